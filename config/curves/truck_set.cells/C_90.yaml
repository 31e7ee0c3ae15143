# Damping curve found by optimize_curve (2026-12-16T03:36:04+00:00): truck, multipoint, ISO 8608 class C (eq. 4 filtered white noise), 90 km/h.
# Convergence history: C_90.history.csv. Reproduce with:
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
      coefficients: [973.2840624340155, 814.0006186380989, 1370.0039202168532, 653.6827628619388, 1400.818420884736,
        1047.4113574233997, 973.0826338548967, 1580.6039375758735]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:36:04+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class C (eq. 4 filtered white noise)
      road_grade: C
      speed_kmh: 90.0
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
      wall_time_s: 235.341
      best_cost: 0.4935972592227564
      travel_rms: 0.018389275509762795
      tyre_load_rms: 9617.139688727106
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.56342354137617
      travel_rms_c_min: 0.025906438935906172
      tyre_load_rms_c_min: 9614.763066434165
      c_max: 3000.0
      cost_c_max: 0.6250751315223633
      travel_rms_c_max: 0.0099765996110588
      tyre_load_rms_c_max: 9621.78445458229
      best_constant_c: 1083.3333333333333
      best_constant_cost: 0.49634293102511334
      best_constant_travel_rms: 0.018427724981883862
      best_constant_tyre_load_rms: 9616.872573654156
      best_constant_feasible: true
      gain_vs_c_min_pct: -12.393213457652475
      gain_vs_c_max_pct: -21.033931069917
      gain_vs_best_constant_pct: -0.5531803982150474
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: C_90.history.csv
