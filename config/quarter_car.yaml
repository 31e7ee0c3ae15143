# The quarter car of the paper (Table 1, eq. 1-3), in ROS 2 parameter-file form so that
# plant_node reads it with --params-file and the numeric core reads the same file.
# Table 1 prints m_c = 50 and m_f = 400, but the text defines m_c as the sprung mass: 400 kg
# sprung / 50 kg unsprung is the physical reading (body mode ~1.1 Hz, wheel hop ~12 Hz).
plant_node:
  ros__parameters:
    model: quarter_car
    dt: 0.001                     # s, simulation and sensor rate (1 kHz)
    quarter_car:
      sprung_mass: 400.0          # kg (m_c)
      unsprung_mass: 50.0         # kg (m_f)
      spring_stiffness: 20000.0   # N/m (k_s)
      tyre_stiffness: 250000.0    # N/m (k_t)
      c_min: 500.0                # N s/m, softest damper setting
      c_max: 2000.0               # N s/m, hardest damper setting
      actuator_time_constant: 0.0 # s, first-order damper lag; 0 as in the paper
      velocity_noise_std: 0.0     # m/s, ride-height sensor velocity noise
      position_noise_std: 0.0     # m, ride-height sensor position noise
    road:
      n0: 0.1                     # cycles/m, ISO 8608 reference spatial frequency
      n00: 0.011                  # cycles/m, lower cut-off of the paper's eq. 4
