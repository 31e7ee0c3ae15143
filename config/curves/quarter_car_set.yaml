# Curve set found by optimize_curve (2026-12-16T05:52:15+00:00): quarter_car, multipoint, classes B,C,D,E x 30,50,70,90 km/h.
# Cells and histories: quarter_car_set.cells/. Reproduce with:
# optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations 100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml --overwrite --quiet --note 'Reduced budget to fit the session (machine shared, load 10-16): 100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper'"'"'s budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate'"'"'s noise; where c_max cannot meet it, c_max'"'"'s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'
controller_node:
  ros__parameters:
    mode: curve
    dampers: [qc]
    c_min: 500.0
    c_max: 2000.0
    curve_set:
      grades: [B, C, D, E]
      speeds_kmh: [30.0, 50.0, 70.0, 90.0]
      default_grade: E
      default_speed_kmh: 90.0
      constraint: {max_travel_rms: 0.05}
      cells:
        B_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 500.0, 1588.403036071999, 500.0, 500.0, 500.0, 500.0]
        B_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 523.9003505087811, 2000.0, 778.9039693205273, 500.0, 500.0, 500.0]
        B_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 741.0345596748754, 1999.9792032369517, 1115.101332934927, 500.0,
            500.0, 500.0]
        B_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 889.3570453782252, 2000.0, 1488.7634941968909, 500.0, 500.0, 500.0]
        C_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 500.0, 1077.5907939325903, 2000.0, 2000.0, 500.0, 500.0, 500.0]
        C_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 766.3501228096891, 1385.4329940400244, 2000.0, 2000.0, 500.0, 500.0,
            500.0]
        C_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1115.5815031015288, 1193.7457232000545, 2000.0, 2000.0, 500.0, 500.0,
            500.0]
        C_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1128.8968540004955, 1784.4128302132785, 2000.0, 2000.0, 500.0, 500.0,
            500.0]
        D_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 1668.8119397910793, 2000.0, 2000.0, 2000.0, 500.0, 500.0, 500.0]
        D_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 2000.0, 2000.0, 2000.0, 2000.0, 500.0, 1999.9539109082787, 508.1304954325883]
        D_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [500.0, 2000.0, 2000.0, 2000.0, 2000.0, 500.0, 1767.9929005260612, 500.0]
        D_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [537.3605817810261, 905.4606967880704, 1453.457911757592, 1532.800644554924,
            1141.7251307086162, 1159.4994313415084, 1391.7626868282798, 745.0690102323548]
        E_30:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [841.7407914703226, 1393.13535976611, 898.4950181056736, 1197.1308423359592,
            1574.0916664156186, 748.2699882231414, 523.3161030497799, 931.9243410288328]
        E_50:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1378.8689623352889, 1380.9263686828117, 1381.7752328334645, 1380.2230262662172,
            1382.294428552897, 1282.9170519443073, 1369.9428898682413, 1384.2285089163365]
        E_70:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1879.6391983477818, 1879.687246187592, 1879.6874556390317, 1879.687832685105,
            1879.6875057273237, 1879.6874221670016, 1879.687105658358, 1879.6395972799476]
        E_90:
          form: multipoint
          velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
          coefficients: [1943.401485078825, 1999.8200969803197, 1949.9791144985443, 1951.7441509320915,
            1679.5550009914987, 1999.8058178546232, 1844.6568292150582, 1974.4572408096342]
    provenance:
      generator: optimize_curve
      command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
        E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations 100
        --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml --overwrite
        --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16): 100 iterations
        x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s budget is 500 x 10
        on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed damper rattle space
        of +-0.15 m (the paper gives none). Each cell is optimized under a design limit with a margin
        for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows
        (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise; where c_max cannot meet
        it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the hardest cell).'''
      model: quarter_car
      form: multipoint
      date: '2026-12-16T05:52:15+00:00'
      all_feasible: true
      cells_dir: quarter_car_set.cells
      pso_iterations: 100
      pso_particles: 10
      duration_s: 30.0
      road_seeds: [1, 2]
      cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
      note: 'Reduced budget to fit the session (machine shared, load 10-16): 100 iterations x 10 particles
        on 2 training roads of 30 s (seeds 1-2); the paper''s budget is 500 x 10 on 50 s. Working-space
        limit: travel RMS <= 0.05 m, a third of an assumed damper rattle space of +-0.15 m (the paper
        gives none). Each cell is optimized under a design limit with a margin for fresh roads: L / (1
        + 2 cv), cv the seed-to-seed spread of the travel RMS over 20 s windows (20 roads, seeds 1001-1020)
        with the training estimate''s noise; where c_max cannot meet it, c_max''s travel + 1 %. Fallback:
        class E at 90 km/h (the hardest cell).'
      travel_margin_z: 2.0
      margin_window_s: 20.0
      margin_roads: 20
      margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2 =
        cv_window^2 (1 + window / (roads x (duration - discard)))
      min_p_window_within_limit: 0.813210062319141
      constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum of
        relative violations max(0, value/limit - 1)'
      cells:
        B_30:
          generator: optimize_curve
          date: '2026-12-16T05:42:18+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 30.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 100
          pso_nfev: 1004
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 15
          pso_polish_nfev: 135
          wall_time_s: 46.483
          best_cost: 0.26078434673602624
          travel_rms: 0.006347955218912821
          tyre_load_rms: 531.9765486116489
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.26303584246181233
          travel_rms_c_min: 0.006666044729782439
          tyre_load_rms_c_min: 544.879112573072
          c_max: 2000.0
          cost_c_max: 0.38255019575679344
          travel_rms_c_max: 0.0033802909253638725
          tyre_load_rms_c_max: 326.57279280527257
          best_constant_c: 500.0
          best_constant_cost: 0.26303584246181233
          best_constant_travel_rms: 0.006666044729782439
          best_constant_tyre_load_rms: 544.879112573072
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.85596537137822
          gain_vs_c_max_pct: -31.83003181579338
          gain_vs_best_constant_pct: -0.85596537137822
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03960187979569428
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11214761881589891
          travel_spread_cv: 0.13128316456124708
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_30.history.csv
        B_50:
          generator: optimize_curve
          date: '2026-12-16T05:43:04+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 50.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 101
          pso_nfev: 1006
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 23
          pso_polish_nfev: 207
          wall_time_s: 46.335
          best_cost: 0.33554438446527524
          travel_rms: 0.008187705445857656
          tyre_load_rms: 689.4474848185314
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.3388335324444839
          travel_rms_c_min: 0.008557646723004913
          tyre_load_rms_c_min: 703.1603169823227
          c_max: 2000.0
          cost_c_max: 0.4936424117745313
          travel_rms_c_max: 0.0043410337787644325
          tyre_load_rms_c_max: 421.4298331162794
          best_constant_c: 500.0
          best_constant_cost: 0.3388335324444839
          best_constant_travel_rms: 0.008557646723004913
          best_constant_tyre_load_rms: 703.1603169823227
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.9707268213625109
          gain_vs_c_max_pct: -32.026832285526254
          gain_vs_best_constant_pct: -0.9707268213625109
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03961186605803323
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.1120116676625172
          travel_spread_cv: 0.13112401630798812
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_50.history.csv
        B_70:
          generator: optimize_curve
          date: '2026-12-16T05:43:47+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 70.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 99
          pso_nfev: 1005
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 13
          pso_polish_nfev: 117
          wall_time_s: 42.754
          best_cost: 0.39581634003533595
          travel_rms: 0.009566271983214247
          tyre_load_rms: 811.5848121035697
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.39964171092082307
          travel_rms_c_min: 0.01004280859803457
          tyre_load_rms_c_min: 831.5132822342937
          c_max: 2000.0
          cost_c_max: 0.5836964813171401
          travel_rms_c_max: 0.0050982833589173285
          tyre_load_rms_c_max: 498.3482751252827
          best_constant_c: 500.0
          best_constant_cost: 0.39964171092082307
          best_constant_travel_rms: 0.01004280859803457
          best_constant_tyre_load_rms: 831.5132822342937
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.9572001072343017
          gain_vs_c_max_pct: -32.187985930263494
          gain_vs_best_constant_pct: -0.9572001072343017
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03963102132714742
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11175108307825936
          travel_spread_cv: 0.13081896864653572
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_70.history.csv
        B_90:
          generator: optimize_curve
          date: '2026-12-16T05:44:26+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class B (eq. 4 filtered white noise)
          road_grade: B
          speed_kmh: 90.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 100
          pso_nfev: 1005
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 14
          pso_polish_nfev: 126
          wall_time_s: 38.562
          best_cost: 0.4469482224630147
          travel_rms: 0.010739611964024155
          tyre_load_rms: 920.4732741849843
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.4513175428982148
          travel_rms_c_min: 0.011267861789941281
          tyre_load_rms_c_min: 942.1566142782001
          c_max: 2000.0
          cost_c_max: 0.6612860186084084
          travel_rms_c_max: 0.005727387483951538
          tyre_load_rms_c_max: 564.6543516371354
          best_constant_c: 500.0
          best_constant_cost: 0.4513175428982148
          best_constant_travel_rms: 0.011267861789941281
          best_constant_tyre_load_rms: 942.1566142782001
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.9681255479549344
          gain_vs_c_max_pct: -32.412267931573716
          gain_vs_best_constant_pct: -0.9681255479549344
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03965990447680362
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11135863821336298
          travel_spread_cv: 0.1303595616227987
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: B_90.history.csv
        C_30:
          generator: optimize_curve
          date: '2026-12-16T05:45:06+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 30.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 99
          pso_nfev: 1002
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 7
          pso_polish_nfev: 63
          wall_time_s: 39.671
          best_cost: 0.5202337720382446
          travel_rms: 0.01276044388575431
          tyre_load_rms: 1067.3532915016476
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.5260716849236247
          travel_rms_c_min: 0.013332089459564878
          tyre_load_rms_c_min: 1089.758225146144
          c_max: 2000.0
          cost_c_max: 0.7651003915135869
          travel_rms_c_max: 0.006760581850727745
          tyre_load_rms_c_max: 653.1455856105451
          best_constant_c: 500.0
          best_constant_cost: 0.5260716849236247
          best_constant_travel_rms: 0.013332089459564878
          best_constant_tyre_load_rms: 1089.758225146144
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.1097181339892126
          gain_vs_c_max_pct: -32.00450845292684
          gain_vs_best_constant_pct: -1.1097181339892126
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03960187979569428
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11214761881589891
          travel_spread_cv: 0.13128316456124708
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_30.history.csv
        C_50:
          generator: optimize_curve
          date: '2026-12-16T05:45:52+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 50.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 99
          pso_nfev: 1007
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 11
          pso_polish_nfev: 99
          wall_time_s: 45.684
          best_cost: 0.6700988933418752
          travel_rms: 0.016351296700143174
          tyre_load_rms: 1374.1555744316174
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.6776670648889678
          travel_rms_c_min: 0.017115293446009826
          tyre_load_rms_c_min: 1406.3206339646454
          c_max: 2000.0
          cost_c_max: 0.9872848235490626
          travel_rms_c_max: 0.008682067557528865
          tyre_load_rms_c_max: 842.8596662325588
          best_constant_c: 500.0
          best_constant_cost: 0.6776670648889678
          best_constant_travel_rms: 0.017115293446009826
          best_constant_tyre_load_rms: 1406.3206339646454
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.116797899619415
          gain_vs_c_max_pct: -32.12709469866828
          gain_vs_best_constant_pct: -1.116797899619415
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03961186605803323
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.1120116676625172
          travel_spread_cv: 0.13112401630798812
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_50.history.csv
        C_70:
          generator: optimize_curve
          date: '2026-12-16T05:46:20+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 70.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 101
          pso_nfev: 1006
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 23
          pso_polish_nfev: 207
          wall_time_s: 26.982
          best_cost: 0.79060898883542
          travel_rms: 0.019232886691757323
          tyre_load_rms: 1627.6874583047909
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.7992834218416461
          travel_rms_c_min: 0.02008561719606914
          tyre_load_rms_c_min: 1663.0265644685874
          c_max: 2000.0
          cost_c_max: 1.1673929626342803
          travel_rms_c_max: 0.010196566717834657
          tyre_load_rms_c_max: 996.6965502505655
          best_constant_c: 500.0
          best_constant_cost: 0.7992834218416461
          best_constant_travel_rms: 0.02008561719606914
          best_constant_tyre_load_rms: 1663.0265644685874
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.08527623233311
          gain_vs_c_max_pct: -32.27567630257327
          gain_vs_best_constant_pct: -1.08527623233311
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03963102132714742
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11175108307825936
          travel_spread_cv: 0.13081896864653572
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_70.history.csv
        C_90:
          generator: optimize_curve
          date: '2026-12-16T05:47:09+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class C (eq. 4 filtered white noise)
          road_grade: C
          speed_kmh: 90.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 99
          pso_nfev: 1007
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 11
          pso_polish_nfev: 99
          wall_time_s: 49.419
          best_cost: 0.8932461124970351
          travel_rms: 0.021704337365130066
          tyre_load_rms: 1852.3546141655531
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 0.9026350857964296
          travel_rms_c_min: 0.022535723579882563
          tyre_load_rms_c_min: 1884.3132285564002
          c_max: 2000.0
          cost_c_max: 1.3225720372168168
          travel_rms_c_max: 0.011454774967903076
          tyre_load_rms_c_max: 1129.3087032742708
          best_constant_c: 500.0
          best_constant_cost: 0.9026350857964296
          best_constant_travel_rms: 0.022535723579882563
          best_constant_tyre_load_rms: 1884.3132285564002
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.0401737587133808
          gain_vs_c_max_pct: -32.461439727944274
          gain_vs_best_constant_pct: -1.0401737587133808
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03965990447680362
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11135863821336298
          travel_spread_cv: 0.1303595616227987
          p_window_within_limit: 1.0
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: C_90.history.csv
        D_30:
          generator: optimize_curve
          date: '2026-12-16T05:48:05+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
          speed_kmh: 30.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 101
          pso_nfev: 1006
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 23
          pso_polish_nfev: 207
          wall_time_s: 54.994
          best_cost: 1.0395863691967753
          travel_rms: 0.02556509256171377
          tyre_load_rms: 2141.448099841201
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.0521433698472493
          travel_rms_c_min: 0.026664178919129755
          tyre_load_rms_c_min: 2179.516450292288
          c_max: 2000.0
          cost_c_max: 1.5302007830271738
          travel_rms_c_max: 0.01352116370145549
          tyre_load_rms_c_max: 1306.2911712210903
          best_constant_c: 500.0
          best_constant_cost: 1.0521433698472493
          best_constant_travel_rms: 0.026664178919129755
          best_constant_tyre_load_rms: 2179.516450292288
          best_constant_feasible: true
          gain_vs_c_min_pct: -1.1934685909104847
          gain_vs_c_max_pct: -32.06209402532282
          gain_vs_best_constant_pct: -1.1934685909104847
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03960187979569428
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11214761881589891
          travel_spread_cv: 0.13128316456124708
          p_window_within_limit: 0.9999999999998336
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_30.history.csv
        D_50:
          generator: optimize_curve
          date: '2026-12-16T05:48:31+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
          speed_kmh: 50.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 94
          pso_nfev: 1008
          pso_reason: max_iter
          pso_restarts: 9
          pso_polish_steps: 23
          pso_polish_nfev: 207
          wall_time_s: 26.268
          best_cost: 1.3423384945126342
          travel_rms: 0.03281084828501449
          tyre_load_rms: 2757.033542104048
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.3553341297779355
          travel_rms_c_min: 0.03423058689201965
          tyre_load_rms_c_min: 2812.6412679292907
          c_max: 2000.0
          cost_c_max: 1.974569647098125
          travel_rms_c_max: 0.01736413511505773
          tyre_load_rms_c_max: 1685.7193324651175
          best_constant_c: 500.0
          best_constant_cost: 1.3553341297779355
          best_constant_travel_rms: 0.03423058689201965
          best_constant_tyre_load_rms: 2812.6412679292907
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.9588510301463904
          gain_vs_c_max_pct: -32.01868080544198
          gain_vs_best_constant_pct: -0.9588510301463904
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03961186605803323
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.1120116676625172
          travel_spread_cv: 0.13112401630798812
          p_window_within_limit: 0.9999677005167685
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_50.history.csv
        D_70:
          generator: optimize_curve
          date: '2026-12-16T05:49:19+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
          speed_kmh: 70.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 98
          pso_nfev: 1004
          pso_reason: max_iter
          pso_restarts: 4
          pso_polish_steps: 22
          pso_polish_nfev: 198
          wall_time_s: 47.954
          best_cost: 1.5845854486803042
          travel_rms: 0.03944109558440005
          tyre_load_rms: 3297.9633121434226
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.5985668436832923
          travel_rms_c_min: 0.04017123439213828
          tyre_load_rms_c_min: 3326.0531289371747
          c_max: 2000.0
          cost_c_max: 2.3347859252685605
          travel_rms_c_max: 0.020393133435669314
          tyre_load_rms_c_max: 1993.393100501131
          best_constant_c: 515.625
          best_constant_cost: 1.5996107142565195
          best_constant_travel_rms: 0.03959014002347762
          best_constant_tyre_load_rms: 3278.597170820498
          best_constant_feasible: true
          gain_vs_c_min_pct: -0.8746206052149375
          gain_vs_c_max_pct: -32.131445905558294
          gain_vs_best_constant_pct: -0.9393076354329621
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03963102132714742
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11175108307825936
          travel_spread_cv: 0.13081896864653572
          p_window_within_limit: 0.9796434850632819
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_70.history.csv
        D_90:
          generator: optimize_curve
          date: '2026-12-16T05:50:02+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class D (eq. 4 filtered white noise)
          road_grade: D
          speed_kmh: 90.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 100
          pso_nfev: 1006
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 13
          pso_polish_nfev: 117
          wall_time_s: 41.542
          best_cost: 1.8291315567177586
          travel_rms: 0.03960217973335379
          tyre_load_rms: 3346.4502889700316
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 1.8052701715928592
          travel_rms_c_min: 0.045071447159765125
          tyre_load_rms_c_min: 3768.6264571128004
          c_max: 2000.0
          cost_c_max: 2.6451440744336336
          travel_rms_c_max: 0.022909549935806153
          tyre_load_rms_c_max: 2258.6174065485416
          best_constant_c: 653.125
          best_constant_cost: 1.842537539160579
          best_constant_travel_rms: 0.039622934285603074
          best_constant_tyre_load_rms: 3333.384060547948
          best_constant_feasible: true
          gain_vs_c_min_pct: 1.3217625539032607
          gain_vs_c_max_pct: -30.849454500530214
          gain_vs_best_constant_pct: -0.7275825950839421
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.03965990447680362
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 500.0
          travel_spread_cv_window: 0.11135863821336298
          travel_spread_cv: 0.1303595616227987
          p_window_within_limit: 0.9780003105864384
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: D_90.history.csv
        E_30:
          generator: optimize_curve
          date: '2026-12-16T05:50:26+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 30.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 101
          pso_nfev: 1009
          pso_reason: max_iter
          pso_restarts: 1
          pso_polish_steps: 20
          pso_polish_nfev: 180
          wall_time_s: 22.97
          best_cost: 2.2695215899109638
          travel_rms: 0.040158154137342625
          tyre_load_rms: 3374.735933914858
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.1042867396944986
          travel_rms_c_min: 0.05332835783825951
          tyre_load_rms_c_min: 4359.032900584576
          c_max: 2000.0
          cost_c_max: 3.0604015660543475
          travel_rms_c_max: 0.02704232740291098
          tyre_load_rms_c_max: 2612.5823424421806
          best_constant_c: 892.1875
          best_constant_cost: 2.275772423019516
          best_constant_travel_rms: 0.0401567278063726
          best_constant_tyre_load_rms: 3369.3390967523897
          best_constant_feasible: true
          gain_vs_c_min_pct: 7.8522972701170035
          gain_vs_c_max_pct: -25.842359542477734
          gain_vs_best_constant_pct: -0.2746686375722396
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.04017861020856365
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 573.4375
          travel_spread_cv_window: 0.10440686650681116
          travel_spread_cv: 0.12222162165956445
          p_window_within_limit: 0.9775284443543658
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_30.history.csv
        E_50:
          generator: optimize_curve
          date: '2026-12-16T05:50:57+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 50.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 100
          pso_nfev: 1009
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 19
          pso_polish_nfev: 171
          wall_time_s: 30.902
          best_cost: 3.3847660502158528
          travel_rms: 0.04155657110120876
          tyre_load_rms: 3701.399126772465
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 2.710668259555871
          travel_rms_c_min: 0.0684611737840393
          tyre_load_rms_c_min: 5625.2825358585815
          c_max: 2000.0
          cost_c_max: 3.94913929419625
          travel_rms_c_max: 0.03472827023011546
          tyre_load_rms_c_max: 3371.438664930235
          best_constant_c: 1382.8125
          best_constant_cost: 3.386149903999828
          best_constant_travel_rms: 0.041541878186781914
          best_constant_tyre_load_rms: 3700.4012415828993
          best_constant_feasible: true
          gain_vs_c_min_pct: 24.868324933661533
          gain_vs_c_max_pct: -14.2910442488016
          gain_vs_best_constant_pct: -0.04086806028110734
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.041558282548136816
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 950.0
          travel_spread_cv_window: 0.08676093925723026
          travel_spread_cv: 0.10156480169849628
          p_window_within_limit: 0.9772761950986772
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_50.history.csv
        E_70:
          generator: optimize_curve
          date: '2026-12-16T05:51:35+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 70.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 100
          pso_nfev: 1010
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 18
          pso_polish_nfev: 162
          wall_time_s: 37.955
          best_cost: 4.543933461586308
          travel_rms: 0.042028446249066785
          tyre_load_rms: 4035.3352516401774
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 3.1971336873665845
          travel_rms_c_min: 0.08034246878427656
          tyre_load_rms_c_min: 6652.1062578743495
          c_max: 2000.0
          cost_c_max: 4.669571850537121
          travel_rms_c_max: 0.04078626687133863
          tyre_load_rms_c_max: 3986.786201002262
          best_constant_c: 1879.6875
          best_constant_cost: 4.543983765650323
          best_constant_travel_rms: 0.04202793028959009
          best_constant_tyre_load_rms: 4035.313817912558
          best_constant_feasible: true
          gain_vs_c_min_pct: 42.12522546497126
          gain_vs_c_max_pct: -2.6905762021064428
          gain_vs_best_constant_pct: -0.0011070476174435129
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.04202847742287329
          design_capped_at_c_max: false
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1315.625
          travel_spread_cv_window: 0.08101186827024137
          travel_spread_cv: 0.09483477710744224
          p_window_within_limit: 0.9772503704201833
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_70.history.csv
        E_90:
          generator: optimize_curve
          date: '2026-12-16T05:52:12+00:00'
          command: 'optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --default-grade
            E --default-speed 90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations
            100 --particles 10 --duration 30 --seed 1 --workers 2 --out config/curves/quarter_car_set.yaml
            --overwrite --quiet --note ''Reduced budget to fit the session (machine shared, load 10-16):
            100 iterations x 10 particles on 2 training roads of 30 s (seeds 1-2); the paper''"''"''s
            budget is 500 x 10 on 50 s. Working-space limit: travel RMS <= 0.05 m, a third of an assumed
            damper rattle space of +-0.15 m (the paper gives none). Each cell is optimized under a design
            limit with a margin for fresh roads: L / (1 + 2 cv), cv the seed-to-seed spread of the travel
            RMS over 20 s windows (20 roads, seeds 1001-1020) with the training estimate''"''"''s noise;
            where c_max cannot meet it, c_max''"''"''s travel + 1 %. Fallback: class E at 90 km/h (the
            hardest cell).'''
          complete: true
          model: quarter_car
          form: multipoint
          road: ISO 8608 class E (eq. 4 filtered white noise)
          road_grade: E
          speed_kmh: 90.0
          duration_s: 30.0
          dt_s: 0.001
          road_seeds: [1, 2]
          discard_s: 3.0
          cost: ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2
          pso_schedule: ours
          pso_particles: 10
          pso_iterations: 100
          pso_c1: 2.0
          pso_c2: 2.0
          pso_inertia: ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
          pso_boundary: clip
          pso_v_max_fraction: 0.2
          pso_restarts_allowed: 1000
          pso_polish_fraction: 0.2
          pso_seed: 1
          pso_rng: numpy.random.default_rng([1, 2])
          pso_nit: 100
          pso_nfev: 1010
          pso_reason: max_iter
          pso_restarts: 2
          pso_polish_steps: 18
          pso_polish_nfev: 162
          wall_time_s: 37.342
          best_cost: 5.241722802696218
          travel_rms: 0.04627726889828117
          tyre_load_rms: 4534.532655463729
          feasible: true
          max_travel_rms: 0.05
          constraint_rule: 'feasibility first (Deb 2000): cost = comfort if feasible, else 1e+06 + sum
            of relative violations max(0, value/limit - 1)'
          c_min: 500.0
          cost_c_min: 3.6105403431857184
          travel_rms_c_min: 0.09014289431953025
          tyre_load_rms_c_min: 7537.252914225601
          c_max: 2000.0
          cost_c_max: 5.290288148867267
          travel_rms_c_max: 0.045819099871612305
          tyre_load_rms_c_max: 4517.234813097083
          best_constant_c: 1959.375
          best_constant_cost: 5.242471978678699
          best_constant_travel_rms: 0.04627454784478968
          best_constant_tyre_load_rms: 4534.559068083612
          best_constant_feasible: true
          gain_vs_c_min_pct: 45.17834740689381
          gain_vs_c_max_pct: -0.9180094695115604
          gain_vs_best_constant_pct: -0.014290510002301637
          constants_note: passive references evaluated as flat curves on the same roads through the same
            kernel path; gains = 100 (curve / ref - 1)
          travel_margin_z: 2.0
          design_max_travel_rms: 0.046277290870328426
          design_capped_at_c_max: true
          travel_spread_window_s: 20.0
          travel_spread_roads: [1001, 1002, 1003, 1004, 1005, 1006, 1007, 1008, 1009, 1010, 1011, 1012,
            1013, 1014, 1015, 1016, 1017, 1018, 1019, 1020]
          travel_spread_c: 1670.3125
          travel_spread_cv_window: 0.07723044790447893
          travel_spread_cv: 0.09040813981103571
          p_window_within_limit: 0.813210062319141
          margin_rule: design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); cv^2
            = cv_window^2 (1 + window / (roads x (duration - discard)))
          history_csv: E_90.history.csv
