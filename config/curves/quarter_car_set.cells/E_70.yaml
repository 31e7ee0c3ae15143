# Damping curve found by optimize_curve (2026-12-16T03:20:02+00:00): quarter_car, multipoint, ISO 8608 class E (eq. 4 filtered white noise), 70 km/h.
# Convergence history: E_70.history.csv. Reproduce with:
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
      coefficients: [1139.1970184046218, 1019.1697494173733, 1605.9249380887757, 1951.1595270710923,
        839.2945408482739, 972.06507753266, 1872.2954424161849, 1253.5518561651722]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:20:02+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class E (eq. 4 filtered white noise)
      road_grade: E
      speed_kmh: 70.0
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
      pso_nit: 199
      pso_nfev: 2009
      pso_reason: max_iter
      pso_restarts: 4
      pso_polish_steps: 27
      pso_polish_nfev: 243
      wall_time_s: 137.394
      best_cost: 3.654790533723028
      travel_rms: 0.04999999519941149
      tyre_load_rms: 4497.67426535476
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 3.1414048750182553
      travel_rms_c_min: 0.08049606707849065
      tyre_load_rms_c_min: 6548.200010230005
      c_max: 2000.0
      cost_c_max: 4.481460885291147
      travel_rms_c_max: 0.038747880862422784
      tyre_load_rms_c_max: 3889.7611909635643
      best_constant_c: 1203.125
      best_constant_cost: 3.662933138484429
      best_constant_travel_rms: 0.04998528037284913
      best_constant_tyre_load_rms: 4490.571565224737
      best_constant_feasible: true
      gain_vs_c_min_pct: 16.342549882297153
      gain_vs_c_max_pct: -18.44644799380889
      gain_vs_best_constant_pct: -0.2222973899209557
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: E_70.history.csv
