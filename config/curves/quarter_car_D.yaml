# Damping curve found by optimize_curve (2026-12-15T05:30:00+00:00): quarter_car, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 50 km/h.
# Convergence history: quarter_car_D.history.csv. Reproduce with:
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
      coefficients: [500.0, 2000.0, 2000.0, 2000.0, 2000.0, 840.5570754530123, 2000.0, 515.5899922721592]
    provenance:
      generator: optimize_curve
      date: '2026-12-15T05:30:00+00:00'
      command: optimize_curve --model quarter_car --form multipoint --grades B,C,D,E --speed-kmh 50 --duration
        50 --iterations 500 --particles 10 --seed 1 --out 'config/curves/quarter_car_{grade}.yaml' --quiet
      complete: true
      model: quarter_car
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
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
      pso_nit: 497
      pso_nfev: 5007
      pso_reason: max_iter
      pso_restarts: 9
      pso_polish_steps: 54
      pso_polish_nfev: 486
      wall_time_s: 39.094
      best_cost: 1.3425485042327256
      travel_rms: 0.03357418784147545
      tyre_load_rms: 2715.1441533074526
      feasible: true
      c_min: 500.0
      cost_c_min: 1.361794520501811
      travel_rms_c_min: 0.03579655452253377
      tyre_load_rms_c_min: 2785.7843719657276
      c_max: 2000.0
      cost_c_max: 1.9187142754252504
      travel_rms_c_max: 0.016799340962956762
      tyre_load_rms_c_max: 1656.7066377789115
      best_constant_c: 546.875
      best_constant_cost: 1.3590806766450403
      best_constant_travel_rms: 0.03405063620336832
      best_constant_tyre_load_rms: 2671.5443248453103
      best_constant_feasible: true
      gain_vs_c_min_pct: -1.4132834270763062
      gain_vs_c_max_pct: -30.028742610195437
      gain_vs_best_constant_pct: -1.2164231819648208
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: quarter_car_D.history.csv
