# Signal map of damper_j1939.dbc: the truck's cab dampers on J1939 (250 kbit/s, 29-bit
# identifiers = priority, PGN, source address; docs/can.md). Fewer, fuller frames than the
# classic layout: one setpoint and one sensor frame per cab axle, one ECU status frame, all
# under 8 bytes (no transport protocol). The vehicle speed is the truck's own CCVS1.
version: 1
dbc: damper_j1939.dbc
bus: {bitrate: 250000, extended: true}
rate: 100                       # Hz: 5 frames of at most 160 bits per sample, 32 % load
load_limit: 0.5
timeout_periods: 10
messages:
  CabSetpointsFront: {period: sample, direction: tx, e2e: {profile: P11, data_id: 0xFF10}}
  CabSetpointsRear: {period: sample, direction: tx, e2e: {profile: P11, data_id: 0xFF11}}
  CabSensorsFront: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0xFF20}}
  CabSensorsRear: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0xFF21}}
  CabEcuStatus: {period: sample, direction: rx, e2e: {profile: P11, data_id: 0xFF30}}
  ControllerStatus: {period: 0.1, direction: tx, e2e: {profile: P11, data_id: 0xFF40}}
  CCVS1: {period: 0.1, direction: rx, e2e: {profile: none}}
# the rear sensor frame wins arbitration after the front one (higher identifier) and closes
# the sample; its stamp (10 us, 16 bits, wraps at 0.655 s) is unwrapped by the receiver
stamp: CabSensorsRear.SampleTime
setpoint_stamp: CabSetpointsFront.SampleTime
corners:
  cab_fl:
    position: {signal: CabSensorsFront.Height_FL, range: [-0.1, 0.1]}
    fault: CabSensorsFront.Fault_FL
    current: CabSetpointsFront.Current_FL
    measured_current: CabEcuStatus.MeasCurrent_FL
    stage: ControllerStatus.Stage_FL
  cab_fr:
    position: {signal: CabSensorsFront.Height_FR, range: [-0.1, 0.1]}
    fault: CabSensorsFront.Fault_FR
    current: CabSetpointsFront.Current_FR
    measured_current: CabEcuStatus.MeasCurrent_FR
    stage: ControllerStatus.Stage_FR
  cab_rl:
    position: {signal: CabSensorsRear.Height_RL, range: [-0.1, 0.1]}
    fault: CabSensorsRear.Fault_RL
    current: CabSetpointsRear.Current_RL
    measured_current: CabEcuStatus.MeasCurrent_RL
    stage: ControllerStatus.Stage_RL
  cab_rr:
    position: {signal: CabSensorsRear.Height_RR, range: [-0.1, 0.1]}
    fault: CabSensorsRear.Fault_RR
    current: CabSetpointsRear.Current_RR
    measured_current: CabEcuStatus.MeasCurrent_RR
    stage: ControllerStatus.Stage_RR
# km/h to m/s; 0xFFxx "not available" and 0xFExx "error" of J1939 are the invalid raws
vehicle_speed: {signal: CCVS1.WheelBasedVehicleSpeed, scale: 0.2777777777777778,
                invalid: [65024, 65535]}
mode: CabSetpointsFront.Mode
ecu_state: CabEcuStatus.EcuState
controller_mode: ControllerStatus.Mode
controller_faults: ControllerStatus.Faults
