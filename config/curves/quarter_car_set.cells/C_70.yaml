# Damping curve found by optimize_curve (2026-12-16T03:02:17+00:00): quarter_car, multipoint, ISO 8608 class C (eq. 4 filtered white noise), 70 km/h.
# Convergence history: C_70.history.csv. Reproduce with:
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
      coefficients: [500.0, 1542.3523943354253, 500.0, 2000.0, 2000.0, 500.0, 500.0, 505.1130572513932]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:02:17+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class C (eq. 4 filtered white noise)
      road_grade: C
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
      pso_nit: 200
      pso_nfev: 2009
      pso_reason: max_iter
      pso_restarts: 3
      pso_polish_steps: 28
      pso_polish_nfev: 252
      wall_time_s: 77.199
      best_cost: 0.7750301124593844
      travel_rms: 0.018714413316528185
      tyre_load_rms: 1585.246533864682
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.7853512187545638
      travel_rms_c_min: 0.020124016769622662
      tyre_load_rms_c_min: 1637.0500025575013
      c_max: 2000.0
      cost_c_max: 1.1203652213227868
      travel_rms_c_max: 0.009686970215605696
      tyre_load_rms_c_max: 972.4402977408911
      best_constant_c: 526.5625
      best_constant_cost: 0.7848589094368622
      best_constant_travel_rms: 0.01956519869676165
      best_constant_tyre_load_rms: 1597.8656652311927
      best_constant_feasible: true
      gain_vs_c_min_pct: -1.3142026202680346
      gain_vs_c_max_pct: -30.823440632660304
      gain_vs_best_constant_pct: -1.2523011281772911
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: C_70.history.csv
