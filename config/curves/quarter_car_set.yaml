# Curve set found by optimize_curve (2026-12-16T03:28:15+00:00): quarter_car, multipoint, classes B,C,D,E x 30,50,70,90 km/h.
# Cells and histories: quarter_car_set.cells/. Reproduce with:
# optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations 200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml --quiet --note 'Reduced budget to fit the session: 200 iterations x 10 particles, one 30 s road per cell (the single-class curves used 500 x 10 on 50 s). Working-space limit: travel RMS <= 0.05 m, a third of an assumed damper rattle space of +-0.15 m (the paper gives none); it binds on every class E cell (travel 0.050 m) and on no other.'
controller_node:
  ros__parameters:
    mode: curve
    dampers: [qc]
    c_min: 500.0
    c_max: 2000.0
    curve_set:
      grades: [B, C, D, E]
      speeds_kmh: [30.0, 50.0, 70.0, 90.0]
      default_grade: D
      default_speed_kmh: 50.0
      constraint: {max_travel_rms: 0.05}
      cells:
        B_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 500.0, 1666.0580986352309, 500.0, 500.0, 500.0103161967823, 500.0]
        B_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 685.5143645284714, 2000.0, 500.0, 500.0, 500.0, 500.0]
        B_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 977.5027997216814, 2000.0, 500.0, 500.0, 500.0, 500.0]
        B_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 505.54401276536, 1117.5411794154331, 1992.8861011377594, 500.0, 500.0,
            500.0, 500.0]
        C_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 677.7421808694822, 1108.1111193305437, 2000.0, 935.0389794322357, 500.0,
            599.0643498301359, 500.0]
        C_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1333.4119092961266, 577.1268218457853, 2000.0, 2000.0, 500.0, 687.1910054114903,
            500.0]
        C_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1542.3523943354253, 500.0, 2000.0, 2000.0, 500.0, 500.0, 505.1130572513932]
        C_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1457.2943389776983, 1014.0521157842416, 2000.0, 2000.0, 500.0, 500.0,
            500.0]
        D_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1835.830721012558, 1246.7551002601049, 2000.0, 2000.0, 500.0, 500.0,
            500.0]
        D_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 2000.0, 500.0, 2000.0, 2000.0, 500.0, 1353.7983317758424, 573.6518890519084]
        D_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1685.3582073909631, 2000.0, 2000.0, 2000.0, 500.0, 500.0, 560.9323582016458]
        D_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 2000.0, 2000.0, 2000.0, 2000.0, 500.00030000003846, 500.0, 563.8211019311001]
        E_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 706.7979508195483, 2000.0, 2000.0, 2000.0, 2000.0, 500.0, 609.1439837779853]
        E_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [809.6125609121217, 1786.2851704758234, 1999.24320655778, 1438.931667794472,
            1448.6473318235364, 524.7215317067837, 1781.8706591270452, 930.7395480045909]
        E_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1139.1970184046218, 1019.1697494173733, 1605.9249380887757, 1951.1595270710923,
            839.2945408482739, 972.06507753266, 1872.2954424161849, 1253.5518561651722]
        E_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1469.5542716247883, 1848.9491883384023, 1945.7818929369919, 1723.6020293496404,
            1994.410088838858, 1473.390672710324, 769.5229191602429, 1538.267170402705]
    provenance:
      generator: optimize_curve
      command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
        200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
        --quiet --note ''Reduced budget to fit the session: 200 iterations x 10 particles, one 30 s road
        per cell (the single-class curves used 500 x 10 on 50 s). Working-space limit: travel RMS <=
        0.05 m, a third of an assumed damper rattle space of +-0.15 m (the paper gives none); it binds
        on every class E cell (travel 0.050 m) and on no other.'''
      model: quarter_car
      form: multipoint
      date: '2026-12-16T03:28:15+00:00'
      all_feasible: true
      cells_dir: quarter_car_set.cells
      pso_iterations: 200
      pso_particles: 10
      duration_s: 30.0
      road_seeds: [1]
      cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
      note: 'Reduced budget to fit the session: 200 iterations x 10 particles, one 30 s road per cell
        (the single-class curves used 500 x 10 on 50 s). Working-space limit: travel RMS <= 0.05 m, a
        third of an assumed damper rattle space of +-0.15 m (the paper gives none); it binds on every
        class E cell (travel 0.050 m) and on no other.'
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      cells:
        B_30:
          generator: optimize_curve
          date: '2026-12-16T02:54:02+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 30.0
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
          pso_nfev: 2010
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 17
          pso_polish_nfev: 153
          wall_time_s: 72.013
          best_cost: 0.25584093498780486
          travel_rms: 0.0062526301447081035
          tyre_load_rms: 522.4525227985229
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.2585817670909733
          travel_rms_c_min: 0.006683139420641252
          tyre_load_rms_c_min: 536.4138039224102
          c_max: 2000.0
          cost_c_max: 0.3671509193546145
          travel_rms_c_max: 0.003215103770680554
          tyre_load_rms_c_max: 318.6316029014211
          best_constant_c: 532.8125
          best_constant_cost: 0.2583354700153274
          best_constant_travel_rms: 0.006455731385235604
          best_constant_tyre_load_rms: 520.6951801675714
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.0599479360059338
          gain_vs_c_max_pct: -30.317228828535324
          gain_vs_best_constant_pct: -0.9656184756102415
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_30.history.csv
        B_50:
          generator: optimize_curve
          date: '2026-12-16T02:55:09+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 50.0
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
          pso_nfev: 2009
          pso_reason: max_iter
          pso_restarts: 4
          pso_polish_steps: 7
          pso_polish_nfev: 63
          wall_time_s: 67.133
          best_cost: 0.32927357773388305
          travel_rms: 0.007994675674886672
          tyre_load_rms: 671.7488982277696
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.3330241727822255
          travel_rms_c_min: 0.008577197401466374
          tyre_load_rms_c_min: 692.2098059995149
          c_max: 2000.0
          cost_c_max: 0.4737637699200105
          travel_rms_c_max: 0.0041268042494766255
          tyre_load_rms_c_max: 411.1771543680798
          best_constant_c: 530.46875
          best_constant_cost: 0.33275385497417015
          best_constant_travel_rms: 0.008305349971328905
          best_constant_tyre_load_rms: 673.3112837569328
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.1262230657337557
          gain_vs_c_max_pct: -30.498362551134495
          gain_vs_best_constant_pct: -1.045901403774041
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_50.history.csv
        B_70:
          generator: optimize_curve
          date: '2026-12-16T02:55:51+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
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
          pso_nit: 198
          pso_nfev: 2005
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 12
          pso_polish_nfev: 108
          wall_time_s: 41.129
          best_cost: 0.3883643668199839
          travel_rms: 0.009325536346499876
          tyre_load_rms: 791.0467967492768
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.3926756093772819
          travel_rms_c_min: 0.010062008384811331
          tyre_load_rms_c_min: 818.5250012787507
          c_max: 2000.0
          cost_c_max: 0.5601826106613934
          travel_rms_c_max: 0.004843485107802848
          tyre_load_rms_c_max: 486.22014887044554
          best_constant_c: 526.5625
          best_constant_cost: 0.3924294547184311
          best_constant_travel_rms: 0.009782599348380825
          best_constant_tyre_load_rms: 798.9328326155963
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.0979145264802481
          gain_vs_c_max_pct: -30.67182746685908
          gain_vs_best_constant_pct: -1.0358773658730391
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_70.history.csv
        B_90:
          generator: optimize_curve
          date: '2026-12-16T02:56:49+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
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
          pso_nit: 202
          pso_nfev: 2004
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 44
          pso_polish_nfev: 396
          wall_time_s: 58.769
          best_cost: 0.43872987436295313
          travel_rms: 0.010537009683460557
          tyre_load_rms: 900.0972255691395
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.4432927938117812
          travel_rms_c_min: 0.011284203452020967
          tyre_load_rms_c_min: 927.3882834633181
          c_max: 2000.0
          cost_c_max: 0.6346375729229442
          travel_rms_c_max: 0.0054370324084691115
          tyre_load_rms_c_max: 550.9110573989324
          best_constant_c: 521.875
          best_constant_cost: 0.443105064503397
          best_constant_travel_rms: 0.011024673510387585
          best_constant_tyre_load_rms: 908.9833392758079
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.0293240748608823
          gain_vs_c_max_pct: -30.86922472265562
          gain_vs_best_constant_pct: -0.987393395141456
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_90.history.csv
        C_30:
          generator: optimize_curve
          date: '2026-12-16T02:59:20+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 30.0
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
          pso_nit: 198
          pso_nfev: 2004
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 13
          pso_polish_nfev: 117
          wall_time_s: 150.681
          best_cost: 0.510763565543944
          travel_rms: 0.012290247368962176
          tyre_load_rms: 1030.2478670284752
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.5171635341819466
          travel_rms_c_min: 0.013366278841282504
          tyre_load_rms_c_min: 1072.8276078448205
          c_max: 2000.0
          cost_c_max: 0.734301838709229
          travel_rms_c_max: 0.006430207541361108
          tyre_load_rms_c_max: 637.2632058028422
          best_constant_c: 532.8125
          best_constant_cost: 0.5166709400306548
          best_constant_travel_rms: 0.012911462770471208
          best_constant_tyre_load_rms: 1041.3903603351428
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.2375135165177742
          gain_vs_c_max_pct: -30.44228699715982
          gain_vs_best_constant_pct: -1.1433533471730262
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: C_30.history.csv
        C_50:
          generator: optimize_curve
          date: '2026-12-16T03:01:00+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 50.0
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
          pso_nit: 198
          pso_nfev: 2005
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 12
          pso_polish_nfev: 108
          wall_time_s: 99.417
          best_cost: 0.6564386437915117
          travel_rms: 0.015496558279174842
          tyre_load_rms: 1318.4478742625602
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.666048345564451
          travel_rms_c_min: 0.017154394802932748
          tyre_load_rms_c_min: 1384.4196119990297
          c_max: 2000.0
          cost_c_max: 0.947527539840021
          travel_rms_c_max: 0.008253608498953251
          tyre_load_rms_c_max: 822.3543087361596
          best_constant_c: 530.46875
          best_constant_cost: 0.6655077099483403
          best_constant_travel_rms: 0.01661069994265781
          best_constant_tyre_load_rms: 1346.6225675138655
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.4427934303771095
          gain_vs_c_max_pct: -30.720890297041525
          gain_vs_best_constant_pct: -1.3627289393134956
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: C_50.history.csv
        C_70:
          generator: optimize_curve
          date: '2026-12-16T03:02:17+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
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
          pso_nit: 200
          pso_nfev: 2009
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 28
          pso_polish_nfev: 252
          wall_time_s: 77.199
          best_cost: 0.7750301124593844
          travel_rms: 0.018714413316528185
          tyre_load_rms: 1585.246533864682
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.7853512187545638
          travel_rms_c_min: 0.020124016769622662
          tyre_load_rms_c_min: 1637.0500025575013
          c_max: 2000.0
          cost_c_max: 1.1203652213227868
          travel_rms_c_max: 0.009686970215605696
          tyre_load_rms_c_max: 972.4402977408911
          best_constant_c: 526.5625
          best_constant_cost: 0.7848589094368622
          best_constant_travel_rms: 0.01956519869676165
          best_constant_tyre_load_rms: 1597.8656652311927
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.3142026202680346
          gain_vs_c_max_pct: -30.823440632660304
          gain_vs_best_constant_pct: -1.2523011281772911
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: C_70.history.csv
        C_90:
          generator: optimize_curve
          date: '2026-12-16T03:03:48+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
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
          pso_nit: 198
          pso_nfev: 2009
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 8
          pso_polish_nfev: 72
          wall_time_s: 90.557
          best_cost: 0.8771912012799714
          travel_rms: 0.021421522082677082
          tyre_load_rms: 1816.8718149147057
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.8865855876235624
          travel_rms_c_min: 0.022568406904041934
          tyre_load_rms_c_min: 1854.7765669266362
          c_max: 2000.0
          cost_c_max: 1.2692751458458884
          travel_rms_c_max: 0.010874064816938223
          tyre_load_rms_c_max: 1101.8221147978647
          best_constant_c: 521.875
          best_constant_cost: 0.886210129006794
          best_constant_travel_rms: 0.02204934702077517
          best_constant_tyre_load_rms: 1817.9666785516158
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.0596141505945345
          gain_vs_c_max_pct: -30.890382266535187
          gain_vs_best_constant_pct: -1.0176963038021625
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: C_90.history.csv
        D_30:
          generator: optimize_curve
          date: '2026-12-16T03:05:11+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
          speed_kmh: 30.0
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
          pso_nfev: 2001
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 6
          pso_polish_nfev: 54
          wall_time_s: 83.306
          best_cost: 1.0198986313661718
          travel_rms: 0.02523827786317364
          tyre_load_rms: 2106.97841217688
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.0343270683638932
          travel_rms_c_min: 0.02673255768256501
          tyre_load_rms_c_min: 2145.655215689641
          c_max: 2000.0
          cost_c_max: 1.468603677418458
          travel_rms_c_max: 0.012860415082722216
          tyre_load_rms_c_max: 1274.5264116056844
          best_constant_c: 532.8125
          best_constant_cost: 1.0333418800613097
          best_constant_travel_rms: 0.025822925540942416
          best_constant_tyre_load_rms: 2082.7807206702855
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.3949588518982203
          gain_vs_c_max_pct: -30.553174621013433
          gain_vs_best_constant_pct: -1.3009487909597106
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: D_30.history.csv
        D_50:
          generator: optimize_curve
          date: '2026-12-16T03:06:56+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
          speed_kmh: 50.0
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
          pso_nfev: 2005
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 32
          pso_polish_nfev: 288
          wall_time_s: 104.333
          best_cost: 1.3195955604628613
          travel_rms: 0.03173118856118746
          tyre_load_rms: 2645.667896271195
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.332096691128902
          travel_rms_c_min: 0.034308789605865496
          tyre_load_rms_c_min: 2768.8392239980594
          c_max: 2000.0
          cost_c_max: 1.895055079680042
          travel_rms_c_max: 0.016507216997906502
          tyre_load_rms_c_max: 1644.7086174723192
          best_constant_c: 530.46875
          best_constant_cost: 1.3310154198966806
          best_constant_travel_rms: 0.03322139988531562
          best_constant_tyre_load_rms: 2693.245135027731
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.9384551999334634
          gain_vs_c_max_pct: -30.366374327987366
          gain_vs_best_constant_pct: -0.8579810018058076
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: D_50.history.csv
        D_70:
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
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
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
        D_90:
          generator: optimize_curve
          date: '2026-12-16T03:13:08+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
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
          pso_nit: 198
          pso_nfev: 2003
          pso_reason: max_iter
          pso_restarts: 3
          pso_polish_steps: 14
          pso_polish_nfev: 126
          wall_time_s: 274.547
          best_cost: 1.757686671002537
          travel_rms: 0.04289695219656065
          tyre_load_rms: 3588.2515332117855
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.7731711752471249
          travel_rms_c_min: 0.04513681380808387
          tyre_load_rms_c_min: 3709.5531338532724
          c_max: 2000.0
          cost_c_max: 2.538550291691777
          travel_rms_c_max: 0.021748129633876446
          tyre_load_rms_c_max: 2203.6442295957295
          best_constant_c: 521.875
          best_constant_cost: 1.772420258013588
          best_constant_travel_rms: 0.04409869404155034
          best_constant_tyre_load_rms: 3635.9333571032316
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.8732661832510202
          gain_vs_c_max_pct: -30.760218666727525
          gain_vs_best_constant_pct: -0.831269386841893
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: D_90.history.csv
        E_30:
          generator: optimize_curve
          date: '2026-12-16T03:15:17+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 30.0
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
          pso_nit: 198
          pso_nfev: 2003
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 5
          pso_polish_nfev: 45
          wall_time_s: 128.328
          best_cost: 2.0515730339518083
          travel_rms: 0.04999998008251016
          tyre_load_rms: 4079.142117761009
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.0686541367277864
          travel_rms_c_min: 0.05346511536513002
          tyre_load_rms_c_min: 4291.310431379282
          c_max: 2000.0
          cost_c_max: 2.937207354836916
          travel_rms_c_max: 0.025720830165444433
          tyre_load_rms_c_max: 2549.052823211369
          best_constant_c: 565.625
          best_constant_cost: 2.0684735305238178
          best_constant_travel_rms: 0.04998037354609557
          best_constant_tyre_load_rms: 4051.31905287874
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.8257109041435506
          gain_vs_c_max_pct: -30.15225736196896
          gain_vs_best_constant_pct: -0.8170516239446202
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: E_30.history.csv
        E_50:
          generator: optimize_curve
          date: '2026-12-16T03:17:44+00:00'
          command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --iterations
            200 --particles 10 --duration 30 --seed 1 --max-travel-rms 0.05 --out config/curves/quarter_car_set.yaml
            --quiet
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 50.0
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
          pso_nfev: 2005
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 23
          pso_polish_nfev: 207
          wall_time_s: 146.978
          best_cost: 2.815680137309456
          travel_rms: 0.04999282351586359
          tyre_load_rms: 4302.547811158236
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.664193382257804
          travel_rms_c_min: 0.06861757921173099
          tyre_load_rms_c_min: 5537.678447996119
          c_max: 2000.0
          cost_c_max: 3.790110159360084
          travel_rms_c_max: 0.033014433995813004
          tyre_load_rms_c_max: 3289.4172349446385
          best_constant_c: 890.625
          best_constant_cost: 2.837875701200866
          best_constant_travel_rms: 0.049966065902039024
          best_constant_tyre_load_rms: 4271.421703472724
          best_constant_feasible: true
          gain_vs_c_min_pct: 5.686027000159899
          gain_vs_c_max_pct: -25.7098073955494
          gain_vs_best_constant_pct: -0.782118958981104
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: E_50.history.csv
        E_70:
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
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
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
        E_90:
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
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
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
