# Damping curve found by optimize_curve (2026-12-15T05:28:41+00:00): quarter_car, multipoint, ISO 8608 class B (eq. 4 filtered white noise), 50 km/h.
# Convergence history: quarter_car_B.history.csv. Reproduce with:
# optimize_curve --model quarter_car --form multipoint --grades B,C,D,E --speed-kmh 50 --duration 50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/quarter_car_{grade}.yaml' --quiet
controller_node:
  ros__parameters:
    mode: curve
    dampers: [qc]
    c_min: 500.0
    c_max: 2000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [500.0, 500.0, 500.0, 2000.0, 784.302439050461, 744.5824125830183, 500.0, 500.0]
    provenance:
      generator: optimize_curve
      date: '2026-12-15T05:28:41+00:00'
      command: optimize_curve --model quarter_car --form multipoint --grades B,C,D,E --speed-kmh 50 --duration
        50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/quarter_car_{grade}.yaml' --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class B (eq. 4 filtered white noise)
      road_grade: B
      speed_kmh: 50.0
      duration_s: 50.0
      dt_s: 0.001
      road_seeds: [1]
      discard_s: 3.0
      cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
      pso_schedule: ours
      pso_particles: 10
      pso_iterations: 500
      pso_c1: 2.0
      pso_c2: 2.0
      pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
      pso_boundary: clip
      pso_v_max_fraction: 0.2
      pso_restarts_allowed: 1000
      pso_polish_fraction: 0.2
      pso_seed: 1
      pso_rng: numpy.random.default_rng([1, 2])
      pso_nit: 492
      pso_nfev: 5004
      pso_reason: max_iter
      pso_restarts: 9
      pso_polish_steps: 7
      pso_polish_nfev: 63
      wall_time_s: 38.714
      best_cost: 0.3356883617176877
      travel_rms: 0.008201515412771915
      tyre_load_rms: 670.4845137431658
      feasible: true
      c_min: 500.0
      cost_c_min: 0.34044863012545273
      travel_rms_c_min: 0.008949138630633442
      tyre_load_rms_c_min: 696.4460929914319
      c_max: 2000.0
      cost_c_max: 0.4796785688563126
      travel_rms_c_max: 0.004199835240739191
      tyre_load_rms_c_max: 414.1766594447279
      best_constant_c: 546.875
      best_constant_cost: 0.33977016916126007
      best_constant_travel_rms: 0.00851265905084208
      best_constant_tyre_load_rms: 667.8860812113276
      best_constant_feasible: true
      gain_vs_c_min_pct: -1.3982339732167337
      gain_vs_c_max_pct: -30.018061361786017
      gain_vs_best_constant_pct: -1.2013436770062946
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: quarter_car_B.history.csv
