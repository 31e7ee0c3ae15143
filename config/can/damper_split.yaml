# Signal map of damper_split.dbc: the production split (docs/can.md). The damper ECU runs
# the curve lookup itself on its hard-wired sensors, at its own rate (the plant's); over the
# bus the package sends the mode, the road class and the curve (CurveSegment frames, one
# per period, repeated until EcuStatus.ActiveCurve reports the version), and the ECU
# reports its sensors, measured currents and active curve. Every message is on the link's
# period (rate: 100 Hz, 10 ms), none at the ECU's sample rate.
version: 1
dbc: damper_split.dbc           # relative to this file
bus:
  bitrate: 500000               # bit/s, arbitration
  data_bitrate: 2000000         # bit/s, CAN FD data phase
  extended: false
rate: 100                       # Hz: the link's period (the ECU's loop runs at the plant's)
load_limit: 0.5
timeout_periods: 10             # a message unseen 10 periods (100 ms): its timeout
messages:
  SplitCommand: {period: sample, direction: tx, e2e: {profile: P05, data_id: 0x00E0}}
  Sensors: {period: sample, direction: rx, e2e: {profile: P05, data_id: 0x0100}}
  EcuStatus: {period: sample, direction: rx, e2e: {profile: P05, data_id: 0x0110}}
  VehicleSpeed: {period: sample, direction: rx, e2e: {profile: P05, data_id: 0x0200}}
  ControllerStatus: {period: 0.1, direction: tx, e2e: {profile: P05, data_id: 0x0210}}
  CurveSegment: {period: sample, direction: tx, e2e: {profile: P05, data_id: 0x0300}}
stamp: Sensors.SampleTime
curve_segment: CurveSegment     # the message that carries a curve (can/curve_link.py)
corners:
  FL:
    position: {signal: Sensors.Height_FL, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_FL, absent: -32768}
    fault: Sensors.Fault_FL
    measured_current: EcuStatus.MeasCurrent_FL
    stage: ControllerStatus.Stage_FL
  FR:
    position: {signal: Sensors.Height_FR, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_FR, absent: -32768}
    fault: Sensors.Fault_FR
    measured_current: EcuStatus.MeasCurrent_FR
    stage: ControllerStatus.Stage_FR
  RL:
    position: {signal: Sensors.Height_RL, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_RL, absent: -32768}
    fault: Sensors.Fault_RL
    measured_current: EcuStatus.MeasCurrent_RL
    stage: ControllerStatus.Stage_RL
  RR:
    position: {signal: Sensors.Height_RR, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_RR, absent: -32768}
    fault: Sensors.Fault_RR
    measured_current: EcuStatus.MeasCurrent_RR
    stage: ControllerStatus.Stage_RR
vehicle_speed: VehicleSpeed.Speed
mode: SplitCommand.Mode
road_class: SplitCommand.RoadClass
curve_version: SplitCommand.CurveVersion
active_curve: EcuStatus.ActiveCurve
ecu_state: EcuStatus.EcuState
dtc: EcuStatus.Dtc
controller_mode: ControllerStatus.Mode
controller_faults: ControllerStatus.Faults
