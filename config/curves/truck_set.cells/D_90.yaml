# Damping curve found by optimize_curve (2026-12-16T03:48:20+00:00): truck, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 90 km/h.
# Convergence history: D_90.history.csv. Reproduce with:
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
      coefficients: [984.6978784904146, 1341.5643683292476, 1575.189615453116, 2757.5299924244505, 2346.025151058943,
        1073.9020197288032, 500.00045126801683, 1122.0616040998339]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:48:20+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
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
      wall_time_s: 173.989
      best_cost: 0.9875011275976032
      travel_rms: 0.037171937282878556
      tyre_load_rms: 19233.526845886317
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.12684708275234
      travel_rms_c_min: 0.051812877871812345
      tyre_load_rms_c_min: 19229.52613286833
      c_max: 3000.0
      cost_c_max: 1.2501502630447265
      travel_rms_c_max: 0.0199531992221176
      tyre_load_rms_c_max: 19243.56890916458
      best_constant_c: 1083.3333333333333
      best_constant_cost: 0.9926858620502267
      best_constant_travel_rms: 0.036855449963767724
      best_constant_tyre_load_rms: 19233.745147308313
      best_constant_feasible: true
      gain_vs_c_min_pct: -12.366003984709472
      gain_vs_c_max_pct: -21.009405286004935
      gain_vs_best_constant_pct: -0.5222935725019084
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: D_90.history.csv
