# Damping curve found by optimize_curve (2026-12-16T03:56:14+00:00): truck, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 90 km/h.
# Convergence history: E_90.history.csv. Reproduce with:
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
      coefficients: [1513.925091330024, 1817.2516393656601, 1975.1550545663276, 1137.3886915426765, 1438.4549666557393,
        1326.1336507571289, 1791.0457712731647, 1628.9864077423827]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:56:14+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
      speed_kmh: 90.0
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
      wall_time_s: 115.879
      best_cost: 2.061030926506045
      travel_rms: 0.05991404320359364
      tyre_load_rms: 38474.6739792884
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 2.25369416550468
      travel_rms_c_min: 0.10362575574362469
      tyre_load_rms_c_min: 38459.05226573666
      c_max: 3000.0
      cost_c_max: 2.500300526089453
      travel_rms_c_max: 0.0399063984442352
      tyre_load_rms_c_max: 38487.13781832916
      best_constant_c: 1575.5208333333335
      best_constant_cost: 2.05686617259647
      best_constant_travel_rms: 0.059996731008916955
      best_constant_tyre_load_rms: 38474.34205855314
      best_constant_feasible: true
      gain_vs_c_min_pct: -8.548774804832105
      gain_vs_c_max_pct: -17.56867204561363
      gain_vs_best_constant_pct: 0.20248054856761843
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: E_90.history.csv
