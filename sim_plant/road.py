"""Road excitation: ISO 8608 filtered white noise (paper eq. 4) and sine sweeps.

Eq. 4: ``z_r' = -2 pi n00 u z_r + 2 pi n0 sqrt(Gq(n0) u) W(t)``. For the spatial PSD of z_r to
be ``Gq(n0) (n0/n)^2`` (above n00), W must have a one-sided PSD of 1, i.e. a two-sided
intensity of 1/2: its discrete samples, held over one step, are N(0, 1/(2 dt)). The filter is
then integrated exactly over each step (W held), so the stationary RMS is
``n0 sqrt(pi Gq / (2 n00))`` whatever the speed (class D: 38.2 mm).

Roads are returned as one track ``(n_steps,)``; :func:`sample_delayed` lets several wheels
sample the same track with delays (rear axles), from a track generated with a pre-roll.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy.signal import lfilter

# ISO 8608 geometric-mean displacement PSD Gq(n0) at n0 = 0.1 cycles/m, m^3, classes A..H.
ISO8608_GQ = {
    'A': 16e-6, 'B': 64e-6, 'C': 256e-6, 'D': 1024e-6,
    'E': 4096e-6, 'F': 16384e-6, 'G': 65536e-6, 'H': 262144e-6,
}


def gq(grade):
    """Gq(n0) in m^3 of an ISO 8608 class letter ('A'..'H')."""
    key = str(grade).strip().upper()
    if key not in ISO8608_GQ:
        raise ValueError(f'road grade {grade!r}: expected one of {"".join(ISO8608_GQ)}')
    return ISO8608_GQ[key]


@dataclass(frozen=True)
class RoadParams:
    """Spatial constants of eq. 4 (from config): n0 and n00 in cycles/m."""

    n0: float = 0.1
    n00: float = 0.011

    def __post_init__(self):
        if not (self.n0 > 0 and self.n00 > 0):
            raise ValueError(f'road: n0 and n00 must be > 0, got {self.n0}, {self.n00}')


def stationary_rms(grade, params=RoadParams()):
    """Closed-form stationary RMS (m) of the eq. 4 road: n0 sqrt(pi Gq / (2 n00))."""
    return params.n0 * math.sqrt(math.pi * gq(grade) / (2.0 * params.n00))


def white_noise_road(grade, speed, duration, dt, rng, params=RoadParams(), pre_roll=0.0,
                     stationary_start=True):
    """One road track sampled every dt: ``-> (n_steps + n_pre,)`` heights in m.

    speed in m/s, duration and pre_roll in s (the pre-roll precedes t = 0 so that delayed
    wheels have road to sample; it is the leading ``round(pre_roll / dt)`` samples).
    ``n_steps = round(duration / dt) + 1`` samples cover t = 0..duration inclusive.
    With ``stationary_start`` the first height is drawn from the stationary distribution
    (no start-up transient in the road); otherwise the road starts at 0.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError('rng must be a numpy.random.Generator')
    if not (speed > 0 and duration > 0 and dt > 0 and pre_roll >= 0):
        raise ValueError(f'road: need speed, duration, dt > 0 and pre_roll >= 0, got '
                         f'{speed}, {duration}, {dt}, {pre_roll}')
    g = gq(grade)
    n = int(round(duration / dt)) + 1 + int(round(pre_roll / dt))
    a = 2.0 * math.pi * params.n00 * speed
    b = 2.0 * math.pi * params.n0 * math.sqrt(g * speed)
    phi = math.exp(-a * dt)
    gain = b * (1.0 - phi) / a
    w = rng.standard_normal(n - 1) * math.sqrt(1.0 / (2.0 * dt))
    z = np.empty(n)
    z[0] = rng.standard_normal() * stationary_rms(grade, params) if stationary_start else 0.0
    _ar1(z, w * gain, phi)
    return z


def _ar1(z, drive, phi):
    # z[k+1] = phi z[k] + drive[k], in place, as a one-pole IIR filter.
    z[1:], _ = lfilter([1.0], [1.0, -phi], drive, zi=[phi * z[0]])


def sample_delayed(track, delays, dt, pre_roll):
    """Wheels that sample one track with delays: ``(n_total,) -> (n_steps, n_wheels)``.

    ``delays`` (s, >= 0, each <= pre_roll) are rounded to whole samples (error <= dt/2).
    The front wheel (delay 0) sees ``track[n_pre:]``.
    """
    n_pre = int(round(pre_roll / dt))
    shifts = [int(round(d / dt)) for d in delays]
    if any(s < 0 or s > n_pre for s in shifts):
        raise ValueError(f'delays {list(delays)} must lie in [0, pre_roll={pre_roll}]')
    n_steps = track.shape[0] - n_pre
    return np.stack([track[n_pre - s:n_pre - s + n_steps] for s in shifts], axis=1)


def sine_sweep(amplitude, f_start, f_end, duration, dt, log=True):
    """Sine-sweep road heights ``-> (n_steps,)``, m; frequency f_start -> f_end (Hz).

    ``log`` gives an exponential sweep (equal time per octave); otherwise linear.
    """
    if not (amplitude > 0 and f_start > 0 and f_end > f_start and duration > 0 and dt > 0):
        raise ValueError('sweep: need amplitude > 0, 0 < f_start < f_end, duration, dt > 0')
    t = np.arange(int(round(duration / dt)) + 1) * dt
    if log:
        k = math.log(f_end / f_start) / duration
        phase = 2.0 * math.pi * f_start * (np.exp(k * t) - 1.0) / k
    else:
        phase = 2.0 * math.pi * (f_start * t + 0.5 * (f_end - f_start) / duration * t * t)
    return amplitude * np.sin(phase)
