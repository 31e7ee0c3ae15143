# What `make docs-check` (test/docs_check/test_docs_run.py) does with each command the
# docs show. Every command line of a code block in README.md and docs/*.md is run, in the
# order of its page, in a scratch directory of that page (config/, bench/, docs/ and
# dampers/ linked in read-only use, runs/ its own), by the venv's tools, unless it is listed
# here:
#   short: the command docs-check runs instead (a long command's short form: fewer
#          iterations, seeds or seconds; the same options otherwise);
#   skip:  why it is not run here, and which test covers it;
#   output: the first line of the page's code block that shows what this command prints;
#          every number of that block is compared, in order, with the numbers of the
#          command's output from that line on, within `rel` (relative) or one unit of the
#          last digit shown, whichever is larger (machines differ in the last bits).
# An entry whose command no longer appears in its page fails the check (no stale entry).
# A check that compares numbers runs the full command (no short form): its figures must
# come out as shown.
#
# Generated tables (`make docs-tables`, docs/make_tables.py) sit between two markers:
#   <!-- table from `COMMAND` after "TEXT" -->   (after "TEXT" optional)
#   | the table, as COMMAND prints it ... |
#   <!-- /table -->
# COMMAND runs from the repository root and prints markdown tables; the page's table is the
# first one after the output's first line starting with TEXT. Never edit such a table by
# hand: change the code, then `make docs-tables`. docs-check runs COMMAND (or an entry's
# short form) and compares the tables row by row (rows matched by their label cells):
#   table: COMMAND (and after: TEXT, else every table of that command on the page);
#   short: a short form printing the same table with some of its rows, each bit for bit
#          the full run's (fewer models or laws, the same seeds and seconds): every printed
#          row must be on the page; without short every row of the page must be printed;
#   rel, skip: as above.
#
# Typed figures (test/docs_check/test_docs_prose.py, in make test and make docs-check): a
# number typed into prose is compared with nothing, so it says where it comes from. In
# README.md's result sections (Quick start, Results, The real damper, Road-adaptive
# control, The paper), the whole of faults.md, analysis.md, own_vehicle.md and damper.md,
# road_adaptive.md's mixed drives (the module's CHECKED) every number of a paragraph, list
# item or typed table, and every number of a typed table of tuning.md, is under one of these
# (HTML comments, invisible on the rendered page; inside the block or on the line right
# after it):
#   <!-- figures from SOURCE[#TEXT], ... -->  each number is among the numbers of a source,
#       within half a unit of its last digit shown, sign ignored ("beats it by 11 %" is a
#       table's -11.2 %). A page (README.md, docs/*.md) gives only its checked content: its
#       generated tables and the code blocks an `output:` entry compares; another file (a
#       saved result: docs/figures/*.txt, docs/paper/report.md of make docs-figures; a
#       default's own file: config/controller.yaml) all its text; #TEXT keeps only the
#       lines holding TEXT.
#   <!-- computed: 14 = 9431.6 / 668.7 -->  a figure derived from source figures: the
#       operands with a decimal point are in the sources, the result rounds to the figure.
#   <!-- inputs: 3, 6 -->  those numbers are what a run was given (settings, seeds,
#       lengths) or a test's bound; <!-- inputs --> or words without a digit: the block's.
#   the words "measured once on" (date, machine, load) in the block, or in the paragraph
#       right above a table: one-off measurements (wall times, soaks) no run repeats to the
#       digit; not compared, and the reader is told.

# ---------------------------------------------------------------------- README.md
- doc: README.md
  command: make demo
  short: damper_demo --transport inproc --out runs/demo
  output: quarter_car, class D road, 50 km/h, 50 s, seed 1
  rel: 0.001
  why: the same bags, byte for byte, as over DDS (test_closed_loop); inproc is ~10 s
- doc: README.md
  command: make test
  skip: the test suite itself (CI runs it)
- doc: README.md
  command: damper_limit --headline
  output: share of the gap closed, class D
  rel: 0.001
  why: the shipped rows of make limit's four diagrams (about two minutes); run in full
- doc: README.md
  command: run_scenario --strategy curve --curve config/curves/quarter_car_set.yaml --route config/routes/mixed_drive.yaml --transport inproc --out runs/mixed
  short: run_scenario --strategy curve --curve config/curves/quarter_car_set.yaml --route config/routes/mixed_drive.yaml --transport inproc --out runs/mixed
  why: a 4-minute route, about a minute inproc; run as written

# ---------------------------------------------------------------------- nodes.md
- doc: nodes.md
  command: run_scenario --strategy clipped_lq --duration 20 --out runs/lq
  short: run_scenario --strategy clipped_lq --duration 2 --out runs/lq
  why: over DDS; the same bag as inproc byte for byte (test_closed_loop.py)
- doc: nodes.md
  prefix: [mkdir, cd, rosdep, colcon, ros2, controller_node, plant_node, damper_ctl]
  skip: a colcon workspace (test_colcon_build.py), ros2cli (test_ros2cli.py), nodes that run
    until stopped and damper_ctl against one (test_controller_node.py, test_damper_ctl.py)

# ---------------------------------------------------------------------- faults.md
- doc: faults.md
  command: analyze_bag runs/faults
  output: failsafe time qc
  rel: 0.001
- doc: faults.md
  prefix: [damper_ctl]
  skip: needs a running controller_node (test_damper_ctl.py runs each command against one)

# ---------------------------------------------------------------------- road_adaptive.md
- doc: road_adaptive.md
  prefix: [controller_node]
  skip: a node runs until stopped (test_controller_node.py schedules a set on the node)
- doc: road_adaptive.md
  command: optimize_curve --model quarter_car --grades B,C,D,E --speeds 30,50,70,90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations 100 --particles 10 --duration 30 --seed 1 --default-grade E --default-speed 90 --workers 2 --out runs/curves/quarter_car_set.yaml
  short: optimize_curve --model quarter_car --grades D,E --speeds 50,90 --max-travel-rms 0.05 --travel-margin-z 2 --road-seeds 2 --iterations 2 --particles 4 --duration 8 --seed 1 --default-grade E --default-speed 90 --workers 2 --out runs/curves/quarter_car_set.yaml
- doc: road_adaptive.md
  command: python bench/bench_travel_spread.py --model quarter_car --grades D,E --seeds 40 --window 20
  short: python bench/bench_travel_spread.py --model quarter_car --grades E --seeds 3 --window 5
- doc: road_adaptive.md
  command: python bench/bench_mixed_drive.py --report docs/figures/mixed_drive_quarter_car.json
  output: "## Mixed drive, quarter_car: mixed_drive (240 s), 10 fresh seeds (7100..7109)"
  rel: 0.001
  why: the tables of the saved measurement (the measuring command above it is skipped)
- doc: road_adaptive.md
  command: python bench/bench_mixed_drive.py --report docs/figures/mixed_drive_truck.json
  output: "## Mixed drive, truck: mixed_drive (240 s), 4 fresh seeds (7100..7103)"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car_uniform.txt
  output: quarter_car, config/curves/quarter_car_set.yaml, ideal plant, seeds from 9000, 48 seeds
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car.txt
  output: quarter_car, config/curves/quarter_car_set.yaml, ideal plant, seeds from 9000, 12 seeds
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car_vehicle.txt
  output: quarter_car, config/curves/quarter_car_set.yaml, config/quarter_car_vehicle.yaml
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck.txt
  output: truck, config/curves/truck_set.yaml, ideal plant, seeds from 9000,
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_vehicle.txt
  output: truck, config/curves/truck_set.yaml, config/truck_vehicle.yaml, seeds from 9000, 12 seeds
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_vehicle_uniform.txt
  output: "schedule vs oracle: -0.56 % [-1.76, +0.64] (n = 6)"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_vehicle_steps.txt
  output: "B -> D at 14 s, 50 km/h: time to the new band: median 2.87, max 5.50"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_vehicle_events.txt
  output: "time moved > 0.25 class either way: median 0.00, max 1.00, per seed [0.0, 0.0, 0.0, 1.0"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car_steps_24.txt
  output: "B -> D at 14 s, 50 km/h: time to the new band: median 2.25, max 3.50, per seed [2.0, 2.25, 3.25, 2.0"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car_events_24.txt
  output: "quarter_car, config/curves/quarter_car_set.yaml, ideal plant, seeds from 12000, 24 seeds x 20.0 s, schedule {'block_s': 0.25, 'window_s': 4.0, 'hysteresis': 0.15, 'dwell_s': 2.0, 'blend_s': 1.0, 'rise_window_s': 1.0, 'rise_margin': 0.35, 'speed_timeout_s': 0.5, 'min_speed_kmh': 5.0, 'q_rate': 2.0, 'event_classes': 1.5, 'event_hold_s': 1.5, 'event_max_s': 0.75, 'q_rate_up': 0.0, 'valve_time_constant': 0.01, 'valve_delay': 2, 'block_clip': 2.0, 'long_window_s': 0.0, 'long_band': 0.35, 'long_band_down': 0.15, 'event_lower_end': 1, 'event_jolt': 10.0, 'event_jolt_end': 3.0, 'event_jolt_max_s': 0.75}; load 3.2"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car_vehicle_24.txt
  output: "schedule vs oracle: -0.10 % [-0.32, +0.13] (n = 24)"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_uniform_24.txt
  output: "schedule vs oracle: -0.19 % [-0.55, +0.17] (n = 24)"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_steps_24.txt
  output: "B -> D at 14 s, 50 km/h: time to the new band: median 2.75, max 4.25, per seed [2.25, 2.25, 2.75, 3."
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_events_24.txt
  output: "truck, config/curves/truck_set.yaml, ideal plant, seeds from 12000, 24 seeds x 16.0 s, schedule {'block_s': 0.25, 'window_s': 4.0, 'hysteresis': 0.15, 'dwell_s': 2.0, 'blend_s': 1.0, 'rise_window_s': 1.0, 'rise_margin': 0.35, 'speed_timeout_s': 0.5, 'min_speed_kmh': 5.0, 'q_rate': 2.0, 'event_classes': 1.5, 'event_hold_s': 1.5, 'event_max_s': 0.75, 'q_rate_up': 0.0, 'valve_time_constant': 0.01, 'valve_delay': 2, 'block_clip': 2.0, 'long_window_s': 0.0, 'long_band': 0.35, 'long_band_down': 0.15, 'event_lower_end': 1, 'event_jolt': 10.0, 'event_jolt_end': 3.0, 'event_jolt_max_s': 0.75}; load 4.8"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_vehicle_uniform_24.txt
  output: "schedule vs oracle: -0.02 % [-0.11, +0.06] (n = 24)"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_vehicle_transients_24.txt
  output: "B -> D at 14 s, 50 km/h: time to the new band: median 3.25, max 5.00, per seed [1.5, 2.5, 4.0, 3.75,"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_long_window_9800.txt
  output: "truck, config/curves/truck_set.yaml, ideal plant, seeds from 9800, 8 seeds x 16.0 s, schedule {'block_s': 0.25, 'window_s': 4.0, 'hysteresis': 0.15, 'dwell_s': 2.0, 'blend_s': 1.0, 'rise_window_s': 1.0, 'rise_margin': 0.35, 'speed_timeout_s': 0.5, 'min_speed_kmh': 5.0, 'q_rate': 2.0, 'event_classes': 1.5, 'event_hold_s': 1.5, 'event_max_s': 0.75, 'q_rate_up': 0.0, 'valve_time_constant': 0.01, 'valve_delay': 2, 'block_clip': 2.0, 'long_window_s': 8.0"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_long_window_11000.txt
  output: "truck, config/curves/truck_set.yaml, ideal plant, seeds from 11000, 8 seeds x 16.0 s, schedule {'block_s': 0.25, 'window_s': 4.0, 'hysteresis': 0.15, 'dwell_s': 2.0, 'blend_s': 1.0, 'rise_window_s': 1.0, 'rise_margin': 0.35, 'speed_timeout_s': 0.5, 'min_speed_kmh': 5.0, 'q_rate': 2.0, 'event_classes': 1.5, 'event_hold_s': 1.5, 'event_max_s': 0.75, 'q_rate_up': 0.0, 'valve_time_constant': 0.01, 'valve_delay': 2, 'block_clip': 2.0, 'long_window_s': 8.0"
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car_bias.txt
  output: quarter_car, config/curves/quarter_car_set.yaml, ideal plant, seeds from 12000
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_quarter_car_vehicle_bias.txt
  output: quarter_car, config/curves/quarter_car_set.yaml, config/quarter_car_vehicle.yaml, seeds from 12000
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_bias.txt
  output: truck, config/curves/truck_set.yaml, ideal plant, seeds from 12000
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_vehicle_bias.txt
  output: truck, config/curves/truck_set.yaml, config/truck_vehicle.yaml, seeds from 12000
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_transients.txt
  output: truck, config/curves/truck_set.yaml, ideal plant, seeds from 9800
  rel: 0.001
- doc: road_adaptive.md
  command: python bench/bench_road_goals.py --report docs/figures/road_goals_truck_fresh.txt
  output: truck, config/curves/truck_set.yaml, ideal plant, seeds from 11000
  rel: 0.001
- doc: road_adaptive.md
  prefix: [python bench/bench_road_estimate.py, python bench/bench_mixed_drive.py,
           python bench/bench_road_goals.py, python bench/bench_road_windows.py --save]
  skip: benchmarks of many minutes; their figures are the page's tables (test_road_estimate.py
    and test_drive.py test the code)

# ---------------------------------------------------------------------- realtime.md
- doc: realtime.md
  prefix: [controller_node]
  skip: soaks under CPU load run for minutes (make soak-short); nodes run until stopped
    (test_realtime.py)

# ---------------------------------------------------------------------- tuning.md
- doc: tuning.md
  prefix: [controller_node]
  skip: a node runs until stopped (test_controller_node.py loads curve files)

- doc: tuning.md
  table: python bench/bench_optimize.py --part proof
  rel: 0.001
  why: run as written (about 30 s quiet, 2 minutes at load 15)
- doc: tuning.md
  table: python bench/bench_optimize.py --part constrained
  rel: 0.001
  why: run as written (one PSO of the full budget and three comparisons, about 20 s)
- doc: tuning.md
  table: python bench/bench_optimize.py --part schedules --part schedules_travel
  rel: 0.001
  why: run as written (2 x 80 swarms of 100 x 10 on a 10 s road, 44 s at load 4)
- doc: tuning.md
  table: python bench/bench_optimize.py --part forms
  rel: 0.001
  why: run as written (six full-budget runs, 1-4 minutes)
- doc: tuning.md
  table: python bench/bench_pso_schedules.py
  rel: 0.001
  why: run as written (about 40 s quiet, 4 minutes at load 13)

# ---------------------------------------------------------------------- analysis.md
- doc: analysis.md
  command: controller_node --ros-args -p qos:=reliable -p sensor_timeout:=10.0
  skip: a node runs until stopped; --live against it is test_live_replay.py
- doc: analysis.md
  command: analyze_bag runs/curve_d --live --out runs/live
  skip: needs the controller_node of the line above (test_live_replay.py)
- doc: analysis.md
  command: analyze_bag --compare runs/cmin/seed_* runs/curve/seed_*
  output: strategy                 seeds   comfort
  rel: 0.001

# ---------------------------------------------------------------------- damper.md
- doc: damper.md
  command: python bench/bench_reality.py --figure runs/figures/valve_sweep.png
  short: python bench/bench_reality.py --models quarter_car --seeds 2 --duration 8 --figure runs/figures/valve_sweep.png
  why: the full run takes about 20 minutes

- doc: damper.md
  table: python bench/bench_estimate.py
  rel: 0.001
  why: run as written (four 50 s runs of the vehicle configurations, under a minute)
- doc: damper.md
  table: python bench/bench_reality.py --figure runs/figures/valve_sweep.png --overwrite
  after: 'quarter_car: class D'
  short: python bench/bench_reality.py --models quarter_car --no-sweep
  rel: 0.001
  why: the full run (both models, the sweep and the figure) takes 20-40 minutes; the quarter
    car's table alone about a minute, every row
- doc: damper.md
  table: python bench/bench_reality.py --figure runs/figures/valve_sweep.png --overwrite
  after: 'truck: class D'
  short: python bench/bench_reality.py --models truck --laws 'c_min,curve (ideal)' --no-sweep
  rel: 0.001
  why: two of the seven laws, about a minute
- doc: damper.md
  table: python bench/bench_reality.py --figure runs/figures/valve_sweep.png --overwrite
  after: 'quarter_car: valve time constant'
  short: python bench/bench_reality.py --models quarter_car --laws 'c_min,SH-ADD' --no-table
  rel: 0.001
- doc: damper.md
  table: python bench/bench_reality.py --figure runs/figures/valve_sweep.png --overwrite
  after: 'truck: valve time constant'
  short: python bench/bench_reality.py --models truck --laws 'curve (ideal)' --no-table
  rel: 0.001

# ---------------------------------------------------------------------- damper.md (identify)
- doc: damper.md
  prefix: [identify_damper --characteristic sine.csv, run_scenario --plant-config runs/my_cdc,
           optimize_curve --plant-config runs/my_cdc, controller_node,
           python bench/bench_reality.py --plant-config runs/my_cdc]
  skip: a user's own dyno files and a node that runs until stopped; the same commands run on
    the virtual dyno's files further down the page (test/ident tests the loop)

# ---------------------------------------------------------------------- damper.md (more)
- doc: damper.md
  command: optimize_curve --plant-config config/quarter_car_vehicle.yaml --iterations 150 --out runs/qc_vehicle_D.yaml
  short: optimize_curve --plant-config config/quarter_car_vehicle.yaml --iterations 2 --particles 4 --duration 8 --out runs/qc_vehicle_D.yaml
  why: 150 iterations on the vehicle configuration take minutes

- doc: damper.md
  prefix: [identify_damper --characteristic sine.csv, run_scenario --plant-config runs/my_vehicle.yaml, optimize_curve --plant-config runs/my_vehicle.yaml, controller_node]
  skip: needs your dyno files (sine.csv ...); the virtual dyno lines below run the same
    path, and test/ident/ tests it

# ---------------------------------------------------------------------- sros2.md
- doc: sros2.md
  prefix: [export, ros2]
  skip: needs sros2 and a keystore (not installed here); the policy file is checked by
    test_launch.py

# ---------------------------------------------------------------------- own_vehicle.md
- doc: own_vehicle.md
  command: run_scenario --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --strategy passive_min --transport inproc --out runs/mine/first
  short: run_scenario --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --strategy passive_min --transport inproc --duration 8 --out runs/mine/first
- doc: own_vehicle.md
  command: identify_damper --characteristic runs/mine/dyno/characteristic.csv --gas runs/mine/dyno/gas.csv --steps runs/mine/dyno/steps.csv --out runs/mine/damper.yaml --plant-out runs/mine/damper_vehicle.yaml --plot runs/mine/damper_figures
  output: 'runs/mine/damper.yaml: 7 currents'
  rel: 0.01
  why: the dyno campaign is seeded (a few seconds); its fit to 1 % across machines
- doc: own_vehicle.md
  command: optimize_curve --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --road-grade D --speed-kmh 50 --iterations 150 --seed 1 --out runs/mine/curve_D.yaml
  short: optimize_curve --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --road-grade D --speed-kmh 50 --iterations 2 --particles 4 --duration 8 --seed 1 --out runs/mine/curve_D.yaml
- doc: own_vehicle.md
  command: run_scenario --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --strategy passive_min --transport inproc --seeds 101-110 --out runs/mine/cmin
  short: run_scenario --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --strategy passive_min --transport inproc --seeds 101-102 --duration 8 --out runs/mine/cmin
- doc: own_vehicle.md
  command: run_scenario --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --strategy curve --curve runs/mine/curve_D.yaml --transport inproc --seeds 101-110 --out runs/mine/curve
  short: run_scenario --plant-config config/quarter_car_vehicle.yaml --set quarter_car.sprung_mass=450 --set quarter_car.spring_stiffness=24000 --strategy curve --curve runs/mine/curve_D.yaml --transport inproc --seeds 101-102 --duration 8 --out runs/mine/curve
- doc: own_vehicle.md
  table: python bench/bench_seeds.py
  rel: 0.001
  why: run as written (60 runs of 50 s in the compiled kernel, 6 s at load 4)
- doc: own_vehicle.md
  prefix: [controller_node, damper_ctl]
  skip: a node runs until stopped; damper_ctl against one is test_damper_ctl.py

# ---------------------------------------------------------------------- models.md
- doc: models.md
  table: python bench/bench_truck_curves.py
  rel: 0.001
  why: run as written (44 truck runs of 50 s in the compiled kernel, 15 s at load 9)
- doc: models.md
  command: damper_demo --model truck --transport inproc
  output: truck, class D road, 50 km/h, 50 s, seed 1
  rel: 0.001

# ---------------------------------------------------------------------- limit.md
- doc: limit.md
  command: make limit
  short: damper_limit --out runs/limit --seeds 2 --duration 12 --sweep 2 --front 0 --sequence-duration 0 --no-figures
  why: the full diagram takes minutes (docs/limit.md gives its time)
- doc: limit.md
  command: damper_limit --out runs/limit --seeds 8 --duration 60
  short: damper_limit --out runs/limit2 --seeds 2 --duration 12 --sweep 2 --front 0 --sequence-duration 0 --no-figures
  why: the full diagram takes minutes
- doc: limit.md
  command: damper_limit --plant-config config/quarter_car_vehicle.yaml --out runs/limit_vehicle
  short: damper_limit --plant-config config/quarter_car_vehicle.yaml --out runs/limit_vehicle --seeds 2 --duration 12 --sweep 2 --no-figures
  why: the vehicle diagram takes half a minute to minutes
- doc: limit.md
  command: damper_limit --model truck --out runs/limit_truck
  short: damper_limit --model truck --out runs/limit_truck --seeds 2 --duration 14 --sweep 2 --no-figures --schedule ''
  why: the truck diagram takes minutes (docs/limit.md gives its time)
- doc: limit.md
  command: damper_limit --model truck --plant-config config/truck_vehicle.yaml --out runs/limit_truck_vehicle
  short: damper_limit --model truck --plant-config config/truck_vehicle.yaml --out runs/limit_truck_vehicle --seeds 2 --duration 14 --sweep 2 --no-figures
  why: the truck's vehicle diagram takes minutes (docs/limit.md gives its time)
- doc: limit.md
  command: damper_limit --headline
  skip: the README's block (README.md's entry runs it and compares its figures)
- doc: limit.md
  table: damper_limit --out runs/limit
  rel: 0.001
  why: run as written (80 s at load 13)
- doc: limit.md
  table: damper_limit --plant-config config/quarter_car_vehicle.yaml --out runs/limit_vehicle
  rel: 0.001
  why: run as written (30 s at load 13)
- doc: limit.md
  table: damper_limit --model truck --out runs/limit_truck
  rel: 0.001
  why: run as written (3-5 minutes at load 12-14)
- doc: limit.md
  table: damper_limit --model truck --plant-config config/truck_vehicle.yaml --out runs/limit_truck_vehicle
  rel: 0.001
  why: run as written (about 2.5 minutes at load 4)
- doc: limit.md
  command: damper_limit --bound 0.03 50
  skip: the page's example of a refused input (exit 2); test/optim/test_limit.py tests it
- doc: limit.md
  prefix: [ros2]
  skip: a node runs until stopped; test_controller_node.py sets mode clipped_lq through the
    parameter service and starts the node with a refused lq_file
- doc: limit.md
  command: run_scenario --strategy clipped_lq --duration 20 --out runs/lq_dds
  short: run_scenario --strategy clipped_lq --duration 2 --out runs/lq_dds
  why: over DDS; the same bag as inproc byte for byte (test_closed_loop.py)
- doc: limit.md
  command: analyze_bag --compare runs/lq_vs/lq/seed_* --ref runs/lq_vs/sh_add/seed_*
  output: strategy                 seeds   comfort
  rel: 0.02
  why: switching laws (clipped LQ, SH-ADD) reproduce to their intervals, not digits, on
    another machine (docs/architecture.md)

# ---------------------------------------------------------------------- can.md
- doc: can.md
  command: run_scenario --transport can --can-map config/can/damper_split.yaml --strategy curve --plant-config config/quarter_car_vehicle.yaml --duration 60 --out runs/split
  short: run_scenario --transport can --can-map config/can/damper_split.yaml --strategy curve --plant-config config/quarter_car_vehicle.yaml --duration 5 --out runs/split
  why: the same run, 5 s of it (test_run_scenario_can.py compares its bag with inproc's)
- doc: can.md
  prefix: [ros2]
  skip: launch trees that run until stopped (a car on can0, or the ECU simulator's road);
    test/ros/test_car_launch.py runs car.launch.py with the simulator, in real time and in
    lockstep, with the real ros2 launch
- doc: can.md
  command: run_scenario --transport can --plant-config config/quarter_car_vehicle.yaml --duration 60 --out runs/can --can-log runs/can.blf
  short: run_scenario --transport can --plant-config config/quarter_car_vehicle.yaml --duration 2 --out runs/can --can-log runs/can.blf
  why: 60 s over the chain of processes in lockstep takes about a minute (docs/can.md gives it)
- doc: can.md
  command: run_scenario --transport can-inproc --plant-config config/quarter_car_vehicle.yaml --duration 60 --out runs/can_inproc --can-log runs/can_inproc.blf
  short: run_scenario --transport can-inproc --plant-config config/quarter_car_vehicle.yaml --duration 2 --out runs/can_inproc --can-log runs/can_inproc.blf
  why: the 60 s run over the bus takes 21-25 s here
