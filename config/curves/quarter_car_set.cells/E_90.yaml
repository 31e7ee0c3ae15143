# Damping curve found by optimize_curve (2026-12-16T03:21:45+00:00): quarter_car, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 90 km/h.
# Convergence history: E_90.history.csv. Reproduce with:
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
      coefficients: [1469.5542716247883, 1848.9491883384023, 1945.7818929369919, 1723.6020293496404,
        1994.410088838858, 1473.390672710324, 769.5229191602429, 1538.267170402705]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:21:45+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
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
      pso_nit: 200
      pso_nfev: 2010
      pso_reason: max_iter
      pso_restarts: 3
      pso_polish_steps: 27
      pso_polish_nfev: 243
      wall_time_s: 103.493
      best_cost: 4.5039909706559795
      travel_rms: 0.04999999104623355
      tyre_load_rms: 4727.281782284398
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 3.5463423504942497
      travel_rms_c_min: 0.09027362761616774
      tyre_load_rms_c_min: 7419.106267706545
      c_max: 2000.0
      cost_c_max: 5.077100583383554
      travel_rms_c_max: 0.04349625926775289
      tyre_load_rms_c_max: 4407.288459191459
      best_constant_c: 1509.375
      best_constant_cost: 4.51194169039854
      best_constant_travel_rms: 0.04997869665851156
      best_constant_tyre_load_rms: 4722.729772974491
      best_constant_feasible: true
      gain_vs_c_min_pct: 27.003840168681492
      gain_vs_c_max_pct: -11.288128003673192
      gain_vs_best_constant_pct: -0.17621503751876766
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: E_90.history.csv
