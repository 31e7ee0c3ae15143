# The truck of config/truck.yaml with real cabin-mount dampers and real sensors (see
# config/quarter_car_vehicle.yaml for the form; the model's parameters come from the base).
plant_node:
  ros__parameters:
    base: truck.yaml
    damper:
      # A CDC-type digressive cabin damper valve, 0.3-1.6 A (config/dampers/truck_cab_cdc.yaml).
      map: dampers/truck_cab_cdc.yaml
      valve_time_constant: 0.010  # s, first-order valve lag
      command_delay: 2            # samples (2 ms at 1 kHz): CAN bus frame + compute
      slew_limit: .inf            # A/s
    sensors:
      # Cabin-mount height sensors: 12-bit ADC over +-0.1 m, 0.1 mm RMS noise, position only.
      ride_height_velocity: false
      adc_bits: 12
      adc_lo: -0.1                # m
      adc_hi: 0.1                 # m
      position_noise_std: 0.0001  # m
      position_bias: 0.0          # m
      sample_period: 1
      accel_noise_std: 0.04       # m/s^2, cabin accelerometers
      accel_bias: 0.02            # m/s^2
