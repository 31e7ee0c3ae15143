# Damping curve found by optimize_curve (2026-12-16T03:14:00+00:00): truck, multipoint, ISO 8608 class B (eq. 4 filtered white noise), 30 km/h.
# Convergence history: B_30.history.csv. Reproduce with:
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
      coefficients: [814.2776584973204, 2212.749065028414, 1661.1221826070996, 1105.3739369882537, 1704.6249359707588,
        1056.3154714922664, 2589.949073785508, 2845.2329047296403]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:14:00+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class B (eq. 4 filtered white noise)
      road_grade: B
      speed_kmh: 30.0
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
      wall_time_s: 304.712
      best_cost: 0.13453688265140779
      travel_rms: 0.004863431563656875
      tyre_load_rms: 2790.048812039519
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.17790231446929158
      travel_rms_c_min: 0.007981212100229174
      tyre_load_rms_c_min: 2788.310530881229
      c_max: 3000.0
      cost_c_max: 0.16159021031776358
      travel_rms_c_max: 0.0029143356105879124
      tyre_load_rms_c_max: 2792.15604331823
      best_constant_c: 1395.8333333333335
      best_constant_cost: 0.13483234817906092
      best_constant_travel_rms: 0.004852173896463625
      best_constant_tyre_load_rms: 2790.0976374975126
      best_constant_feasible: true
      gain_vs_c_min_pct: -24.375979563418937
      gain_vs_c_max_pct: -16.741934807285674
      gain_vs_best_constant_pct: -0.21913549058772963
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: B_30.history.csv
