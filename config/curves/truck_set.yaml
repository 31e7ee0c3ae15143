# Curve set found by optimize_curve (2026-12-16T03:57:10+00:00): truck, multipoint, classes B,C,D,E x 30,50,70,90 km/h.
# Cells and histories: truck_set.cells/. Reproduce with:
# optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet --overwrite --note 'Reduced budget to fit the session: 40 iterations x 8 particles, one 20 s road per cell (6 s discarded; the single-class truck curves used 500 x 10 on 50 s). Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount travel (the paper gives none); it binds on class E at 70 and 90 km/h (0.060 m); at 50 km/h class E travels 0.059 m and at 30 km/h 0.039 m, unconstrained: the truck'"'"'s comfort optimum is already a medium-hard damper.'
controller_node:
  ros__parameters:
    mode: curve
    dampers: [cab_fl, cab_fr, cab_rl, cab_rr]
    c_min: 500.0
    c_max: 3000.0
    curve_set:
      grades: [B, C, D, E]
      speeds_kmh: [30.0, 50.0, 70.0, 90.0]
      default_grade: D
      default_speed_kmh: 50.0
      constraint: {max_travel_rms: 0.06}
      cells:
        B_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [814.2776584973204, 2212.749065028414, 1661.1221826070996, 1105.3739369882537,
            1704.6249359707588, 1056.3154714922664, 2589.949073785508, 2845.2329047296403]
        B_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1545.6493169791565, 2133.5450364403314, 1041.9095388973183, 1301.908051295853,
            1555.354542170231, 1143.716237690003, 901.5771328157216, 2336.007579899995]
        B_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [782.7373088513821, 1740.26324757964, 747.8627677997589, 1402.3441150027688,
            1256.958450986423, 1115.2272436156204, 2068.067578832372, 2242.289153684764]
        B_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [2146.763151278604, 500.38815880863183, 1065.5868733691884, 1277.6586794595753,
            990.8563756758904, 928.192474322052, 2097.223405631913, 2385.158579279014]
        C_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1400.3075415695048, 1842.886043098653, 1121.4682646170527, 1298.9647631619807,
            1762.58541771891, 1392.4662024947706, 1479.3348446631312, 2034.773713854567]
        C_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1465.0062509653753, 1119.5148648467145, 1290.7628235500733, 1106.3795836681381,
            1216.0218448852665, 1524.1644516188883, 1140.252472836397, 500.0]
        C_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1358.2161606558645, 671.4269765783522, 1296.6239737529181, 1133.9069104384967,
            1086.801256930947, 1471.0637770375877, 1156.6396851363947, 1419.229138263381]
        C_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [973.2840624340155, 814.0006186380989, 1370.0039202168532, 653.6827628619388,
            1400.818420884736, 1047.4113574233997, 973.0826338548967, 1580.6039375758735]
        D_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1475.450089121525, 1073.8844850058144, 1054.458503320331, 1115.130401153221,
            2407.6757740936173, 1731.263050232249, 1700.8303481637427, 1394.2028423371266]
        D_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1056.647299551534, 1215.3052641161833, 964.7888293616084, 845.9062992905987,
            2242.5011706594582, 1520.0272970393858, 1615.7383348705705, 1318.3640648607168]
        D_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [953.4822037303519, 1523.331535100687, 1517.0974791736476, 2303.5039664464034,
            817.1625978532006, 701.0002603653996, 1138.195942310993, 1231.0714905070527]
        D_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [984.6978784904146, 1341.5643683292476, 1575.189615453116, 2757.5299924244505,
            2346.025151058943, 1073.9020197288032, 500.00045126801683, 1122.0616040998339]
        E_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1291.0124657083406, 1264.4805804309447, 1170.5080141719377, 2097.3135290040855,
            582.8904035143851, 1822.7397216480792, 1580.5743885941802, 1441.6779004096416]
        E_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1248.4409158092822, 1202.994643611448, 1358.5425665053726, 2608.4641299860327,
            2449.785394163925, 559.8583474945167, 1664.6633590552403, 1250.9325340644143]
        E_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1391.608558360882, 1651.3808870019777, 1794.806725385916, 2844.1359589079334,
            2785.6164142048133, 1337.9537285151728, 1200.3159108063896, 1572.3813793177605]
        E_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1513.925091330024, 1817.2516393656601, 1975.1550545663276, 1137.3886915426765,
            1438.4549666557393, 1326.1336507571289, 1791.0457712731647, 1628.9864077423827]
    provenance:
      generator: optimize_curve
      command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40 --particles
        8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml --quiet --overwrite
        --note ''Reduced budget to fit the session: 40 iterations x 8 particles, one 20 s road per cell
        (6 s discarded; the single-class truck curves used 500 x 10 on 50 s). Working-space limit: cabin-mount
        travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount travel (the paper gives none); it
        binds on class E at 70 and 90 km/h (0.060 m); at 50 km/h class E travels 0.059 m and at 30 km/h
        0.039 m, unconstrained: the truck''"''"''s comfort optimum is already a medium-hard damper.'''
      model: truck
      form: multipoint
      date: '2026-12-16T03:57:10+00:00'
      all_feasible: true
      cells_dir: truck_set.cells
      pso_iterations: 40
      pso_particles: 8
      duration_s: 20.0
      road_seeds: [1]
      cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k = 0.63
        and 0.4), m/s^2
      note: 'Reduced budget to fit the session: 40 iterations x 8 particles, one 20 s road per cell (6
        s discarded; the single-class truck curves used 500 x 10 on 50 s). Working-space limit: cabin-mount
        travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount travel (the paper gives none); it
        binds on class E at 70 and 90 km/h (0.060 m); at 50 km/h class E travels 0.059 m and at 30 km/h
        0.039 m, unconstrained: the truck''s comfort optimum is already a medium-hard damper.'
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      cells:
        B_30:
          generator: optimize_curve
          date: '2026-12-16T03:14:00+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 30.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 304.712
          best_cost: 0.13453688265140779
          travel_rms: 0.004863431563656875
          tyre_load_rms: 2790.048812039519
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.17790231446929158
          travel_rms_c_min: 0.007981212100229174
          tyre_load_rms_c_min: 2788.310530881229
          c_max: 3000.0
          cost_c_max: 0.16159021031776358
          travel_rms_c_max: 0.0029143356105879124
          tyre_load_rms_c_max: 2792.15604331823
          best_constant_c: 1395.8333333333335
          best_constant_cost: 0.13483234817906092
          best_constant_travel_rms: 0.004852173896463625
          best_constant_tyre_load_rms: 2790.0976374975126
          best_constant_feasible: true
          gain_vs_c_min_pct: -24.375979563418937
          gain_vs_c_max_pct: -16.741934807285674
          gain_vs_best_constant_pct: -0.21913549058772963
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_30.history.csv
        B_50:
          generator: optimize_curve
          date: '2026-12-16T03:17:16+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 50.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 195.681
          best_cost: 0.1940933596779223
          travel_rms: 0.0072459190505876556
          tyre_load_rms: 3533.281538183992
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.2406440311327112
          travel_rms_c_min: 0.011157868828889072
          tyre_load_rms_c_min: 3535.5704567982175
          c_max: 3000.0
          cost_c_max: 0.23388581600478353
          travel_rms_c_max: 0.004231625506136813
          tyre_load_rms_c_max: 3531.9614334888206
          best_constant_c: 1289.0625
          best_constant_cost: 0.19468567603176792
          best_constant_travel_rms: 0.007242920453968884
          best_constant_tyre_load_rms: 3533.357269988566
          best_constant_feasible: true
          gain_vs_c_min_pct: -19.344203650377267
          gain_vs_c_max_pct: -17.01362528373562
          gain_vs_best_constant_pct: -0.3042423900508129
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_50.history.csv
        B_70:
          generator: optimize_curve
          date: '2026-12-16T03:20:21+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 70.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 185.241
          best_cost: 0.232988540282285
          travel_rms: 0.008603952692468572
          tyre_load_rms: 4161.541577528676
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.2722378509257083
          travel_rms_c_min: 0.012550043037517871
          tyre_load_rms_c_min: 4167.676016112939
          c_max: 3000.0
          cost_c_max: 0.28215203122808347
          travel_rms_c_max: 0.004751363644219933
          tyre_load_rms_c_max: 4154.92940973366
          best_constant_c: 1184.8958333333333
          best_constant_cost: 0.23385191947906592
          best_constant_travel_rms: 0.008514684142729096
          best_constant_tyre_load_rms: 4161.470758477447
          best_constant_feasible: true
          gain_vs_c_min_pct: -14.417286394952534
          gain_vs_c_max_pct: -17.424468196032993
          gain_vs_best_constant_pct: -0.36919910629948927
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_70.history.csv
        B_90:
          generator: optimize_curve
          date: '2026-12-16T03:22:31+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 90.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 129.526
          best_cost: 0.24693255719909785
          travel_rms: 0.009242043590319837
          tyre_load_rms: 4808.397318535568
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.281711770688085
          travel_rms_c_min: 0.012953219467953086
          tyre_load_rms_c_min: 4807.3815332170825
          c_max: 3000.0
          cost_c_max: 0.31253756576118163
          travel_rms_c_max: 0.0049882998055294
          tyre_load_rms_c_max: 4810.892227291145
          best_constant_c: 1083.3333333333333
          best_constant_cost: 0.24817146551255667
          best_constant_travel_rms: 0.009213862490941931
          best_constant_tyre_load_rms: 4808.436286827078
          best_constant_feasible: true
          gain_vs_c_min_pct: -12.345672814465091
          gain_vs_c_max_pct: -20.991079393065448
          gain_vs_best_constant_pct: -0.49921465020165146
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: B_90.history.csv
        C_30:
          generator: optimize_curve
          date: '2026-12-16T03:25:02+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 30.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 151.161
          best_cost: 0.2690775956244694
          travel_rms: 0.009753453160433757
          tyre_load_rms: 5580.132215734432
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.35580462893858317
          travel_rms_c_min: 0.015962424200458347
          tyre_load_rms_c_min: 5576.621061762458
          c_max: 3000.0
          cost_c_max: 0.32318042063552715
          travel_rms_c_max: 0.005828671221175825
          tyre_load_rms_c_max: 5584.31208663646
          best_constant_c: 1395.8333333333335
          best_constant_cost: 0.26966469635812185
          best_constant_travel_rms: 0.00970434779292725
          best_constant_tyre_load_rms: 5580.195274995025
          best_constant_feasible: true
          gain_vs_c_min_pct: -24.374903039579078
          gain_vs_c_max_pct: -16.740749611212745
          gain_vs_best_constant_pct: -0.2177150889906443
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: C_30.history.csv
        C_50:
          generator: optimize_curve
          date: '2026-12-16T03:28:27+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 50.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 205.488
          best_cost: 0.3875373859996318
          travel_rms: 0.01458206553264439
          tyre_load_rms: 7066.578690168948
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.4812880622654224
          travel_rms_c_min: 0.022315737657778143
          tyre_load_rms_c_min: 7071.140913596435
          c_max: 3000.0
          cost_c_max: 0.46777163200956706
          travel_rms_c_max: 0.008463251012273626
          tyre_load_rms_c_max: 7063.922866977641
          best_constant_c: 1289.0625
          best_constant_cost: 0.38937135206353585
          best_constant_travel_rms: 0.014485840907937768
          best_constant_tyre_load_rms: 7066.714539977132
          best_constant_feasible: true
          gain_vs_c_min_pct: -19.47911939151499
          gain_vs_c_max_pct: -17.15243946394216
          gain_vs_best_constant_pct: -0.4710069331461231
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: C_50.history.csv
        C_70:
          generator: optimize_curve
          date: '2026-12-16T03:32:08+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 70.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 220.853
          best_cost: 0.46525707305458613
          travel_rms: 0.017176095380592674
          tyre_load_rms: 8322.972649934254
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.5444757018514166
          travel_rms_c_min: 0.025100086075035742
          tyre_load_rms_c_min: 8335.352032225877
          c_max: 3000.0
          cost_c_max: 0.5643040624561669
          travel_rms_c_max: 0.009502727288439866
          tyre_load_rms_c_max: 8309.85881946732
          best_constant_c: 1184.8958333333333
          best_constant_cost: 0.46770383895813183
          best_constant_travel_rms: 0.01702936828545819
          best_constant_tyre_load_rms: 8322.941516954894
          best_constant_feasible: true
          gain_vs_c_min_pct: -14.549525080266779
          gain_vs_c_max_pct: -17.552060314872254
          gain_vs_best_constant_pct: -0.5231442848526058
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: C_70.history.csv
        C_90:
          generator: optimize_curve
          date: '2026-12-16T03:36:04+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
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
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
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
        D_30:
          generator: optimize_curve
          date: '2026-12-16T03:39:14+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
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
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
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
        D_50:
          generator: optimize_curve
          date: '2026-12-16T03:42:03+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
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
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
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
        D_70:
          generator: optimize_curve
          date: '2026-12-16T03:45:26+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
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
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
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
        D_90:
          generator: optimize_curve
          date: '2026-12-16T03:48:20+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
          speed_kmh: 90.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 173.989
          best_cost: 0.9875011275976032
          travel_rms: 0.037171937282878556
          tyre_load_rms: 19233.526845886317
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.12684708275234
          travel_rms_c_min: 0.051812877871812345
          tyre_load_rms_c_min: 19229.52613286833
          c_max: 3000.0
          cost_c_max: 1.2501502630447265
          travel_rms_c_max: 0.0199531992221176
          tyre_load_rms_c_max: 19243.56890916458
          best_constant_c: 1083.3333333333333
          best_constant_cost: 0.9926858620502267
          best_constant_travel_rms: 0.036855449963767724
          best_constant_tyre_load_rms: 19233.745147308313
          best_constant_feasible: true
          gain_vs_c_min_pct: -12.366003984709472
          gain_vs_c_max_pct: -21.009405286004935
          gain_vs_best_constant_pct: -0.5222935725019084
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: D_90.history.csv
        E_30:
          generator: optimize_curve
          date: '2026-12-16T03:50:17+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 30.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 117.19
          best_cost: 1.0761026903213973
          travel_rms: 0.038957686273967854
          tyre_load_rms: 22320.633599645684
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.4232185157543327
          travel_rms_c_min: 0.06384969680183339
          tyre_load_rms_c_min: 22306.484247049833
          c_max: 3000.0
          cost_c_max: 1.2927216825421086
          travel_rms_c_max: 0.0233146848847033
          tyre_load_rms_c_max: 22337.24834654584
          best_constant_c: 1395.8333333333335
          best_constant_cost: 1.0786587854324874
          best_constant_travel_rms: 0.038817391171709
          best_constant_tyre_load_rms: 22320.7810999801
          best_constant_feasible: true
          gain_vs_c_min_pct: -24.389496172972247
          gain_vs_c_max_pct: -16.75681588280742
          gain_vs_best_constant_pct: -0.2369697577779717
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: E_30.history.csv
        E_50:
          generator: optimize_curve
          date: '2026-12-16T03:52:33+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 50.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 135.844
          best_cost: 1.5552671193965661
          travel_rms: 0.05855399901906962
          tyre_load_rms: 28267.888808096366
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.9251522490616897
          travel_rms_c_min: 0.08926295063111257
          tyre_load_rms_c_min: 28284.56365438574
          c_max: 3000.0
          cost_c_max: 1.8710865280382682
          travel_rms_c_max: 0.033853004049094505
          tyre_load_rms_c_max: 28255.691467910565
          best_constant_c: 1289.0625
          best_constant_cost: 1.5574854082541434
          best_constant_travel_rms: 0.05794336363175107
          best_constant_tyre_load_rms: 28266.858159908526
          best_constant_feasible: true
          gain_vs_c_min_pct: -19.21329234326292
          gain_vs_c_max_pct: -16.8789312471199
          gain_vs_best_constant_pct: -0.14242758524870558
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: E_50.history.csv
        E_70:
          generator: optimize_curve
          date: '2026-12-16T03:54:18+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 70.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 105.073
          best_cost: 1.890493362118823
          travel_rms: 0.05990150263029965
          tyre_load_rms: 33279.46484194705
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.1779028074056663
          travel_rms_c_min: 0.10040034430014297
          tyre_load_rms_c_min: 33341.40812890351
          c_max: 3000.0
          cost_c_max: 2.2572162498246677
          travel_rms_c_max: 0.038010909153759466
          tyre_load_rms_c_max: 33239.43527786928
          best_constant_c: 1484.375
          best_constant_cost: 1.894910196251834
          best_constant_travel_rms: 0.05998032478688743
          best_constant_tyre_load_rms: 33279.396447832354
          best_constant_feasible: true
          gain_vs_c_min_pct: -13.196614849365462
          gain_vs_c_max_pct: -16.246688270755204
          gain_vs_best_constant_pct: -0.23308936443255934
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: E_70.history.csv
        E_90:
          generator: optimize_curve
          date: '2026-12-16T03:56:14+00:00'
          command: optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --iterations 40
            --particles 8 --duration 20 --seed 1 --max-travel-rms 0.06 --out config/curves/truck_set.yaml
            --quiet
          complete: true
          model: truck
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 90.0
          duration_s: 20.0
          dt_s: 0.001
          road_seeds: [1]
          discard_s: 6.0
          cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k
            = 0.63 and 0.4), m/s^2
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
          wall_time_s: 115.879
          best_cost: 2.061030926506045
          travel_rms: 0.05991404320359364
          tyre_load_rms: 38474.6739792884
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.25369416550468
          travel_rms_c_min: 0.10362575574362469
          tyre_load_rms_c_min: 38459.05226573666
          c_max: 3000.0
          cost_c_max: 2.500300526089453
          travel_rms_c_max: 0.0399063984442352
          tyre_load_rms_c_max: 38487.13781832916
          best_constant_c: 1575.5208333333335
          best_constant_cost: 2.05686617259647
          best_constant_travel_rms: 0.059996731008916955
          best_constant_tyre_load_rms: 38474.34205855314
          best_constant_feasible: true
          gain_vs_c_min_pct: -8.548774804832105
          gain_vs_c_max_pct: -17.56867204561363
          gain_vs_best_constant_pct: 0.20248054856761843
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          history_csv: E_90.history.csv
