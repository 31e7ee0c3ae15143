# Damping curve found by optimize_curve (2026-12-16T03:17:44+00:00): quarter_car, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 50 km/h.
# Convergence history: E_50.history.csv. Reproduce with:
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
      coefficients: [809.6125609121217, 1786.2851704758234, 1999.24320655778, 1438.931667794472, 1448.6473318235364,
        524.7215317067837, 1781.8706591270452, 930.7395480045909]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:17:44+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
      speed_kmh: 50.0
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
      pso_nit: 200
      pso_nfev: 2005
      pso_reason: max_iter
      pso_restarts: 2
      pso_polish_steps: 23
      pso_polish_nfev: 207
      wall_time_s: 146.978
      best_cost: 2.815680137309456
      travel_rms: 0.04999282351586359
      tyre_load_rms: 4302.547811158236
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 2.664193382257804
      travel_rms_c_min: 0.06861757921173099
      tyre_load_rms_c_min: 5537.678447996119
      c_max: 2000.0
      cost_c_max: 3.790110159360084
      travel_rms_c_max: 0.033014433995813004
      tyre_load_rms_c_max: 3289.4172349446385
      best_constant_c: 890.625
      best_constant_cost: 2.837875701200866
      best_constant_travel_rms: 0.049966065902039024
      best_constant_tyre_load_rms: 4271.421703472724
      best_constant_feasible: true
      gain_vs_c_min_pct: 5.686027000159899
      gain_vs_c_max_pct: -25.7098073955494
      gain_vs_best_constant_pct: -0.782118958981104
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: E_50.history.csv
