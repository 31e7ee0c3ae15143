"""Online road estimate (ISO 8608 Gq) and the road-adaptive curve scheduler.

The estimate
------------
For a linear plant with constant damping c, the road of eq. 4 (spatial PSD
``Gq n0^2 / (n^2 + n00^2)``) seen at speed u is a stationary input whose one-sided time PSD is
``S(f) = Gq n0^2 u / (f^2 + (n00 u)^2)``; tyres on one wheel path see it with their delays
``d_i / u``, wheel paths are independent. Any output y (damper deflection, v_d) then has the
variance ``var(y) = Gq K_y(c, u)`` with

    K_y(c, u) = n0^2 u  int_0^inf  sum_tracks |sum_{i in track} H_yi(j 2 pi f; c)
                e^{-j 2 pi f d_i / u}|^2 / (f^2 + (n00 u)^2) df,

``H(s; c) = C_y (s I - A - B_force diag(c) C_vd)^-1 B_road`` the model's frequency response
(:func:`response_table` integrates it on a log-spaced frequency grid; the test holds it
against the Lyapunov solution of the road-filter-augmented quarter car). Gq enters linearly,
so ``Gq_hat = mean(y^2) / K_y(c_eq, u)`` is unbiased for a linear damper, whatever the
damping: this is how the estimate allows for the damping the controller commands. For the
semi-active curve c(t) varies; ``c_eq = sum c v_d^2 / sum v_d^2`` (over the block and the
dampers) is the constant damper that dissipates the same energy (equivalent linearisation).
Nothing is fitted to data.

Per block of ``block_s`` the sums of deflection^2, v_d^2 and c v_d^2 per damper give one
block estimate (the mean over dampers and both channels of ``mean(y^2) / K_y``); the window
estimate is the mean of the last ``window_s / block_s`` block estimates, valid only when all
of them had a valid speed.

The robust window (``block_clip`` > 0)
--------------------------------------
A short event too small to open an event of its own (the truck's pothole: the cabin mounts
see it through the chassis, from three axles 0.26 and 0.35 s apart at 50 km/h, as about 1 s
of blocks 0.6-1 class up, as often as the road's own scatter gives such a second; the jolts
below tell it by its v_d) would sit in the plain mean for a whole window. So every block
enters the mean at most ``block_clip`` times the window's median, and the clipped mean is
divided by what clipping takes from the mean on the model's road: ``E[min(X, F med X)] /
E[X]`` for a gamma X of the block estimate's squared coefficient of variation cv2
(:func:`clipped_mean_ratio`; the response table's ``cv2`` at the block's c_eq and speed,
:func:`block_cv2` from the model's cross-covariances). On that road the estimate stays
unbiased; a burst of 1 s counts with at most F times the median per block. A lasting rise
enters whole: once the newest half window's mean lies half an event (``2^event_classes``,
as a hold that ends high) times the median or more, the window is the plain mean (the
truck's pothole: about 2 x; a class up for 1 s: 2.5-5 x). The rise estimate below takes the
blocks unclipped.

Jolts (``event_jolt`` > 0)
--------------------------
The truck's pothole is no event by its blocks (the chassis and cabin smear it over about a
second of blocks 0.6-1 class up, as the road's own scatter gives), but its v_d is: each
axle's hit moves the chassis points under the mounts at once, a step in v_d. The energy of
the v_d increments per block (``sum (v_d[k] - v_d[k-1])^2`` over the block and the dampers,
the relative acceleration's) is high-frequency, so its blocks scatter little on a road (the
truck's at most 2.8 x their window's median on 16 s roads, the quarter car's 7.7 x), and a
50 mm pothole lifts it 15-29 x on the truck (88-124 x on the quarter car). A block
``event_jolt`` times above the median of the window's energies begins a jolt; it ends at
the second block in a row under ``event_jolt_end`` times (one such block is a rougher
road's scatter as often). A jolt with no more than ``event_jolt_max_s`` of blocks above the
end is an event: the blocks entered since it began are replaced by the estimate before it,
and the next ``event_hold_s`` of blocks are held as after an event (a jolt among them, the
next axle, restarts the hold's quiet time). A jolt that lasts longer is a rougher road: its
blocks were never held (a rise is not delayed), and no jolt begins again until a block is
under ``event_jolt_end``. A position-only v_d (differentiated samples with ADC noise) is
high-frequency noise: its energies do not rise at a pothole, the rule never fires there.

The long window (``long_window_s`` > 0, a trial, off as shipped)
---------------------------------------------------------------
A burst of c high blocks moves a clipped mean of n blocks about c / n: in a 4 s window
the truck's pothole (5-6 blocks 0.6-1 class up) moves it 0.15-0.3 class whatever the
clip (bench/bench_window_contamination.py), in an 8 s window half that. But the longer
window would follow a drop late, so the estimate is the long window's clipped mean held
within ``long_band`` class below and ``long_band_down`` above the ``window_s`` window's: a
lasting change moves the short window first and drags the estimate within the band of it
(a burst only raises the short window, so the band is narrower above it: a smoother road
is followed nearly as soon as by the short window), a burst stays inside the band; a
lasting rise (the short window's plain mean) is taken whole. Until the long window is
full the short window's estimate stands.

Classes and hysteresis
----------------------
``q = log4(Gq / 16e-6 m^3)`` is the class on a continuous scale (A = 0, B = 1, ..., H = 7;
the ISO bands are ``[k - 1/2, k + 1/2)``). The estimated class k changes only when q leaves
``[k - 1/2 - h, k + 1/2 + h)`` (``h = hysteresis``, in class units), and not within
``dwell_s`` of the last change: at most one change per dwell time, so never more than
``60 / dwell_s`` per minute whatever the road. Estimated classes in B-H beyond the set's
grades use the nearest grade of the set.

Rises are seen sooner than falls. The window mean reaches a rougher band late (a class
up is a factor 4 in Gq: the 4 s mean crosses the widened boundary after about half a
window), and until then the softer curve runs on the rougher road, where it travels about
twice as far: on a 20 s stretch one second of it adds some 7 % to the travel RMS. So a
short estimate, the mean of the last ``rise_window_s`` of blocks, also moves the class up
(never down) once it lies ``rise_margin`` beyond the band's upper edge (the class becomes
``floor(q_rise - rise_margin + 1/2)``, at least one up). Its scatter is larger, so its
margin is: a false rise needs the short mean ``rise_margin`` above the edge, a harder
curve than needed for a while, never a softer one. ``rise_window_s = 0`` turns it off.
The dwell time holds for every change.

Fallback (the default curve)
----------------------------
- speed missing (never given, NaN, below ``min_speed_kmh``) or stale (older than
  ``speed_timeout_s``): the set's ``default_grade`` at its ``default_speed_kmh``;
- speed valid but no valid estimate yet (warm-up: a full window after the speed became valid)
  or the estimate below B (q < 0.5): ``default_grade`` at the current speed;
- the estimate beyond H (q >= 7.5): the roughest grade of the set at the current speed
  (reported as ``out_of_range``): a road rougher than any class is never given a softer
  curve than the roughest cell.
The shipped sets' default is their roughest class at their highest speed (the hardest
cell), so that no fallback softens below what the working-space limit needs.
The reason is reported (:attr:`RoadScheduler.fallback`); the node never fails on it.

Blending (the step bound)
-------------------------
The scheduler holds cell weights w (a convex combination over the set's cells). Every sample,
w moves toward the target weights of the class in use at the current speed (or of the
fallback) by at most ``dt / blend_s`` in half the L1 norm, along the straight line, so w
stays convex. For any v_d the command step between samples k and k+1 is then

    |c_{k+1}(v) - c_k(v)| <= dt / blend_s * (max_i c_i(v) - min_i c_i(v)),  i in supp w_k u
    supp w_{k+1}

(``sum (w_{k+1} - w_k) = 0``), and a class change from X to Y at one speed moves the command
by at most ``|c_Y(v) - c_X(v)| dt / blend_s`` per sample: the curves' difference spread over
the blend time. Commands are convex combinations of clamped curves: within [c_min, c_max].
"""

from dataclasses import dataclass, field, MISSING
import math
from typing import Optional

import numpy as np

from damper_control.core import curve_set as cs_mod
from damper_control.core import laws

GQ_A = 16e-6  # m^3, ISO 8608 class A (geometric mean); classes grow by 4
LOG4 = math.log(4.0)
GRADES = cs_mod.ISO_GRADES
NO_CLASS = -100  # ClassTracker.k without a valid estimate
# 'no_sample': nothing observed yet (the default cell), the state before the first sample.
FALLBACK_REASONS = ('none', 'no_sample', 'speed_missing', 'speed_stale', 'warmup',
                    'out_of_range', 'below_set', 'above_set')
# Speed faults counted by the scheduler (the fallback of each: the module docstring).
SPEED_FAULTS = ('speed_nonfinite', 'speed_negative', 'speed_above_set')


def class_coordinate(gq):
    """Continuous class ``q = log4(Gq / 16e-6)`` (A = 0 ... H = 7): ``(...) -> (...)``."""
    return np.log(np.asarray(gq, dtype=np.float64) / GQ_A) / math.log(4.0)


def class_letter(gq):
    """ISO 8608 class letter of a Gq (m^3) by its band; '' outside A-H or not finite."""
    q = float(class_coordinate(gq)) if gq > 0 else -math.inf
    k = int(math.floor(q + 0.5)) if math.isfinite(q) else -1
    return GRADES[k] if 0 <= k < len(GRADES) else ''


# --- the model's response to the road ------------------------------------------------------

@dataclass(frozen=True, eq=False)
class ResponseTable:
    """Variance per unit Gq of each damper's deflection and v_d, on a (c, u) grid.

    c (n_c,) N s/m and u (n_u,) m/s, both increasing; k_defl, k_vd (n_c, n_u, m) in
    m^2 / m^3 and (m/s)^2 / m^3. Lookups interpolate log K bilinearly in (log c, log u),
    holding the ends.
    """

    c: np.ndarray
    u: np.ndarray
    k_defl: np.ndarray
    k_vd: np.ndarray
    # The block estimate's squared coefficient of variation (n_c, n_u) on a Gaussian road
    # for blocks of block_s (s) (:func:`block_cv2`); None: not computed (block_s 0).
    block_s: float = 0.0
    cv2: Optional[np.ndarray] = None
    # log k_defl, log k_vd (log cv2): derived in __post_init__, what lookup interpolates
    log_defl: np.ndarray = field(init=False, repr=False)
    log_vd: np.ndarray = field(init=False, repr=False)
    log_cv2: Optional[np.ndarray] = field(init=False, repr=False)

    def lookup(self, c, u, k_defl_out, k_vd_out):
        """Fill ``(m,)`` outputs with K at damping c (N s/m) and speed u (m/s); returns them."""
        ic, fc = _bracket(self.c, c)
        iu, fu = _bracket(self.u, u)
        for table, out in ((self.log_defl, k_defl_out), (self.log_vd, k_vd_out)):
            a = table[ic, iu] * (1 - fu) + table[ic, iu + 1] * fu
            b = table[ic + 1, iu] * (1 - fu) + table[ic + 1, iu + 1] * fu
            np.exp(a * (1 - fc) + b * fc, out=out)
        return k_defl_out, k_vd_out

    def lookup_cv2(self, c, u):
        """Return the block estimate's cv2 at damping c (N s/m) and speed u (m/s)."""
        ic, fc = _bracket(self.c, c)
        iu, fu = _bracket(self.u, u)
        t = self.log_cv2
        if t is None:
            raise ValueError('response table: no cv2 (computed without block_s)')
        a = t[ic, iu] * (1 - fu) + t[ic, iu + 1] * fu
        b = t[ic + 1, iu] * (1 - fu) + t[ic + 1, iu + 1] * fu
        return math.exp(a * (1 - fc) + b * fc)

    def __post_init__(self):
        names = ('c', 'u', 'k_defl', 'k_vd') + (('cv2',) if self.cv2 is not None else ())
        for name in names:
            arr = np.array(getattr(self, name), dtype=np.float64)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if np.any(self.k_defl <= 0) or np.any(self.k_vd <= 0):
            raise ValueError('response table: variances must be > 0')
        object.__setattr__(self, 'log_defl', np.log(self.k_defl))
        object.__setattr__(self, 'log_vd', np.log(self.k_vd))
        object.__setattr__(self, 'block_s', float(self.block_s))
        log_cv2 = None
        if self.cv2 is not None:
            if self.cv2.shape != self.k_vd.shape[:2] or not np.all(self.cv2 > 0) \
                    or not self.block_s > 0:
                raise ValueError(f'response table: cv2 must be > 0 of shape '
                                 f'{self.k_vd.shape[:2]}, with block_s > 0')
            log_cv2 = np.log(self.cv2)
        object.__setattr__(self, 'log_cv2', log_cv2)


def _bracket(grid, x):
    # Index i and fraction f of x between grid[i] and grid[i + 1] in log scale, ends held.
    if grid.size == 1 or not x > grid[0]:
        return 0, 0.0
    if x >= grid[-1]:
        return grid.size - 2, 1.0
    i = int(np.searchsorted(grid, x, side='right')) - 1
    return i, math.log(x / grid[i]) / math.log(grid[i + 1] / grid[i])


def frequency_grid(f_lo=1e-3, f_hi=300.0, n=4000):
    """Log-spaced frequencies (Hz) for the response integral: ``-> (n,)``."""
    return np.geomspace(f_lo, f_hi, n)


def frequency_response(A, B_road, C_out, f):
    """Return ``H(f) = C_out (j 2 pi f I - A)^-1 B_road``: ``-> (F, p, r)`` (complex)."""
    A = np.asarray(A, dtype=np.float64)
    s = 2j * np.pi * np.asarray(f, dtype=np.float64)
    rhs = np.broadcast_to(np.asarray(B_road, dtype=np.complex128), (s.size,) + np.shape(B_road))
    return np.asarray(C_out, dtype=np.float64) @ np.linalg.solve(
        s[:, None, None] * np.eye(A.shape[0]) - A, rhs)


def variance_per_gq(H, f, road_delays, road_tracks, u, n0, n00):
    """``var(y) / Gq`` of outputs with response H (F, p, r) for the eq. 4 road: ``-> (p,)``.

    f (F,) Hz, a log grid; road_delays (r,) m behind the front axle, road_tracks (r,)
    wheel-path indices; u m/s; n0, n00 cycles/m. The integral of the module docstring, by
    the trapezoidal rule in log f.
    """
    f = np.asarray(f, dtype=np.float64)
    s = 2j * np.pi * f
    delays = np.asarray(road_delays, dtype=np.float64) / u
    phase = np.exp(-s[:, None] * delays[None, :])  # (F, r)
    tracks = np.asarray(road_tracks)
    power = np.zeros((f.size, H.shape[1]))
    for tr in np.unique(tracks):
        cols = tracks == tr
        power += np.abs(np.sum(H[:, :, cols] * phase[:, None, cols], axis=2)) ** 2
    spectrum = n0 ** 2 * u / (f ** 2 + (n00 * u) ** 2)
    integrand = power * (spectrum * f)[:, None]  # d f = f d(ln f)
    return np.trapezoid(integrand, np.log(f), axis=0)


def covariance_grid():
    """Frequencies (Hz) for :func:`block_cv2`: log below 1 Hz, then 0.05 Hz steps to 60 Hz.

    The covariance at lags up to a block (0.25 s) needs a step much finer than 1 / lag in f
    (0.05 Hz: at most 0.08 rad of phase per step); above 60 Hz the dampers' response to the
    road is too small to matter for the block's scatter.
    """
    return np.concatenate((np.geomspace(1e-3, 1.0, 300, endpoint=False),
                           np.linspace(1.0, 60.0, 1181)))


def block_cv2(H, f, road_delays, road_tracks, u, n0, n00, block_s, n_tau=26):
    """Squared coefficient of variation of one block estimate of Gq on the eq. 4 road.

    H (F, 2m, r): the response of the m deflections then the m v_d on a fine grid f (F,)
    Hz (:func:`covariance_grid`); the other arguments as :func:`variance_per_gq`, block_s
    s. The block estimate is the mean over the 2m channels of ``mean(y^2) / K_y`` over the
    block; for a Gaussian road (Isserlis: ``cov(y_j(t)^2, y_l(s)^2) = 2 R_jl(t - s)^2``)

        var = 2 / T int_0^T (1 - tau / T) sum_jl w_j w_l (R_jl(tau)^2 + R_lj(tau)^2) dtau,

    ``w_j = 1 / (2m K_j)``, ``R_jl(tau) = int S_jl(f) e^{j 2 pi f tau} df`` (the
    cross-covariance of the outputs, S their cross-spectrum); the mean is 1 per unit Gq, so
    this is cv2 itself. ``-> float``.
    """
    f = np.asarray(f, dtype=np.float64)
    delays = np.asarray(road_delays, dtype=np.float64) / u
    P = H * np.exp(-2j * np.pi * f[:, None, None] * delays[None, None, :])
    tracks = np.asarray(road_tracks)
    p = H.shape[1]
    S = np.zeros((f.size, p, p), dtype=np.complex128)
    for tr in np.unique(tracks):
        pt = np.sum(P[:, :, tracks == tr], axis=2)
        S += pt[:, :, None] * pt[:, None, :].conj()
    S *= (n0 ** 2 * u / (f ** 2 + (n00 * u) ** 2))[:, None, None]
    tau = np.linspace(0.0, block_s, n_tau)
    weights = np.gradient(f)  # the trapezoidal rule's weights on a non-uniform grid
    phase = 2.0 * np.pi * tau[:, None] * f[None, :]
    flat = S.reshape(f.size, p * p)
    # Re(e^{j phase} S), as two real products (a complex one is many times slower here)
    R = ((np.cos(phase) * weights) @ np.ascontiguousarray(flat.real)
         - (np.sin(phase) * weights) @ np.ascontiguousarray(flat.imag)).reshape(-1, p, p)
    w = 1.0 / (p * np.diagonal(R[0]))
    q = np.einsum('j,l,tjl->t', w, w, R ** 2 + np.transpose(R, (0, 2, 1)) ** 2)
    return float(2.0 / block_s * np.trapezoid((1.0 - tau / block_s) * q, tau))


def response_table(plant, c_values=None, u_values=None, f=None, block_s=0.25):
    """Build the :class:`ResponseTable` of a plant (any object with the LinearPlant fields).

    Default grids: 9 log-spaced dampings over [c_min, c_max] (c_min = 0 starts at 1 % of
    c_max) and 14 log-spaced speeds over 1.5-45 m/s (5.4-162 km/h). All dampers get the same
    c (the set commands one curve for all of them). ``block_s`` (s, 0: none): also the block
    estimate's cv2 for that block (:func:`block_cv2`, what ``block_clip`` needs).
    """
    lo = plant.c_min if plant.c_min > 0 else 0.01 * plant.c_max
    c_values = np.geomspace(lo, plant.c_max, 9) if c_values is None else c_values
    u_values = np.geomspace(1.5, 45.0, 14) if u_values is None else u_values
    m = plant.n_dampers
    C_out = np.vstack((plant.C_defl, plant.C_vd))
    f = frequency_grid() if f is None else np.asarray(f, dtype=np.float64)
    k = np.empty((len(c_values), len(u_values), 2 * m))
    cv2 = np.empty((len(c_values), len(u_values)))
    for i, c in enumerate(c_values):
        a = plant.A + plant.B_force @ (np.full(m, float(c))[:, None] * plant.C_vd)
        H = frequency_response(a, plant.B_road, C_out, f)
        for j, u in enumerate(u_values):
            k[i, j] = variance_per_gq(H, f, plant.road_delays, plant.road_tracks, float(u),
                                      plant.road.n0, plant.road.n00)
        if block_s:
            fc = covariance_grid()
            Hc = frequency_response(a, plant.B_road, C_out, fc)
            for j, u in enumerate(u_values):
                cv2[i, j] = block_cv2(Hc, fc, plant.road_delays, plant.road_tracks, float(u),
                                      plant.road.n0, plant.road.n00, block_s)
    return ResponseTable(np.asarray(c_values, dtype=float), np.asarray(u_values, dtype=float),
                         k[:, :, :m], k[:, :, m:], block_s=block_s if block_s else 0.0,
                         cv2=cv2 if block_s else None)


# --- the estimator -------------------------------------------------------------------------

@dataclass(frozen=True)
class ScheduleParams:
    """Estimator and scheduler settings (config/controller.yaml ``road_schedule``), SI units.

    block_s, window_s: block and sliding-window lengths (s); hysteresis: class units (see the
    module docstring); dwell_s: least time between class changes (s); blend_s: blend time
    (s); rise_window_s: the short window that moves the class up (s, 0 = off, at most
    window_s); rise_margin: class units beyond the upper band edge it needs;
    speed_timeout_s: age after which a speed is stale (s); min_speed_kmh: slower counts as no
    speed (the road response vanishes at standstill). q_rate: class/s, the rate limit of the
    continuous scheduling variable (0: schedule on classes with hysteresis and dwell, the
    earlier rule). event_classes: a block this many classes above the window estimate opens
    an event (0: no event detection); event_hold_s: blocks excluded after the event's last
    high block (the body mode's ringing); event_max_s: high blocks for longer than this are
    the road, not an event (the held blocks enter the window). q_rate_up: class/s, the
    rate limit of q upward (0: q_rate both ways); a rougher road costs travel while the
    softer curve runs, a smoother one only comfort. valve_time_constant (s) and
    valve_delay (samples): the valve the estimate predicts with a damper map (the vehicle
    file's ``damper.valve_time_constant`` and ``command_delay``; unused without a map).
    block_clip: a block enters the window mean at most this many times the window's median
    (0: off), the mean divided by its expected value on the model's road (the robust window
    of the module docstring; it needs the response table's ``cv2`` for ``block_s``).
    long_window_s: s, a longer robust window whose estimate is used, held within
    ``long_band`` class below and ``long_band_down`` class above the window_s estimate (0:
    off; module docstring).
    event_lower_end: 1: a dropped event's blocks are replaced by the lower of the estimate
    before it and the mean of the hold's last rise window (0: by the estimate before it).
    event_jolt: a block whose energy of the v_d increments (a high-pass: the damper's
    relative acceleration) lies this many times above the median of the window's before it
    begins a jolt (0: off); it ends at the second block in a row under ``event_jolt_end``
    times the median.
    A jolt that ends within ``event_jolt_max_s`` is an event: its blocks are replaced by
    the estimate before it and the next ``event_hold_s`` held (the module docstring's
    jolts); a longer one is the road.
    """

    block_s: float
    window_s: float
    hysteresis: float
    dwell_s: float
    blend_s: float
    rise_window_s: float
    rise_margin: float
    speed_timeout_s: float
    min_speed_kmh: float
    q_rate: float = 0.0
    event_classes: float = 0.0
    event_hold_s: float = 1.5
    event_max_s: float = 1.0
    q_rate_up: float = 0.0
    valve_time_constant: float = 0.0
    valve_delay: float = 0.0
    block_clip: float = 0.0
    long_window_s: float = 0.0
    long_band: float = 0.35
    long_band_down: float = 0.15
    event_lower_end: float = 0.0
    event_jolt: float = 0.0
    event_jolt_end: float = 2.0
    event_jolt_max_s: float = 0.75

    def __post_init__(self):
        for name in self.__dataclass_fields__:
            val = getattr(self, name)
            if isinstance(val, bool) or not isinstance(val, (int, float)) \
                    or not math.isfinite(val) or val < 0:
                raise ValueError(f'road_schedule.{name}: expected a finite number >= 0, got '
                                 f'{val!r}')
        for name in ('block_s', 'window_s', 'blend_s', 'speed_timeout_s'):
            if not getattr(self, name) > 0:
                raise ValueError(f'road_schedule.{name}: must be > 0')
        if self.window_s < self.block_s:
            raise ValueError('road_schedule.window_s: must be >= block_s')
        if self.event_lower_end not in (0, 1):
            raise ValueError(f'road_schedule.event_lower_end: expected 0 or 1, got '
                             f'{self.event_lower_end!r}')
        if self.event_jolt and not (self.event_jolt > self.event_jolt_end >= 1.0
                                    and self.event_classes
                                    and self.event_jolt_max_s >= self.block_s):
            raise ValueError('road_schedule.event_jolt: must be > event_jolt_end >= 1 with '
                             'event_classes on and event_jolt_max_s >= block_s (or 0: off)')
        if self.long_window_s and self.long_window_s < self.window_s:
            raise ValueError('road_schedule.long_window_s: must be >= window_s (or 0: off)')
        if self.rise_window_s > self.window_s:
            raise ValueError('road_schedule.rise_window_s: must be <= window_s')
        if self.hysteresis >= 0.5:
            raise ValueError('road_schedule.hysteresis: must be < 0.5 class')
        if not float(self.valve_delay).is_integer():
            raise ValueError('road_schedule.valve_delay: expected a whole number of samples')
        if self.block_clip and not self.block_clip > 1.0:
            raise ValueError('road_schedule.block_clip: must be > 1 (or 0: off)')
        if self.event_classes and not (self.event_hold_s >= self.block_s
                                       and self.event_max_s >= self.block_s):
            raise ValueError('road_schedule.event_hold_s, event_max_s: must be >= block_s')

    @classmethod
    def from_params(cls, params):
        """Build from a mapping of the field names (unknown keys refused)."""
        if not isinstance(params, dict):
            raise ValueError('road_schedule: expected a mapping')
        unknown = sorted(set(params) - set(cls.__dataclass_fields__))
        missing = sorted(k for k, f in cls.__dataclass_fields__.items()
                         if k not in params and f.default is MISSING)
        if unknown or missing:
            raise ValueError(f'road_schedule: unknown keys {unknown}, missing {missing}')
        return cls(**{k: params[k] for k in cls.__dataclass_fields__ if k in params})


def gammainc(a, x):
    """Return the regularized lower incomplete gamma function P(a, x), a > 0, x >= 0.

    ``scipy.special.gammainc`` without scipy: the controller node imports no scipy (its
    start-up and memory on the ECU, test_controller_node), and this runs in it at every
    block end. The series for x < a + 1, the Lentz continued fraction of Q = 1 - P above
    (Numerical Recipes 6.2), each to 1e-15 within 500 terms. ``-> float``.
    """
    if x <= 0.0:
        return 0.0
    front = math.exp(a * math.log(x) - x - math.lgamma(a))
    if x < a + 1.0:
        term = total = 1.0 / a
        for n in range(1, 500):
            term *= x / (a + n)
            total += term
            if abs(term) < abs(total) * 1e-15:
                break
        return min(1.0, front * total)
    tiny = 1e-300
    b = x + 1.0 - a
    c, d = 1.0 / tiny, 1.0 / b
    h = d
    for n in range(1, 500):
        an = -n * (n - a)
        b += 2.0
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1.0 / d
        h *= d * c
        if abs(d * c - 1.0) < 1e-15:
            break
    return max(0.0, 1.0 - front * h)


def gamma_median(k):
    """Return the median of a gamma variable of shape k >= 0.5 and scale 1 (``-> float``).

    ``scipy.special.gammaincinv(k, 0.5)`` without scipy (see :func:`gammainc`): Newton on
    P(k, x) = 1/2 from Choi's ``k - 1/3 + 8 / (405 k)``, at most 50 steps, to 1e-13.
    """
    x = max(k - 1.0 / 3.0 + 8.0 / (405.0 * k), 1e-3)
    for _ in range(50):
        pdf = math.exp((k - 1.0) * math.log(x) - x - math.lgamma(k))
        step = (gammainc(k, x) - 0.5) / pdf
        x = max(x - step, 0.5 * x)
        if abs(step) < 1e-13 * x:
            break
    return x


def clipped_mean_ratio(cv2, clip):
    """Return ``E[min(X, clip median X)] / E[X]`` for a gamma variable X of a given cv2.

    A block estimate of a Gaussian road is a sum of squares: a gamma variable of shape
    ``k = 1 / cv2`` is its usual approximation (exact for independent samples). With mean 1
    and t = clip times its median, ``E[min(X, t)] = P(k + 1, k t) + t (1 - P(k, k t))`` (P the
    regularized lower incomplete gamma function). ``-> float`` in (0, 1].
    """
    k = 1.0 / cv2
    t = clip * gamma_median(k) / k
    return float(gammainc(k + 1.0, k * t) + t * (1.0 - gammainc(k, k * t)))


def block_estimate(table, n, sum_defl2, sum_vd2, sum_cvd2, speed, k_defl, k_vd):
    """Gq estimate (m^3) of one block from its sums; NaN if it cannot be formed.

    n samples; sum_defl2, sum_vd2 (m,) per-damper sums of deflection^2 and v_d^2; sum_cvd2
    the sum of c v_d^2 over samples and dampers; speed m/s (block mean); k_defl, k_vd (m,)
    scratch. Mean over dampers and the two channels of ``mean(y^2) / K_y(c_eq, u)``.
    """
    total = float(np.sum(sum_vd2))
    if not (n > 0 and total > 0.0 and speed > 0.0):
        return math.nan
    c_eq = float(sum_cvd2) / total
    table.lookup(c_eq, speed, k_defl, k_vd)
    m = k_vd.shape[0]
    return (float(np.sum(sum_defl2 / k_defl)) + float(np.sum(sum_vd2 / k_vd))) / (2 * m * n)


class RoadEstimator:
    """Sliding-window Gq estimate from per-sample damper signals (no allocation per sample).

    ``update`` takes deflection, v_d and the commanded c of every damper (m,) and the speed
    (m/s, NaN when missing); it returns True when a block ended (the estimate may have
    changed). :attr:`gq` is the window estimate (NaN until a full valid window).
    """

    def __init__(self, table, n_dampers, dt, params):
        self.table = table
        self.n_block = max(1, int(round(params.block_s / dt)))
        self.n_window = max(1, int(round(params.window_s / params.block_s)))
        self.n_rise = min(self.n_window, int(round(params.rise_window_s / params.block_s)))
        # The ring holds the long window (long_window_s) when on, else the window.
        self.n_long = max(self.n_window, int(round(params.long_window_s / params.block_s)))
        self._band = 4.0 ** params.long_band if params.long_window_s else 0.0
        self._band_down = 4.0 ** params.long_band_down
        self._ring = np.full(self.n_long, math.nan)
        self._short = np.empty(self.n_window)
        self._short_in = np.zeros(self.n_window, dtype=bool)
        self._sorted_long = np.empty(self.n_long)
        self.gq_long = math.nan
        self._i = 0
        self._sd = np.zeros(n_dampers)
        self._sv = np.zeros(n_dampers)
        self._scv = 0.0
        self._su = 0.0
        self._n = 0
        self._speed_ok = True
        self._kd = np.empty(n_dampers)
        self._kv = np.empty(n_dampers)
        self.gq = math.nan
        self.gq_rise = math.nan
        # The robust window (block_clip): the clip, scratch for the median, and the expected
        # clipped mean per unit mean at the last block's damping and speed.
        self._clip = params.block_clip
        if self._clip and (table.cv2 is None
                           or abs(table.block_s - params.block_s) > 1e-9 * params.block_s):
            raise ValueError(f'road_schedule.block_clip: the response table has no cv2 for '
                             f'blocks of {params.block_s:g} s (it has {table.block_s:g} s; '
                             'write it with python -m damper_control.tools.road_response)')
        self._sorted = np.empty(self.n_window)
        self._ratio = 1.0
        # Window slots holding a stand-in (a restart's level, a dropped event's estimate),
        # not a block estimate: neither clipped nor corrected (they do not scatter).
        self._stand_in = np.zeros(self.n_long, dtype=bool)
        # A lasting rise enters unclipped: the newest half window's mean half an event
        # (2^event_classes) times the median or more (never without event detection).
        self._n_half = max(1, self.n_window // 2)
        self._lasting = 2.0 ** params.event_classes if params.event_classes else math.inf
        # Events (module docstring): blocks held back while one lasts.
        self._factor = 4.0 ** params.event_classes if params.event_classes > 0 else 0.0
        # The end of a hold still this far above the window is the road (push_block).
        self._half_event = 2.0 ** params.event_classes if self.n_rise else math.inf
        self.n_hold = max(1, int(round(params.event_hold_s / params.block_s)))
        self._lower_end = bool(params.event_lower_end)
        self.n_max = max(1, int(round(params.event_max_s / params.block_s)))
        self._held = np.empty((self.n_max + 1) * (self.n_hold + 1))
        self._n_held = 0
        self._n_high = 0
        self._quiet = 0
        # Jolts (event_jolt): the window's blocks of v_d-increment energy, the block sums,
        # the previous v_d, and the jolt in progress: blocks entered since it began, its
        # high blocks and the estimate before it.
        self._jolt = params.event_jolt
        self._jolt_end = params.event_jolt_end
        self.n_jolt_max = max(1, int(round(params.event_jolt_max_s / params.block_s)))
        self._hf_ring = np.full(self.n_window, math.nan)
        self._hf_sorted = np.empty(self.n_window)
        self._hf_i = 0
        self._sa = 0.0
        self._v_prev = np.full(n_dampers, math.nan)
        self._jolt_n = 0
        self._jolt_len = 0
        self._jolt_before = math.nan
        self._jolt_road = False
        self._jolt_below = False  # the jolt's last block was under event_jolt_end
        self._jolt_last = math.nan
        self._hold_jolts = 0
        self._hold_jolt = False   # the hold began with a jolt
        self.events = 0       # events excluded
        self.jolts = 0        # jolts found (their blocks replaced, a hold begun)
        self.excluded = 0     # blocks excluded with them
        self.restarts = 0     # lasting rises that restarted the window

    def update(self, defl, v_d, c, speed):
        """Add one sample: arrays (m,) m, m/s, N s/m; speed m/s (NaN = missing)."""
        # Plain loops: for a handful of dampers they beat numpy's per-call overhead.
        # With jolts the same loop also sums the v_d increments' energy (one loop: a second
        # pass over the dampers cost more, measured once); without, the loop of before.
        sd, sv, vp = self._sd, self._sv, self._v_prev
        scv = sa = 0.0
        if self._jolt:
            for i in range(sd.shape[0]):
                d = defl[i]
                v = v_d[i]
                v2 = v * v
                sd[i] += d * d
                sv[i] += v2
                scv += c[i] * v2
                a = v - vp[i]
                if a == a:
                    sa += a * a
                vp[i] = v
            self._sa += sa
        else:
            for i in range(sd.shape[0]):
                d = defl[i]
                v2 = v_d[i] * v_d[i]
                sd[i] += d * d
                sv[i] += v2
                scv += c[i] * v2
        self._scv += scv
        if speed > 0.0:
            self._su += speed
        else:
            self._speed_ok = False
        self._n += 1
        if self._n < self.n_block:
            return False
        g = math.nan
        if self._speed_ok:
            g = block_estimate(self.table, self._n, self._sd, self._sv, self._scv,
                               self._su / self._n, self._kd, self._kv)
            self.block_ratio(self._scv, float(np.sum(self._sv)), self._su / self._n)
        self.push_block(g, self.jolt_ratio(self._sa if self._speed_ok else math.nan))
        self._sd[:] = 0.0
        self._sv[:] = 0.0
        self._scv = self._su = self._sa = 0.0
        self._n = 0
        self._speed_ok = True
        return True

    def block_ratio(self, sum_cvd2, sum_vd2, speed):
        """Set the clipped window's expected ratio from a block's sums and mean speed (m/s).

        ``E[min(X, block_clip median X)] / E[X]`` for the block estimate X, a gamma variable
        of the model's cv2 at the block's c_eq and speed (:func:`clipped_mean_ratio`); kept
        when the block gives none (no clip, no v_d).
        """
        if self._clip and sum_vd2 > 0.0 and speed > 0.0:
            cv2 = self.table.lookup_cv2(sum_cvd2 / sum_vd2, speed)
            self._ratio = clipped_mean_ratio(cv2, self._clip)

    def jolt_ratio(self, energy):
        """Return a block's v_d-increment energy over the median of the window's before it.

        NaN for an invalid block (energy NaN), until half a window of valid blocks came, and
        always with event_jolt 0. Every block enters the window of energies: a lasting rise
        raises its median within half a window, a jolt of a few blocks hardly.
        """
        if not self._jolt:
            return math.nan
        ring = self._hf_ring
        s = self._hf_sorted
        s[:] = ring
        s.sort()  # NaN last
        k = 0
        while k < s.shape[0] and s[k] == s[k]:
            k += 1
        ratio = math.nan
        if k >= max(1, ring.shape[0] // 2):
            ratio = energy / (0.5 * (s[(k - 1) // 2] + s[k // 2]))
        ring[self._hf_i] = energy
        self._hf_i = (self._hf_i + 1) % ring.shape[0]
        return ratio

    def push_block(self, g, jolt=math.nan):
        """Take one block estimate (NaN = invalid block): an event's, or into the window.

        With event detection on (``event_classes > 0``), a block above the window estimate
        by ``event_classes`` opens an event: it and the blocks after it are held back until
        ``event_hold_s`` passed without another high block (then they are dropped: the
        estimate never saw the event; the estimate before the event stands in for them, so
        that older blocks leave the window on time), or until more than ``event_max_s`` of
        high blocks came (then it is the road: a lasting rise). A lasting rise restarts the
        window from the held blocks: the older blocks are replaced by the held blocks' mean
        and the held blocks enter in order, so that the window estimate is the mean since
        the rise (a shorter window upward) and grows back to ``window_s`` as blocks come. A
        hold whose last ``rise_window_s`` of blocks still lies half ``event_classes`` above
        the window is the road as well (:meth:`_settle`).

        ``jolt`` (:meth:`jolt_ratio`, NaN = none): above ``event_jolt`` a jolt begins. Its
        blocks enter the window as they come; once it ends (the second block in a row under
        ``event_jolt_end``) with no more than ``event_jolt_max_s`` of blocks above, the blocks
        entered since it began are replaced by the estimate before it and a hold begins (as
        an event's: a new jolt inside it restarts its quiet time, more of them than
        event_jolt_max_s end it as the road); a jolt that lasts longer is the road, its
        blocks stay (:meth:`_jolt_step`).
        """
        if self._factor:
            high = g > self.gq * self._factor  # False while the window is not valid
            start = False
            holding = self._n_held > 0
            if self._jolt and not holding:
                if high:  # an event of its own: the jolt's entered blocks stay
                    self._jolt_n = self._jolt_len = 0
                else:
                    start = self._jolt_step(jolt)
            # In a hold, a new jolt (the next axle): above event_jolt after a block under
            # event_jolt_end (the second block of a decaying one is not a new one).
            last, self._jolt_last = self._jolt_last, jolt
            jolt = holding and jolt > self._jolt and last < self._jolt_end
            if start:
                self._hold_jolt = True
            if self._n_held or high or start:
                self._held[self._n_held] = g
                self._n_held += 1
                if jolt:
                    self._hold_jolts += 1
                if high:
                    self._n_high += 1
                    self._quiet = 0
                elif jolt:
                    self._quiet = 0
                else:
                    self._quiet += 1
                if self._hold_jolts > self.n_jolt_max:
                    # Jolts for longer than a jolt lasts: a rougher road (its blocks enter).
                    self._jolt_road = True
                    self._release(False)
                elif self._n_high > self.n_max or self._n_held == self._held.size:
                    self._release(self._n_high > self.n_max)
                elif self._quiet >= self.n_hold and self._settled_above():
                    if self._hold_jolt:
                        # A jolt is no rise: the road under its hold enters as it came (a
                        # restart at the hold's end would take a rough second for the road).
                        self._release(False)
                    else:
                        self._settle()
                elif self._quiet >= self.n_hold:
                    # The event's blocks are replaced by the estimate before it: the window
                    # moves on in time (older blocks leave as they would), blind to it.
                    self.events += 1
                    self.excluded += self._n_held
                    before = self.gq
                    if self._lower_end:
                        # A road that got smoother under the hold shows it at its end.
                        end = self._hold_end()
                        if end < before:
                            before = end
                    n, self._n_held = self._n_held, 0
                    self._n_high = self._quiet = self._hold_jolts = 0
                    self._hold_jolt = False
                    for _ in range(n):
                        self._enter(before, stand_in=True)
                return
        self._enter(g)

    def _release(self, restart):
        """End a hold as the road: the held blocks enter in order (after a restart)."""
        n, self._n_held = self._n_held, 0
        if restart:
            self._restart(n)
        self._n_high = self._quiet = self._hold_jolts = 0
        self._hold_jolt = False
        for j in range(n):
            self._enter(self._held[j])

    def _jolt_step(self, ratio):
        """Follow a jolt outside a hold; return True if one just ended (a hold begins).

        While a jolt lasts its blocks enter the window (a rougher road must not wait). It
        ends at the second block in a row under event_jolt_end; if no more than n_jolt_max
        of its blocks lay above, the blocks entered since it began (the first block under
        included) are replaced by the estimate before it (stand-ins, as a dropped event's).
        NaN ratios neither begin nor end one.
        """
        if self._jolt_road:  # a jolt that lasted: the road, until a block ends it
            self._jolt_road = not ratio < self._jolt_end
            return False
        if not self._jolt_len:
            if ratio > self._jolt and self.gq == self.gq:
                self._jolt_n, self._jolt_len, self._jolt_before = 0, 1, self.gq
                self._jolt_below = False
            return False
        if not ratio < self._jolt_end:
            self._jolt_below = False
            self._jolt_len += 1
            if self._jolt_len > self.n_jolt_max:
                self._jolt_n = self._jolt_len = 0
                self._jolt_road = True
            return False
        if not self._jolt_below:
            # One block under event_jolt_end does not end it: a rougher road's energies
            # scatter (the quarter car's B -> D: 20, 6, 11, 2.7, 9.5 x), a jolt's decay stays.
            self._jolt_below = True
            return False
        ring, big = self._ring, self.n_long
        before = self._jolt_before
        for j in range(1, min(self._jolt_n, big) + 1):
            ring[(self._i - j) % big] = before
            self._stand_in[(self._i - j) % big] = True
        self._refresh()
        self.jolts += 1  # the hold that begins counts the event
        self.excluded += self._jolt_n
        self._jolt_n = self._jolt_len = 0
        return True

    def _hold_end(self):
        """Return the mean of the last rise window of held blocks (NaN if none)."""
        k = min(self.n_rise, self._n_held)
        total = 0.0
        for j in range(self._n_held - k, self._n_held):
            total += self._held[j]
        return total / k if k else math.nan

    def _settled_above(self):
        """Return True if the hold ends half an event (event_classes / 2) above gq."""
        # An isolated event's ringing decays back to the window within the hold (a pothole
        # on the quarter car: its last 1 s of hold 0.4-0.6 class above); a rise the hold
        # stopped stays up (the truck's B -> D: about 1 class). False if a block is NaN.
        return self.gq > 0.0 and self._hold_end() > self.gq * self._half_event

    def _settle(self):
        """End a hold as the road: its end level stands in for the window and its highs.

        A rise spread over several blocks (the truck's cabin mounts take ~2 s to follow a
        rougher road, so few of its blocks clear event_classes): the window restarts at the
        mean of the hold's last rise window, the held blocks enter in order, each high block
        replaced by that mean (a pothole inside the rise is still kept out).
        """
        level, limit = self._hold_end(), self.gq * self._factor
        n, self._n_held = self._n_held, 0
        self._n_high = self._quiet = self._hold_jolts = 0
        self._hold_jolt = False
        self._ring[:] = level
        self._stand_in[:] = True
        self.restarts += 1
        self._forget_energies()
        for j in range(n):
            g = self._held[j]
            self._enter(level if g > limit else g, stand_in=g > limit)

    def _restart(self, n):
        """Fill the window with the mean of the first n held blocks (finite ones only)."""
        total, k = 0.0, 0
        for j in range(n):
            g = self._held[j]
            if g == g:
                total += g
                k += 1
        if k:
            self._ring[:] = total / k
            self._stand_in[:] = True
            self.restarts += 1
            self._forget_energies()

    def _forget_energies(self):
        """Empty the window of v_d-increment energies (a restart: the old road's are stale)."""
        # Else the rougher road's blocks look like jolts until its energies fill the window.
        self._hf_ring[:] = math.nan
        self._jolt_n = self._jolt_len = 0
        self._jolt_road = False

    def _enter(self, g, stand_in=False):
        """Enter one block estimate (or a stand-in for one) and update :attr:`gq`."""
        ring, big = self._ring, self.n_long
        ring[self._i] = g
        self._stand_in[self._i] = stand_in
        self._i = (self._i + 1) % big
        if self._jolt_len:
            self._jolt_n += 1
        self._refresh()

    def _refresh(self):
        """Recompute :attr:`gq` and :attr:`gq_rise` from the ring."""
        ring, big = self._ring, self.n_long
        n = self.n_window
        if big == n:
            short, short_in = ring, self._stand_in
        else:
            short, short_in = self._short, self._short_in
            for j in range(n):  # the newest window (order does not matter below)
                k = (self._i - n + j) % big
                short[j] = ring[k]
                short_in[j] = self._stand_in[k]
        # Mean of a full window of valid blocks (NaN propagates: any invalid block -> NaN).
        self.gq = float(np.sum(short)) / n
        lasting = False
        if self._clip and self.gq == self.gq:
            s = self._sorted
            median = self._median(short, s)
            newest = 0.0
            for j in range(1, self._n_half + 1):
                newest += ring[(self._i - j) % big]
            lasting = newest >= self._lasting * median * self._n_half
            if not lasting:
                self.gq = self._clipped_mean(short, short_in, median, s)
        if self._band:
            self._long_estimate(lasting)
        # The short (rise) mean of the last n_rise blocks; NaN while the window is not valid.
        total = 0.0
        for j in range(1, self.n_rise + 1):
            total += ring[(self._i - j) % big]
        self.gq_rise = total / self.n_rise if self.n_rise and self.gq == self.gq else math.nan

    @staticmethod
    def _median(x, scratch):
        """Return the median of x (n,) sorted into scratch (n,)."""
        scratch[:] = x
        scratch.sort()
        n = x.shape[0]
        return 0.5 * (scratch[(n - 1) // 2] + scratch[n // 2])

    def _clipped_mean(self, x, x_in, median, scratch):
        """Mean of x (n,) clipped at block_clip x median over the ratio; stand-ins whole."""
        np.minimum(x, self._clip * median, out=scratch)
        scratch /= self._ratio
        np.copyto(scratch, x, where=x_in)
        return float(np.sum(scratch)) / x.shape[0]

    def _long_estimate(self, lasting):
        """Replace :attr:`gq` by the long window's, held within long_band class of it.

        A burst of high blocks (an event too small to open one) moves the long window's
        clipped mean about half as far as the window's (bench_window_contamination.py);
        a lasting change moves the window's first, and the band lets the estimate follow
        it within long_band class (up) or long_band_down (down); a lasting rise (the plain
        window) is taken whole.
        Until the long window is full of valid blocks, the window's estimate stands.
        """
        ring = self._ring
        total = float(np.sum(ring))
        if not total == total or not self.gq == self.gq:
            self.gq_long = math.nan
            return
        if self._clip:
            median = self._median(ring, self._sorted_long)
            total = self._clipped_mean(ring, self._stand_in, median, self._sorted_long)
        else:
            total /= self.n_long
        self.gq_long = total
        if not lasting:
            self.gq = min(max(total, self.gq / self._band), self.gq * self._band_down)

    def reset(self):
        """Forget the window (e.g. after the speed was lost)."""
        self._n_held = self._n_high = self._quiet = self._hold_jolts = 0
        self._hold_jolt = False
        self._forget_energies()
        self._v_prev[:] = math.nan
        self._ring[:] = math.nan
        self.gq = math.nan
        self.gq_long = math.nan
        self.gq_rise = math.nan


def estimate_series(table, dt, params, defl, v_d, c, speed, rise=False):
    """Window estimates at every block end of recorded series: ``-> (n_blocks,)`` m^3.

    defl, v_d, c (N, m); speed (N,) m/s. The same block and window arithmetic as the
    per-sample :class:`RoadEstimator` (block sums formed here by reshaping). ``rise``: also
    return the short (rise) estimates, ``-> (window (n_blocks,), rise (n_blocks,))``.
    """
    est = RoadEstimator(table, defl.shape[1], dt, params)
    nb = est.n_block
    n = (defl.shape[0] // nb) * nb
    shape = (n // nb, nb, defl.shape[1])
    sd = np.sum(defl[:n].reshape(shape) ** 2, axis=1)
    # v_d increments (the first sample has none), as update() sums them.
    inc = np.diff(v_d[:n], axis=0, prepend=np.full((1, v_d.shape[1]), math.nan))
    sa = np.nansum((inc * inc).reshape(shape), axis=(1, 2))
    sv2 = v_d[:n].reshape(shape) ** 2
    sv = np.sum(sv2, axis=1)
    scv = np.sum(c[:n].reshape(shape) * sv2, axis=(1, 2))
    sp = np.asarray(speed[:n], dtype=np.float64).reshape(shape[:2])
    ok = np.all(sp > 0.0, axis=1)
    um = np.mean(sp, axis=1)
    out = np.empty(shape[0])
    out_rise = np.empty(shape[0])
    kd = np.empty(defl.shape[1])
    kv = np.empty(defl.shape[1])
    for b in range(shape[0]):
        g = math.nan
        if ok[b]:
            g = block_estimate(table, nb, sd[b], sv[b], scv[b], um[b], kd, kv)
            est.block_ratio(scv[b], float(np.sum(sv[b])), um[b])
        est.push_block(g, est.jolt_ratio(sa[b] if ok[b] else math.nan))
        out[b] = est.gq
        out_rise[b] = est.gq_rise
    return (out, out_rise) if rise else out


# --- the scheduler -------------------------------------------------------------------------

class ClassTracker:
    """The estimated ISO class with hysteresis and dwell (module docstring).

    :attr:`k` is the class index (A = 0 ... H = 7; may lie outside, e.g. -1 below A) or
    :data:`NO_CLASS` without a valid estimate; :attr:`changes` counts its changes.
    """

    def __init__(self, hysteresis, dwell_s, rise_margin=0.5):
        self.hysteresis = float(hysteresis)
        self.dwell_s = float(dwell_s)
        self.rise_margin = float(rise_margin)
        self.k = NO_CLASS
        self.changes = 0
        self._t_change = -math.inf

    def update(self, t, gq, gq_rise=math.nan):
        """Take the window estimate gq and the short one gq_rise (m^3, NaN = none) at t (s).

        Returns :attr:`k`; gq_rise can only move the class up (module docstring).
        """
        if not (gq > 0.0 and math.isfinite(gq)):
            self.k = NO_CLASS
            return self.k
        q = math.log(gq / GQ_A) / LOG4
        k = self.k
        h = self.hysteresis
        if k == NO_CLASS:
            self.k = int(math.floor(q + 0.5))
            return self.k
        if t - self._t_change < self.dwell_s:
            return k
        new = k
        if q < k - 0.5 - h or q >= k + 0.5 + h:
            new = int(math.floor(q + 0.5))
        elif gq_rise > 0.0 and math.isfinite(gq_rise):
            q_rise = math.log(gq_rise / GQ_A) / LOG4
            if q_rise >= k + 0.5 + self.rise_margin:
                new = int(math.floor(q_rise - self.rise_margin + 0.5))
        if new != k:
            self.k = new
            self._t_change = t
            self.changes += 1
        return self.k


class RoadScheduler:
    """Commands of a curve set scheduled by the online road estimate and the speed.

    Per sample: :meth:`command` gives the commands for all dampers from the current weights,
    feeds the estimator, re-targets and moves the weights (module docstring). ``oracle``
    (an ISO letter) replaces the estimate by a given class (:meth:`set_oracle`).
    ``damper``: a :class:`~damper_control.core.damper_map.ActingDamper` (the map at the
    valve's lagged current): the estimate allows for the damping that acts, not the one
    commanded; None: the commanded coefficient is taken as applied.
    Reports: :attr:`gq` (m^3, NaN if none), :attr:`grade` (letter in use),
    :attr:`switches`, :attr:`fallback` (one of :data:`FALLBACK_REASONS`).
    """

    def __init__(self, cset, table, n_dampers, dt, params, oracle=None, damper=None):
        self.cset = cset
        # The damper that acts (damper_map.ActingDamper) or None: the commanded coefficient.
        self.damper = damper
        self._c_acting = np.empty(n_dampers)
        self.params = params
        self.dt = float(dt)
        self.estimator = RoadEstimator(table, n_dampers, dt, params)
        self._rate = self.dt / params.blend_s
        self._default = cset.grades.index(cset.default_grade)
        self.w = cset.target_weights(self._default, cset.default_speed_kmh)
        self._target = self.w.copy()
        self._dw = np.empty_like(self.w)
        self._aim = (self._default, cset.default_speed_kmh)
        self._settled = True
        self._packed = cset.blended_packed(self.w) if cset.coefficient_blend else None
        self._zeros = np.zeros(n_dampers)
        # ISO class index (B..H = 1..7) -> the nearest grade of the set, looked up per block.
        idx = np.array([GRADES.index(g) for g in cset.grades])
        self._nearest = tuple(int(np.argmin(np.abs(idx - k))) for k in range(len(GRADES)))
        self.tracker = ClassTracker(params.hysteresis, params.dwell_s, params.rise_margin)
        self._roughest = len(cset.grades) - 1
        self._speed = math.nan    # m/s
        self._t_speed = -math.inf
        self._valid_blocks = 0
        self.grade = cset.default_grade
        self.switches = 0
        self.fallback = 'no_sample'
        self.oracle = None
        # Continuous scheduling (params.q_rate > 0): the scheduling variable q (class units,
        # NaN until an estimate), the estimate it follows, its step per sample.
        self.continuous = params.q_rate > 0
        self.q = math.nan
        self.q_estimate = math.nan
        self._q_step = params.q_rate * self.dt
        self._q_step_up = (params.q_rate_up or params.q_rate) * self.dt
        self._q_lo = float(GRADES.index(cset.grades[0]))
        self._q_hi = float(GRADES.index(cset.grades[-1]))
        self._v_top = float(cset.speeds_kmh[-1])
        self.faults = dict.fromkeys(SPEED_FAULTS, 0)
        if oracle is not None:
            self.set_oracle(oracle)

    @property
    def gq(self):
        """The window estimate (m^3), NaN if none."""
        return self.estimator.gq

    def set_oracle(self, letter):
        """Use the given ISO class instead of the estimate (None: back to the estimate).

        A letter gives its class centre; a number is the class coordinate itself (the true
        ``class_coordinate(Gq)`` of a road, for the continuous schedule).
        """
        if letter is None or isinstance(letter, str):
            self.oracle = None if letter is None else GRADES.index(str(letter).upper())
        else:
            self.oracle = float(letter)

    def set_speed(self, t, speed_mps):
        """Take a speed (m/s) measured at t (s); a bad one is a counted fault.

        Not finite (``speed_nonfinite``) or negative (``speed_negative``): missing, the
        default curve (a speed source that says backwards at speed is not trusted). Above
        the set's highest speed (``speed_above_set``): kept, the cells of the highest speed
        serve it (the schedule holds the end speed).
        """
        if not math.isfinite(speed_mps):
            self.faults['speed_nonfinite'] += 1
            speed_mps = math.nan
        elif speed_mps < 0.0:
            self.faults['speed_negative'] += 1
            speed_mps = math.nan
        elif speed_mps * 3.6 > self._v_top:
            self.faults['speed_above_set'] += 1
        self._speed = speed_mps
        self._t_speed = float(t)

    def speed_now(self, t):
        """Speed (m/s) valid at t, or NaN if missing, too slow or stale (reason in fallback)."""
        if not (t - self._t_speed <= self.params.speed_timeout_s):
            return math.nan, ('speed_stale' if math.isfinite(self._t_speed)
                              and math.isfinite(self._speed) else 'speed_missing')
        if not self._speed * 3.6 >= self.params.min_speed_kmh:
            return math.nan, 'speed_missing'
        return self._speed, 'none'

    @property
    def packed(self):
        """The live packed curve of the current blend (coefficient-blend sets, else None).

        Updated in place by :meth:`observe`: a caller that evaluates the curve law itself
        (a node's sample guard) may hand this very array to ``laws.commands``.
        """
        return self._packed

    def command(self, t, defl, v_d, out):
        """Return the commands (N s/m) for all dampers at sample time t: (m,) -> out (m,).

        The commands of the current weights, then :meth:`observe` of this sample.
        """
        cset = self.cset
        if self._packed is not None:
            laws.commands(laws.CURVE, self._packed, v_d, self._zeros, self._zeros,
                          self._zeros, cset.c_min, cset.c_max, out)
        else:
            cset.evaluate(self.w, v_d, out)
        return self.observe(t, defl, v_d, out)

    def observe(self, t, defl, v_d, c):
        """Take one answered sample: deflection, v_d and the commands c sent (m,); returns c.

        Feeds the estimator (with the coefficients of the damper that acts, given a
        :attr:`damper`), re-targets and moves the weights once (the next sample's curve).
        """
        speed, reason = self.speed_now(t)
        acting = c
        if self.damper is not None:
            acting = self.damper.coefficients(v_d, c, self._c_acting)
        if self.estimator.update(defl, v_d, acting, speed):
            est = self.estimator
            if self.continuous:
                self.q_estimate = self._q_of(est.gq, est.gq_rise)
            else:
                self.tracker.update(t, est.gq, est.gq_rise)
        if self.continuous:
            self._retarget_q(speed, reason)
        else:
            self._retarget(speed, reason)
        self._move()
        return c

    def _q_of(self, gq, gq_rise):
        # The window's class coordinate; the short estimate raises it (never lowers it)
        # once it lies rise_margin above.
        if not (gq > 0.0 and math.isfinite(gq)):
            return math.nan
        q = math.log(gq / GQ_A) / LOG4
        if gq_rise > 0.0 and math.isfinite(gq_rise):
            q_rise = math.log(gq_rise / GQ_A) / LOG4 - self.params.rise_margin
            if q_rise > q:
                q = q_rise
        return q

    def _retarget_q(self, speed, reason):
        """Continuous schedule: the rate-limited q, clamped to the set, blends the cells."""
        cset = self.cset
        if reason == 'none':
            target = self.oracle if self.oracle is not None else self.q_estimate
            if not math.isfinite(target):
                reason = 'warmup'
            else:
                q = self.q
                if q != q:  # the first estimate: start there
                    q = target
                elif target > q + self._q_step_up:
                    q += self._q_step_up
                elif target < q - self._q_step:
                    q -= self._q_step
                else:
                    q = target
                self.q = q
        aim: tuple  # ('default', km/h) or (q clamped to the set, km/h)
        if reason != 'none':
            aim = ('default', cset.default_speed_kmh)
            g = self._default
            letter = cset.grades[g]
        else:
            q = self.q
            if q < self._q_lo:
                reason = 'below_set'
            elif q > self._q_hi:
                reason = 'above_set'
            qc = min(max(q, self._q_lo), self._q_hi)
            aim = (qc, speed * 3.6)
            k = int(math.floor(q + 0.5))
            letter = GRADES[min(max(k, 0), len(GRADES) - 1)]  # the class, for reporting
        self.fallback = reason
        if letter != self.grade:
            self.grade = letter
            self.switches += 1
        if aim != self._aim:
            self._aim = aim
            if aim[0] == 'default':
                cset.target_weights(self._default, aim[1], self._target)
            else:
                cset.class_weights(aim[0], aim[1], self._target)
            self._settled = False

    def _retarget(self, speed, reason):
        cset = self.cset
        if reason != 'none':
            g, speed_kmh = self._default, cset.default_speed_kmh
        else:
            speed_kmh = speed * 3.6
            k = self.oracle if self.oracle is not None else self.tracker.k
            if self.oracle is None and not math.isfinite(self.estimator.gq):
                reason = 'warmup'
            elif not 1 <= k <= 7:
                reason = 'out_of_range'
            if reason == 'out_of_range' and k > 7:
                g = self._roughest  # rougher than H: never a softer curve than the roughest
            elif reason != 'none':
                g = self._default
            else:
                g = self._nearest[k]
        self.fallback = reason
        letter = cset.grades[g]
        if letter != self.grade:
            self.grade = letter
            self.switches += 1
        if (g, speed_kmh) != self._aim:
            # A new target (class or speed changed); otherwise the weights are already
            # there or on their way to it (self._settled says which).
            self._aim = (g, speed_kmh)
            cset.target_weights(g, speed_kmh, self._target)
            self._settled = False

    def _move(self):
        if self._settled:
            return
        np.subtract(self._target, self.w, out=self._dw)
        dist = 0.5 * float(np.sum(np.abs(self._dw)))
        if dist == 0.0:
            self._settled = True
            return
        if dist <= self._rate:
            self.w[:] = self._target
            self._settled = True
        else:
            self.w += self._dw * (self._rate / dist)
        if self._packed is not None:
            self.cset.blended_packed(self.w, self._packed)

    @property
    def cell(self):
        """The cell the blend is moving to (or holds): ``'D 50 km/h'`` (class, speed).

        In the continuous schedule the aim is a class coordinate between cells: the cell
        reads ``'C-D 50 km/h (q 2.40)'`` there (the two cells blended, q in class units).
        """
        g, speed_kmh = self._aim
        if g == 'default':
            g = self._default
        if isinstance(g, (int, np.integer)):
            return f'{self.cset.grades[g]} {speed_kmh:g} km/h'
        lo = GRADES[min(max(int(math.floor(g)), 0), len(GRADES) - 1)]
        hi = GRADES[min(max(int(math.ceil(g)), 0), len(GRADES) - 1)]
        name = lo if lo == hi else f'{lo}-{hi}'
        return f'{name} {speed_kmh:g} km/h (q {g:.2f})'

    def describe(self):
        """One line of what this scheduler runs: the set's cells and its fallback rule."""
        cset, p = self.cset, self.params
        speeds = ', '.join(f'{s:g}' for s in cset.speeds_kmh)
        head = (f'curve set {"".join(cset.grades)} x [{speeds}] km/h '
                f'({len(cset.grades) * len(cset.speeds_kmh)} cells); fallback class '
                f'{cset.default_grade} at {cset.default_speed_kmh:g} km/h without a speed '
                f'(below {p.min_speed_kmh:g} km/h or older than {p.speed_timeout_s:g} s)')
        if self.continuous:  # every fallback is the default cell (_retarget_q)
            return (head + f' or an estimate (the first {p.window_s:g} s); between them '
                    'the class scheduled continuously, rate-limited, clamped to the set')
        return (head + f', class {cset.default_grade} at the speed for the first '
                f'{p.window_s:g} s of estimate, class {cset.grades[-1]} above H')

    def status(self):
        """Diagnostics values: road_class, road_gq (m^3), road_switches, road_fallback.

        With the continuous schedule also road_q (the scheduling variable, class units);
        road_events (events excluded) and the speed faults by cause.
        """
        out = {'road_class': self.grade, 'road_gq': self.gq, 'road_switches': self.switches,
               'road_fallback': self.fallback}
        if self.continuous:
            out['road_q'] = self.q
        out['road_events'] = self.estimator.events
        out.update(self.faults)
        return out
