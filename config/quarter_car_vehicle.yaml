# The quarter car of config/quarter_car.yaml with a real damper and real sensors: a plant
# parameter file in place of config/quarter_car.yaml (run_scenario / optimize_curve /
# damper_demo --plant-config, plant_node plant_config:=...). The model's parameters come from
# the base file; --set SECTION.NAME=VALUE still overrides single values. Every value below at
# its default (map '', 0 s, 0 samples, .inf, true, 0 bits, 0 noise) is the paper's ideal.
plant_node:
  ros__parameters:
    base: quarter_car.yaml
    damper:
      # A CDC-type digressive valve, 0.3-1.6 A (config/dampers/quarter_car_cdc.yaml).
      map: dampers/quarter_car_cdc.yaml
      valve_time_constant: 0.010  # s, first-order valve lag (Tenneco CES ~10 ms; MagneRide
                                  # ~5 ms, MR dampers 14-15 ms measured)
      command_delay: 2            # samples (2 ms at 1 kHz): CAN bus frame + compute
      slew_limit: .inf            # A/s, current driver limit (off: the lag dominates)
    sensors:
      # Ride-height sensor: an angle sensor through a linkage and a 12-bit ADC over +-0.1 m
      # of damper deflection (resolution 0.2 m / 4096 = 0.049 mm), 0.1 mm RMS noise, read
      # every sample; it reports position only, the controller estimates v_d.
      ride_height_velocity: false
      adc_bits: 12
      adc_lo: -0.1                # m
      adc_hi: 0.1                 # m
      position_noise_std: 0.0001  # m, white, before quantization
      position_bias: 0.0          # m (calibrated at static ride height)
      sample_period: 1            # plant steps between readings
      # Body accelerometer (MEMS, ~200 ug/sqrt(Hz) over 500 Hz: 0.04 m/s^2 RMS), with a
      # 0.02 m/s^2 residual offset; only the laws see it (SH, ADD, SH-ADD).
      accel_noise_std: 0.04       # m/s^2
      accel_bias: 0.02            # m/s^2
