"""ISO 8608 roads against the closed forms of eq. 4 and the standard's classes."""

import math

import numpy as np
import pytest
from scipy.signal import welch

from sim_plant import road


def test_iso8608_class_values_follow_the_standard():
    # ISO 8608 geometric means: 16e-6 m^3 for class A, x4 per class.
    values = [road.gq(g) for g in 'ABCDEFGH']
    assert values[0] == pytest.approx(16e-6)
    assert np.allclose(np.diff(np.log2(values)), 2.0)
    assert road.gq('d') == pytest.approx(1024e-6)
    with pytest.raises(ValueError, match='road grade'):
        road.gq('Z')


def test_class_d_stationary_rms_is_38_mm():
    assert road.stationary_rms('D') == pytest.approx(0.0382, abs=5e-5)


@pytest.mark.parametrize('grade,speed_kmh', [('D', 50.0), ('B', 20.0), ('E', 90.0)])
def test_road_rms_matches_closed_form(grade, speed_kmh):
    u = speed_kmh / 3.6
    dt = 0.002
    rms = []
    for seed in range(4):
        z = road.white_noise_road(grade, u, 600.0, dt, np.random.default_rng(seed))
        rms.append(np.sqrt(np.mean(z ** 2)))
    expected = 0.1 * math.sqrt(math.pi * road.gq(grade) / (2 * 0.011))
    assert np.sqrt(np.mean(np.square(rms))) == pytest.approx(expected, rel=0.05)


def test_spatial_psd_has_slope_minus_two_and_the_class_level():
    u = 50 / 3.6
    dt = 0.001
    z = road.white_noise_road('D', u, 1200.0, dt, np.random.default_rng(7))
    f, p_t = welch(z, fs=1 / dt, nperseg=2 ** 16)
    n = f / u          # spatial frequency, cycles/m
    g_n = p_t * u      # spatial PSD, m^3
    band = (n >= 0.05) & (n <= 2.0)
    slope = np.polyfit(np.log(n[band]), np.log(g_n[band]), 1)[0]
    assert slope == pytest.approx(-2.0, abs=0.1)
    # Level at n0: Gq(n0) n0^2 / (n0^2 + n00^2) for the first-order filter of eq. 4.
    near = (n > 0.08) & (n < 0.125)
    fit = np.exp(np.mean(np.log(g_n[near] * (n[near] / 0.1) ** 2)))
    assert fit == pytest.approx(1024e-6 * 0.1 ** 2 / (0.1 ** 2 + 0.011 ** 2), rel=0.1)


def test_same_seed_same_road_bit_for_bit():
    a = road.white_noise_road('C', 10.0, 5.0, 0.001, np.random.default_rng(3))
    b = road.white_noise_road('C', 10.0, 5.0, 0.001, np.random.default_rng(3))
    c = road.white_noise_road('C', 10.0, 5.0, 0.001, np.random.default_rng(4))
    assert a.tobytes() == b.tobytes()
    assert not np.array_equal(a, c)


def test_delayed_wheels_sample_the_same_track():
    dt = 0.001
    track = road.white_noise_road('D', 10.0, 2.0, dt, np.random.default_rng(1), pre_roll=0.5)
    wheels = road.sample_delayed(track, [0.0, 0.35], dt, 0.5)
    assert wheels.shape == (2001, 2)
    # The rear wheel sees at t what the front wheel saw at t - 0.35 s.
    assert np.array_equal(wheels[350:, 1], wheels[:-350, 0])
    with pytest.raises(ValueError, match='pre_roll'):
        road.sample_delayed(track, [0.6], dt, 0.5)


def test_sine_sweep_frequency_rises_from_start_to_end():
    dt = 0.001
    z = road.sine_sweep(0.01, 1.0, 8.0, 20.0, dt)
    assert np.max(np.abs(z)) == pytest.approx(0.01, rel=1e-3)
    crossings = np.flatnonzero(np.diff(np.signbit(z)))
    periods = np.diff(crossings[::2]) * dt
    assert periods[0] == pytest.approx(1.0, rel=0.1)
    assert periods[-1] == pytest.approx(1 / 8.0, rel=0.1)


def test_bad_arguments_are_refused_clearly():
    rng = np.random.default_rng(0)
    with pytest.raises(ValueError, match='speed'):
        road.white_noise_road('D', 0.0, 1.0, 0.001, rng)
    with pytest.raises(TypeError, match='Generator'):
        road.white_noise_road('D', 10.0, 1.0, 0.001, 42)
