# Signal map of damper_fd.dbc: the package's private CAN FD link to a damper ECU.
# Which DBC message and signal feeds which topic field (and which field feeds which
# signal), with scale and offset to SI (value = DBC physical value * scale + offset),
# raw values that mean "invalid" (the corner's fault) or "absent" (the field is not sent),
# the range a field must hold, each message's period and its protection (docs/can.md).
version: 1
dbc: damper_fd.dbc              # relative to this file
bus:
  bitrate: 500000               # bit/s, arbitration (SocketCAN: set with `ip link`)
  data_bitrate: 2000000         # bit/s, CAN FD data phase; absent: classic CAN
  extended: false               # 29-bit identifiers
rate: 500                       # Hz: the sample rate, the period of every 'sample' message
load_limit: 0.5                 # the schedule must keep the bus load at or below this
timeout_periods: 10             # a message unseen this many periods: its corners' fault
messages:
  Setpoints: {period: sample, direction: tx, e2e: {profile: P05, data_id: 0x00F0}}
  Sensors: {period: sample, direction: rx, e2e: {profile: P05, data_id: 0x0100}}
  EcuStatus: {period: sample, direction: rx, e2e: {profile: P05, data_id: 0x0110}}
  VehicleSpeed: {period: 0.01, direction: rx, e2e: {profile: P05, data_id: 0x0200}}
  ControllerStatus: {period: 0.1, direction: tx, e2e: {profile: P05, data_id: 0x0210}}
# The sample's stamp (s, wraps at 2^32 us: unwrapped by the receiver); absent: the time the
# frame was received.
stamp: Sensors.SampleTime
setpoint_stamp: Setpoints.SampleTime
corners:
  FL:
    position: {signal: Sensors.Height_FL, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_FL, absent: -32768}
    fault: Sensors.Fault_FL
    current: Setpoints.Current_FL
    coefficient: Setpoints.Coef_FL
    measured_current: EcuStatus.MeasCurrent_FL
    stage: ControllerStatus.Stage_FL
  FR:
    position: {signal: Sensors.Height_FR, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_FR, absent: -32768}
    fault: Sensors.Fault_FR
    current: Setpoints.Current_FR
    coefficient: Setpoints.Coef_FR
    measured_current: EcuStatus.MeasCurrent_FR
    stage: ControllerStatus.Stage_FR
  RL:
    position: {signal: Sensors.Height_RL, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_RL, absent: -32768}
    fault: Sensors.Fault_RL
    current: Setpoints.Current_RL
    coefficient: Setpoints.Coef_RL
    measured_current: EcuStatus.MeasCurrent_RL
    stage: ControllerStatus.Stage_RL
  RR:
    position: {signal: Sensors.Height_RR, range: [-0.1, 0.1]}
    velocity: {signal: Sensors.Velocity_RR, absent: -32768}
    fault: Sensors.Fault_RR
    current: Setpoints.Current_RR
    coefficient: Setpoints.Coef_RR
    measured_current: EcuStatus.MeasCurrent_RR
    stage: ControllerStatus.Stage_RR
body_accel:
  heave: {signal: Sensors.BodyHeave, absent: -32768}
  roll: {signal: Sensors.BodyRoll, absent: -32768}
  pitch: {signal: Sensors.BodyPitch, absent: -32768}
vehicle_speed: VehicleSpeed.Speed
mode: Setpoints.Mode
ecu_state: EcuStatus.EcuState
dtc: EcuStatus.Dtc
controller_mode: ControllerStatus.Mode
controller_faults: ControllerStatus.Faults
