# Damping curve found by optimize_curve (2026-12-15T06:14:12+00:00): truck, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 50 km/h.
# Convergence history: truck_D.history.csv. Reproduce with:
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
      coefficients: [737.3348857749779, 777.3228509093129, 500.0, 500.0, 2918.3869978500384, 1267.32680223622,
        1356.4675072265482, 1320.8926030629352]
    provenance:
      generator: optimize_curve
      date: '2026-12-15T06:14:12+00:00'
      command: optimize_curve --model truck --form multipoint --grades B,C,D,E --speed-kmh 50 --duration
        50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/truck_{grade}.yaml' --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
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
      wall_time_s: 396.519
      best_cost: 0.8280403653956923
      travel_rms: 0.03228554763509026
      tyre_load_rms: 14047.935323727275
      feasible: true
      c_min: 500.0
      cost_c_min: 0.9450905580458254
      travel_rms_c_min: 0.04299583287098905
      tyre_load_rms_c_min: 14054.024542508228
      c_max: 3000.0
      cost_c_max: 1.08384620871017
      travel_rms_c_max: 0.017949907823156978
      tyre_load_rms_c_max: 14039.624162218062
      best_constant_c: 1026.0416666666665
      best_constant_cost: 0.8323634318483156
      best_constant_travel_rms: 0.031617865868445
      best_constant_tyre_load_rms: 14048.262278643702
      best_constant_feasible: true
      gain_vs_c_min_pct: -12.385076927671268
      gain_vs_c_max_pct: -23.601673490088515
      gain_vs_best_constant_pct: -0.5193724624619422
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: truck_D.history.csv
