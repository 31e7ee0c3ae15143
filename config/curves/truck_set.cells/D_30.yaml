# Damping curve found by optimize_curve (2026-12-16T03:39:14+00:00): truck, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 30 km/h.
# Convergence history: D_30.history.csv. Reproduce with:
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
      coefficients: [1475.450089121525, 1073.8844850058144, 1054.458503320331, 1115.130401153221, 2407.6757740936173,
        1731.263050232249, 1700.8303481637427, 1394.2028423371266]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:39:14+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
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
      wall_time_s: 189.877
      best_cost: 0.5377968059343926
      travel_rms: 0.019465907427349747
      tyre_load_rms: 11160.32005653874
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.7116092578771663
      travel_rms_c_min: 0.031924848400916694
      tyre_load_rms_c_min: 11153.242123524917
      c_max: 3000.0
      cost_c_max: 0.6463608412710543
      travel_rms_c_max: 0.01165734244235165
      tyre_load_rms_c_max: 11168.62417327292
      best_constant_c: 1395.8333333333335
      best_constant_cost: 0.5393293927162437
      best_constant_travel_rms: 0.0194086955858545
      best_constant_tyre_load_rms: 11160.39054999005
      best_constant_feasible: true
      gain_vs_c_min_pct: -24.425265694446065
      gain_vs_c_max_pct: -16.796196242825122
      gain_vs_best_constant_pct: -0.2841652619992474
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: D_30.history.csv
