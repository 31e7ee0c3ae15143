# Damping curve found by optimize_curve (2026-12-16T03:08:34+00:00): quarter_car, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 70 km/h.
# Convergence history: D_70.history.csv. Reproduce with:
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
      coefficients: [500.0, 1685.3582073909631, 2000.0, 2000.0, 2000.0, 500.0, 500.0, 560.9323582016458]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:08:34+00:00'
      command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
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
      pso_nit: 197
      pso_nfev: 2002
      pso_reason: max_iter
      pso_restarts: 3
      pso_polish_steps: 5
      pso_polish_nfev: 45
      wall_time_s: 97.782
      best_cost: 1.5575329786402994
      travel_rms: 0.038314428982506206
      tyre_load_rms: 3168.9939853474757
      feasible: true
      max_travel_rms: 0.05
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 1.5707024375091276
      travel_rms_c_min: 0.040248033539245325
      tyre_load_rms_c_min: 3274.1000051150027
      c_max: 2000.0
      cost_c_max: 2.2407304426455736
      travel_rms_c_max: 0.019373940431211392
      tyre_load_rms_c_max: 1944.8805954817822
      best_constant_c: 526.5625
      best_constant_cost: 1.5697178188737244
      best_constant_travel_rms: 0.0391303973935233
      best_constant_tyre_load_rms: 3195.7313304623854
      best_constant_feasible: true
      gain_vs_c_min_pct: -0.8384439060088789
      gain_vs_c_max_pct: -30.48994430577916
      gain_vs_best_constant_pct: -0.7762439902840423
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: D_70.history.csv
