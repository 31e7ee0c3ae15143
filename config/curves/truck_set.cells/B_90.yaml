# Damping curve found by optimize_curve (2026-12-16T03:22:31+00:00): truck, multipoint, ISO 8608 class B (eq. 4 filtered white noise), 90 km/h.
# Convergence history: B_90.history.csv. Reproduce with:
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
      coefficients: [2146.763151278604, 500.38815880863183, 1065.5868733691884, 1277.6586794595753, 990.8563756758904,
        928.192474322052, 2097.223405631913, 2385.158579279014]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:22:31+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class B (eq. 4 filtered white noise)
      road_grade: B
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
      wall_time_s: 129.526
      best_cost: 0.24693255719909785
      travel_rms: 0.009242043590319837
      tyre_load_rms: 4808.397318535568
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.281711770688085
      travel_rms_c_min: 0.012953219467953086
      tyre_load_rms_c_min: 4807.3815332170825
      c_max: 3000.0
      cost_c_max: 0.31253756576118163
      travel_rms_c_max: 0.0049882998055294
      tyre_load_rms_c_max: 4810.892227291145
      best_constant_c: 1083.3333333333333
      best_constant_cost: 0.24817146551255667
      best_constant_travel_rms: 0.009213862490941931
      best_constant_tyre_load_rms: 4808.436286827078
      best_constant_feasible: true
      gain_vs_c_min_pct: -12.345672814465091
      gain_vs_c_max_pct: -20.991079393065448
      gain_vs_best_constant_pct: -0.49921465020165146
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: B_90.history.csv
