# Signal map of damper_classic.dbc: the same contract on classic CAN 500 kbit/s, one
# frame per corner (format: docs/can.md). Classic CAN carries about a third of the FD
# link's rate: its schedule fits the 50 % load limit up to the rate below.
version: 1
dbc: damper_classic.dbc
bus: {bitrate: 500000, extended: false}
rate: 100
load_limit: 0.5
timeout_periods: 10
messages:
  SetpointFL: {period: sample, direction: tx, e2e: {profile: P11, data_id: 0x00f0}}
  SetpointFR: {period: sample, direction: tx, e2e: {profile: P11, data_id: 0x00f1}}
  SetpointRL: {period: sample, direction: tx, e2e: {profile: P11, data_id: 0x00f2}}
  SetpointRR: {period: sample, direction: tx, e2e: {profile: P11, data_id: 0x00f3}}
  SensorFL: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0x0100}}
  SensorFR: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0x0101}}
  SensorRL: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0x0102}}
  SensorRR: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0x0103}}
  BodyAccel: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0x0104}}
  EcuStatusFront: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0x0110}}
  EcuStatusRear: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0x0111}}
  VehicleSpeed: {period: 0.01, direction: rx, e2e: {profile: P11, data_id: 0x0200}}
  ControllerStatus: {period: 0.1, direction: tx, e2e: {profile: P11, data_id: 0x0210}}
# the last sensor frame to win arbitration (the highest ID) closes a sample; its 16-bit
# stamp (us) is unwrapped by the receiver
stamp: SensorRR.SampleTime
setpoint_stamp: SetpointFL.SampleTime
corners:
  FL:
    position: {signal: SensorFL.Height, range: [-0.1, 0.1]}
    velocity: {signal: SensorFL.Velocity, absent: -32768}
    fault: SensorFL.Fault
    current: SetpointFL.Current
    coefficient: SetpointFL.Coef
    measured_current: EcuStatusFront.MeasCurrent_FL
    stage: ControllerStatus.Stage_FL
  FR:
    position: {signal: SensorFR.Height, range: [-0.1, 0.1]}
    velocity: {signal: SensorFR.Velocity, absent: -32768}
    fault: SensorFR.Fault
    current: SetpointFR.Current
    coefficient: SetpointFR.Coef
    measured_current: EcuStatusFront.MeasCurrent_FR
    stage: ControllerStatus.Stage_FR
  RL:
    position: {signal: SensorRL.Height, range: [-0.1, 0.1]}
    velocity: {signal: SensorRL.Velocity, absent: -32768}
    fault: SensorRL.Fault
    current: SetpointRL.Current
    coefficient: SetpointRL.Coef
    measured_current: EcuStatusRear.MeasCurrent_RL
    stage: ControllerStatus.Stage_RL
  RR:
    position: {signal: SensorRR.Height, range: [-0.1, 0.1]}
    velocity: {signal: SensorRR.Velocity, absent: -32768}
    fault: SensorRR.Fault
    current: SetpointRR.Current
    coefficient: SetpointRR.Coef
    measured_current: EcuStatusRear.MeasCurrent_RR
    stage: ControllerStatus.Stage_RR
body_accel:
  heave: {signal: BodyAccel.Heave, absent: -32768}
  roll: {signal: BodyAccel.Roll, absent: -32768}
  pitch: {signal: BodyAccel.Pitch, absent: -32768}
vehicle_speed: VehicleSpeed.Speed
mode: SetpointFL.Mode
ecu_state: EcuStatusFront.EcuState
dtc: EcuStatusFront.Dtc
controller_mode: ControllerStatus.Mode
controller_faults: ControllerStatus.Faults
