# Damping curve found by optimize_curve (2026-12-16T03:13:08+00:00): quarter_car, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 90 km/h.
# Convergence history: D_90.history.csv. Reproduce with:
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
      coefficients: [500.0, 2000.0, 2000.0, 2000.0, 2000.0, 500.00030000003846, 500.0, 563.8211019311001]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:13:08+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
      speed_kmh: 90.0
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
      pso_restarts: 3
      pso_polish_steps: 14
      pso_polish_nfev: 126
      wall_time_s: 274.547
      best_cost: 1.757686671002537
      travel_rms: 0.04289695219656065
      tyre_load_rms: 3588.2515332117855
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.7731711752471249
      travel_rms_c_min: 0.04513681380808387
      tyre_load_rms_c_min: 3709.5531338532724
      c_max: 2000.0
      cost_c_max: 2.538550291691777
      travel_rms_c_max: 0.021748129633876446
      tyre_load_rms_c_max: 2203.6442295957295
      best_constant_c: 521.875
      best_constant_cost: 1.772420258013588
      best_constant_travel_rms: 0.04409869404155034
      best_constant_tyre_load_rms: 3635.9333571032316
      best_constant_feasible: true
      gain_vs_c_min_pct: -0.8732661832510202
      gain_vs_c_max_pct: -30.760218666727525
      gain_vs_best_constant_pct: -0.831269386841893
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: D_90.history.csv
