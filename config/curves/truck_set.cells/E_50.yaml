# Damping curve found by optimize_curve (2026-12-16T03:52:33+00:00): truck, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 50 km/h.
# Convergence history: E_50.history.csv. Reproduce with:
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
      coefficients: [1248.4409158092822, 1202.994643611448, 1358.5425665053726, 2608.4641299860327, 2449.785394163925,
        559.8583474945167, 1664.6633590552403, 1250.9325340644143]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:52:33+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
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
      wall_time_s: 135.844
      best_cost: 1.5552671193965661
      travel_rms: 0.05855399901906962
      tyre_load_rms: 28267.888808096366
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.9251522490616897
      travel_rms_c_min: 0.08926295063111257
      tyre_load_rms_c_min: 28284.56365438574
      c_max: 3000.0
      cost_c_max: 1.8710865280382682
      travel_rms_c_max: 0.033853004049094505
      tyre_load_rms_c_max: 28255.691467910565
      best_constant_c: 1289.0625
      best_constant_cost: 1.5574854082541434
      best_constant_travel_rms: 0.05794336363175107
      best_constant_tyre_load_rms: 28266.858159908526
      best_constant_feasible: true
      gain_vs_c_min_pct: -19.21329234326292
      gain_vs_c_max_pct: -16.8789312471199
      gain_vs_best_constant_pct: -0.14242758524870558
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: E_50.history.csv
