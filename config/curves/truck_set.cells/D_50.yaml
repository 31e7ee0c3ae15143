# Damping curve found by optimize_curve (2026-12-16T03:42:03+00:00): truck, multipoint, ISO 8608 class D (eq. 4 filtered white noise), 50 km/h.
# Convergence history: D_50.history.csv. Reproduce with:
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
      coefficients: [1056.647299551534, 1215.3052641161833, 964.7888293616084, 845.9062992905987, 2242.5011706594582,
        1520.0272970393858, 1615.7383348705705, 1318.3640648607168]
    provenance:
      generator: optimize_curve
      date: '2026-12-16T03:42:03+00:00'
      command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet
      complete: true
      model: truck
      form: multipoint
      road: ISO 8608 class D (eq. 4 filtered white noise)
      road_grade: D
      speed_kmh: 50.0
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
      wall_time_s: 169.334
      best_cost: 0.7774368008661057
      travel_rms: 0.029245470410152092
      tyre_load_rms: 14133.46658463239
      feasible: true
      max_travel_rms: 0.06
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      c_min: 500.0
      cost_c_min: 0.9625761245308448
      travel_rms_c_min: 0.044631475315556286
      tyre_load_rms_c_min: 14142.28182719287
      c_max: 3000.0
      cost_c_max: 0.9355432640191341
      travel_rms_c_max: 0.016926502024547253
      tyre_load_rms_c_max: 14127.845733955282
      best_constant_c: 1289.0625
      best_constant_cost: 0.7787427041270717
      best_constant_travel_rms: 0.028971681815875536
      best_constant_tyre_load_rms: 14133.429079954263
      best_constant_feasible: true
      gain_vs_c_min_pct: -19.23373320265711
      gain_vs_c_max_pct: -16.899962752529074
      gain_vs_best_constant_pct: -0.16769380362027242
      constants_note: passive references evaluated as flat curves on the same roads through the same
        kernel path; gains = 100 (curve / ref - 1)
      history_csv: D_50.history.csv
