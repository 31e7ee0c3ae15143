# Damping curve found by optimize_curve (2026-12-15T06:07:35+00:00): truck, multipoint, ISO 8608 class C (eq. 4 filtered white noise), 50 km/h.
# Convergence history: truck_C.history.csv. Reproduce with:
# optimize_curve --model truck --form multipoint --grades B,C,D,E --speed-kmh 50 --duration 50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/truck_{grade}.yaml' --quiet
controller_node:
  ros__parameters:
    mode: curve
    dampers: [cab_fl, cab_fr, cab_rl, cab_rr]
    c_min: 500.0
    c_max: 3000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [500.0, 813.7260856298338, 859.8725455551207, 500.0, 1415.2881259976741, 1286.771109937145,
        1156.1618736941814, 1753.4368462992218]
    provenance:
      generator: optimize_curve
      date: '2026-12-15T06:07:35+00:00'
      command: optimize_curve --model truck --form multipoint --grades B,C,D,E --speed-kmh 50 --duration
        50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/truck_{grade}.yaml' --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class C (eq. 4 filtered white noise)
      road_grade: C
      speed_kmh: 50.0
      duration_s: 50.0
      dt_s: 0.001
      road_seeds: [1]
      discard_s: 6.0
      cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k = 0.63
        and 0.4), m/s^2
      pso_schedule: ours
      pso_particles: 10
      pso_iterations: 500
      pso_c1: 2.0
      pso_c2: 2.0
      pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
      pso_boundary: clip
      pso_v_max_fraction: 0.2
      pso_restarts_allowed: 1000
      pso_polish_fraction: 0.2
      pso_seed: 1
      pso_rng: numpy.random.default_rng([1, 2])
      pso_nit: 492
      pso_nfev: 5004
      pso_reason: max_iter
      pso_restarts: 9
      pso_polish_steps: 7
      pso_polish_nfev: 63
      wall_time_s: 413.377
      best_cost: 0.4136360638953077
      travel_rms: 0.01599526982050109
      tyre_load_rms: 7024.285555463232
      feasible: true
      c_min: 500.0
      cost_c_min: 0.4725452790229127
      travel_rms_c_min: 0.021497916435494525
      tyre_load_rms_c_min: 7027.012271254114
      c_max: 3000.0
      cost_c_max: 0.541923104355085
      travel_rms_c_max: 0.008974953911578489
      tyre_load_rms_c_max: 7019.812081109031
      best_constant_c: 1026.0416666666665
      best_constant_cost: 0.4161817159241578
      best_constant_travel_rms: 0.0158089329342225
      best_constant_tyre_load_rms: 7024.131139321851
      best_constant_feasible: true
      gain_vs_c_min_pct: -12.466364122695772
      gain_vs_c_max_pct: -23.67255417398103
      gain_vs_best_constant_pct: -0.6116683966274961
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: truck_C.history.csv
