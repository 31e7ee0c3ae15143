# Damping curve found by optimize_curve (2026-12-16T05:49:19+00:00): quarter_car, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 70 km/h.
# Convergence history: D_70.history.csv. Reproduce with:
# optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations 100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml --overwrite --quiet --note 'Reduced budget to fit the session (machine shared, load 10-16): 100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper'"'"'s budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate'"'"'s noise; where c_max cannot meet it, c_max'"'"'s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'
controller_node:
  ros__parameters:
    mode: curve
    dampers: [qc]
    c_min: 500.0
    c_max: 2000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [500.0, 2000.0, 2000.0, 2000.0, 2000.0, 500.0, 1767.9929005260612, 500.0]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T05:49:19+00:00'
      command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
        E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations 100
        --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml --overwrite
        --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 100 iterations
        x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s budget is 500 x 10
        on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed damper rattle space
        of +-0.15 m (the paper gives none). Each cell is optimized under a design limit with a margin
        for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows
        (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise; where c_max cannot meet
        it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'''
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
      speed_kmh: 70.0
      duration_s: 30.0
      dt_s: 0.001
      road_seeds: [1, 2]
      discard_s: 3.0
      cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
      pso_schedule: ours
      pso_particles: 10
      pso_iterations: 100
      pso_c1: 2.0
      pso_c2: 2.0
      pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
      pso_boundary: clip
      pso_v_max_fraction: 0.2
      pso_restarts_allowed: 1000
      pso_polish_fraction: 0.2
      pso_seed: 1
      pso_rng: numpy.random.default_rng([1, 2])
      pso_nit: 98
      pso_nfev: 1004
      pso_reason: max_iter
      pso_restarts: 4
      pso_polish_steps: 22
      pso_polish_nfev: 198
      wall_time_s: 47.954
      best_cost: 1.5845854486803042
      travel_rms: 0.03944109558440005
      tyre_load_rms: 3297.9633121434226
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.5985668436832923
      travel_rms_c_min: 0.04017123439213828
      tyre_load_rms_c_min: 3326.0531289371747
      c_max: 2000.0
      cost_c_max: 2.3347859252685605
      travel_rms_c_max: 0.020393133435669314
      tyre_load_rms_c_max: 1993.393100501131
      best_constant_c: 515.625
      best_constant_cost: 1.5996107142565195
      best_constant_travel_rms: 0.03959014002347762
      best_constant_tyre_load_rms: 3278.597170820498
      best_constant_feasible: true
      gain_vs_c_min_pct: -0.8746206052149375
      gain_vs_c_max_pct: -32.131445905558294
      gain_vs_best_constant_pct: -0.9393076354329621
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      travel_margin_z: 2.0
      design_max_travel_rms: 0.03963102132714742
      design_capped_at_c_max: false
      travel_spread_window_s: 20.0
      travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012, 1013,
        1014, 1015, 1016, 1017, 1018, 1019, 1020]
      travel_spread_c: 500.0
      travel_spread_cv_window: 0.11175108307825936
      travel_spread_cv: 0.13081896864653572
      p_window_within_limit: 0.9796434850632819
      margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2 =
        cv_window^2 (1 + window / (roads x (duration - discard)))
      history_csv: D_70.history.csv
