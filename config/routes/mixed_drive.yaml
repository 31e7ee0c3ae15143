# A 4-minute drive over ISO 8608 classes B, C, D and E at 30-90 km/h (run_scenario --route).
# Each segment: grade (A..H), speed_kmh, and duration_s or length_m. The road profile is
# continuous at the boundaries (the eq. 4 filter state carries over); the speed steps there.
route:
  name: mixed_drive
  segments:
    - {grade: C, speed_kmh: 50, duration_s: 30}    # town
    - {grade: B, speed_kmh: 90, duration_s: 40}    # main road
    - {grade: D, speed_kmh: 50, duration_s: 35}    # worn road
    - {grade: E, speed_kmh: 30, duration_s: 35}    # broken stretch
    - {grade: C, speed_kmh: 70, duration_s: 30}
    - {grade: D, speed_kmh: 90, duration_s: 25}
    - {grade: E, speed_kmh: 50, duration_s: 20}
    - {grade: B, speed_kmh: 30, length_m: 208.33333333333334}   # 25 s
