# Damping curve found by optimize_curve (2026-12-16T03:20:21+00:00): truck, multipoint, ISO 8608 class B (eq. 4 filtered white noise), 70 km/h.
# Convergence history: B_70.history.csv. Reproduce with:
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
      coefficients: [782.7373088513821, 1740.26324757964, 747.8627677997589, 1402.3441150027688, 1256.958450986423,
        1115.2272436156204, 2068.067578832372, 2242.289153684764]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:20:21+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class B (eq. 4 filtered white noise)
      road_grade: B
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
      wall_time_s: 185.241
      best_cost: 0.232988540282285
      travel_rms: 0.008603952692468572
      tyre_load_rms: 4161.541577528676
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.2722378509257083
      travel_rms_c_min: 0.012550043037517871
      tyre_load_rms_c_min: 4167.676016112939
      c_max: 3000.0
      cost_c_max: 0.28215203122808347
      travel_rms_c_max: 0.004751363644219933
      tyre_load_rms_c_max: 4154.92940973366
      best_constant_c: 1184.8958333333333
      best_constant_cost: 0.23385191947906592
      best_constant_travel_rms: 0.008514684142729096
      best_constant_tyre_load_rms: 4161.470758477447
      best_constant_feasible: true
      gain_vs_c_min_pct: -14.417286394952534
      gain_vs_c_max_pct: -17.424468196032993
      gain_vs_best_constant_pct: -0.36919910629948927
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: B_70.history.csv
