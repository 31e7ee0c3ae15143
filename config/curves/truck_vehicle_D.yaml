# Damping curve found by optimize_curve (2026-12-16T03:58:14+00:00): truck, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 50 km/h.
# Convergence history: truck_vehicle_D.history.csv. Reproduce with:
# optimize_curve --plant-config config/truck_vehicle.yaml --iterations 100 --out config/curves/truck_vehicle_D.yaml --quiet
controller_node:
  ros__parameters:
    mode: curve
    dampers: [cab_fl, cab_fr, cab_rl, cab_rr]
    c_min: 500.0
    c_max: 3000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [714.5350464844573, 898.9194467308355, 794.5580632412988, 2951.4282453276955, 2929.9336696839828,
        1140.8183892499785, 1068.139608051878, 1131.6150038864478]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:58:14+00:00'
      command: optimize_curve --plant-config config/truck_vehicle.yaml --iterations 100 --out config/curves/truck_vehicle_D.yaml
        --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
      speed_kmh: 50.0
      duration_s: 50.0
      dt_s: 0.001
      road_seeds: [1]
      discard_s: 6.0
      cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k = 0.63
        and 0.4), m/s^2
      plant_config: config/truck_vehicle.yaml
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
      pso_nit: 100
      pso_nfev: 1007
      pso_reason: max_iter
      pso_restarts: 1
      pso_polish_steps: 12
      pso_polish_nfev: 108
      wall_time_s: 1863.879
      best_cost: 0.8297448648291436
      travel_rms: 0.03260302339553595
      tyre_load_rms: 14047.658813635002
      feasible: true
      c_min: 500.0
      cost_c_min: 0.9602154192296389
      travel_rms_c_min: 0.04327073523630572
      tyre_load_rms_c_min: 14054.240180082275
      c_max: 3000.0
      cost_c_max: 0.9427217939758202
      travel_rms_c_max: 0.023126062954669558
      tyre_load_rms_c_max: 14041.62682044447
      best_constant_c: 1028.6458333333333
      best_constant_cost: 0.8455884229743448
      best_constant_travel_rms: 0.031749786621728934
      best_constant_tyre_load_rms: 14048.362276167229
      best_constant_feasible: true
      gain_vs_c_min_pct: -13.587633752556194
      gain_vs_c_max_pct: -11.984121918960788
      gain_vs_best_constant_pct: -1.8736725473927018
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: truck_vehicle_D.history.csv
