# The 12-DOF commercial vehicle of the paper (section IV.D, eq. 30-39, Table 5), in ROS 2
# parameter-file form like quarter_car.yaml (plant_node reads it with --params-file and the
# numeric core reads the same file; override with truck.<name>=<value>).
#
# 6 wheels (vertical), chassis heave/roll/pitch on 6 passive suspensions, cabin
# heave/roll/pitch on 4 mounts, each a spring k_c and a semi-active damper c in
# [c_min, c_max] (the plant's 4 dampers cab_fl, cab_fr, cab_rl, cab_rr).
#
# Axes (ISO 8855 / ROS REP 103): x forward, y left, z up, from each body's centroid; roll
# positive = left side up (right side down), pitch positive = nose down, so that a point
# (x, y) of a body is at z + alpha y - gamma x (eq. 37-39 as printed). The equations are
# derived from the potential and dissipation energies (symmetric K and C); where the printed
# eq. 30-39 disagree with that: eq. 30 has z_wi for z_wi' in its damping term, eq. 33 lacks
# the minus of eq. 36 on both sums (as printed, K would be unsymmetric). See
# sim_plant.models.truck.
plant_node:
  ros__parameters:
    model: truck
    dt: 0.001                     # s, simulation and sensor rate (1 kHz)
    truck:
      # --- Table 5 (per wheel / per mount where the paper indexes i) ---
      m_w: 483.0                  # kg, wheel (axle share) mass m_wi, each of 6
      k_w: 1350000.0              # N/m, tyre stiffness k_wi
      m_f: 4455.0                 # kg, chassis (frame) mass m_f
      I_fxx: 2283.0               # kg m^2, chassis roll inertia
      I_fyy: 35402.0              # kg m^2, chassis pitch inertia
      k_s: 250000.0               # N/m, chassis suspension spring k_si, each of 6
      c_s: 5000.0                 # N s/m, chassis suspension damper c_si (passive)
      m_c: 975.0                  # kg, cabin mass m_c
      I_cxx: 940.0                # kg m^2, cabin roll inertia (Table 5 prints I_crr)
      I_cyy: 1084.0               # kg m^2, cabin pitch inertia
      k_c: 12000.0                # N/m, cabin mount spring k_ci, each of 4
      c_min: 500.0                # N s/m, softest cabin damper setting (c_cmin)
      c_max: 3000.0               # N s/m, hardest cabin damper setting (c_cmax)
      # --- geometry: OUR CHOICE, Table 6 is missing from the paper ---
      # A 6x4 cab-over tractor: wheelbase 3.6 m to the first rear axle, tandem spacing 1.3 m,
      # track 2.0 m; cabin over the front axle. Road delays follow: the tyres of axles 2
      # and 3 are 3.6 m and 4.9 m behind the front axle.
      x_axle_1: 2.0               # m, front axle ahead of the chassis centroid
      x_axle_2: -1.6              # m, first rear axle (behind: negative)
      x_axle_3: -2.9              # m, second rear axle
      y_wheel: 1.0                # m, half-track of every axle (wheels at y = +-1.0)
      x_cab: 2.4                  # m, cabin centroid ahead of the chassis centroid (y = 0)
      x_mount: 0.7                # m, cabin mounts at x = +-0.7 from the cabin centroid
      y_mount: 0.6                # m, cabin mounts at y = +-0.6 from the cabin centroid
      # (chassis-side mount points: x = 3.1 and 1.7, y = +-0.6 from the chassis centroid)
      # --- sensor and actuator options, as for the quarter car ---
      actuator_time_constant: 0.0 # s, first-order damper lag; 0 as in the paper
      velocity_noise_std: 0.0     # m/s, mount relative-velocity sensor noise
      position_noise_std: 0.0     # m, mount deflection sensor noise
    road:
      # Left tyres roll on one ISO 8608 track, right tyres on another, independent track.
      n0: 0.1                     # cycles/m, ISO 8608 reference spatial frequency
      n00: 0.011                  # cycles/m, lower cut-off of the paper's eq. 4
