# controller_node defaults (ROS 2 parameter file). The hard limits c_min / c_max come from
# the curve file the node loads (config/curves/<model>_<grade>.yaml by default).
controller_node:
  ros__parameters:
    mode: curve                   # curve, passive, skyhook, add, sh_add, groundhook,
                                  # clipped_lq
    dampers: [qc]                 # damper names, as in /suspension/ride_height
    passive_c: 1250.0             # N s/m, the coefficient of mode passive
    failsafe_c: 1250.0            # N s/m, fixed medium-hard damping on a sensor fault
    # With a damper map (damper_map, a config/dampers file; '': none): the valve current of
    # the failsafe stage, a medium-hard setting (1.1 A: 1285 N s/m at 0.052 m/s on the quarter
    # car map, 1812 on the truck's). A dead controller commands nothing: the valve's
    # de-energized setting.
    damper_map: ''                # a config/dampers/*.yaml file: also publish valve currents
    failsafe_current: 1.1         # A
    sensor_timeout: 0.02          # s without a valid sample before failsafe
    watchdog_period: 0.005        # s, repetition of the watchdog failsafe (<= timeout)
    recovery_samples: 10          # valid samples in a row before control resumes
    # Graded fail-safe (damper_control/core/guard.py; docs/faults.md justifies the values).
    substitute_time: 0.005        # s, an invalid damper is served from its last valid
                                  # values this long, then failsafe (0: at once)
    latch_count: 3                # failsafe entries of one damper within latch_window
    latch_window: 10.0            # s: ... latch it until ~/reset_failsafe or reconfigure
    stuck_samples: 100            # bit-identical raw samples in a row: that damper is stuck
                                  # (invalid), unless every damper is (at rest); 0: off
    # Plausibility limits of a sample; beyond them that damper is invalid (substitute,
    # then failsafe).
    max_velocity: 5.0             # m/s, |v_d| and |body velocity|
    max_deflection: 0.5           # m, |deflection from static|
    max_accel: 100.0              # m/s^2, |body acceleration|
    # SH-ADD frequency selector (Savaresi & Spelta 2007), rad/s: 2 pi x 1.475 Hz, where the
    # passive c_min and c_max body-acceleration responses of the quarter car cross.
    sh_add_alpha: 9.27
    # Mode clipped_lq: its gains and Kalman filter (damper_limit --write-lq-law), made for
    # the model and its sample rate; the node refuses a file that is not (docs/limit.md).
    lq_file: limit/quarter_car_clipped_lq_D.yaml
    velocity_cutoff_hz: 100.0     # Hz, corner of the v_d estimator (position-only sensors)
    model: quarter_car            # config/<model>.yaml: its damper's c_min, c_max bound
                                  # the hard limits
    autostart: true               # configure and activate at start (false: lifecycle)
    failsafe_on_stop: true        # SIGINT/SIGTERM: deactivate (failsafe_c once) first
    # Real-time options, applied at start (docs/realtime.md): a refusal is logged in one
    # line and shown on /diagnostics; the node runs on without it.
    rt_priority: 0                # SCHED_FIFO priority 1..98 (0: normal scheduling)
    rt_mlockall: false            # lock current and future memory pages
    rt_cpus: ''                   # CPU list like 1 or 0-1 ('': every CPU)
    # Road-adaptive scheduling of a curve set (damper_control/core/road_estimate.py).
    curve_set_file: ''            # a curve-set file to schedule ('': the curve.* parameters)
    speed_kmh: 50.0               # km/h while /vehicle/twist has not arrived (0: no speed)
    # The plant response the road estimate assumes ('': config/road_response/<model>.yaml,
    # the nominal payload); a vehicle's own: python -m damper_control.tools.road_response
    # --model quarter_car --set quarter_car.sprung_mass=480 --out road_response/mine.yaml
    road_response_file: ''
    road_schedule:
      block_s: 0.25               # s, one block estimate of Gq per block
      window_s: 4.0               # s, sliding window (mean of its block estimates)
      hysteresis: 0.15            # class units beyond a class band before the class changes
      dwell_s: 2.0                # s, least time between class changes (<= 30 per minute)
      blend_s: 1.0                # s, a change of curve is spread over this time
      rise_window_s: 1.0          # s, a short estimate that moves the class up sooner (0 = off)
      rise_margin: 0.35           # class units beyond the upper band edge it needs
      speed_timeout_s: 0.5        # s, a speed older than this is stale (fallback)
      min_speed_kmh: 5.0          # km/h, slower counts as no speed (fallback)
      # The continuous schedule (docs/road_adaptive.md): the scheduling variable q (class
      # units) follows the estimate at most q_rate; 0 schedules on classes (hysteresis,
      # dwell).
      q_rate: 2.0                 # class/s
      q_rate_up: 0.0              # class/s upward (0: q_rate)
      # Events apart from roughness: a block event_classes above the window estimate opens
      # an event; it and the next event_hold_s (the body mode's ringing) stay out of the
      # estimate, unless high blocks last longer than event_max_s (then it is the road).
      event_classes: 1.5          # class units (0: no event detection)
      event_hold_s: 1.5           # s
      event_max_s: 0.75           # s
      # A dropped event's blocks stand in at the lower of the estimate before it and the
      # hold's last 1 s (a road that got smoother under the hold shows it).
      event_lower_end: 1          # 0: the estimate before it
      # Jolts: a block whose energy of v_d increments (the damper's relative acceleration,
      # a high-pass) lies event_jolt times above the window's median begins one; the
      # second block in a row under event_jolt_end times ends it. One no longer than
      # event_jolt_max_s is an event (a pothole the cabin mounts see through the chassis):
      # its blocks stand in at the estimate before it and the next event_hold_s are kept
      # out; a longer one is the road.
      event_jolt: 10.0            # x median (0: off)
      event_jolt_end: 3.0         # x median
      event_jolt_max_s: 0.75      # s
      # With a damper map (damper_map) the estimate takes the force of the map at the
      # current the valve gives: its lag and delay as the vehicle file's damper section.
      valve_time_constant: 0.010  # s
      valve_delay: 2              # samples
      # The robust window: a block enters the window mean at most block_clip times the
      # window's median, the mean divided by its expected value on the model's road (the
      # response table's cv2); an event too small to open one (the truck's pothole) moves
      # the estimate little. 0: the plain mean.
      block_clip: 2.0
      # A longer robust window (a trial, off): its estimate is used, held within long_band
      # class below and long_band_down above the window_s one; a burst of high blocks moves
      # it about half as far (bench/bench_window_contamination.py).
      long_window_s: 0.0          # s (0: off; else >= window_s)
      long_band: 0.35             # class units
      long_band_down: 0.15        # class units
