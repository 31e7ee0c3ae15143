"""The damper-velocity estimator: a filtered differentiator, against its closed forms.

:func:`damper_control.core.estimator.estimator_step` is the one implementation; the
controller's :class:`~damper_control.core.estimator.VelocityEstimator` and the compiled
vehicle kernel (:func:`sim_plant.hardware.simulate_batch_hw`) both call it.
"""

import math

import numpy as np
import pytest

from damper_control.core.estimator import estimator_step, MAX_GAP, VelocityEstimator


def test_estimator_recovers_a_ramp_slope_exactly_even_with_irregular_stamps():
    # The derivative of a ramp is its slope; a first-order filtered differentiator reaches
    # it exactly once the transient (tau = 1/(2 pi 100 Hz)) has decayed.
    est = VelocityEstimator(2, 100.0)
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.0008, 0.0012, 400))
    out = np.empty(2)
    slope = np.array([0.25, -1.5])
    for ti in t:
        ns = int(round(ti * 1e9))
        est.update(slope * (ns * 1e-9) + 0.01, ns, out)
    np.testing.assert_allclose(out, slope, rtol=1e-9)


def test_estimator_on_a_sine_has_the_first_order_gain_and_phase():
    # x = A sin(w t): steady state of s/(tau s + 1) is A w / sqrt(1 + (w tau)^2) times
    # cos(w t - atan(w tau)). Tustin at 1 kHz warps 10 Hz by (w T / 2) / tan(w T / 2) - 1,
    # about 3e-4, hence the tolerance.
    f, fc, a, dt = 10.0, 100.0, 0.02, 0.001
    w, tau = 2 * math.pi * f, 1 / (2 * math.pi * fc)
    est = VelocityEstimator(1, fc)
    out = np.empty(1)
    got, want = [], []
    for k in range(3000):
        t = k * dt
        est.update(np.array([a * math.sin(w * t)]), int(round(t * 1e9)), out)
        if k >= 1000:
            got.append(out[0])
            want.append(a * w / math.hypot(1, w * tau) * math.cos(w * t - math.atan(w * tau)))
    assert np.max(np.abs(np.array(got) - np.array(want))) <= 2e-3 * a * w


def test_estimator_restarts_after_a_gap_instead_of_spiking():
    est = VelocityEstimator(1, 100.0)
    out = np.empty(1)
    est.update(np.array([0.0]), 0, out)
    est.update(np.array([0.001]), 1_000_000, out)
    assert out[0] > 0
    est.update(np.array([0.5]), 2_000_000_000, out)  # 2 s later, a jump: no 500 m/s spike
    assert out[0] == 0.0


def _signal(t_ns):
    """Positions of two dampers at stamps ``t_ns`` ``(k,) -> (k, 2)`` (m): two sines."""
    t = np.asarray(t_ns) * 1e-9
    return np.stack((0.02 * np.sin(2 * np.pi * 3.0 * t), 0.01 * np.cos(2 * np.pi * 7.0 * t)),
                    axis=-1)


def test_after_a_gap_the_estimate_is_a_fresh_estimators_bit_for_bit():
    # 1 kHz samples, then a gap longer than MAX_GAP, then 1 kHz again: from the first sample
    # after the gap on, the estimate is the one of an estimator that never saw the samples
    # before the gap (the history is forgotten), not a slope across the gap.
    before = np.arange(200) * 1_000_000
    gap = int((MAX_GAP + 0.05) * 1e9)
    after = before[-1] + gap + np.arange(300) * 1_000_000
    x_before, x_after = _signal(before), _signal(after)
    est, fresh = VelocityEstimator(2, 100.0), VelocityEstimator(2, 100.0)
    out, ref = np.empty(2), np.empty(2)
    for t, x in zip(before, x_before):
        est.update(x, int(t), out)
    assert np.all(out != 0.0)
    for k, (t, x) in enumerate(zip(after, x_after)):
        est.update(x, int(t), out)
        fresh.update(x, int(t), ref)
        if k == 0:
            np.testing.assert_array_equal(out, 0.0)
        assert out.tobytes() == ref.tobytes(), k
    assert np.all(ref != 0.0)


def test_a_gap_just_within_the_limit_keeps_the_history():
    est = VelocityEstimator(1, 100.0)
    out = np.empty(1)
    est.update(np.array([0.0]), 0, out)
    est.update(np.array([0.001]), int(MAX_GAP * 1e9), out)
    tau = 1 / (2 * math.pi * 100.0)
    # y0 = 0: one step of the Tustin recurrence, 2 (x1 - x0) / (2 tau + T), is the slope.
    assert out[0] == pytest.approx(2 * 0.001 / (2 * tau + MAX_GAP), rel=1e-14)


def test_the_kernel_step_is_the_estimator_with_the_gap_as_the_kernel_passes_it():
    # The vehicle kernel passes gap 0 for its first sample and the stamp difference after:
    # the same sequence of calls as the estimator, so the same bits, gaps and all.
    t = np.concatenate((np.arange(50), 400 + np.arange(50))) * 1_000_000
    x = _signal(t)
    est = VelocityEstimator(2, 80.0)
    xs, ys, got, want = np.zeros(2), np.zeros(2), np.empty(2), np.empty(2)
    for k in range(t.size):
        gap = 0 if k == 0 else int(t[k] - t[k - 1])
        estimator_step(xs, ys, x[k], gap, est.max_gap_ns, est.tau, got)
        est.update(x[k], int(t[k]), want)
        assert got.tobytes() == want.tobytes(), k
