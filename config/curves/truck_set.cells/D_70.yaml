# Damping curve found by optimize_curve (2026-12-16T03:45:26+00:00): truck, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 70 km/h.
# Convergence history: D_70.history.csv. Reproduce with:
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
      coefficients: [953.4822037303519, 1523.331535100687, 1517.0974791736476, 2303.5039664464034, 817.1625978532006,
        701.0002603653996, 1138.195942310993, 1231.0714905070527]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:45:26+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
      speed_kmh: 70.0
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
      wall_time_s: 202.517
      best_cost: 0.9315514463048332
      travel_rms: 0.03445089066688893
      tyre_load_rms: 16646.727862917403
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.0889514037028332
      travel_rms_c_min: 0.050200172150071484
      tyre_load_rms_c_min: 16670.704064451755
      c_max: 3000.0
      cost_c_max: 1.1286081249123339
      travel_rms_c_max: 0.019005454576879733
      tyre_load_rms_c_max: 16619.71763893464
      best_constant_c: 1184.8958333333333
      best_constant_cost: 0.9354076779162637
      best_constant_travel_rms: 0.03405873657091638
      best_constant_tyre_load_rms: 16645.883033909788
      best_constant_feasible: true
      gain_vs_c_min_pct: -14.454268286241467
      gain_vs_c_max_pct: -17.460150627819317
      gain_vs_best_constant_pct: -0.4122514388614662
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: D_70.history.csv
