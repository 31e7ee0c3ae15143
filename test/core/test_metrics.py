"""Tests of damper_control.core.metrics against ISO 2631-1 tables and closed forms."""

import math

import numpy as np
import pytest
from scipy import signal

from damper_control.core import metrics

FS = 1000.0

# Third-octave centre frequencies, Hz.
CENTRES = np.array([0.5, 0.63, 0.8, 1.0, 1.25, 1.6, 2.0, 2.5, 3.15, 4.0, 5.0, 6.3, 8.0, 10.0,
                    12.5, 16.0, 20.0, 25.0, 31.5, 40.0, 50.0, 63.0, 80.0])

# ISO 2631-1:1997 Table 3, Wk x 1000 (as in paper-notes.md).
WK_TABLE = np.array([418, 459, 477, 482, 484, 494, 531, 631, 804, 967, 1039, 1054, 1036, 988,
                     902, 768, 636, 513, 405, 314, 246, 186, 132]) / 1000.0

# ISO 2631-1:1997 Table 4 (additional weightings), We x 1000, as tabulated in a public
# ISO 2631 analysis script found with the search tool (third-party copy of the standard).
WE_TABLE = np.array([862, 939, 941, 880, 772, 632, 512, 409, 323, 253, 202, 160, 125, 100,
                     80.1, 62.5, 50.0, 39.9, 31.6, 24.7, 19.4, 14.8, 10.5]) / 1000.0

# ISO 2631-1:1997 Table 3, Wd x 1000, same third-party copy, at the centres we check. That copy
# lists 212 at 10 Hz, which disagrees by 5 % with the Annex A formula (about 202) while every
# other entry agrees within 0.4 %; we take it for a transcription slip and leave 10 Hz out.
WD_CHECK = {0.5: 0.853, 1.0: 1.011, 2.0: 0.890, 4.0: 0.512, 8.0: 0.253, 16.0: 0.125,
            31.5: 0.0632, 80.0: 0.0211}


def _sine(amp, f, duration, phase=0.0, fs=FS):
    t = np.arange(int(round(duration * fs))) / fs
    return t, amp * np.sin(2.0 * np.pi * f * t + phase)


def _rel_err(got, want):
    return np.max(np.abs(np.asarray(got) / np.asarray(want) - 1.0))


# ---------------------------------------------------------------- weighting magnitudes


def test_analog_wk_matches_iso_table():
    """Analog Wk is within 1 % of ISO 2631-1 Table 3 at all centres."""
    # The table has three significant figures (<= 0.4 % rounding at 132).
    assert _rel_err(metrics.weighting_response('Wk', CENTRES), WK_TABLE) < 0.01


def test_digital_wk_sosfreqz_matches_iso_table_at_1khz():
    """Digital Wk (sosfreqz) at 1 kHz is within 2 % of the table."""
    _, h = signal.sosfreqz(metrics.weighting_sos('Wk', FS), worN=CENTRES, fs=FS)
    assert _rel_err(np.abs(h), WK_TABLE) < 0.02


def test_digital_wk_sine_gain_matches_iso_table():
    """Filtered sines show the tabulated Wk gain within 2 %."""
    # Filter long sines and measure the RMS gain over whole periods after the transient.
    freqs = np.array([0.5, 1.0, 2.5, 6.3, 16.0, 40.0, 80.0])
    table = WK_TABLE[np.searchsorted(CENTRES, freqs)]
    t = np.arange(int(30.0 * FS)) / FS
    x = np.sin(2.0 * np.pi * freqs[:, None] * t)                  # (7, n)
    y = metrics.weight(x, FS, 'Wk')
    keep = t >= 10.0                                              # 20 s: whole periods
    gain = np.sqrt(2.0) * np.sqrt(np.mean(y[:, keep] ** 2, axis=1))
    assert _rel_err(gain, table) < 0.02


def test_digital_wk_usable_at_200hz():
    """At fs = 200 Hz the digital Wk is finite and within 2 % up to 16 Hz."""
    fs = 200.0
    sos = metrics.weighting_sos('Wk', fs)
    assert np.all(np.isfinite(sos))
    band = CENTRES <= 16.0
    _, h = signal.sosfreqz(sos, worN=CENTRES[band], fs=fs)
    assert _rel_err(np.abs(h), WK_TABLE[band]) < 0.02


def test_we_analog_and_digital_match_iso_table():
    """We (analog 1 %, digital 2 %) matches ISO 2631-1 Table 4."""
    assert _rel_err(metrics.weighting_response('We', CENTRES), WE_TABLE) < 0.01
    _, h = signal.sosfreqz(metrics.weighting_sos('We', FS), worN=CENTRES, fs=FS)
    assert _rel_err(np.abs(h), WE_TABLE) < 0.02


def test_we_hand_computed_factor_products():
    """We at 1 Hz and 10 Hz equals the hand-computed factor products."""
    # 1 Hz: high-pass 1/sqrt(1 + (0.4/1)^4) = 0.987441; low-pass 1/sqrt(1 + (1/100)^4) = 1.0;
    #   transition at f = f3 = f4: |1 + j| / |1 - 1 + j/0.63| = 1.414214 / 1.587302 = 0.890955;
    #   product 0.879765.
    # 10 Hz: high-pass 1/sqrt(1 + 0.04^4) = 0.999999; low-pass 1/sqrt(1 + 0.1^4) = 0.999950;
    #   transition |1 + 10j| / |1 - 100 + j 10/0.63| = 10.049876 / 100.264414 = 0.100234;
    #   product 0.100229.
    want = np.array([0.879765, 0.100229])
    got = metrics.weighting_response('We', np.array([1.0, 10.0]))
    np.testing.assert_allclose(got, want, rtol=1e-5)
    _, h = signal.sosfreqz(metrics.weighting_sos('We', FS), worN=[1.0, 10.0], fs=FS)
    np.testing.assert_allclose(np.abs(h), want, rtol=2e-3)


def test_wd_matches_iso_table():
    """Wd (analog 1 %, digital 2 %) matches ISO 2631-1 Table 3."""
    f = np.array(list(WD_CHECK))
    want = np.array(list(WD_CHECK.values()))
    assert _rel_err(metrics.weighting_response('Wd', f), want) < 0.01
    _, h = signal.sosfreqz(metrics.weighting_sos('Wd', FS), worN=f, fs=FS)
    assert _rel_err(np.abs(h), want) < 0.02


def test_weighting_shape_and_limits():
    """Band limits, one stable biquad per factor, for fs from 100 Hz."""
    f = np.array([0.0, 1e-3, 1e4])
    w = metrics.weighting_response('Wk', f)
    assert w.shape == (3,)
    assert w[0] == 0.0 and w[1] < 1e-4 and w[2] < 1e-3      # band-limited both sides
    for kind, n_sec in (('Wk', 4), ('We', 3), ('Wd', 3)):
        for fs in (100.0, 150.0, 200.0, FS):                  # f2 = 100 Hz may exceed fs/2
            sos = metrics.weighting_sos(kind, fs)
            assert sos.shape == (n_sec, 6)
            np.testing.assert_allclose(sos[:, 3], 1.0)
            poles = np.concatenate([np.roots(row[3:]) for row in sos])
            assert np.all(np.abs(poles) < 1.0), (kind, fs)    # stable


def test_bad_kind_and_fs_raise():
    """Unknown kind, low fs and excessive discard_s raise ValueError."""
    with pytest.raises(ValueError, match='Wx'):
        metrics.weighting_response('Wx', [1.0])
    with pytest.raises(ValueError, match='fs'):
        metrics.weighting_sos('Wk', 20.0)
    with pytest.raises(ValueError, match='fs'):
        metrics.weight(np.zeros(10), -1.0)
    with pytest.raises(ValueError, match='discard_s'):
        metrics.weighted_rms(np.zeros(100), FS, discard_s=0.2)


# ---------------------------------------------------------------- RMS, VDV, vtv


@pytest.mark.parametrize('f, w_table', [(4.0, 0.967), (8.0, 1.036)])
def test_weighted_rms_of_sine(f, w_table):
    """Weighted RMS of a sine is A / sqrt(2) |Wk(f)|."""
    amp = 0.7
    _, a = _sine(amp, f, 15.0, phase=0.3)
    got = metrics.weighted_rms(a, FS, 'Wk', discard_s=5.0)
    assert abs(got / (amp / math.sqrt(2.0) * w_table) - 1.0) < 0.005


def test_rms_of_sine_and_constant():
    """RMS of a sine is A / sqrt(2), of a constant its magnitude."""
    _, a = _sine(2.0, 5.0, 2.0)
    assert metrics.rms(a) == pytest.approx(2.0 / math.sqrt(2.0), rel=1e-9)
    assert metrics.rms(np.full((2, 7), -3.0)).tolist() == [3.0, 3.0]


def test_vdv_of_sine_closed_form():
    """VDV of a sine is A |W| (3 T / 8)^(1/4)."""
    # a_w = A |W| sin: integral of sin^4 over whole periods is 3T/8.
    amp, f, kept = 1.3, 5.0, 10.0
    _, a = _sine(amp, f, 5.0 + kept)
    got = metrics.vdv(a, FS, 'Wk', discard_s=5.0)
    want = amp * 1.039 * (3.0 * kept / 8.0) ** 0.25          # 1.8796 m/s^1.75
    assert abs(got / want - 1.0) < 0.002                     # table rounding: 0.05 %


def test_overall_vtv():
    """Overall vibration total value with the ISO seat k factors."""
    # sqrt(0.3^2 + (0.63 * 0.1)^2 + (0.4 * 0.2)^2) = sqrt(0.09 + 0.003969 + 0.0064) = 0.316811
    got = metrics.overall_vtv({'z': 0.3, 'roll': 0.1, 'pitch': 0.2})
    assert got == pytest.approx(0.316811, rel=1e-5)
    assert metrics.SEAT_K_FACTORS['z'] == 1.0
    assert metrics.SEAT_K_FACTORS['roll'] == 0.63
    assert metrics.SEAT_K_FACTORS['pitch'] == 0.4
    arr = metrics.overall_vtv(np.array([[0.3, 0.1, 0.2], [0.0, 0.0, 1.0]]), [1.0, 0.63, 0.4])
    np.testing.assert_allclose(arr, [0.316811, 0.4], rtol=1e-5)
    with pytest.raises(ValueError, match='heave'):
        metrics.overall_vtv({'heave': 1.0})


# ---------------------------------------------------------------- jerk, peak-to-peak


def test_jerk_of_sine():
    """Jerk of A sin(w t) is A w cos(w t)."""
    amp, f = 0.8, 3.0
    w = 2.0 * np.pi * f
    t, a = _sine(amp, f, 2.0)
    err = np.max(np.abs(metrics.jerk(a, FS) - amp * w * np.cos(w * t)))
    assert err < 1e-3 * amp * w


def test_peak_to_peak():
    """Peak-to-peak of known arrays."""
    x = np.array([[1.0, -2.0, 5.0], [0.0, 0.0, 0.0]])
    np.testing.assert_array_equal(metrics.peak_to_peak(x), [7.0, 0.0])
    _, a = _sine(1.5, 2.5, 2.0)                            # samples hit both peaks
    assert metrics.peak_to_peak(a) == pytest.approx(3.0, rel=1e-9)


# ---------------------------------------------------------------- command tremor


def _square(f, duration, lo, hi, fs=FS):
    t = np.arange(int(round(duration * fs)) + 1) / fs     # spans exactly `duration`
    return np.where((np.round(t * f * 1e6) / 1e6) % 1.0 < 0.5, hi, lo)


def test_switching_rate_of_square_wave():
    """A square wave of frequency f crosses the mid level 2 f times a second."""
    c = _square(4.0, 10.0, 500.0, 3000.0)
    assert metrics.switching_rate(c, FS, 500.0, 3000.0) == pytest.approx(8.0, rel=0.02)


def test_switching_rate_ignores_touching_mid_level():
    """Touching the mid level is no crossing; bad bounds raise."""
    c = np.array([500.0, 1750.0, 500.0, 1750.0, 3000.0, 1750.0, 3000.0])
    # mid = 1750: only the climb 1750 -> 3000 after a low side is a crossing.
    assert metrics.switching_rate(c, 1.0, 500.0, 3000.0) == pytest.approx(1.0 / 6.0)
    assert metrics.switching_rate(np.full(50, 2000.0), FS, 500.0, 3000.0) == 0.0
    with pytest.raises(ValueError, match='c_min'):
        metrics.switching_rate(c, FS, 3000.0, 500.0)


def test_total_variation_rate():
    """Total variation rate of a square wave and of a sine."""
    c = _square(4.0, 10.0, 500.0, 3000.0)
    # 8 switches per second of 2500 N s/m each.
    assert metrics.total_variation_rate(c, FS) == pytest.approx(20000.0, rel=0.02)
    _, s = _sine(100.0, 2.0, 5.0)
    s = np.append(s, 0.0)                                  # 5 whole periods
    # a sine covers 4 A per period: 4 * 100 * 2 = 800 per second
    assert metrics.total_variation_rate(s, FS) == pytest.approx(800.0, rel=1e-3)


# ---------------------------------------------------------------- spectra


def test_welch_psd_of_white_noise():
    """White noise has the flat one-sided density 2 sigma^2 / fs."""
    rng = np.random.default_rng(1)
    sigma = 2.0
    x = sigma * rng.standard_normal(2 ** 16)
    f, p = metrics.welch_psd(x, FS, nperseg=1024)
    assert f[0] == 0.0 and f[-1] == pytest.approx(FS / 2.0)
    inner = (f > 5.0) & (f < 495.0)
    assert np.mean(p[inner]) == pytest.approx(2.0 * sigma ** 2 / FS, rel=0.03)
    assert np.trapezoid(p, f) == pytest.approx(sigma ** 2, rel=0.03)   # Parseval


def test_transmissibility_of_first_order_filter():
    """|H1| of a first-order filter fed white noise matches its closed form."""
    # y[n] = alpha y[n-1] + (1 - alpha) x[n]:
    # |H(e^jw)| = (1 - alpha) / sqrt(1 - 2 alpha cos w + alpha^2)
    rng = np.random.default_rng(2)
    x = rng.standard_normal(2 ** 17)
    alpha = math.exp(-2.0 * math.pi * 10.0 / FS)
    y = signal.lfilter([1.0 - alpha], [1.0, -alpha], x)
    f, h = metrics.transmissibility(x, y, FS, nperseg=2048)
    w = 2.0 * np.pi * f / FS
    want = (1.0 - alpha) / np.sqrt(1.0 - 2.0 * alpha * np.cos(w) + alpha ** 2)
    band = (f > 0.5) & (f < 200.0)
    assert _rel_err(h[band], want[band]) < 0.03
    assert want[band].min() < 0.1                           # the band spans the roll-off


# ---------------------------------------------------------------- vectorization, summary


def test_vectorized_equals_1d_calls():
    """A (3, n) input gives the same as three 1-D calls."""
    rng = np.random.default_rng(3)
    x = rng.standard_normal((3, 4000))
    c = 1750.0 + 1250.0 * np.sign(rng.standard_normal((3, 4000)))
    stacked = {
        'weight': metrics.weight(x, FS, 'Wk'),
        'wrms': metrics.weighted_rms(x, FS, 'We', discard_s=1.0),
        'vdv': metrics.vdv(x, FS, 'Wk', discard_s=1.0),
        'rms': metrics.rms(x),
        'jerk': metrics.jerk(x, FS),
        'p2p': metrics.peak_to_peak(x),
        'tv': metrics.total_variation_rate(c, FS),
        'sw': metrics.switching_rate(c, FS, 500.0, 3000.0),
        'psd': metrics.welch_psd(x, FS)[1],
        'tr': metrics.transmissibility(x, 2.0 * x + x[::-1], FS, nperseg=512)[1],
    }
    for i in range(3):
        single = {
            'weight': metrics.weight(x[i], FS, 'Wk'),
            'wrms': metrics.weighted_rms(x[i], FS, 'We', discard_s=1.0),
            'vdv': metrics.vdv(x[i], FS, 'Wk', discard_s=1.0),
            'rms': metrics.rms(x[i]),
            'jerk': metrics.jerk(x[i], FS),
            'p2p': metrics.peak_to_peak(x[i]),
            'tv': metrics.total_variation_rate(c[i], FS),
            'sw': metrics.switching_rate(c[i], FS, 500.0, 3000.0),
            'psd': metrics.welch_psd(x[i], FS)[1],
            'tr': metrics.transmissibility(x[i], 2.0 * x[i] + x[::-1][i], FS, nperseg=512)[1],
        }
        for key, value in single.items():
            np.testing.assert_allclose(stacked[key][i], value, rtol=1e-12, atol=1e-15,
                                       err_msg=key)
            assert np.shape(stacked[key][i]) == np.shape(value)


def test_inputs_not_mutated():
    """Inputs are left unchanged."""
    x = np.linspace(-1.0, 1.0, 2000)
    before = x.copy()
    metrics.summarize(x, FS, discard_s=0.5)
    metrics.switching_rate(x, FS, -1.0, 1.0)
    np.testing.assert_array_equal(x, before)


def test_summarize_sine():
    """Summary of a sine matches the closed forms; bad shape raises."""
    amp, f = 0.5, 8.0
    w = 2.0 * np.pi * f
    _, a = _sine(amp, f, 12.0)
    out = metrics.summarize(a, FS, discard_s=2.0)
    assert {'weighted_rms', 'rms', 'vdv', 'jerk_p2p'} <= set(out)
    assert out['weighted_rms'] == pytest.approx(amp / math.sqrt(2.0) * 1.036, rel=0.005)
    assert out['rms'] == pytest.approx(amp / math.sqrt(2.0), rel=1e-3)
    assert out['vdv'] == pytest.approx(amp * 1.036 * (3.0 * 10.0 / 8.0) ** 0.25, rel=0.005)
    assert out['jerk_p2p'] == pytest.approx(2.0 * amp * w, rel=1e-3)
    assert out['crest_factor'] == pytest.approx(math.sqrt(2.0), rel=1e-3)
    assert out['duration_s'] == pytest.approx(10.0)
    assert all(isinstance(v, float) for v in out.values())
    step = metrics.summarize(np.r_[np.full(1000, 5.0), np.ones(1000)], FS, discard_s=1.0)
    assert step['rms'] == 1.0 and step['accel_p2p'] == 0.0   # only the kept second counts
    with pytest.raises(ValueError, match='1-D'):
        metrics.summarize(np.zeros((2, 100)), FS)


def test_body_vtv_of_three_sinusoids_matches_the_analog_weightings():
    # Heave at 5 Hz, roll at 1 Hz, pitch at 2 Hz, amplitudes 1, 0.5, 0.8: each weighted RMS
    # is |W(f)| A / sqrt(2) from the analog ISO 2631-1 responses; the total uses k = 0.63
    # (roll) and 0.4 (pitch).
    fs, n = 1000.0, 40_000
    t = np.arange(n) / fs
    heave = np.sin(2 * np.pi * 5.0 * t)
    roll = 0.5 * np.sin(2 * np.pi * 1.0 * t)
    pitch = 0.8 * np.sin(2 * np.pi * 2.0 * t)
    vtv, az, ar, ap = metrics.body_vtv(heave, roll, pitch, fs, discard_s=10.0)
    wk = abs(metrics.weighting_response('Wk', np.array([5.0]))[0])
    we = np.abs(metrics.weighting_response('We', np.array([1.0, 2.0])))
    assert az == pytest.approx(wk / np.sqrt(2), rel=0.02)
    assert ar == pytest.approx(0.5 * we[0] / np.sqrt(2), rel=0.02)
    assert ap == pytest.approx(0.8 * we[1] / np.sqrt(2), rel=0.02)
    assert vtv == pytest.approx(np.sqrt(az ** 2 + (0.63 * ar) ** 2 + (0.4 * ap) ** 2), rel=1e-12)
    # Batched over leading axes: (2, n) -> (2,), the second row heave-only.
    z = np.zeros_like(heave)
    both = metrics.body_vtv(np.stack([heave, heave]), np.stack([roll, z]),
                            np.stack([pitch, z]), fs, discard_s=10.0)[0]
    assert both.shape == (2,) and both[0] == pytest.approx(vtv) and both[1] == pytest.approx(az)


# ---------------------------------------------------------------- streamed (in parts)

def _cut(n, sizes):
    """Slices cutting n samples into parts of the given sizes in turn (the last shorter)."""
    out, k, i = [], 0, 0
    while k < n:
        step = sizes[i % len(sizes)]
        out.append(slice(k, min(n, k + step)))
        k, i = k + step, i + 1
    return out


CUTS = ([1], [1, 2, 701], [4095, 4097], [metrics.SUM_BLOCK], [10 ** 6])


@pytest.mark.parametrize('sizes', CUTS)
def test_block_sum_is_the_same_for_any_cut_and_near_the_exact_sum(sizes):
    rng = np.random.default_rng(3)
    x = rng.standard_normal((2, 3 * metrics.SUM_BLOCK + 123)) * 1e3 + 5.0
    whole = metrics.BlockSum((2,)).add(x).total
    acc = metrics.BlockSum((2,))
    for sl in _cut(x.shape[1], sizes):
        acc.add(x[:, sl])
    assert acc.total.tobytes() == whole.tobytes() and acc.count == x.shape[1]
    # Against the correctly rounded sum (math.fsum): the error of float64 blocks of 4096.
    for row, got in zip(x, whole):
        assert abs(got / math.fsum(row) - 1.0) < 1e-13
    # Integer-valued samples sum exactly (no rounding below 2**53).
    ints = rng.integers(-1000, 1000, 20_000).astype(float)
    assert metrics.BlockSum().add(ints).total == float(np.sum(ints.astype(np.int64)))


@pytest.mark.parametrize('sizes', CUTS)
def test_weighting_and_jerk_in_parts_are_the_whole_filter_and_gradient(sizes):
    rng = np.random.default_rng(4)
    a = rng.standard_normal(9001)
    w, j = metrics.WeightStream('Wk', FS), metrics.JerkStream(FS)
    ws, js = [], []
    for sl in _cut(a.size, sizes):
        ws.append(w.add(a[sl]))
        js.append(j.add(a[sl]))
    js.append(j.finish())
    assert np.concatenate(ws).tobytes() == metrics.weight(a, FS, 'Wk').tobytes()
    assert np.concatenate(js).tobytes() == metrics.jerk(a, FS).tobytes()


def test_jerk_stream_of_a_parabola_is_its_derivative_everywhere():
    # a = t^2: second-order differences (edges included) are exact for a parabola.
    t = np.arange(10) / FS
    j = metrics.JerkStream(FS)
    got = np.concatenate([j.add(t[:1] ** 2), j.add(t[1:2] ** 2), j.add(t[2:] ** 2),
                          j.finish()])
    np.testing.assert_allclose(got, 2.0 * t, rtol=1e-9, atol=1e-12)
    short = metrics.JerkStream(FS)
    assert short.add(np.zeros(2)).size == 0
    with pytest.raises(ValueError, match='at least 3 samples'):
        short.finish()


@pytest.mark.parametrize('sizes', CUTS)
@pytest.mark.slow
def test_summary_and_command_figures_in_parts_are_the_whole_ones(sizes):
    rng = np.random.default_rng(5)
    a = rng.standard_normal(12_345) + np.sin(np.arange(12_345) / 50.0)
    c = _square(4.0, 12.344, 500.0, 3000.0)[None, :] + np.zeros((3, 1))
    c[1] = 1750.0       # on the mid level throughout: no crossing
    acc = metrics.ComfortStream(FS, discard_s=2.0)
    cmd = metrics.CommandStream(FS, (3,), (500.0, 3000.0))
    for sl in _cut(a.size, sizes):
        acc.add(a[sl])
        cmd.add(c[:, sl])
    assert acc.result() == metrics.summarize(a, FS, discard_s=2.0)
    assert cmd.switching_rate().tobytes() == metrics.switching_rate(
        c, FS, 500.0, 3000.0).tobytes()
    assert cmd.total_variation_rate().tobytes() == metrics.total_variation_rate(
        c, FS).tobytes()
    # 4 Hz: 8 crossings and 8 x 2500 N s/m of variation a second, none on the mid level.
    assert cmd.switching_rate()[[0, 1]] == pytest.approx([8.0, 0.0], abs=0.1)
    assert cmd.total_variation_rate()[0] == pytest.approx(20000.0, rel=0.01)


def test_summary_agrees_with_the_numpy_pairwise_sums():
    # The block sums against numpy's one-shot definitions (pairwise sums): the last bits.
    rng = np.random.default_rng(6)
    a = rng.standard_normal(200_001) * 2.0 + 0.3
    out = metrics.summarize(a, FS, discard_s=3.0)
    aw = metrics.weight(a, FS, 'Wk')[3000:]
    want = {'weighted_rms': metrics.weighted_rms(a, FS, 'Wk', 3.0),
            'vdv': metrics.vdv(a, FS, 'Wk', 3.0), 'rms': metrics.rms(a[3000:]),
            'jerk_rms': metrics.rms(metrics.jerk(a, FS)[3000:]),
            'crest_factor': np.max(np.abs(aw)) / metrics.rms(aw)}
    for key, value in want.items():
        assert out[key] == pytest.approx(float(value), rel=1e-12), key
