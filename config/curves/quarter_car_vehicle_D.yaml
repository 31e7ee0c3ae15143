# Damping curve found by optimize_curve (2026-12-16T03:28:05+00:00): quarter_car, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 50 km/h.
# Convergence history: quarter_car_vehicle_D.history.csv. Reproduce with:
# optimize_curve --plant-config config/quarter_car_vehicle.yaml --iterations 150 --out config/curves/quarter_car_vehicle_D.yaml --quiet
controller_node:
  ros__parameters:
    mode: curve
    dampers: [qc]
    c_min: 500.0
    c_max: 2000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [500.0, 2000.0, 1987.0675754696672, 2000.0, 2000.0, 2000.0, 882.7541995883073, 500.0]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:28:05+00:00'
      command: optimize_curve --plant-config config/quarter_car_vehicle.yaml --iterations 150 --out config/curves/quarter_car_vehicle_D.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
      speed_kmh: 50.0
      duration_s: 50.0
      dt_s: 0.001
      road_seeds: [1]
      discard_s: 3.0
      cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
      plant_config: config/quarter_car_vehicle.yaml
      pso_schedule: ours
      pso_particles: 10
      pso_iterations: 150
      pso_c1: 2.0
      pso_c2: 2.0
      pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
      pso_boundary: clip
      pso_v_max_fraction: 0.2
      pso_restarts_allowed: 1000
      pso_polish_fraction: 0.2
      pso_seed: 1
      pso_rng: numpy.random.default_rng([1, 2])
      pso_nit: 150
      pso_nfev: 1502
      pso_reason: max_iter
      pso_restarts: 2
      pso_polish_steps: 26
      pso_polish_nfev: 234
      wall_time_s: 349.135
      best_cost: 1.3425935757832237
      travel_rms: 0.03295249252195958
      tyre_load_rms: 2673.938041811429
      feasible: true
      c_min: 500.0
      cost_c_min: 1.3959469714765538
      travel_rms_c_min: 0.03781636739135337
      tyre_load_rms_c_min: 2935.1346236179447
      c_max: 2000.0
      cost_c_max: 1.4935500692032848
      travel_rms_c_max: 0.023845940335905653
      tyre_load_rms_c_max: 2048.26729954316
      best_constant_c: 607.8125
      best_constant_cost: 1.3812883166895764
      best_constant_travel_rms: 0.033839154213038874
      best_constant_tyre_load_rms: 2670.120260807718
      best_constant_feasible: true
      gain_vs_c_min_pct: -3.822021665829889
      gain_vs_c_max_pct: -10.107226837101413
      gain_vs_best_constant_pct: -2.8013514947472618
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: quarter_car_vehicle_D.history.csv
