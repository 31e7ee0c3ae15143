# Damping curve found by optimize_curve (2026-12-15T05:30:41+00:00): quarter_car, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 50 km/h.
# Convergence history: quarter_car_E.history.csv. Reproduce with:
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
      coefficients: [500.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 2000.0, 590.8261062368208]
    provenance:
      generator: optimize_curve
      date: '2026-12-15T05:30:41+00:00'
      command: optimize_curve --model quarter_car --form multipoint --grades B,C,D,E --speed-kmh 50 --duration
        50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/quarter_car_{grade}.yaml' --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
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
      wall_time_s: 40.936
      best_cost: 2.6956436135987514
      travel_rms: 0.06740355659919298
      tyre_load_rms: 5335.418625303676
      feasible: true
      c_min: 500.0
      cost_c_min: 2.723589041003622
      travel_rms_c_min: 0.07159310904506754
      tyre_load_rms_c_min: 5571.568743931455
      c_max: 2000.0
      cost_c_max: 3.837428550850501
      travel_rms_c_max: 0.033598681925913525
      tyre_load_rms_c_max: 3313.413275557823
      best_constant_c: 546.875
      best_constant_cost: 2.7181613532900806
      best_constant_travel_rms: 0.06810127240673663
      best_constant_tyre_load_rms: 5343.0886496906205
      best_constant_feasible: true
      gain_vs_c_min_pct: -1.026051543905937
      gain_vs_c_max_pct: -29.753907391935474
      gain_vs_best_constant_pct: -0.8284180651775386
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: quarter_car_E.history.csv
