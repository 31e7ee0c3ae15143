# Damping curve found by optimize_curve (2026-12-16T05:52:08+00:00): truck, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 50 km/h.
# Convergence history: E_50.history.csv. Reproduce with:
# optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations 40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite --quiet --note 'Reduced budget to fit the session (machine shared, load 10-16): 40 iterations x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper'"'"'s budget is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate'"'"'s noise; where c_max cannot meet it, c_max'"'"'s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'
controller_node:
  ros__parameters:
    mode: curve
    dampers: [cab_fl, cab_fr, cab_rl, cab_rr]
    c_min: 500.0
    c_max: 3000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [1748.6488569139874, 1749.7988568740475, 1749.9519282875326, 1750.0295752995821,
        1749.9097598891371, 1749.932953134744, 1749.8121502972524, 1748.6893803249222]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T05:52:08+00:00'
      command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade E
        --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations 40 --particles
        8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite --quiet --note
        ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations x 8 particles
        on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget is 500 x 10 on
        50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount
        travel (the paper gives none). Each cell is optimized under a design limit with a margin for
        fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20
        roads, seeds 1001-1020) with the training estimate''"''"''s noise; where c_max cannot meet it,
        c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'''
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
      speed_kmh: 50.0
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
      wall_time_s: 42.529
      best_cost: 1.6017364400852674
      travel_rms: 0.048403092292416884
      tyre_load_rms: 28261.06284529122
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.9251522490618376
      travel_rms_c_min: 0.08926295063111427
      tyre_load_rms_c_min: 28284.563654309255
      c_max: 3000.0
      cost_c_max: 1.871086528038368
      travel_rms_c_max: 0.033853004049101194
      tyre_load_rms_c_max: 28255.6914678336
      best_constant_c: 1750.0
      best_constant_cost: 1.6019255723138583
      best_constant_travel_rms: 0.048382524099083835
      best_constant_tyre_load_rms: 28261.051614755208
      best_constant_feasible: true
      gain_vs_c_min_pct: -16.799492566584107
      gain_vs_c_max_pct: -14.395383854079958
      gain_vs_best_constant_pct: -0.011806555301929755
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      travel_margin_z: 2.0
      design_max_travel_rms: 0.048413689714130126
      design_capped_at_c_max: false
      travel_spread_window_s: 20.0
      travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013,
        1014, 1015, 1016, 1017, 1018, 1019, 1020]
      travel_spread_c: 1289.0625
      travel_spread_cv_window: 0.07678414206304186
      travel_spread_cv: 0.11965944296214494
      p_window_within_limit: 0.97737201974853
      margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2 =
        cv_window^2 (1 + window / (roads x (duration - discard)))
      history_csv: E_50.history.csv
