# Bringing your own DBC: a map for opendbc's Ford Suspension_Data (ford_lincoln_base_pt.dbc,
# message 570, 20 ms, classic CAN 500 kbit/s), read-only: four ride heights of 9 bits in
# millimetres, raw 511 = "Faulty". No E2E on this message (Ford's own frames carry none
# here): profile none, so only the timeout protects it. The heights are the ECU's, relative
# to its own reference: the offset below (m) would be the car's static ride height at each
# corner, to be calibrated; positive = extension is assumed.
version: 1
dbc: ford_suspension_data.dbc
bus: {bitrate: 500000}
rate: 50
load_limit: 0.5
timeout_periods: 10
messages:
  Suspension_Data: {period: sample, direction: rx, e2e: {profile: none}}
corners:
  FL:
    position: {signal: Suspension_Data.SuspFrnt_L_Actl, scale: 0.001, invalid: [511]}
  FR:
    position: {signal: Suspension_Data.SuspFrntRight_L_Actl, scale: 0.001, invalid: [511]}
  RL:
    position: {signal: Suspension_Data.SuspRear_L_Actl, scale: 0.001, invalid: [511]}
  RR:
    position: {signal: Suspension_Data.SuspRearRight_L_Actl, scale: 0.001, invalid: [511]}
