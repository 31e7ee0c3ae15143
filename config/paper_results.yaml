# The paper's published results, for `make paper` to print beside ours (one copy).
# Table 8: truck cabin, ISO 8608 class D, 50 km/h, 50 s. Comfort in m/s^2, jerk
# peak to peak in m/s^3; changes in percent as the paper prints them (blank: none).
# Table 7 (the quarter car) is missing from the paper's text.
table8:
  road: class D, 50 km/h, 50 s
  rows:
    c_min: {comfort: 0.5374, jerk_p2p: 75.3}
    c_max: {comfort: 0.4532, jerk_p2p: 135.3}
    curve: {comfort: 0.4292, vs_c_min: -20.1, vs_c_max: -5.3, jerk_p2p: 158.9}
    SH: {comfort: 0.4103, vs_c_min: -23.7, vs_c_max: -9.5, jerk_p2p: 448.5}
    ADD: {comfort: 0.4343, vs_c_min: -19.2, vs_c_max: -4.2, jerk_p2p: 680.0}
table7: null
