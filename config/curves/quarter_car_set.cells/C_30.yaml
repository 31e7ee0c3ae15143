# Damping curve found by optimize_curve (2026-12-16T02:59:20+00:00): quarter_car, multipoint, ISO 8608 class C (eq. 4 filtered white noise), 30 km/h.
# Convergence history: C_30.history.csv. Reproduce with:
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
      coefficients: [500.0, 677.7421808694822, 1108.1111193305437, 2000.0, 935.0389794322357, 500.0,
        599.0643498301359, 500.0]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T02:59:20+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class C (eq. 4 filtered white noise)
      road_grade: C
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
      pso_nfev: 2004
      pso_reason: max_iter
      pso_restarts: 3
      pso_polish_steps: 13
      pso_polish_nfev: 117
      wall_time_s: 150.681
      best_cost: 0.510763565543944
      travel_rms: 0.012290247368962176
      tyre_load_rms: 1030.2478670284752
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.5171635341819466
      travel_rms_c_min: 0.013366278841282504
      tyre_load_rms_c_min: 1072.8276078448205
      c_max: 2000.0
      cost_c_max: 0.734301838709229
      travel_rms_c_max: 0.006430207541361108
      tyre_load_rms_c_max: 637.2632058028422
      best_constant_c: 532.8125
      best_constant_cost: 0.5166709400306548
      best_constant_travel_rms: 0.012911462770471208
      best_constant_tyre_load_rms: 1041.3903603351428
      best_constant_feasible: true
      gain_vs_c_min_pct: -1.2375135165177742
      gain_vs_c_max_pct: -30.44228699715982
      gain_vs_best_constant_pct: -1.1433533471730262
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: C_30.history.csv
