# Damping curve found by optimize_curve (2026-12-16T03:32:08+00:00): truck, multipoint, ISO 8608 class C (eq. 4 filtered white noise), 70 km/h.
# Convergence history: C_70.history.csv. Reproduce with:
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
      coefficients: [1358.2161606558645, 671.4269765783522, 1296.6239737529181, 1133.9069104384967, 1086.801256930947,
        1471.0637770375877, 1156.6396851363947, 1419.229138263381]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:32:08+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class C (eq. 4 filtered white noise)
      road_grade: C
      speed_kmh: 70.0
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
      wall_time_s: 220.853
      best_cost: 0.46525707305458613
      travel_rms: 0.017176095380592674
      tyre_load_rms: 8322.972649934254
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.5444757018514166
      travel_rms_c_min: 0.025100086075035742
      tyre_load_rms_c_min: 8335.352032225877
      c_max: 3000.0
      cost_c_max: 0.5643040624561669
      travel_rms_c_max: 0.009502727288439866
      tyre_load_rms_c_max: 8309.85881946732
      best_constant_c: 1184.8958333333333
      best_constant_cost: 0.46770383895813183
      best_constant_travel_rms: 0.01702936828545819
      best_constant_tyre_load_rms: 8322.941516954894
      best_constant_feasible: true
      gain_vs_c_min_pct: -14.549525080266779
      gain_vs_c_max_pct: -17.552060314872254
      gain_vs_best_constant_pct: -0.5231442848526058
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: C_70.history.csv
