"""The static characteristic from dyno files: strokes, gas force, friction, F(v, I).

Steps (docs/damper.md, "How to test a damper"):

1. :func:`velocity`: the velocity from the displacement, differentiated with zero phase (a
   Butterworth low-pass run forwards and backwards, then central differences), so that a
   loop is not shifted.
2. :func:`find_strokes`: the strokes between the turning points of the displacement; each
   is read at mid-stroke (where the position passes the middle of the stroke: velocity
   peak, zero acceleration), the force and velocity averaged over a short window there.
   Strokes whose velocity does not peak at mid-stroke (fade-in, rests) are dropped.
3. :func:`fit_gas_friction`: slow triangular strokes at two or more speeds give, position
   by position, the mean of the two directions (the gas force ``F_gas(x)``, fitted as rod
   area times a polytropic pressure ``-F0 (L / (L + x))^n``) and half their difference,
   extrapolated to speed 0 (the seal's Coulomb friction).
4. :func:`peak_points`: one point per test and direction, the gas force at its position and
   the friction removed.
5. :func:`fit_rows`: the monotone fit (below).

The fit, monotone by construction: on each side (rebound v > 0, compression v < 0) the
force magnitudes at the velocity knots g_1 < ... < g_K of the rows in order of hardness
are cumulative sums of increments, ``|F|[j, k] = sum_{j' <= j, k' <= k} D[j', k']``, with
``D[0, k] >= s_min (g_k - g_{k-1})`` (the softest row rises with at least the minimum
slope), ``D[j, k] >= 0`` for j > 0 and ``D[j, 1] >= eps`` (each harder row is above the
softer one by at least eps and the gap never shrinks with speed, so the end slopes keep
the order too). Every feasible D is a valid map; the weighted least-squares problem with
those bounds is solved by :func:`scipy.optimize.lsq_linear`. A light penalty on the slope
changes ties down the knots between tested velocities.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy import optimize, signal


class IdentificationError(ValueError):
    """The data cannot give a map (too few levels, no current effect, non-monotone data)."""


# Knots of the fitted map (|v|, m/s): dense at 0.01-0.1 m/s (the knee and blow-off).
DEFAULT_KNOTS = (0.01, 0.02, 0.03, 0.04, 0.05, 0.065, 0.08, 0.1, 0.13, 0.16, 0.2, 0.25,
                 0.3, 0.4, 0.5, 0.65, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0)


def sample_rate(t):
    """Return the sample rate (Hz) of time stamps ``t (n,)`` (median interval)."""
    return 1.0 / float(np.median(np.diff(t)))


def velocity(t, x, cutoff=40.0):
    """Differentiate displacement ``x (n,)`` at times ``t (n,)`` with zero phase: ``-> (n,)``.

    A 4th-order Butterworth low-pass at ``cutoff`` Hz, forwards and backwards
    (:func:`scipy.signal.sosfiltfilt`), then central differences.
    """
    fs = sample_rate(t)
    if not 0 < cutoff < 0.5 * fs:
        raise ValueError(f'velocity cutoff {cutoff:g} Hz: expected 0 < cutoff < fs / 2 '
                         f'({0.5 * fs:g} Hz)')
    sos = signal.butter(4, cutoff, fs=fs, output='sos')
    return np.gradient(signal.sosfiltfilt(sos, x), t)


def smooth(t, y, cutoff=40.0):
    """Zero-phase low-pass of ``y (n,)`` (as :func:`velocity`, without the derivative)."""
    sos = signal.butter(4, cutoff, fs=sample_rate(t), output='sos')
    return signal.sosfiltfilt(sos, y)


@dataclass(frozen=True)
class Strokes:
    """Strokes of one file read at mid-stroke, ``(n_strokes,)`` arrays.

    center (sample index), start, stop (turning points), v (m/s), force (N, raw), x (m),
    current (A, the command), temperature (degC, NaN without the channel), length (m).
    """

    center: np.ndarray
    start: np.ndarray
    stop: np.ndarray
    v: np.ndarray
    force: np.ndarray
    x: np.ndarray
    current: np.ndarray
    temperature: np.ndarray
    length: np.ndarray


def turning_points(x, prominence):
    """Return the indices of the alternating extremes of x ``(n,)``, of that prominence."""
    hi, _ = signal.find_peaks(x, prominence=prominence)
    lo, _ = signal.find_peaks(-x, prominence=prominence)
    idx = np.concatenate([hi, lo])
    kind = np.concatenate([np.ones(hi.size), -np.ones(lo.size)])
    order = np.argsort(idx)
    idx, kind = idx[order], kind[order]
    keep: list[tuple[int, float]] = []
    for i, k in zip(idx, kind):
        if keep and keep[-1][1] == k:  # two maxima in a row: keep the more extreme one
            if k * x[i] > k * x[keep[-1][0]]:
                keep[-1] = (i, k)
            continue
        keep.append((i, k))
    return np.array([i for i, _ in keep], dtype=np.int64)


def find_strokes(t, x, v, force, current, temperature=None, window=0.03, prominence=None):
    """Read every stroke at mid-stroke: ``(n,) channels -> Strokes``.

    ``window``: the share of the stroke's duration averaged on each side of mid-stroke.
    ``prominence`` (m): the smallest stroke (default: 50 x the displacement noise, at
    least 0.2 mm). A stroke is kept when its velocity peaks at mid-stroke (at least 0.9 x
    the stroke's largest |v| there) and its current is constant.
    """
    xs = smooth(t, x, min(40.0, 0.2 * sample_rate(t)))
    if prominence is None:
        noise = np.std(np.diff(x, 2)) / math.sqrt(6.0)
        prominence = max(2e-4, 50.0 * noise)
    tp = turning_points(xs, prominence)
    rows = []
    for a, b in zip(tp[:-1], tp[1:]):
        mid = 0.5 * (xs[a] + xs[b])
        seg = xs[a:b + 1]
        sign = 1.0 if xs[b] > xs[a] else -1.0
        c = a + int(np.argmax(sign * seg >= sign * mid))
        w = max(1, int(round(window * (b - a))))
        lo, hi = c - w, c + w + 1
        if lo < a or hi > b + 1:
            continue
        v_mid = float(np.mean(v[lo:hi]))
        if sign * v_mid < 0.9 * float(np.max(sign * v[a:b + 1])):
            continue
        cur = current[a:b + 1]
        if np.ptp(cur) > 1e-3 + 0.01 * np.max(np.abs(cur)):
            continue
        temp = math.nan if temperature is None else float(np.mean(temperature[lo:hi]))
        rows.append((c, a, b, v_mid, float(np.mean(force[lo:hi])), float(np.mean(x[lo:hi])),
                     float(np.median(cur)), temp, abs(xs[b] - xs[a])))
    if not rows:
        raise IdentificationError('no strokes found (no turning points of the displacement '
                                  'with a velocity peak at mid-stroke)')
    cols = list(zip(*rows))
    return Strokes(*(np.array(c, dtype=np.int64 if k < 3 else np.float64)
                     for k, c in enumerate(cols)))


# ------------------------------------------------------------------ gas and friction

@dataclass(frozen=True)
class GasFriction:
    """The gas force ``-F0 (L / (L + x))^n`` (N) and the Coulomb friction (N).

    ``low_speed_damping`` (N s/m): the slope of the slow strokes' half width over speed;
    ``rms`` (N): residual of the gas fit; ``x_range`` (m): the positions measured.
    """

    force0: float
    length: float
    index: float
    friction: float
    low_speed_damping: float
    rms: float
    x_range: tuple

    def gas(self, x):
        """Return the gas force (N) at displacements x (m): ``(...) -> (...)``."""
        x = np.asarray(x, dtype=np.float64)
        return -self.force0 * (self.length / (self.length + x)) ** self.index

    def remove(self, force, x, v):
        """Return the force without gas and friction: ``(...) -> (...)``."""
        return np.asarray(force) - self.gas(x) - self.friction * np.sign(v)


NO_GAS = GasFriction(0.0, 1.0, 1.0, 0.0, 0.0, 0.0, (0.0, 0.0))


def fit_gas_friction(t, x, v, force, bins=40, where='slow strokes'):
    """Gas force and friction from slow triangular strokes: ``(n,) channels -> GasFriction``.

    The samples of the middle 80 % of each stroke are binned by position per speed level
    and direction; the mean of the directions is the gas force (plus a negligible damping
    asymmetry), half the difference is friction plus damping, extrapolated linearly to
    speed 0 over the levels. Needs two speed levels (one gives friction plus the damping
    at that speed, with a warning left to the caller: ``low_speed_damping`` NaN).
    """
    st = find_strokes(t, x, v, force, np.zeros_like(x), window=0.4)
    speeds = np.abs(st.v)
    levels: list[list[float]] = []
    for s in np.sort(speeds):
        if not levels or s > 1.15 * levels[-1][0]:
            levels.append([s])
        else:
            levels[-1].append(s)
    if len(levels) > 4:
        raise IdentificationError(f'{where}: {len(levels)} speed levels; expected slow '
                                  'triangular strokes at 1-4 constant speeds')
    lo = max(np.min(x[st.start[0]:st.stop[-1]]), np.min(x)) * 0.8
    hi = np.max(x) * 0.8
    edges = np.linspace(lo, hi, bins + 1)
    centers = 0.5 * (edges[:-1] + edges[1:])
    mids, halves, level_speed = [], [], []
    for lev in levels:
        s_lo, s_hi = min(lev) / 1.15, max(lev) * 1.15
        up = np.zeros(bins)
        dn = np.zeros(bins)
        n_up = np.zeros(bins)
        n_dn = np.zeros(bins)
        for k in range(st.center.size):
            if not s_lo <= abs(st.v[k]) <= s_hi:
                continue
            a, b = st.start[k], st.stop[k]
            m = (b - a) // 10
            sl = slice(a + m, b - m)
            ib = np.digitize(x[sl], edges) - 1
            ok = (ib >= 0) & (ib < bins)
            tgt, cnt = (up, n_up) if st.v[k] > 0 else (dn, n_dn)
            np.add.at(tgt, ib[ok], force[sl][ok])
            np.add.at(cnt, ib[ok], 1)
        good = (n_up > 0) & (n_dn > 0)
        if good.sum() < 5:
            continue
        up = up[good] / n_up[good]
        dn = dn[good] / n_dn[good]
        mids.append((centers[good], 0.5 * (up + dn)))
        halves.append(float(np.mean(0.5 * (up - dn))))
        level_speed.append(float(np.median(lev)))
    if not mids:
        raise IdentificationError(f'{where}: no position measured in both directions')
    if len(halves) >= 2:
        slope, icpt = np.polyfit(level_speed, halves, 1)
    else:
        slope, icpt = math.nan, halves[0]
    xg = np.concatenate([m[0] for m in mids])
    fg = np.concatenate([m[1] for m in mids])
    span = float(np.max(np.abs(xg)))

    def model(p, xx):
        return -p[0] * (p[1] / (p[1] + xx)) ** p[2]

    def resid(p: np.ndarray) -> np.ndarray:  # not a lambda: scipy-stubs' Concatenate
        return model(p, xg) - fg

    f0 = -float(np.interp(0.0, np.sort(xg), fg[np.argsort(xg)]))
    sol = optimize.least_squares(
        resid, x0=[f0, 20 * span, 1.1],
        bounds=([-1e5, 2 * span, 1.0], [1e5, 1e3, 1.4]))
    rms = float(np.sqrt(np.mean(sol.fun ** 2)))
    return GasFriction(float(sol.x[0]), float(sol.x[1]), float(sol.x[2]), float(icpt),
                       float(slope), rms, (float(xg.min()), float(xg.max())))


# --------------------------------------------------------------- peak-velocity points

@dataclass(frozen=True)
class Points:
    """Peak-velocity points, one per test and direction, ``(n,)`` arrays.

    v (m/s), force (N, gas and friction removed), current (A), temperature (degC),
    n_strokes, line (the file line of the test's first mid-stroke), source (file).
    """

    v: np.ndarray
    force: np.ndarray
    current: np.ndarray
    temperature: np.ndarray
    n_strokes: np.ndarray
    line: np.ndarray
    source: tuple


def group_tests(st, tol=0.05):
    """Label consecutive strokes of one test: ``Strokes -> (n_strokes,) int labels``.

    A test is a run of strokes with the same current, the same length (within 2 %) and,
    per direction, the same peak velocity within ``tol``: the fade-in and fade-out strokes
    of a test fall out as tests of their own, of one stroke.
    """
    labels = np.zeros(st.center.size, dtype=np.int64)
    lab = 0
    for k in range(1, st.center.size):
        same_i = abs(st.current[k] - st.current[k - 1]) <= 1e-3 + 0.005 * abs(st.current[k])
        prev = k - 2 if k >= 2 else k - 1  # the last stroke in the same direction
        same_v = abs(abs(st.v[k]) - abs(st.v[prev])) <= tol * abs(st.v[prev])
        same_len = abs(st.length[k] - st.length[k - 1]) <= 0.02 * st.length[k - 1]
        if not (same_i and same_v and same_len):
            lab += 1
        labels[k] = lab
    return labels


def peak_points(st, gf, line_of, source, tol=0.05, min_strokes=2, per_stroke=False):
    """One point per test and direction: the median of its strokes, gas and friction off.

    ``line_of(index) -> file line``. Tests of fewer than ``min_strokes`` strokes (both
    directions) are dropped (a fade or a lone stroke); within a test the strokes more
    than ``tol`` below the test's largest |v| too. ``per_stroke``: one point per stroke
    kept instead (for the residuals: they show the scatter too). ``-> Points``.
    """
    labels = group_tests(st, tol)
    out = []
    f_corr = gf.remove(st.force, st.x, st.v)
    for lab in np.unique(labels):
        if np.count_nonzero(labels == lab) < min_strokes:
            continue
        for sgn in (1.0, -1.0):
            k = np.flatnonzero((labels == lab) & (np.sign(st.v) == sgn))
            if k.size == 0:
                continue
            vmax = np.max(np.abs(st.v[k]))
            k = k[np.abs(st.v[k]) >= (1 - tol) * vmax]
            if per_stroke:
                out += [(float(st.v[i]), float(f_corr[i]), float(st.current[i]),
                         float(st.temperature[i]), 1, line_of(st.center[i])) for i in k]
                continue
            out.append((float(np.median(st.v[k])), float(np.median(f_corr[k])),
                        float(np.median(st.current[k])), float(np.mean(st.temperature[k])),
                        k.size, line_of(st.center[k[0]])))
    v, force, current, temperature, n_strokes, line = (np.array(c) for c in zip(*out))
    return Points(v, force, current, temperature, n_strokes, line, source=(source,) * len(out))


def merge_points(parts):
    """Concatenate :class:`Points` of several files."""
    v, force, current, temperature, n_strokes, line = (
        np.concatenate([getattr(p, f) for p in parts])
        for f in ('v', 'force', 'current', 'temperature', 'n_strokes', 'line'))
    return Points(v, force, current, temperature, n_strokes, line,
                  source=sum((p.source for p in parts), ()))


# ---------------------------------------------------------------------- the fit

@dataclass(frozen=True)
class RowsFit:
    """Fitted force magnitudes of one side: ``magnitude (n_rows, n_knots)`` at ``knots``.

    Rows in order of hardness. ``increments`` the D of the module docstring.
    """

    knots: np.ndarray
    magnitude: np.ndarray
    increments: np.ndarray


def interpolation_matrix(knots, v):
    """Rows that evaluate a knot table at |v|: ``(n_knots,), (n,) -> (n, n_knots)``.

    Linear between 0 (force 0) and the knots, the last slope beyond the last knot.
    """
    g = np.concatenate([[0.0], np.asarray(knots, dtype=np.float64)])
    v = np.asarray(v, dtype=np.float64)
    P = np.zeros((v.size, g.size))
    i = np.clip(np.searchsorted(g, v, side='right') - 1, 0, g.size - 2)
    w = (v - g[i]) / (g[i + 1] - g[i])
    P[np.arange(v.size), i] = 1.0 - w
    P[np.arange(v.size), i + 1] += w
    return P[:, 1:]  # the knot at 0 carries no force


def cumulative_operator(n_rows, n_knots):
    """Return the matrix M with ``vec(|F|) = M vec(D)`` (row-major): ``(J K, J K)``."""
    return np.kron(np.tril(np.ones((n_rows, n_rows))), np.tril(np.ones((n_knots, n_knots))))


def increment_bounds(knots, n_rows, min_slope, eps):
    """Lower bounds of D ``(n_rows, n_knots)`` (module docstring); upper bounds are inf."""
    dg = np.diff(np.concatenate([[0.0], knots]))
    lb = np.zeros((n_rows, len(knots)))
    lb[0] = min_slope * dg
    lb[1:, 0] = eps
    return lb


def slope_penalty(knots, n_rows):
    """Rows of the slope-change penalty on vec(|F|): ``-> (n_rows (K - 1), n_rows K)``.

    (s_{k+1} - s_k) times the mean knot spacing, s_k the slope of segment k.
    """
    g = np.concatenate([[0.0], knots])
    K = len(knots)
    S = np.zeros((K, K + 1))
    for k in range(K):
        h = g[k + 1] - g[k]
        S[k, k], S[k, k + 1] = -1.0 / h, 1.0 / h
    S = S[:, 1:]  # the force at 0 is 0
    Dd = (S[1:] - S[:-1]) * np.mean(np.diff(g))
    return np.kron(np.eye(n_rows), Dd)


def fit_rows(knots, rows, min_slope=10.0, eps=0.05, smoothing=3e-3):
    """Fit the monotone rows of one side: ``rows [(|v| (n,), |F| (n,))] -> RowsFit``.

    ``rows`` in order of hardness (softest first), velocities and forces as magnitudes.
    Weighted least squares (weights 1 / (|F| + 2 % of the largest), so that low-speed
    points count) with the bounds of :func:`increment_bounds`, solved by
    :func:`scipy.optimize.lsq_linear`; ``smoothing``: weight of :func:`slope_penalty`.
    """
    knots = np.asarray(knots, dtype=np.float64)
    J, K = len(rows), knots.size
    M = cumulative_operator(J, K)
    scale = max(float(np.max(r[1])) for r in rows)
    blocks, rhs = [], []
    for j, (v, f) in enumerate(rows):
        P = np.zeros((v.size, J * K))
        P[:, j * K:(j + 1) * K] = interpolation_matrix(knots, v)
        w = 1.0 / (np.abs(f) + 0.02 * scale)
        blocks.append(w[:, None] * P)
        rhs.append(w * f)
    A_data = np.vstack(blocks)
    R = slope_penalty(knots, J) * (smoothing / scale)
    A = np.vstack([A_data, R]) @ M
    b = np.concatenate(rhs + [np.zeros(R.shape[0])])
    lb = increment_bounds(knots, J, min_slope, eps).ravel()
    sol = optimize.lsq_linear(A, b, bounds=(lb, np.full(lb.size, np.inf)), method='bvls',
                              lsq_solver='exact')
    D = np.maximum(sol.x, lb)  # bvls may leave a variable a rounding below its bound
    return RowsFit(knots, (M @ D).reshape(J, K), D.reshape(J, K))


def knots_for(v_lo, v_hi, grid=DEFAULT_KNOTS):
    """Return the knots of one side (|v|): ``-> (K,)``.

    The grid inside [v_lo, 0.9 v_hi), then v_hi: the last slope spans 10 % at least.
    """
    inner = [g for g in grid if v_lo * 0.999 <= g < 0.9 * v_hi]
    return np.array(inner + [round(float(v_hi), 4)])
