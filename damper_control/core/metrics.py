"""Ride-comfort and command metrics: ISO 2631-1 weighting, RMS, VDV, jerk, tremor, spectra.

Everything here is pure numpy/scipy and free of I/O. Signals are arrays whose *last* axis is
time (``(..., n_samples)``); leading axes (particles, dampers, seat axes) are carried through,
so a ``(3, n)`` input gives the same as three 1-D calls.

Frequency weighting (ISO 2631-1:1997, Annex A). The analog weighting is the product of

* high-pass, 2nd-order Butterworth at f1 = 0.4 Hz:  ``1 / (1 + sqrt(2) w1/s + (w1/s)^2)``
* low-pass, 2nd-order Butterworth at f2 = 100 Hz:  ``1 / (1 + sqrt(2) s/w2 + (s/w2)^2)``
* acceleration-velocity transition:  ``(1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)``
* upward step (Wk only):
  ``(1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) * (w5/w6)^2``

with the parameters of :data:`WEIGHTINGS` (Wk vertical, We rotational, Wd horizontal).

The digital filter (:func:`weighting_sos`) is a cascade of one biquad per analog factor, each
discretised by the bilinear transform pre-warped at that factor's own characteristic
frequency (f1, f2, f4, and sqrt(f5 f6) for the step). A pre-warp frequency is capped at
0.45 fs so that the f2 = 100 Hz low-pass stays defined at fs = 200 Hz. Measured error of the
digital Wk against the analog one: at fs = 1000 Hz below 0.2 % up to 31.5 Hz and 1.4 % at
80 Hz; at fs = 500 Hz 0.5 % at 25 Hz, 3 % at 63 Hz; at fs = 200 Hz below 2 % up to 20 Hz
(the bilinear transform compresses the band near Nyquist). Below fs = 50 Hz
:func:`weighting_sos` refuses.

Filtering starts from rest (zero initial state); use ``discard_s`` to drop the start-up
transient of the 0.4 Hz high-pass (a few seconds).

The comfort convention (one definition for every tool: optimize_curve's cost, run_scenario,
damper_demo, analyze_bag, make paper, the docs): a run's comfort figure is the weighted RMS
(the body's overall VTV where it rolls and pitches) after the first
:func:`comfort_discard_s` seconds, the model's start-up transient (3 s for the quarter car,
6 s for the truck; see :mod:`damper_control.optim.objective`), are left out after
filtering; a figure over several roads is the mean of the per-road figures.
:func:`describe_comfort` is the text printed beside every comfort figure.
"""

from dataclasses import dataclass
import math
from types import MappingProxyType
from typing import Optional

import numpy as np
from scipy import signal


# The start-up transient left out of every comfort figure, per model (s); the reasons are
# in damper_control.optim.objective's docstring (the slowest mode's settling).
COMFORT_DISCARD_S = MappingProxyType({'quarter_car': 3.0, 'truck': 6.0})
DEFAULT_COMFORT_DISCARD_S = 3.0


def comfort_discard_s(model=None, duration_s=None):
    """Return the seconds a comfort figure of ``model`` leaves out at the start.

    The model's start-up transient (:data:`COMFORT_DISCARD_S`; another or unknown model:
    :data:`DEFAULT_COMFORT_DISCARD_S`). A run of ``duration_s`` no longer than twice that is
    scored whole (0 s): a short check run has no stationary part to keep.
    """
    drop = COMFORT_DISCARD_S.get(model, DEFAULT_COMFORT_DISCARD_S)
    if duration_s is not None and not duration_s > 2.0 * drop:
        return 0.0
    return drop


def describe_comfort(metric, discard_s, n_roads=1):
    """Return the convention of a comfort figure as text, printed beside it.

    ``metric``: what is measured (e.g. ``'Wk RMS of the heave (m/s^2)'``);
    ``discard_s``: the seconds left out; ``n_roads``: roads averaged (1: one road).
    """
    drop = (f'the first {discard_s:g} s left out' if discard_s > 0
            else 'the whole run (nothing left out)')
    roads = f', the mean over {n_roads} roads' if n_roads > 1 else ''
    return f'comfort = {metric}, {drop}{roads}'


@dataclass(frozen=True)
class WeightingSpec:
    """Parameters of one ISO 2631-1 Annex A weighting; frequencies in Hz, Q dimensionless.

    ``f3 = None`` means no a-v transition (not used by Wk/We/Wd); ``f5 = None`` means no
    upward step.
    """

    f1: float = 0.4
    f2: float = 100.0
    f3: Optional[float] = None
    f4: Optional[float] = None
    q4: Optional[float] = None
    f5: Optional[float] = None
    q5: Optional[float] = None
    f6: Optional[float] = None
    q6: Optional[float] = None


# ISO 2631-1:1997 Table A.2.
WEIGHTINGS = MappingProxyType({
    'Wk': WeightingSpec(f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91),
    'We': WeightingSpec(f3=1.0, f4=1.0, q4=0.63),
    'Wd': WeightingSpec(f3=2.0, f4=2.0, q4=0.63),
})

# ISO 2631-1 section 8.2.3 (comfort, seated person, seat surface): multiplying factors k for
# the overall vibration total value. Translational axes dimensionless, rotational in m/rad.
SEAT_K_FACTORS = MappingProxyType({
    'x': 1.0, 'y': 1.0, 'z': 1.0,
    'roll': 0.63, 'pitch': 0.4, 'yaw': 0.2,
})

# The weighting that goes with each seat axis in SEAT_K_FACTORS (comfort).
SEAT_AXIS_WEIGHTING = MappingProxyType({
    'x': 'Wd', 'y': 'Wd', 'z': 'Wk',
    'roll': 'We', 'pitch': 'We', 'yaw': 'We',
})

MIN_FS = 50.0              # Hz; below it the digital weighting is meaningless in-band.
_PREWARP_CAP = 0.45        # pre-warp frequencies are capped at this fraction of fs.


def _spec(kind):
    try:
        return WEIGHTINGS[kind]
    except (KeyError, TypeError):
        raise ValueError(f'kind: unknown weighting {kind!r}, expected one of '
                         f'{sorted(WEIGHTINGS)}') from None


def _check_fs(fs):
    try:
        fs = float(fs)
    except (TypeError, ValueError):
        raise ValueError(f'fs: expected a positive number (Hz), got {fs!r}') from None
    if not math.isfinite(fs) or fs <= 0.0:
        raise ValueError(f'fs: expected a positive finite sample rate (Hz), got {fs!r}')
    return fs


def _signal(x, name='a'):
    arr = np.asarray(x, dtype=np.float64)
    if arr.ndim < 1 or arr.shape[-1] < 1:
        raise ValueError(f'{name}: expected an array of shape (..., n_samples) with '
                         f'n_samples >= 1, got shape {arr.shape}')
    return arr


def _analog_factors(kind):
    """Analog factors as ``(b, a, f_prewarp)``; b, a are s-polynomials of degree <= 2.

    Coefficients are highest power first, each polynomial normalised so that ``a`` is monic.
    """
    p = _spec(kind)
    two_pi = 2.0 * math.pi
    w1, w2 = two_pi * p.f1, two_pi * p.f2
    factors = [
        # 1 / (1 + sqrt2 w1/s + w1^2/s^2) = s^2 / (s^2 + sqrt2 w1 s + w1^2)
        ((1.0, 0.0, 0.0), (1.0, math.sqrt(2.0) * w1, w1 * w1), p.f1),
        # 1 / (1 + sqrt2 s/w2 + s^2/w2^2) = w2^2 / (s^2 + sqrt2 w2 s + w2^2)
        ((0.0, 0.0, w2 * w2), (1.0, math.sqrt(2.0) * w2, w2 * w2), p.f2),
    ]
    if p.f3 is not None:
        assert p.f4 is not None and p.q4 is not None, 'an a-v transition needs f4 and q4'
        w3, w4 = two_pi * p.f3, two_pi * p.f4
        # (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2) = (w4^2/w3) (s + w3) / (s^2 + w4/Q4 s + w4^2)
        factors.append(((0.0, w4 * w4 / w3, w4 * w4), (1.0, w4 / p.q4, w4 * w4), p.f4))
    if p.f5 is not None:
        assert p.f6 is not None and p.q5 is not None and p.q6 is not None, \
            'an upward step needs q5, f6 and q6'
        w5, w6 = two_pi * p.f5, two_pi * p.f6
        # (1 + s/(Q5 w5) + s^2/w5^2) / (1 + s/(Q6 w6) + s^2/w6^2) (w5/w6)^2
        #   = (s^2 + w5/Q5 s + w5^2) / (s^2 + w6/Q6 s + w6^2)
        factors.append(((1.0, w5 / p.q5, w5 * w5), (1.0, w6 / p.q6, w6 * w6),
                        math.sqrt(p.f5 * p.f6)))
    return tuple(factors)


def weighting_response(kind, f):
    """Analog magnitude ``|W(j 2 pi f)|`` of an ISO 2631-1 weighting.

    kind: 'Wk' (vertical), 'We' (rotational) or 'Wd' (horizontal).
    f: frequencies in Hz, any shape, e.g. ``(n,) -> (n,)``; f = 0 gives 0.
    """
    f = np.asarray(f, dtype=np.float64)
    s = 2j * math.pi * f
    h = np.ones(f.shape, dtype=np.complex128)
    for b, a, _ in _analog_factors(kind):
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return np.abs(h)


def weighting_ss(kind):
    """Analog ISO 2631-1 weighting as a state-space system, the factors in cascade.

    Returns ``(A (k, k), B (k,), C (k,), D)`` with ``x' = A x + B a``, ``a_w = C x + D a``
    (k = 2 per factor: 8 for Wk); the frequency response is :func:`weighting_response`.
    Each factor is realised on its own (controllable canonical form), so the realisation is
    as well conditioned as the factors.
    """
    blocks = []
    for b, a, _ in _analog_factors(kind):
        a1, a0 = a[1], a[2]
        b2, b1, b0 = b
        # (b2 s^2 + b1 s + b0) / (s^2 + a1 s + a0) = b2 + ((b1 - b2 a1) s + b0 - b2 a0) / (..)
        blocks.append((np.array([[0.0, 1.0], [-a0, -a1]]), np.array([0.0, 1.0]),
                       np.array([b0 - b2 * a0, b1 - b2 * a1]), b2))
    k = 2 * len(blocks)
    A, B, C, D = np.zeros((k, k)), np.zeros(k), np.zeros(k), 1.0
    for i, (ai, bi, ci, di) in enumerate(blocks):
        sl = slice(2 * i, 2 * i + 2)
        # The block's input is the previous blocks' output C x + D a.
        A[sl, sl] = ai
        A[sl, :2 * i] = np.outer(bi, C[:2 * i])
        B[sl] = bi * D
        C = C * di
        C[sl] = ci
        D = D * di
    return A, B, C, D


def _bilinear_biquad(b, a, fs, f_prewarp):
    """Map ``b(s)/a(s)`` (degree <= 2) to one sos row, pre-warped at ``f_prewarp`` Hz."""
    f_p = min(f_prewarp, _PREWARP_CAP * fs)
    k = 2.0 * math.pi * f_p / math.tan(math.pi * f_p / fs)

    def _z(c):
        c2, c1, c0 = c          # c2 s^2 + c1 s + c0 with s = k (1 - z^-1) / (1 + z^-1)
        kk = k * k
        return np.array([c2 * kk + c1 * k + c0, 2.0 * (c0 - c2 * kk), c2 * kk - c1 * k + c0])

    bz, az = _z(b), _z(a)
    return np.concatenate([bz / az[0], az / az[0]])


def weighting_sos(kind, fs):
    """Digital ISO 2631-1 weighting as second-order sections for sample rate ``fs`` (Hz).

    Returns an array ``(n_sections, 6)`` in scipy ``sos`` layout, one biquad per analog factor
    (4 for Wk, 3 for We and Wd), for :func:`scipy.signal.sosfilt`. Accuracy: see the module
    docstring; fs must be >= MIN_FS (50 Hz), fs >= 200 Hz is recommended.
    """
    fs = _check_fs(fs)
    if fs < MIN_FS:
        raise ValueError(f'fs: {fs} Hz is too low for ISO 2631-1 weighting (needs >= {MIN_FS} '
                         'Hz, >= 200 Hz recommended)')
    rows = [_bilinear_biquad(b, a, fs, fp) for b, a, fp in _analog_factors(kind)]
    return np.array(rows)


def weight(a, fs, kind='Wk'):
    """Frequency-weighted signal, filtered along the last axis from rest.

    a: acceleration ``(..., n_samples)`` (m/s^2, or rad/s^2 for We) -> ``(..., n_samples)``.
    """
    a = _signal(a)
    return signal.sosfilt(weighting_sos(kind, fs), a, axis=-1)


def _drop_count(fs, discard_s):
    """Return the samples ``discard_s`` seconds at ``fs`` Hz drop: ``round(discard_s fs)``."""
    try:
        discard_s = float(discard_s)
    except (TypeError, ValueError):
        raise ValueError(f'discard_s: expected a number of seconds, got {discard_s!r}') from None
    if not math.isfinite(discard_s) or discard_s < 0.0:
        raise ValueError(f'discard_s: expected a finite value >= 0 s, got {discard_s!r}')
    return int(round(discard_s * fs))


def _check_kept(n_drop, n, fs, discard_s):
    """Refuse a discard of all ``n`` samples (at least one must remain)."""
    if n_drop >= n:
        raise ValueError(f'discard_s: {discard_s} s discards all {n} samples '
                         f'(duration {n / fs} s at fs = {fs} Hz)')


def _discard(x, fs, discard_s):
    """Drop the first ``discard_s`` seconds of ``(..., n)``; at least one sample must remain."""
    n_drop = _drop_count(fs, discard_s)
    _check_kept(n_drop, x.shape[-1], fs, discard_s)
    return x[..., n_drop:]


def rms(x, axis=-1):
    """Root mean square along ``axis``: ``(..., n) -> (...,)`` for the default axis."""
    x = np.asarray(x, dtype=np.float64)
    return np.sqrt(np.mean(np.square(x), axis=axis))


def weighted_rms(a, fs, kind='Wk', discard_s=0.0):
    """ISO 2631-1 weighted RMS a_w: ``(..., n) -> (...,)``, same unit as ``a``.

    The first ``discard_s`` seconds are dropped after filtering (start-up transient).
    """
    fs = _check_fs(fs)
    return rms(_discard(weight(a, fs, kind), fs, discard_s))


def vdv(a, fs, kind='Wk', discard_s=0.0):
    """Vibration dose value ``(integral a_w^4 dt)^(1/4)``: ``(..., n) -> (...,)``, m/s^1.75.

    The integral is the rectangle rule over the samples kept after ``discard_s``.
    """
    fs = _check_fs(fs)
    aw = _discard(weight(a, fs, kind), fs, discard_s)
    return (np.sum(np.square(np.square(aw)), axis=-1) / fs) ** 0.25


def overall_vtv(weighted_rms_by_axis, k_factors=SEAT_K_FACTORS):
    """Overall vibration total value ``sqrt(sum_i (k_i a_wi)^2)``.

    Either a mapping ``{axis: a_w}`` (values scalars or arrays of a common broadcast shape)
    with ``k_factors`` a mapping holding every such axis (default :data:`SEAT_K_FACTORS`),
    or an array ``(..., n_axes)`` with ``k_factors`` an array ``(n_axes,)`` -> ``(...,)``.
    """
    if hasattr(weighted_rms_by_axis, 'keys'):
        if not hasattr(k_factors, 'keys'):
            raise ValueError('k_factors: expected a mapping {axis: k} when weighted_rms_by_axis '
                             'is a mapping')
        if not weighted_rms_by_axis:
            raise ValueError('weighted_rms_by_axis: empty mapping')
        missing = [ax for ax in weighted_rms_by_axis if ax not in k_factors]
        if missing:
            raise ValueError(f'k_factors: no k factor for axis {missing}; known '
                             f'{sorted(k_factors)}')
        total: float | np.ndarray = 0.0
        for ax, value in weighted_rms_by_axis.items():
            total = total + (float(k_factors[ax]) * np.asarray(value, dtype=np.float64)) ** 2
        return np.sqrt(total)
    aw = np.asarray(weighted_rms_by_axis, dtype=np.float64)
    if aw.ndim < 1:
        raise ValueError('weighted_rms_by_axis: expected a mapping or an array (..., n_axes), '
                         f'got {weighted_rms_by_axis!r}')
    if hasattr(k_factors, 'keys'):
        raise ValueError('k_factors: expected an array (n_axes,) when weighted_rms_by_axis is '
                         'an array (a mapping has no axis order)')
    k = np.asarray(k_factors, dtype=np.float64)
    if k.shape != aw.shape[-1:]:
        raise ValueError(f'k_factors: expected shape {aw.shape[-1:]} to match the last axis of '
                         f'weighted_rms_by_axis {aw.shape}, got {k.shape}')
    return np.sqrt(np.sum((k * aw) ** 2, axis=-1))


def body_vtv(heave, roll, pitch, fs, discard_s=0.0):
    """ISO 2631-1 overall vibration total value of a body (seat surface factors).

    ``sqrt(a_wz^2 + (0.63 a_w,roll)^2 + (0.4 a_w,pitch)^2)`` with Wk on the heave
    acceleration (m/s^2) and We on the roll and pitch accelerations (rad/s^2), each
    ``(..., n)`` at ``fs`` Hz -> ``(...,)`` (m/s^2). Also returns the three weighted RMS
    values: ``-> (vtv, a_wz, a_w_roll, a_w_pitch)``.
    """
    az = weighted_rms(heave, fs, 'Wk', discard_s)
    ar = weighted_rms(roll, fs, 'We', discard_s)
    ap = weighted_rms(pitch, fs, 'We', discard_s)
    return overall_vtv({'z': az, 'roll': ar, 'pitch': ap}), az, ar, ap


def jerk(a, fs):
    """Time derivative of acceleration by central differences: ``(..., n) -> (..., n)``.

    Second-order accurate (one-sided second-order at both ends); needs n >= 3. m/s^3.
    """
    fs = _check_fs(fs)
    a = _signal(a)
    if a.shape[-1] < 3:
        raise ValueError(f'a: jerk needs at least 3 samples, got shape {a.shape}')
    return np.gradient(a, 1.0 / fs, axis=-1, edge_order=2)


def peak_to_peak(x):
    """Peak-to-peak value max - min along the last axis: ``(..., n) -> (...,)``."""
    x = _signal(x, 'x')
    return np.max(x, axis=-1) - np.min(x, axis=-1)


def total_variation_rate(c, fs):
    """Command total variation per second ``sum |diff c| / T``: ``(..., n) -> (...,)``.

    T = (n - 1) / fs is the time spanned by the samples. For damping commands: N s/m per s.
    The sum is :class:`BlockSum`'s (:class:`CommandStream`).
    """
    c = _signal(c, 'c')
    return CommandStream(fs, c.shape[:-1]).add(c).total_variation_rate()


def _check_limits(c_min, c_max):
    if not (math.isfinite(c_min) and math.isfinite(c_max) and c_max > c_min):
        raise ValueError(f'c_min, c_max: expected finite c_min < c_max, got {c_min!r}, '
                         f'{c_max!r}')


def switching_rate(c, fs, c_min, c_max):
    """Crossings of the mid level (c_min + c_max) / 2 per second: ``(..., n) -> (...,)``.

    A crossing is a change of side between successive samples not lying exactly on the mid
    level (samples on it keep the previous side), so touching the level is no crossing.
    A square wave of frequency f between c_min and c_max gives 2 f. Divides by
    T = (n - 1) / fs.
    """
    c = _signal(c, 'c')
    _check_limits(c_min, c_max)
    return CommandStream(fs, c.shape[:-1], (c_min, c_max)).add(c).switching_rate()


class CommandStream:
    """Total variation and mid-level crossings of commands fed in parts, exact for any cut.

    ``add((..., k))`` the parts in order (``shape`` the leading axes); the variation is a
    :class:`BlockSum` of ``|diff c|`` (the last sample carried over), the crossings an
    integer count with the side of the last sample off the mid level carried over.
    ``c_limits`` ``(c_min, c_max)``: count crossings of their mid level (None: do not).
    """

    def __init__(self, fs, shape=(), c_limits=None):
        self.fs = _check_fs(fs)
        shape = tuple(shape)
        self._var = BlockSum(shape)
        self._last = np.empty(shape + (0,))
        self.n = 0
        self._mid = None
        if c_limits is not None:
            _check_limits(*c_limits)
            self._mid = 0.5 * (c_limits[0] + c_limits[1])
            self._side = np.zeros(shape)
            self._crossings = np.zeros(shape, dtype=np.int64)

    def add(self, c):
        """Take in the next commands ``(..., k)``; returns self."""
        c = np.asarray(c, dtype=np.float64)
        self.n += c.shape[-1]
        x = np.concatenate((self._last, c), axis=-1)
        if x.shape[-1] >= 2:
            self._var.add(np.abs(np.diff(x, axis=-1)))
        self._last = x[..., -1:].copy()
        if self._mid is not None and c.shape[-1]:
            # The side of the last sample off the level leads the part's sides (0: none yet).
            side = np.concatenate((self._side[..., None], np.sign(c - self._mid)), axis=-1)
            n = side.shape[-1]
            idx = np.maximum.accumulate(np.where(side != 0.0, np.arange(n), 0), axis=-1)
            side = np.take_along_axis(side, idx, axis=-1)   # forward-fill samples on the level
            self._crossings += np.sum(side[..., 1:] * side[..., :-1] < 0.0, axis=-1)
            self._side = side[..., -1]
        return self

    def _duration(self):
        if self.n < 2:
            raise ValueError(f'c: need at least 2 samples, got {self.n}')
        return (self.n - 1) / self.fs

    def total_variation_rate(self):
        """``sum |diff c| / T``: ``(...)``, T = (n - 1) / fs."""
        return self._var.total / self._duration()

    def switching_rate(self):
        """Mid-level crossings per second: ``(...)`` (needs ``c_limits``)."""
        return self._crossings / self._duration()


def _nperseg(n, fs, nperseg):
    if nperseg is None:
        return int(min(n, round(4.0 * fs)))     # 4 s segments: 0.25 Hz resolution
    if int(nperseg) != nperseg or nperseg < 2:
        raise ValueError(f'nperseg: expected an integer >= 2, got {nperseg!r}')
    return int(min(n, nperseg))


def welch_psd(x, fs, nperseg=None):
    """One-sided power spectral density by Welch's method (Hann, 50 % overlap).

    x: ``(..., n)`` -> ``(f, Pxx)`` with f ``(m,)`` in Hz and Pxx ``(..., m)`` in unit^2/Hz.
    nperseg defaults to 4 s of samples (at most n).
    """
    fs = _check_fs(fs)
    x = _signal(x, 'x')
    return signal.welch(x, fs=fs, nperseg=_nperseg(x.shape[-1], fs, nperseg), axis=-1)


def transmissibility(x_in, y_out, fs, nperseg=None):
    """Transmissibility ``|H1| = |P_xy / P_xx|`` from input to output (Welch estimates).

    x_in, y_out: ``(..., n)`` (broadcastable) -> ``(f, |H1|)`` with f ``(m,)`` in Hz and
    ``|H1|`` ``(..., m)``, output unit per input unit. nperseg as in :func:`welch_psd`.
    """
    fs = _check_fs(fs)
    x = _signal(x_in, 'x_in')
    y = _signal(y_out, 'y_out')
    if x.shape[-1] != y.shape[-1]:
        raise ValueError(f'x_in, y_out: sample counts differ ({x.shape[-1]} vs '
                         f'{y.shape[-1]})')
    seg = _nperseg(x.shape[-1], fs, nperseg)
    f, pxx = signal.welch(x, fs=fs, nperseg=seg, axis=-1)
    _, pxy = signal.csd(x, y, fs=fs, nperseg=seg, axis=-1)
    with np.errstate(divide='ignore', invalid='ignore'):
        return f, np.abs(pxy / pxx)


# Samples per block of the streamed sums (BlockSum): a power of two, so that parts of a
# power-of-two size at least as large hold whole blocks (a caller streaming in parts sizes
# them from this one).
SUM_BLOCK = 4096


class BlockSum:
    """The sum along the last axis of a series fed in parts: the same bits for any cut.

    The series ``(..., n)`` is summed in blocks of :data:`SUM_BLOCK` samples counted from
    its first sample (numpy's sum of each block, over a contiguous copy), the block sums
    added one after the other in order, the last (partial) block last. However the series
    is cut into parts (:meth:`add` ``(..., k)``), the total has the same bits; it differs
    from ``numpy.sum`` of the whole (a pairwise tree) in the last bits. Holds fewer than
    SUM_BLOCK samples per series.
    """

    def __init__(self, shape=()):
        self._shape = tuple(shape)
        self._tail = np.zeros(self._shape + (0,))
        self._total = np.zeros(self._shape)
        self.count = 0

    def add(self, x):
        """Add the next samples ``(..., k)`` of the series; returns self."""
        x = np.asarray(x, dtype=np.float64)
        if x.shape[:-1] != self._shape:
            raise ValueError(f'x: expected shape {self._shape + ("k",)}, got {x.shape}')
        self.count += x.shape[-1]
        if self._tail.shape[-1]:
            x = np.concatenate((self._tail, x), axis=-1)
        nb = x.shape[-1] // SUM_BLOCK
        if nb:
            blocks = np.ascontiguousarray(x[..., :nb * SUM_BLOCK].reshape(
                self._shape + (nb, SUM_BLOCK))).sum(axis=-1)
            for i in range(nb):
                self._total = self._total + blocks[..., i]
        self._tail = x[..., nb * SUM_BLOCK:].copy()
        return self

    @property
    def total(self):
        """The sum of every sample added: ``(...)``."""
        return self._total + np.ascontiguousarray(self._tail).sum(axis=-1)


class WeightStream:
    """:func:`weight` of a series fed in parts: ``add((..., k)) -> (..., k)``, the same bits.

    The filter state is carried from part to part (scipy's sosfilt with ``zi``), starting
    from rest as :func:`weight` does.
    """

    def __init__(self, kind, fs, shape=()):
        self.sos = weighting_sos(kind, fs)
        self._zi = np.zeros((self.sos.shape[0],) + tuple(shape) + (2,))

    def add(self, a):
        """Weighted samples of the next part ``(..., k) -> (..., k)``."""
        y, self._zi = signal.sosfilt(self.sos, np.asarray(a, dtype=np.float64), axis=-1,
                                     zi=self._zi)
        return y


class JerkStream:
    """:func:`jerk` of a 1-D series fed in parts, the same bits (its formulas are local).

    :meth:`add` returns the jerk of the samples now known (one part late by one sample,
    as a central difference needs the next sample), :meth:`finish` the last one.
    """

    def __init__(self, fs):
        self.fs = _check_fs(fs)
        self._held = np.empty(0)
        self._started = False

    def add(self, a):
        """Jerk values of the next part ``(k,) -> (j,)``, following those returned before."""
        x = np.concatenate((self._held, np.asarray(a, dtype=np.float64)))
        if not self._started:
            if x.size < 3:
                self._held = x
                return np.empty(0)
            self._started = True
            out = jerk(x, self.fs)[:-1]
        else:
            # x starts with the last three samples, the jerk of the first two is out already.
            out = jerk(x, self.fs)[2:-1]
        self._held = x[-3:]
        return out

    def finish(self):
        """Return the jerk of the last sample (of all if fewer than 3 came): ``(j,)``."""
        j = jerk(self._held, self.fs)
        return j[-1:] if self._started else j


def _kept(x, k0, n_drop):
    """Return the samples of a part ``(..., k)`` from sample k0 that are not discarded."""
    return x[..., max(0, n_drop - k0):]


class Extremes:
    """Running max and min of a series fed in parts (``(..., k)``): exact for any cut."""

    def __init__(self, shape=()):
        self.max = np.full(tuple(shape), -np.inf)
        self.min = np.full(tuple(shape), np.inf)

    def add(self, x):
        """Take in the next samples ``(..., k)``; returns self."""
        if x.shape[-1]:
            self.max = np.maximum(self.max, np.max(x, axis=-1))
            self.min = np.minimum(self.min, np.min(x, axis=-1))
        return self


class WeightedRmsStream:
    """ISO 2631-1 weighted RMS of a series fed in parts (:class:`BlockSum` of a_w^2).

    ``add((..., k))`` in order; :attr:`value` ``(...)`` over the samples kept after
    ``discard_s``; also keeps the fourth-power sum (VDV) and max |a_w| of them.
    """

    def __init__(self, kind, fs, discard_s=0.0, shape=()):
        self.fs = _check_fs(fs)
        self.discard_s = discard_s
        self.n_drop = _drop_count(self.fs, discard_s)
        self._w = WeightStream(kind, self.fs, shape)
        self.sq, self.quad = BlockSum(shape), BlockSum(shape)
        self.abs_max = Extremes(shape)
        self.n = 0

    def add(self, a):
        """Take in the next samples ``(..., k)``; returns self."""
        a = np.asarray(a, dtype=np.float64)
        aw = _kept(self._w.add(a), self.n, self.n_drop)
        self.n += a.shape[-1]
        aw2 = np.square(aw)
        self.sq.add(aw2)
        self.quad.add(np.square(aw2))
        self.abs_max.add(np.abs(aw))
        return self

    @property
    def value(self):
        """a_w over the kept samples: ``(...)`` (ValueError if none is kept)."""
        _check_kept(self.n_drop, self.n, self.fs, self.discard_s)
        return np.sqrt(self.sq.total / self.sq.count)


class ComfortStream:
    """:func:`summarize` of a vertical acceleration fed in parts: the same bits for any cut.

    ``add((k,))`` the parts in order, :meth:`result` the summary dict.
    """

    def __init__(self, fs, discard_s=0.0):
        self.fs = _check_fs(fs)
        self.wk = WeightedRmsStream('Wk', self.fs, discard_s)
        self.n_drop = self.wk.n_drop
        self._jerk = JerkStream(self.fs)
        self._a2, self._j2 = BlockSum(), BlockSum()
        self._a, self._j = Extremes(), Extremes()
        self._n = self._nj = 0

    def add(self, a):
        """Take in the next samples of the acceleration ``(k,)`` (m/s^2); returns self."""
        a = _signal(a, 'body_accel') if np.size(a) else np.empty(0)
        if a.ndim != 1:
            raise ValueError(f'body_accel: expected a 1-D series (n,), got shape {a.shape}')
        self.wk.add(a)
        kept = _kept(a, self._n, self.n_drop)
        self._n += a.size
        self._a2.add(np.square(kept))
        self._a.add(kept)
        self._add_jerk(self._jerk.add(a))
        return self

    def _add_jerk(self, j):
        kept = _kept(j, self._nj, self.n_drop)
        self._nj += j.size
        self._j2.add(np.square(kept))
        self._j.add(kept)

    def result(self):
        """Return the summary of :func:`summarize` over the samples added (ends the stream)."""
        self._add_jerk(self._jerk.finish())
        fs, wk = self.fs, self.wk
        aw_rms = float(wk.value)
        return {
            'weighted_rms': aw_rms,
            'rms': float(np.sqrt(self._a2.total / self._a2.count)),
            'vdv': float((wk.quad.total / fs) ** 0.25),
            'jerk_p2p': float(self._j.max - self._j.min),
            'jerk_rms': float(np.sqrt(self._j2.total / self._j2.count)),
            'accel_p2p': float(self._a.max - self._a.min),
            'crest_factor': float(wk.abs_max.max / aw_rms) if aw_rms > 0.0 else float('nan'),
            'duration_s': (self._n - self.n_drop) / fs,
        }


def summarize(body_accel, fs, discard_s=0.0):
    """Comfort summary of a 1-D vertical acceleration series ``(n,)`` (m/s^2) at ``fs`` Hz.

    Returns a dict of floats, all over the samples kept after ``discard_s`` (weighting and
    differentiation act on the whole series first, so the kept part carries no edge effects):
    'weighted_rms' (Wk a_w, m/s^2), 'rms' (unweighted, m/s^2, includes any mean),
    'vdv' (Wk, m/s^1.75), 'jerk_p2p' (peak-to-peak of da/dt, m/s^3), 'jerk_rms' (m/s^3),
    'accel_p2p' (m/s^2), 'crest_factor' (max |a_w| / a_w), 'duration_s' (kept time, s).
    The sums are :class:`BlockSum`'s: the summary of the series fed in parts to
    :class:`ComfortStream`, bit for bit.
    """
    a = _signal(body_accel, 'body_accel')
    if a.ndim != 1:
        raise ValueError(f'body_accel: expected a 1-D series (n,), got shape {a.shape}')
    return ComfortStream(fs, discard_s).add(a).result()
