"""The causal bound of a plant with wheelbase delays (the truck): Pade chains in the LQ model.

:mod:`damper_control.optim.limit` bounds the quarter car, whose one tyre sees one road. The
truck's rear tyres see the front tyres' track later, by ``d / speed`` (3.6 m and 4.9 m
behind the front axle, :func:`sim_plant.models.truck`): a delay line, an
infinite-dimensional state. Here each delay is a chain of ``n_sections`` [q/q] Pade
sections of ``tau / n_sections`` each (all-pass, so every tyre's own road spectrum is
exact; only the front-rear correlation is approximated), enough sections that each one
spans at most :data:`SECTION_RAD` radians at the band's top frequency ``f_top``. The two
tracks (left and right wheel paths) are independent eq. 4 processes, as
:func:`sim_plant.road.build_road` draws them: no coherence between them, so none in the
model either.

The augmented state is ``[x (plant), z_r per track, Pade states, Wk (heave), We (roll),
We (pitch)]``, driven by one white noise per track (one-sided PSD 1). The comfort figure is
the body's overall VTV of :func:`damper_control.core.metrics.body_vtv`
(``E[a_wz^2 + 0.63^2 a_w,roll^2 + 0.4^2 a_w,pitch^2]``, quadratic in the state), the travel
each damper's deflection and the tyre load each tyre's: the constrained bound ``min E[VTV^2]``
subject to every damper's travel RMS <= T and every tyre's load RMS <= L (what the tables
call the worst damper's and the worst tyre's figure) is the maximum of the Lagrange dual
over one multiplier per damper and per tyre, as in :mod:`damper_control.optim.limit`
(weak duality: every dual value is a bound for the Pade model).

It is the bound of the Pade model: the true delay keeps more memory of the front road, so
a law could do slightly better than the model at frequencies above ``f_top``. The cabin
sits on two low-pass stages (mounts at about 1 Hz, the chassis on its tyres at 8.4 Hz), so
the bound hardly depends on ``f_top`` (:data:`F_TOP`); :attr:`DelaySystem.pade_error`
states the chain's largest error up to ``f_top`` (:func:`chain_error`), and the test
checks the passive truck's Lyapunov figures against the frequency-domain integral with the
exact delays. A small force weight keeps the Riccati equation regular, as in
:mod:`damper_control.optim.limit` (the force scaled by the cabin's mass).
"""

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np
from scipy import linalg, optimize, signal

from damper_control.core import metrics
from damper_control.optim.limit import LimitError, LOG_R_BOUNDS, RHO, road_filter
from damper_control.optim.sequence import one_blas_thread

# The widest phase a [4/4] Pade section spans at f_top: its error |H - e^{-j w T}| is then
# below 2e-4 per section (1.7e-4 for 8 sections of the 0.26 s delay at 10 Hz).
SECTION_RAD = 2.0
PADE_ORDER = 4
# The band's top frequency (Hz) of the chains. The bound hardly depends on it: at the
# truck's operating point the bounds with f_top = 3, 5 and 10 Hz agree to 1e-5 (relative),
# since the cabin sits above two low-pass stages; 5 Hz takes 102 states, 10 Hz 142.
F_TOP = 5.0
# Seat-surface factors of the body's overall VTV (metrics.body_vtv): heave, roll, pitch.
VTV_FACTORS = (1.0, 0.63, 0.4)
VTV_KINDS = ('Wk', 'We', 'We')


def pade_tf(tau, order=PADE_ORDER):
    """Return the [order/order] Pade approximation of ``e^{-s tau}``: ``-> (num, den)``."""
    f = math.factorial
    c = [f(2 * order - k) * f(order) / (f(2 * order) * f(k) * f(order - k))
         for k in range(order + 1)]
    num = np.array([c[k] * (-tau) ** k for k in range(order + 1)][::-1])
    den = np.array([c[k] * tau ** k for k in range(order + 1)][::-1])
    return num / den[0], den / den[0]


def n_sections(tau, f_top=F_TOP):
    """Return the Pade sections a delay tau (s) needs up to f_top (Hz) (at least 1)."""
    return max(1, int(math.ceil(2 * math.pi * f_top * tau / SECTION_RAD)))


def pade_error(tau, f_top=F_TOP, order=PADE_ORDER):
    """Largest ``|H(jw) - e^{-j w tau}|`` of the chain over 0..f_top (Hz) (a magnitude of 1)."""
    if tau <= 0:
        return 0.0
    m = n_sections(tau, f_top)
    num, den = pade_tf(tau / m, order)
    s = 2j * math.pi * np.linspace(0.0, f_top, 400)
    h = (np.polyval(num, s) / np.polyval(den, s)) ** m
    return float(np.max(np.abs(h - np.exp(-s * tau))))


def chain_error(a, b, outs, taus, f_top, n_f=200):
    """Largest ``|H_i(jw) - e^{-j w tau_i}|`` of a chain's outputs over 0..f_top (Hz)."""
    worst = 0.0
    for f in np.linspace(0.0, f_top, n_f):
        s = 2j * math.pi * f
        x = np.linalg.solve(s * np.eye(a.shape[0]) - a, b)
        for (c, d), tau in zip(outs, taus):
            worst = max(worst, abs(c @ x + d - np.exp(-s * tau)))
    return float(worst)


def _unit_section(order):
    # The [order/order] Pade of e^{-s} in a balanced realisation (controllable canonical
    # forms of short sections have state scales of 1/T^order: Lyapunov loses them).
    num, den = pade_tf(1.0, order)
    a, b, c, d = signal.tf2ss(num, den)
    wc = linalg.solve_continuous_lyapunov(a, -b @ b.T)
    wo = linalg.solve_continuous_lyapunov(a.T, -c.T @ c)
    lc = linalg.cholesky(0.5 * (wc + wc.T), lower=True)
    u, sv, _ = linalg.svd(lc.T @ wo @ lc)
    t = lc @ u @ np.diag(sv ** -0.25)
    ti = np.linalg.inv(t)
    return ti @ a @ t, (ti @ b)[:, 0], (c @ t)[0], float(d[0, 0])


def _chain(taus, f_top, order):
    # One track's delay chain: sections in cascade, the output taken after each delay in
    # taus (increasing, > 0). Returns (A (k, k), b (k,), outs [(C (k,), D)]). A section of
    # T seconds is the unit section in time scaled by T.
    a1, b1, c1, d1 = _unit_section(order)
    blocks: list[Optional[tuple]] = []
    t_prev = 0.0
    for tau in taus:
        seg = tau - t_prev
        m = n_sections(seg, f_top)
        blocks += [(a1 * m / seg, b1 * m / seg, c1, d1)] * m
        blocks.append(None)                    # an output here
        t_prev = tau
    k = sum(blk[0].shape[0] for blk in blocks if blk is not None)
    A, b = np.zeros((k, k)), np.zeros(k)
    C, D = np.zeros(k), 1.0                    # the current output: C s + D u
    outs: list[tuple[np.ndarray, float]] = []
    i = 0
    for blk in blocks:
        if blk is None:
            outs.append((C.copy(), D))
            continue
        a, bb, c, d = blk
        sl = slice(i, i + a.shape[0])
        A[sl, sl] = a
        A[sl, :i] += np.outer(bb, C[:i])
        b[sl] = bb * D
        C = C * d
        C[sl] = c
        D = D * d
        i += a.shape[0]
    return A, b, outs


@dataclass(frozen=True)
class DelaySystem:
    """A plant, its tracks, delay chains and weighting filters: ``s' = A s + B F + G W``.

    A (n, n), B (n, m) the damper forces, G (n, k) one white noise per track (two-sided
    intensity 1/2). Rows: ``c_cost`` (3, n) the weighted heave, roll and pitch with
    ``w_cost`` (3,) their squared factors (E[VTV^2] = sum w E[y^2]); ``c_travel`` (m, n) each
    damper's deflection (m), ``c_tyre`` (r, n) each tyre's load (N), ``c_vd`` (m, n) each
    damper's v_d. ``force_scale`` (N per unit of the LQ input), ``n_plant`` the plant's
    states, ``sections`` the Pade sections per track, ``pade_error`` the chain's largest
    error up to ``f_top`` (Hz).
    """

    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    intensity: float
    c_cost: np.ndarray
    w_cost: np.ndarray
    c_travel: np.ndarray
    c_tyre: np.ndarray
    c_vd: np.ndarray
    force_scale: float
    n_plant: int
    sections: int
    pade_error: float
    f_top: float

    @property
    def n(self):
        """Number of augmented states."""
        return self.A.shape[0]


def augment(plant, speed, grade='D', f_top=F_TOP, order=PADE_ORDER):
    """Build the :class:`DelaySystem` of a plant with road delays at speed (m/s) on grade.

    Any :class:`sim_plant.models.LinearPlant` (the quarter car too: no delay, one track).
    LimitError for a speed that is not a number > 0, or an f_top that is not > 0.
    """
    if not (isinstance(f_top, (int, float)) and math.isfinite(f_top) and f_top > 0):
        raise LimitError(f'f_top: expected a frequency > 0 Hz, got {f_top!r}')
    a_r, b_r = road_filter(plant, speed, grade)
    n_x, r = plant.n_states, plant.n_road
    tracks = sorted(set(plant.road_tracks))
    # Per track: its road state, then its chain (one output per distinct delay > 0).
    parts, road_rows, errors, sections = [], {}, [0.0], 0
    offset = n_x + len(tracks)
    for t in tracks:
        delays = sorted({plant.road_delays[i] / speed for i in range(r)
                         if plant.road_tracks[i] == t and plant.road_delays[i] > 0})
        if delays:
            A_c, b_c, outs = _chain(delays, f_top, order)
            parts.append((t, offset, A_c, b_c))
            for tau, (c_o, d_o) in zip(delays, outs):
                row = np.zeros(offset + A_c.shape[0])
                row[n_x + t] = d_o
                row[offset:] = c_o
                road_rows[(t, tau)] = row
            errors.append(chain_error(A_c, b_c, outs, delays, f_top))
            starts = [0.0] + delays[:-1]
            sections += sum(n_sections(b - a, f_top) for a, b in zip(starts, delays))
            offset += A_c.shape[0]
    n_road_states = offset
    filters = [metrics.weighting_ss(k) for k in VTV_KINDS]
    n = n_road_states + sum(f[0].shape[0] for f in filters)
    R = np.zeros((r, n))                      # tyre road heights r = R s
    for i in range(r):
        t, tau = plant.road_tracks[i], plant.road_delays[i] / speed
        if plant.road_delays[i] > 0:
            row = road_rows[(t, tau)]
            R[i, :row.size] = row
        else:
            R[i, n_x + t] = 1.0
    A = np.zeros((n, n))
    A[:n_x, :n_x] = plant.A
    A[:n_x] += plant.B_road @ R
    for j, t in enumerate(tracks):
        A[n_x + j, n_x + j] = -a_r
    for t, off, A_c, b_c in parts:
        sl = slice(off, off + A_c.shape[0])
        A[sl, sl] = A_c
        A[sl, n_x + tracks.index(t)] = b_c
    B = np.zeros((n, plant.n_dampers))
    B[:n_x] = plant.B_force
    G = np.zeros((n, len(tracks)))
    for j in range(len(tracks)):
        G[n_x + j, j] = b_r
    # Body accelerations acc = C_body x' (heave, roll, pitch) as rows of s and F.
    acc_s = np.zeros((3, n))
    acc_s[:, :n_x] = plant.C_body @ plant.A
    acc_s += plant.C_body @ plant.B_road @ R
    acc_f = plant.C_body @ plant.B_force
    c_cost = np.zeros((3, n))
    off = n_road_states
    for ax, (aw, bw, cw, dw) in enumerate(filters):
        if dw != 0.0:
            raise LimitError('a weighting realisation has a direct term: not supported')
        sl = slice(off, off + aw.shape[0])
        A[sl, sl] = aw
        A[sl] += np.outer(bw, acc_s[ax])
        B[sl] += np.outer(bw, acc_f[ax])
        c_cost[ax, sl] = cw
        off += aw.shape[0]
    pad = np.zeros((plant.n_dampers, n - n_x))
    c_travel = np.hstack([plant.C_defl, pad])
    c_vd = np.hstack([plant.C_vd, pad])
    c_tyre = np.zeros((r, n))
    c_tyre[:, :n_x] = plant.C_tyre
    c_tyre += plant.D_tyre[:, None] * R
    # The force scaled by the body mass (m_s, m_c), as limit.augment scales it.
    scale = float(1.0 / np.max(np.abs(plant.C_body[0] @ plant.B_force)))
    keep = np.array([any(plant.C_body[i]) for i in range(3)], dtype=np.float64)
    w = np.array(VTV_FACTORS) ** 2 * keep
    return DelaySystem(A, B, G, 0.5, c_cost, w, c_travel, c_tyre, c_vd, scale, n_x, sections,
                       max(errors), float(f_top))


@dataclass(frozen=True)
class Figures:
    """Stationary figures of a closed loop: comfort (VTV, m/s^2), travel and tyre RMS.

    ``travel`` (m, n_dampers), ``tyre`` (N, n_tyres) per damper and tyre; ``worst_travel``
    and ``worst_tyre`` their maxima (the tables' figures); ``gain`` (m, n) of an LQ law.
    """

    comfort: float
    travel: np.ndarray
    tyre: np.ndarray
    force: np.ndarray
    gain: Optional[np.ndarray] = None

    @property
    def worst_travel(self):
        """The worst damper's travel RMS (m)."""
        return float(np.max(self.travel))

    @property
    def worst_tyre(self):
        """The worst tyre's load RMS (N)."""
        return float(np.max(self.tyre))


def _figures(sys, a_cl, f_rows, gain=None):
    if np.max(np.linalg.eigvals(a_cl).real) >= 0:
        raise LimitError('the closed loop is not stable: no stationary figures')
    x = linalg.solve_continuous_lyapunov(a_cl, -sys.intensity * sys.G @ sys.G.T)

    def var(rows):
        return np.maximum(np.einsum('ij,jk,ik->i', rows, x, rows), 0.0)
    comfort = math.sqrt(float(sys.w_cost @ var(sys.c_cost)))
    return Figures(comfort, np.sqrt(var(sys.c_travel)), np.sqrt(var(sys.c_tyre)),
                   np.sqrt(var(f_rows)), gain)


def passive_figures(sys, c):
    """Stationary figures of passive dampers c (N s/m, scalar or (m,)): ``-> Figures``."""
    c = np.broadcast_to(np.asarray(c, dtype=np.float64), (sys.B.shape[1],))
    f_rows = c[:, None] * sys.c_vd                 # F = c v_d
    with one_blas_thread():                        # ~10x faster on the loaded machine
        return _figures(sys, sys.A + sys.B @ f_rows, f_rows)


def lq(sys, r_travel, r_tyre, rho=RHO):
    """Full-state LQ forces for per-damper and per-tyre weights: ``-> Figures`` (Riccati).

    Minimises ``E[VTV^2 + sum r_travel_i travel_i^2 + sum r_tyre_j tyre_j^2 +
    rho |F / force_scale|^2]``; r_travel (m,), r_tyre (r,) >= 0.
    """
    r_t = np.asarray(r_travel, dtype=np.float64)
    r_l = np.asarray(r_tyre, dtype=np.float64)
    if not (np.all(np.isfinite(r_t)) and np.all(np.isfinite(r_l)) and np.all(r_t >= 0)
            and np.all(r_l >= 0)):
        raise LimitError('weights: expected finite weights >= 0')
    q = (sys.c_cost.T @ (sys.w_cost[:, None] * sys.c_cost)
         + sys.c_travel.T @ (r_t[:, None] * sys.c_travel)
         + sys.c_tyre.T @ (r_l[:, None] * sys.c_tyre))
    b = sys.B * sys.force_scale
    m = b.shape[1]
    with one_blas_thread():
        try:
            p = linalg.solve_continuous_are(sys.A, b, q, rho * np.eye(m))
        except (ValueError, np.linalg.LinAlgError) as exc:
            raise LimitError(f'LQ problem too ill-conditioned: {exc}') from None
        gain = sys.force_scale * (b.T @ p) / rho    # F = -gain s
        return _figures(sys, sys.A - sys.B @ gain, -gain, gain)


@dataclass(frozen=True)
class Bound:
    """The constrained causal bound: ``comfort`` (m/s^2) = sqrt(max dual) at limits (T, L)."""

    comfort: float
    travel_limit: float
    tyre_limit: float
    r_travel: np.ndarray
    r_tyre: np.ndarray
    at: Figures


def _symmetric_groups(sys):
    # Constraints that a passive damper loads equally (the truck's left and right, whose
    # tracks are independent and alike) share one multiplier. Any tying of multipliers
    # keeps every dual value a bound (weak duality); by the symmetry and the dual's
    # concavity the best one is symmetric anyway, and the search has half the variables.
    f = passive_figures(sys, 1.0)
    vals = np.concatenate([f.travel, f.tyre])
    kind = np.r_[np.zeros(f.travel.size), np.ones(f.tyre.size)]
    groups = -np.ones(vals.size, dtype=int)
    k = 0
    for i in range(vals.size):
        if groups[i] < 0:
            same = (kind == kind[i]) & (np.abs(vals - vals[i]) <= 1e-6 * abs(vals[i]))
            groups[same & (groups < 0)] = k
            k += 1
    return groups


def constrained_bound(sys, travel_limit, tyre_limit, rho=RHO):
    """``min E[VTV^2]`` with every travel RMS <= T and every tyre RMS <= L: ``-> Bound``.

    LimitError naming the constraint when the limits cannot be met (a multiplier runs to
    its search bound with its constraint still violated).
    """
    for name, val in (('travel_limit', travel_limit), ('tyre_limit', tyre_limit)):
        if isinstance(val, bool) or not isinstance(val, (int, float, np.floating)) \
                or not (math.isfinite(val) and val > 0):
            raise LimitError(f'{name}: expected a limit > 0, got {val!r}')
    m, r = sys.c_travel.shape[0], sys.c_tyre.shape[0]
    lim = np.concatenate([np.full(m, float(travel_limit)), np.full(r, float(tyre_limit))])
    groups = _symmetric_groups(sys)            # (m + r,) multiplier index of each constraint
    k = int(groups.max()) + 1
    cache = {}

    def dual(s):
        key = s.tobytes()
        if key not in cache:
            w = np.exp(s[groups]) / lim ** 2
            try:
                fig = lq(sys, w[:m], w[m:], rho)
            except LimitError:
                # Riccati fails at extreme multipliers: a value the line search backs off
                # from (a maximiser never stops there).
                return -1e30, np.zeros(k), None
            var = np.concatenate([fig.travel, fig.tyre]) ** 2
            g = (fig.comfort ** 2 + rho * float(np.sum((fig.force / sys.force_scale) ** 2))
                 + float(w @ (var - lim ** 2)))
            cache[key] = (g, np.bincount(groups, w * (var - lim ** 2), k), fig)
        return cache[key]

    def neg(s):
        g, grad, _ = dual(s)
        return -g, -grad
    with one_blas_thread():
        best = optimize.minimize(neg, np.zeros(k), jac=True, method='L-BFGS-B',
                                 bounds=[LOG_R_BOUNDS] * k,
                                 options={'ftol': 1e-12, 'gtol': 1e-9, 'maxiter': 300})
        g, _, fig = dual(best.x)
    figs = np.concatenate([fig.travel, fig.tyre])
    over = [i for i in range(m + r) if best.x[groups[i]] >= LOG_R_BOUNDS[1] - 1e-6
            and figs[i] > lim[i] * (1 + 1e-3)]
    if over:
        names = ['travel RMS'] * m + ['tyre-load RMS'] * r
        what = sorted({names[i] for i in over})
        raise LimitError(f'infeasible limit: no causal law meets {" and ".join(what)} <= '
                         f'{travel_limit:.4g} m / {tyre_limit:.4g} N (at the largest '
                         f'multipliers: travel {fig.worst_travel:.4g} m, tyre load '
                         f'{fig.worst_tyre:.4g} N)')
    w = np.exp(best.x[groups]) / lim ** 2
    return Bound(math.sqrt(max(g, 0.0)), float(travel_limit), float(tyre_limit), w[:m], w[m:],
                 fig)
