# Damping curve found by optimize_curve (2026-12-16T03:15:17+00:00): quarter_car, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 30 km/h.
# Convergence history: E_30.history.csv. Reproduce with:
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
      coefficients: [500.0, 706.7979508195483, 2000.0, 2000.0, 2000.0, 2000.0, 500.0, 609.1439837779853]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:15:17+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
      speed_kmh: 30.0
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
      pso_nit: 198
      pso_nfev: 2003
      pso_reason: max_iter
      pso_restarts: 2
      pso_polish_steps: 5
      pso_polish_nfev: 45
      wall_time_s: 128.328
      best_cost: 2.0515730339518083
      travel_rms: 0.04999998008251016
      tyre_load_rms: 4079.142117761009
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 2.0686541367277864
      travel_rms_c_min: 0.05346511536513002
      tyre_load_rms_c_min: 4291.310431379282
      c_max: 2000.0
      cost_c_max: 2.937207354836916
      travel_rms_c_max: 0.025720830165444433
      tyre_load_rms_c_max: 2549.052823211369
      best_constant_c: 565.625
      best_constant_cost: 2.0684735305238178
      best_constant_travel_rms: 0.04998037354609557
      best_constant_tyre_load_rms: 4051.31905287874
      best_constant_feasible: true
      gain_vs_c_min_pct: -0.8257109041435506
      gain_vs_c_max_pct: -30.15225736196896
      gain_vs_best_constant_pct: -0.8170516239446202
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: E_30.history.csv
