# Signal map of damper_fd.dbc with authenticated setpoints: damper_fd.yaml's link, the
# Setpoints frame under SecOC (docs/can.md): its 24-byte PDU (E2E Profile 5 inside) gains
# an 8-bit truncated freshness value and a 24-bit truncated AES-128-CMAC, 28 bytes in a
# 32-byte CAN FD frame. The key is not part of the map: both ends load it from a key file of
# mode 0600 (damper_control.can.secoc.load_key).
version: 1
dbc: damper_fd.dbc              # relative to this file
bus:
  bitrate: 500000
  data_bitrate: 2000000
  extended: false
rate: 500
load_limit: 0.5
timeout_periods: 10
messages:
  Setpoints: {period: sample, direction: tx, e2e: {profile: P05, data_id: 0x00F0},
              secoc: {data_id: 0x00F0, window: 16}}
  Sensors: {period: sample, direction: rx, e2e: {profile: P05, data_id: 0x0100}}
  EcuStatus: {period: sample, direction: rx, e2e: {profile: P05, data_id: 0x0110}}
  VehicleSpeed: {period: 0.01, direction: rx, e2e: {profile: P05, data_id: 0x0200}}
  ControllerStatus: {period: 0.1, direction: tx, e2e: {profile: P05, data_id: 0x0210}}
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
