# Damping curve found by optimize_curve (2026-12-16T02:55:51+00:00): quarter_car, multipoint, ISO 8608 class B (eq. 4 filtered white noise), 70 km/h.
# Convergence history: B_70.history.csv. Reproduce with:
# optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations 200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml --quiet
controller_node:
  ros__parameters:
    mode: curve
    dampers: [qc]
    c_min: 500.0
    c_max: 2000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [500.0, 500.0, 977.5027997216814, 2000.0, 500.0, 500.0, 500.0, 500.0]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T02:55:51+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class B (eq. 4 filtered white noise)
      road_grade: B
      speed_kmh: 70.0
      duration_s: 30.0
      dt_s: 0.001
      road_seeds: [1]
      discard_s: 3.0
      cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
      pso_schedule: ours
      pso_particles: 10
      pso_iterations: 200
      pso_c1: 2.0
      pso_c2: 2.0
      pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
      pso_boundary: clip
      pso_v_max_fraction: 0.2
      pso_restarts_allowed: 1000
      pso_polish_fraction: 0.2
      pso_seed: 1
      pso_rng: numpy.random.default_rng([1, 2])
      pso_nit: 198
      pso_nfev: 2005
      pso_reason: max_iter
      pso_restarts: 3
      pso_polish_steps: 12
      pso_polish_nfev: 108
      wall_time_s: 41.129
      best_cost: 0.3883643668199839
      travel_rms: 0.009325536346499876
      tyre_load_rms: 791.0467967492768
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.3926756093772819
      travel_rms_c_min: 0.010062008384811331
      tyre_load_rms_c_min: 818.5250012787507
      c_max: 2000.0
      cost_c_max: 0.5601826106613934
      travel_rms_c_max: 0.004843485107802848
      tyre_load_rms_c_max: 486.22014887044554
      best_constant_c: 526.5625
      best_constant_cost: 0.3924294547184311
      best_constant_travel_rms: 0.009782599348380825
      best_constant_tyre_load_rms: 798.9328326155963
      best_constant_feasible: true
      gain_vs_c_min_pct: -1.0979145264802481
      gain_vs_c_max_pct: -30.67182746685908
      gain_vs_best_constant_pct: -1.0358773658730391
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: B_70.history.csv
