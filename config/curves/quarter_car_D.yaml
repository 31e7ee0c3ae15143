# PLACEHOLDER curve for the quarter car, class D: hand-shaped after the paper's Fig. 1
# (hard at low relative speed, softer at high speed), NOT optimized.
# Replaced by the output of optimize_curve (see README).
controller_node:
  ros__parameters:
    mode: curve
    c_min: 500.0
    c_max: 2000.0
    curve:
      form: multipoint
      velocities: [-0.393, -0.262, -0.131, -0.052, 0.052, 0.131, 0.262, 0.393]
      coefficients: [800.0, 1000.0, 1300.0, 1600.0, 1600.0, 1300.0, 1000.0, 800.0]
    provenance: {placeholder: true, note: 'hand-shaped, NOT OPTIMIZED'}
