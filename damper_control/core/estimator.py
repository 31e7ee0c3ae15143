"""The damper-velocity estimator of position-only ride-height sensors (ROS-free).

One filtered differentiator ``V(s) = s / (tau s + 1) X(s)``, Tustin-discretized, with
``tau = 1 / (2 pi f_c)`` (``velocity_cutoff_hz``). :func:`estimator_step` is its one
implementation: :class:`VelocityEstimator` (the controller's
:class:`damper_control.core.guard.SampleGuard` and the stepwise run of a vehicle
configuration) calls it once per sample, and the compiled vehicle kernel
(:func:`sim_plant.hardware.simulate_batch_hw`) calls it inside its loop, so both give the
same bits, reset after a gap included (test/core/test_estimator.py).
"""

import math

import numpy as np

from damper_control.core.jit import njit

# s: an interval between two samples longer than this restarts the filter.
MAX_GAP = 0.1


@njit(inline='always')
def estimator_step(x, y, position, gap_ns, max_gap_ns, tau, out):
    """Advance the filter by one sample, in place; no allocation.

    ``x`` ``(m,)``: the previous positions (m), ``y`` ``(m,)``: the previous estimates
    (m/s), both updated; ``position`` ``(m,)``: this sample's positions (m); ``gap_ns``:
    the interval since the previous sample (int ns; 0 when there is none); ``max_gap_ns``,
    ``tau`` (s): the filter's. An interval outside ``(0, max_gap_ns]`` (the first sample, a
    gap, a stamp not after the previous one) primes the filter: the estimate is 0, as a
    fresh filter's. Writes the estimates ``(m,)`` (m/s) into ``out``.
    """
    m = x.shape[0]
    if 0 < gap_ns <= max_gap_ns:
        T = gap_ns * 1e-9
        den = 2.0 * tau + T
        a = (2.0 * tau - T) / den
        g = 2.0 / den
        for i in range(m):
            y[i] = y[i] * a + (position[i] - x[i]) * g
            x[i] = position[i]
    else:
        for i in range(m):
            x[i] = position[i]
            y[i] = 0.0
    for i in range(m):
        out[i] = y[i]


def time_constant(cutoff_hz):
    """Return the filter's ``tau = 1 / (2 pi f_c)`` (s); ValueError unless f_c > 0."""
    if not cutoff_hz > 0:
        raise ValueError(f'velocity_cutoff_hz: must be > 0, got {cutoff_hz}')
    return 1.0 / (2.0 * math.pi * float(cutoff_hz))


class VelocityEstimator:
    """The estimator of m dampers, one sample at a time (:func:`estimator_step`).

    Each update uses the actual interval between the two sample stamps, so a dropped
    sample does not distort the slope. The first sample after :meth:`reset` (or after a
    gap longer than ``max_gap`` s) gives 0 and primes the filter. Works in place on
    ``(m,)`` float64 arrays; no allocation per update.
    """

    def __init__(self, m, cutoff_hz, max_gap=MAX_GAP):
        self.tau = time_constant(cutoff_hz)
        self.max_gap_ns = int(max_gap * 1e9)
        self._x = np.zeros(m)
        self._y = np.zeros(m)
        self._t = None

    def reset(self):
        """Forget the history: the next update primes the filter."""
        self._t = None

    def last_position(self, i):
        """Return damper i's last position fed (m; 0 before the first update)."""
        return float(self._x[i])

    def update(self, position, t_ns, out):
        """Feed positions ``(m,)`` (m) at stamp t_ns; write v ``(m,)`` (m/s) into out."""
        gap = 0 if self._t is None else t_ns - self._t
        estimator_step(self._x, self._y, position, gap, self.max_gap_ns, self.tau, out)
        self._t = t_ns
        return out
