# Damping curve found by optimize_curve (2026-12-16T03:50:17+00:00): truck, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 30 km/h.
# Convergence history: E_30.history.csv. Reproduce with:
# optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
controller_node:
  ros__parameters:
    mode: curve
    dampers: [cab_fl, cab_fr, cab_rl, cab_rr]
    c_min: 500.0
    c_max: 3000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [1291.0124657083406, 1264.4805804309447, 1170.5080141719377, 2097.3135290040855,
        582.8904035143851, 1822.7397216480792, 1580.5743885941802, 1441.6779004096416]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:50:17+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
      speed_kmh: 30.0
      duration_s: 20.0
      dt_s: 0.001
      road_seeds: [1]
      discard_s: 6.0
      cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k = 0.63
        and 0.4), m/s^2
      pso_schedule: ours
      pso_particles: 8
      pso_iterations: 40
      pso_c1: 2.0
      pso_c2: 2.0
      pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
      pso_boundary: clip
      pso_v_max_fraction: 0.2
      pso_restarts_allowed: 1000
      pso_polish_fraction: 0.2
      pso_seed: 1
      pso_rng: numpy.random.default_rng([1, 2])
      pso_nit: 39
      pso_nfev: 328
      pso_reason: max_iter
      pso_restarts: 0
      pso_polish_steps: 8
      pso_polish_nfev: 72
      wall_time_s: 117.19
      best_cost: 1.0761026903213973
      travel_rms: 0.038957686273967854
      tyre_load_rms: 22320.633599645684
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.4232185157543327
      travel_rms_c_min: 0.06384969680183339
      tyre_load_rms_c_min: 22306.484247049833
      c_max: 3000.0
      cost_c_max: 1.2927216825421086
      travel_rms_c_max: 0.0233146848847033
      tyre_load_rms_c_max: 22337.24834654584
      best_constant_c: 1395.8333333333335
      best_constant_cost: 1.0786587854324874
      best_constant_travel_rms: 0.038817391171709
      best_constant_tyre_load_rms: 22320.7810999801
      best_constant_feasible: true
      gain_vs_c_min_pct: -24.389496172972247
      gain_vs_c_max_pct: -16.75681588280742
      gain_vs_best_constant_pct: -0.2369697577779717
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: E_30.history.csv
