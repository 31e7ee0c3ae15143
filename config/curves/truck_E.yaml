# Damping curve found by optimize_curve (2026-12-15T06:19:07+00:00): truck, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 50 km/h.
# Convergence history: truck_E.history.csv. Reproduce with:
# optimize_curve --model truck --form multipoint --grades B,C,D,E --speed-kmh 50 --duration 50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/truck_{grade}.yaml' --quiet
controller_node:
  ros__parameters:
    mode: curve
    dampers: [cab_fl, cab_fr, cab_rl, cab_rr]
    c_min: 500.0
    c_max: 3000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [773.5329808155041, 500.0, 500.0, 3000.0, 3000.0, 2237.674309246273, 1119.6517117473406,
        1295.8593575516923]
    provenance:
      generator: optimize_curve
      date: '2026-12-15T06:19:07+00:00'
      command: optimize_curve --model truck --form multipoint --grades B,C,D,E --speed-kmh 50 --duration
        50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/truck_{grade}.yaml' --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
      speed_kmh: 50.0
      duration_s: 50.0
      dt_s: 0.001
      road_seeds: [1]
      discard_s: 6.0
      cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k = 0.63
        and 0.4), m/s^2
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
      pso_nit: 494
      pso_nfev: 5010
      pso_reason: max_iter
      pso_restarts: 8
      pso_polish_steps: 12
      pso_polish_nfev: 108
      wall_time_s: 295.572
      best_cost: 1.6552268984553293
      travel_rms: 0.06416322714291267
      tyre_load_rms: 28095.913805665245
      feasible: true
      c_min: 500.0
      cost_c_min: 1.8901811160916508
      travel_rms_c_min: 0.0859916657419781
      tyre_load_rms_c_min: 28108.049085016457
      c_max: 3000.0
      cost_c_max: 2.16769241742034
      travel_rms_c_max: 0.035899815646313955
      tyre_load_rms_c_max: 28079.248324436125
      best_constant_c: 1026.0416666666665
      best_constant_cost: 1.6647268636966313
      best_constant_travel_rms: 0.06323573173689
      best_constant_tyre_load_rms: 28096.524557287405
      best_constant_feasible: true
      gain_vs_c_min_pct: -12.430248912979247
      gain_vs_c_max_pct: -23.641062488693365
      gain_vs_best_constant_pct: -0.5706620976973165
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: truck_E.history.csv
