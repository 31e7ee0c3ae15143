# Curve set found by optimize_curve (2026-12-16T05:53:05+00:00): truck, multipoint, classes B,C,D,E x 30,50,70,90 km/h.
# Cells and histories: truck_set.cells/. Reproduce with:
# optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations 40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite --quiet --note 'Reduced budget to fit the session (machine shared, load 10-16): 40 iterations x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper'"'"'s budget is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate'"'"'s noise; where c_max cannot meet it, c_max'"'"'s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'
controller_node:
  ros__parameters:
    mode: curve
    dampers: [cab_fl, cab_fr, cab_rl, cab_rr]
    c_min: 500.0
    c_max: 3000.0
    curve_set:
      grades: [B, C, D, E]
      speeds_kmh: [30.0, 50.0, 70.0, 90.0]
      default_grade: E
      default_speed_kmh: 90.0
      constraint: {max_travel_rms: 0.06}
      cells:
        B_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1667.1660384502552, 1457.9728465428127, 1970.9893435260483, 1088.037984938147,
            1728.253437969357, 1061.6787021800722, 1539.5872115197349, 1061.699566666004]
        B_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1038.4857670120791, 2429.9634512626635, 1045.0997210948935, 1243.428754335261,
            1511.1769260993387, 1183.5166988742667, 500.0, 1864.008346753014]
        B_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [744.3600384929005, 1443.5463880651077, 759.4938077262908, 1234.205840413221,
            1413.8816311167475, 1185.5877567263399, 1886.9885094439123, 1743.9117147874852]
        B_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [955.5283620887624, 1057.9576638800177, 897.6936213088246, 1438.2553514306233,
            931.9561046210189, 889.7568394943896, 1795.804433203234, 2101.5109883534546]
        C_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [815.4716217806852, 1654.7447230745292, 1216.3628696613168, 1215.3186511605284,
            1773.8550522523667, 1493.8170591206397, 1247.0615412090829, 2615.8795715038095]
        C_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [2133.9477393840916, 962.1056062612362, 1261.402851309412, 1254.8703232497867,
            1308.4124911329452, 1461.7297315578724, 1209.2087737677812, 500.0]
        C_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1354.695426149456, 785.4837427691721, 1234.6904522389168, 1592.1219854395702,
            927.2468973381946, 1363.9802566499548, 1161.101375072122, 1452.977205166729]
        C_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1009.0819557639483, 855.6029701312715, 1342.9268087100954, 1069.010762024573,
            1440.38944503823, 958.8507052258527, 938.0962163273306, 1599.7677259976406]
        D_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1570.4897215754347, 1111.9562434819711, 1186.2785978780482, 1267.632003562735,
            1932.3108181174782, 1721.848547021016, 1472.9291800603417, 1367.1616436424758]
        D_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1149.8967496637533, 1305.5094034522099, 1208.1028160184685, 1378.5858443733505,
            1422.0182137824745, 1210.5613835912734, 1593.466425594486, 1194.8651177023642]
        D_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [912.9919379053742, 1318.5498563844053, 1355.263402569287, 1039.7693390672146,
            1369.3916057398915, 1055.028875577869, 1328.9404319681535, 1280.6978399863362]
        D_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [963.8763775133615, 1463.9858171290723, 1033.9663495416378, 1793.9064910025002,
            2651.743105110954, 676.3102491604748, 824.834807367755, 1113.9010231549328]
        E_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1255.1748498262361, 1235.6584299979686, 999.6098865410006, 1817.2117581901373,
            753.9634006377134, 1970.331832536743, 1649.6293273212923, 1479.0882199167283]
        E_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1748.6488569139874, 1749.7988568740475, 1749.9519282875326, 1750.0295752995821,
            1749.9097598891371, 1749.932953134744, 1749.8121502972524, 1748.6893803249222]
        E_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [2083.1620478361365, 2083.328988883395, 2083.331076426007, 2083.3330663627685,
            2083.3329615834023, 2083.3283425234317, 2083.3237204758675, 2083.1884838975457]
        E_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [2171.82472459252, 2171.8823508309083, 2171.8894525660326, 2171.8650089593593,
            2171.8785754069136, 2171.885027453262, 2171.879331234078, 2171.8203146182063]
    provenance:
      generator: optimize_curve
      command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade E
        --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations 40 --particles
        8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite --quiet --note
        ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations x 8 particles
        on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget is 500 x 10 on
        50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount
        travel (the paper gives none). Each cell is optimized under a design limit with a margin for
        fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20
        roads, seeds 1001-1020) with the training estimate''"''"''s noise; where c_max cannot meet it,
        c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'''
      model: truck
      form: multipoint
      date: '2026-12-16T05:53:05+00:00'
      all_feasible: true
      cells_dir: truck_set.cells
      pso_iterations: 40
      pso_particles: 8
      duration_s: 20.0
      road_seeds: [1]
      cost: ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and pitch, k = 0.63
        and 0.4), m/s^2
      note: 'Reduced budget to fit the session (machine shared, load 10-16): 40 iterations x 8 particles
        on one training road of 20 s (seed 1; 6 s discarded); the paper''s budget is 500 x 10 on 50 s.
        Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an assumed +-0.18 m mount travel
        (the paper gives none). Each cell is optimized under a design limit with a margin for fresh roads:
        L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20 roads, seeds
        1001-1020) with the training estimate''s noise; where c_max cannot meet it, c_max''s travel +
        1 %. Fallback: class E at 90 km/h (the hardest cell).'
      travel_margin_z: 2.0
      margin_window_s: 20.0
      margin_roads: 20
      margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2 =
        cv_window^2 (1 + window / (roads x (duration - discard)))
      min_p_window_within_limit: 0.97737201974853
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      cells:
        B_30:
          generator: optimize_curve
          date: '2026-12-16T05:42:22+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 50.906
          best_cost: 0.13452882265265415
          travel_rms: 0.00481545894275809
          tyre_load_rms: 2790.0556176012597
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.17790231446933794
          travel_rms_c_min: 0.007981212100230823
          tyre_load_rms_c_min: 2788.3105308818663
          c_max: 3000.0
          cost_c_max: 0.1615902103177793
          travel_rms_c_max: 0.0029143356105885737
          tyre_load_rms_c_max: 2792.1560433188906
          best_constant_c: 1395.8333333333333
          best_constant_cost: 0.13483234817907142
          best_constant_travel_rms: 0.004852173896464259
          best_constant_tyre_load_rms: 2790.097637498156
          best_constant_feasible: true
          gain_vs_c_min_pct: -24.3805101389838
          gain_vs_c_max_pct: -16.746922732451974
          gain_vs_best_constant_pct: -0.22511328365664163
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.045871054288357464
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1395.8333333333333
          travel_spread_cv_window: 0.09882472127112492
          travel_spread_cv: 0.15400720487940261
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_30.history.csv
        B_50:
          generator: optimize_curve
          date: '2026-12-16T05:43:12+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 49.902
          best_cost: 0.19385962424238007
          travel_rms: 0.007317510686993291
          tyre_load_rms: 3533.302912744009
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.2406440311327297
          travel_rms_c_min: 0.011157868828889283
          tyre_load_rms_c_min: 3535.570456788657
          c_max: 3000.0
          cost_c_max: 0.233885816004796
          travel_rms_c_max: 0.004231625506137649
          tyre_load_rms_c_max: 3531.9614334792
          best_constant_c: 1289.0625
          best_constant_cost: 0.19468567603178466
          best_constant_travel_rms: 0.007242920453969752
          best_constant_tyre_load_rms: 3533.357269978995
          best_constant_feasible: true
          gain_vs_c_min_pct: -19.441332772781394
          gain_vs_c_max_pct: -17.113560987210597
          gain_vs_best_constant_pct: -0.4243002393610751
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.048413689714130126
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1289.0625
          travel_spread_cv_window: 0.07678414206304186
          travel_spread_cv: 0.11965944296214494
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_50.history.csv
        B_70:
          generator: optimize_curve
          date: '2026-12-16T05:43:59+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 46.412
          best_cost: 0.23275249011277963
          travel_rms: 0.008631742624813525
          tyre_load_rms: 4161.480408133082
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.27223785092569375
          travel_rms_c_min: 0.012550043037516024
          tyre_load_rms_c_min: 4167.676016116531
          c_max: 3000.0
          cost_c_max: 0.2821520312281111
          travel_rms_c_max: 0.004751363644220808
          tyre_load_rms_c_max: 4154.929409737337
          best_constant_c: 1184.8958333333333
          best_constant_cost: 0.23385191947905878
          best_constant_travel_rms: 0.008514684142729486
          best_constant_tyre_load_rms: 4161.47075848108
          best_constant_feasible: true
          gain_vs_c_min_pct: -14.503993724109844
          gain_vs_c_max_pct: -17.508128826970413
          gain_vs_best_constant_pct: -0.470139124249358
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.04864980321742639
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1184.8958333333333
          travel_spread_cv_window: 0.07485431954926067
          travel_spread_cv: 0.11665203178569042
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_70.history.csv
        B_90:
          generator: optimize_curve
          date: '2026-12-16T05:44:52+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 53.235
          best_cost: 0.24618393145887127
          travel_rms: 0.009312152987550068
          tyre_load_rms: 4808.515348524188
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.28171177068806197
          travel_rms_c_min: 0.012953219467950191
          tyre_load_rms_c_min: 4807.381533216214
          c_max: 3000.0
          cost_c_max: 0.3125375657612114
          travel_rms_c_max: 0.004988299805530194
          tyre_load_rms_c_max: 4810.892227290334
          best_constant_c: 1083.3333333333333
          best_constant_cost: 0.2481714655125603
          best_constant_travel_rms: 0.009213862490941922
          best_constant_tyre_load_rms: 4808.436286826214
          best_constant_feasible: true
          gain_vs_c_min_pct: -12.611414547008938
          gain_vs_c_max_pct: -21.23061083576635
          gain_vs_best_constant_pct: -0.8008713046780302
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.049198150685242796
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1083.3333333333333
          travel_spread_cv_window: 0.07044398240413247
          travel_spread_cv: 0.109779017750735
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_90.history.csv
        C_30:
          generator: optimize_curve
          date: '2026-12-16T05:45:41+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 48.378
          best_cost: 0.2689746941549218
          travel_rms: 0.00966772779956968
          tyre_load_rms: 5580.185639757807
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.35580462893867587
          travel_rms_c_min: 0.015962424200461647
          tyre_load_rms_c_min: 5576.6210617637325
          c_max: 3000.0
          cost_c_max: 0.3231804206355586
          travel_rms_c_max: 0.0058286712211771475
          tyre_load_rms_c_max: 5584.312086637781
          best_constant_c: 1395.8333333333333
          best_constant_cost: 0.26966469635814283
          best_constant_travel_rms: 0.009704347792928518
          best_constant_tyre_load_rms: 5580.195274996312
          best_constant_feasible: true
          gain_vs_c_min_pct: -24.403823818357207
          gain_vs_c_max_pct: -16.772589866068355
          gain_vs_best_constant_pct: -0.25587413278029825
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.045871054288357464
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1395.8333333333333
          travel_spread_cv_window: 0.09882472127112492
          travel_spread_cv: 0.15400720487940261
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_30.history.csv
        C_50:
          generator: optimize_curve
          date: '2026-12-16T05:46:11+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 30.18
          best_cost: 0.3868634580145912
          travel_rms: 0.014690044614550358
          tyre_load_rms: 7066.6002572610005
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.4812880622654594
          travel_rms_c_min: 0.022315737657778566
          tyre_load_rms_c_min: 7071.140913577314
          c_max: 3000.0
          cost_c_max: 0.467771632009592
          travel_rms_c_max: 0.008463251012275299
          tyre_load_rms_c_max: 7063.9228669584
          best_constant_c: 1289.0625
          best_constant_cost: 0.3893713520635693
          best_constant_travel_rms: 0.014485840907939505
          best_constant_tyre_load_rms: 7066.71453995799
          best_constant_feasible: true
          gain_vs_c_min_pct: -19.6191453007175
          gain_vs_c_max_pct: -17.29651147236344
          gain_vs_best_constant_pct: -0.64408797300749
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.048413689714130126
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1289.0625
          travel_spread_cv_window: 0.07678414206304186
          travel_spread_cv: 0.11965944296214494
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_50.history.csv
        C_70:
          generator: optimize_curve
          date: '2026-12-16T05:47:09+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 57.437
          best_cost: 0.4650547661814096
          travel_rms: 0.017082501923990755
          tyre_load_rms: 8323.004890670189
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.5444757018513875
          travel_rms_c_min: 0.025100086075032047
          tyre_load_rms_c_min: 8335.352032233062
          c_max: 3000.0
          cost_c_max: 0.5643040624562222
          travel_rms_c_max: 0.009502727288441617
          tyre_load_rms_c_max: 8309.858819474674
          best_constant_c: 1184.8958333333333
          best_constant_cost: 0.46770383895811757
          best_constant_travel_rms: 0.017029368285458972
          best_constant_tyre_load_rms: 8322.94151696216
          best_constant_feasible: true
          gain_vs_c_min_pct: -14.586681352339859
          gain_vs_c_max_pct: -17.587911000111255
          gain_vs_best_constant_pct: -0.5663996221645706
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.04864980321742639
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1184.8958333333333
          travel_spread_cv_window: 0.07485431954926067
          travel_spread_cv: 0.11665203178569042
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_70.history.csv
        C_90:
          generator: optimize_curve
          date: '2026-12-16T05:48:08+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 58.479
          best_cost: 0.49321649575212523
          travel_rms: 0.018361431843266593
          tyre_load_rms: 9617.126713980568
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.5634235413761239
          travel_rms_c_min: 0.025906438935900382
          tyre_load_rms_c_min: 9614.763066432428
          c_max: 3000.0
          cost_c_max: 0.6250751315224228
          travel_rms_c_max: 0.009976599611060387
          tyre_load_rms_c_max: 9621.784454580667
          best_constant_c: 1083.3333333333333
          best_constant_cost: 0.4963429310251206
          best_constant_travel_rms: 0.018427724981883845
          best_constant_tyre_load_rms: 9616.872573652428
          best_constant_feasible: true
          gain_vs_c_min_pct: -12.460793784463242
          gain_vs_c_max_pct: -21.0948459026269
          gain_vs_best_constant_pct: -0.6298941875807929
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.049198150685242796
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1083.3333333333333
          travel_spread_cv_window: 0.07044398240413247
          travel_spread_cv: 0.109779017750735
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_90.history.csv
        D_30:
          generator: optimize_curve
          date: '2026-12-16T05:48:39+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 30.68
          best_cost: 0.5378722487379501
          travel_rms: 0.019522268260025642
          tyre_load_rms: 11160.171838552058
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.7116092578773517
          travel_rms_c_min: 0.03192484840092329
          tyre_load_rms_c_min: 11153.242123527465
          c_max: 3000.0
          cost_c_max: 0.6463608412711171
          travel_rms_c_max: 0.011657342442354295
          tyre_load_rms_c_max: 11168.624173275562
          best_constant_c: 1395.8333333333333
          best_constant_cost: 0.5393293927162857
          best_constant_travel_rms: 0.019408695585857037
          best_constant_tyre_load_rms: 11160.390549992624
          best_constant_feasible: true
          gain_vs_c_min_pct: -24.41466397691888
          gain_vs_c_max_pct: -16.784524309952943
          gain_vs_best_constant_pct: -0.27017700092271113
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.045871054288357464
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1395.8333333333333
          travel_spread_cv_window: 0.09882472127112492
          travel_spread_cv: 0.15400720487940261
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_30.history.csv
        D_50:
          generator: optimize_curve
          date: '2026-12-16T05:49:43+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 64.164
          best_cost: 0.7773793550197386
          travel_rms: 0.029039432797044695
          tyre_load_rms: 14133.19210368149
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.9625761245309188
          travel_rms_c_min: 0.04463147531555713
          tyre_load_rms_c_min: 14142.281827154628
          c_max: 3000.0
          cost_c_max: 0.935543264019184
          travel_rms_c_max: 0.016926502024550597
          tyre_load_rms_c_max: 14127.8457339168
          best_constant_c: 1289.0625
          best_constant_cost: 0.7787427041271386
          best_constant_travel_rms: 0.02897168181587901
          best_constant_tyre_load_rms: 14133.42907991598
          best_constant_feasible: true
          gain_vs_c_min_pct: -19.23970113027995
          gain_vs_c_max_pct: -16.906103125574113
          gain_vs_best_constant_pct: -0.17507054643011166
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.048413689714130126
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1289.0625
          travel_spread_cv_window: 0.07678414206304186
          travel_spread_cv: 0.11965944296214494
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_50.history.csv
        D_70:
          generator: optimize_curve
          date: '2026-12-16T05:50:16+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 32.596
          best_cost: 0.9312467998557672
          travel_rms: 0.03447195120425506
          tyre_load_rms: 16646.497866102312
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.088951403702775
          travel_rms_c_min: 0.050200172150064094
          tyre_load_rms_c_min: 16670.704064466125
          c_max: 3000.0
          cost_c_max: 1.1286081249124444
          travel_rms_c_max: 0.019005454576883234
          tyre_load_rms_c_max: 16619.717638949347
          best_constant_c: 1184.8958333333333
          best_constant_cost: 0.9354076779162351
          best_constant_travel_rms: 0.034058736570917944
          best_constant_tyre_load_rms: 16645.88303392432
          best_constant_feasible: true
          gain_vs_c_min_pct: -14.482244415201894
          gain_vs_c_max_pct: -17.487143739284015
          gain_vs_best_constant_pct: -0.4448197463737924
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.04864980321742639
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1184.8958333333333
          travel_spread_cv_window: 0.07485431954926067
          travel_spread_cv: 0.11665203178569042
          p_window_within_limit: 0.9999999998911672
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_70.history.csv
        D_90:
          generator: optimize_curve
          date: '2026-12-16T05:50:43+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 27.079
          best_cost: 0.9863702766460021
          travel_rms: 0.03718275670980007
          tyre_load_rms: 19233.829925618124
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.1268470827522479
          travel_rms_c_min: 0.051812877871800764
          tyre_load_rms_c_min: 19229.526132864856
          c_max: 3000.0
          cost_c_max: 1.2501502630448456
          travel_rms_c_max: 0.019953199222120774
          tyre_load_rms_c_max: 19243.568909161335
          best_constant_c: 1083.3333333333333
          best_constant_cost: 0.9926858620502412
          best_constant_travel_rms: 0.03685544996376769
          best_constant_tyre_load_rms: 19233.745147304857
          best_constant_feasible: true
          gain_vs_c_min_pct: -12.466359300779361
          gain_vs_c_max_pct: -21.099862488240838
          gain_vs_best_constant_pct: -0.636211881893356
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.049198150685242796
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1083.3333333333333
          travel_spread_cv_window: 0.07044398240413247
          travel_spread_cv: 0.109779017750735
          p_window_within_limit: 0.9999999886384708
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_90.history.csv
        E_30:
          generator: optimize_curve
          date: '2026-12-16T05:51:25+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 42.091
          best_cost: 1.075996250405228
          travel_rms: 0.038980445817169446
          tyre_load_rms: 22320.691203121725
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.4232185157547035
          travel_rms_c_min: 0.06384969680184659
          tyre_load_rms_c_min: 22306.48424705493
          c_max: 3000.0
          cost_c_max: 1.2927216825422343
          travel_rms_c_max: 0.02331468488470859
          tyre_load_rms_c_max: 22337.248346551125
          best_constant_c: 1395.8333333333333
          best_constant_cost: 1.0786587854325713
          best_constant_travel_rms: 0.03881739117171407
          best_constant_tyre_load_rms: 22320.781099985248
          best_constant_feasible: true
          gain_vs_c_min_pct: -24.396974990544628
          gain_vs_c_max_pct: -16.765049667210608
          gain_vs_best_constant_pct: -0.2468375600608086
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.045871054288357464
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1395.8333333333333
          travel_spread_cv_window: 0.09882472127112492
          travel_spread_cv: 0.15400720487940261
          p_window_within_limit: 0.9997685472038346
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_30.history.csv
        E_50:
          generator: optimize_curve
          date: '2026-12-16T05:52:08+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 42.529
          best_cost: 1.6017364400852674
          travel_rms: 0.048403092292416884
          tyre_load_rms: 28261.06284529122
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.9251522490618376
          travel_rms_c_min: 0.08926295063111427
          tyre_load_rms_c_min: 28284.563654309255
          c_max: 3000.0
          cost_c_max: 1.871086528038368
          travel_rms_c_max: 0.033853004049101194
          tyre_load_rms_c_max: 28255.6914678336
          best_constant_c: 1750.0
          best_constant_cost: 1.6019255723138583
          best_constant_travel_rms: 0.048382524099083835
          best_constant_tyre_load_rms: 28261.051614755208
          best_constant_feasible: true
          gain_vs_c_min_pct: -16.799492566584107
          gain_vs_c_max_pct: -14.395383854079958
          gain_vs_best_constant_pct: -0.011806555301929755
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.048413689714130126
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1289.0625
          travel_spread_cv_window: 0.07678414206304186
          travel_spread_cv: 0.11965944296214494
          p_window_within_limit: 0.97737201974853
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_50.history.csv
        E_70:
          generator: optimize_curve
          date: '2026-12-16T05:52:44+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 35.607
          best_cost: 2.0197272392291805
          travel_rms: 0.04863436093684209
          tyre_load_rms: 33260.552329798375
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.17790280740555
          travel_rms_c_min: 0.10040034430012819
          tyre_load_rms_c_min: 33341.40812893225
          c_max: 3000.0
          cost_c_max: 2.257216249824889
          travel_rms_c_max: 0.03801090915376647
          tyre_load_rms_c_max: 33239.435277898694
          best_constant_c: 2083.333333333333
          best_constant_cost: 2.0197641796349446
          best_constant_travel_rms: 0.04863225997781488
          best_constant_tyre_load_rms: 33260.54851854329
          best_constant_feasible: true
          gain_vs_c_min_pct: -7.262746879177673
          gain_vs_c_max_pct: -10.521322917736942
          gain_vs_best_constant_pct: -0.0018289464748688644
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.04866741109767166
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1484.375
          travel_spread_cv_window: 0.07471115563706227
          travel_spread_cv: 0.1164289269423508
          p_window_within_limit: 0.9776355936576719
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_70.history.csv
        E_90:
          generator: optimize_curve
          date: '2026-12-16T05:53:05+00:00'
          command: 'optimize_curve --model truck --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.06 --travel-margin-z 2 --road-seeds 1 --iterations
            40 --particles 8 --duration 20 --seed 1 --workers 2 --out config/curves/truck_set.yaml --overwrite
            --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 40 iterations
            x 8 particles on one training road of 20 s (seed 1; 6 s discarded); the paper''"''"''s budget
            is 500 x 10 on 50 s. Working-space limit: cabin-mount travel RMS <= 0.06 m, a third of an
            assumed +-0.18 m mount travel (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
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
          wall_time_s: 21.01
          best_cost: 2.2310350068083067
          travel_rms: 0.04932874245678037
          tyre_load_rms: 38481.02918444254
          feasible: true
          max_travel_rms: 0.06
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.2536941655044957
          travel_rms_c_min: 0.10362575574360153
          tyre_load_rms_c_min: 38459.05226572971
          c_max: 3000.0
          cost_c_max: 2.500300526089691
          travel_rms_c_max: 0.03990639844424155
          tyre_load_rms_c_max: 38487.13781832267
          best_constant_c: 2171.875
          best_constant_cost: 2.2310503723610915
          best_constant_travel_rms: 0.04932802938672441
          best_constant_tyre_load_rms: 38481.029572400395
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.005422964793301
          gain_vs_c_max_pct: -10.769326185860484
          gain_vs_best_constant_pct: -0.0006887138441658003
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.0493655366323696
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1575.5208333333335
          travel_spread_cv_window: 0.06911722302225774
          travel_spread_cv: 0.10771141258755451
          p_window_within_limit: 0.9777004880610936
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_90.history.csv
