# Damping curve found by optimize_curve (2026-12-15T05:29:21+00:00): quarter_car, multipoint, ISO 8608 class C (eq. 4 filtered white noise), 50 km/h.
# Convergence history: quarter_car_C.history.csv. Reproduce with:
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
      coefficients: [500.0, 682.6509117627866, 1115.5643842243803, 2000.0, 2000.0, 500.0, 1119.1932716572949,
        500.0]
    provenance:
      generator: optimize_curve
      date: '2026-12-15T05:29:21+00:00'
      command: optimize_curve --model quarter_car --form multipoint --grades B,C,D,E --speed-kmh 50 --duration
        50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/quarter_car_{grade}.yaml' --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class C (eq. 4 filtered white noise)
      road_grade: C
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
      wall_time_s: 39.1
      best_cost: 0.6702146295010672
      travel_rms: 0.016390399870113845
      tyre_load_rms: 1333.3953761358578
      feasible: true
      c_min: 500.0
      cost_c_min: 0.6808972602509055
      travel_rms_c_min: 0.017898277261266884
      tyre_load_rms_c_min: 1392.8921859828638
      c_max: 2000.0
      cost_c_max: 0.9593571377126252
      travel_rms_c_max: 0.008399670481478381
      tyre_load_rms_c_max: 828.3533188894557
      best_constant_c: 546.875
      best_constant_cost: 0.6795403383225201
      best_constant_travel_rms: 0.01702531810168416
      best_constant_tyre_load_rms: 1335.7721624226551
      best_constant_feasible: true
      gain_vs_c_min_pct: -1.5689049396236054
      gain_vs_c_max_pct: -30.13919392948431
      gain_vs_best_constant_pct: -1.372355443162343
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: quarter_car_C.history.csv
