"""The semi-active limit on a known road: the best damper sequence c(t), optimised whole.

One recorded road, the quarter car with the ideal damper, and the decision variable the
command c_k in [c_min, c_max] at every sample (tens of thousands of variables). The cost
is the simulator's own: the states are stepped exactly as :mod:`sim_plant.simulate` steps
them (the exact part at the reference damping ``c_ref``, the rest of the force held over
the step with v_d at mid-step), the body acceleration sampled as the kernel samples it
(with the previous command in effect), weighted by the digital Wk filter of
:mod:`damper_control.core.metrics` and averaged over the samples kept after both ends of
the horizon are discarded. The gradient is the adjoint of that very discretisation (one
backward sweep; the Wk filter's adjoint is the filter run backwards in time); the optimiser
is L-BFGS-B with the box [c_min, c_max]; a travel RMS limit enters by an augmented
Lagrangian (Powell-Hestenes-Rockafellar, inequality form).

The sequence knows the road ahead, so it may beat the causal bound of
:mod:`damper_control.optim.limit`. Its own bound is the **non-causal active optimum**: the
same problem with the damper force replaced by a free force ``c_ref v_d + d_k`` (d_k held
over the step, the acceleration sample taking the previous step's d). That problem is
quadratic, so its optimum is global; the semi-active forces are in it up to the half-step
at which the acceleration samples the force (O(dt)).

Starts: every causal law's own command sequence on the road (from the simulator) and
constant c_min, c_max; the result is the best feasible candidate found, starts included, so
by construction it is no worse than any causal law that meets the same limit.
"""

import contextlib
from dataclasses import dataclass
import math

import numpy as np
from scipy import optimize, signal

from damper_control.core import metrics
from damper_control.core.jit import njit
from sim_plant import simulate


def one_blas_thread():
    """Return a context holding BLAS to one thread (threadpoolctl; a no-op without it).

    L-BFGS-B's Fortran step over tens of thousands of variables calls BLAS on vectors: with
    OpenBLAS's threads on a loaded 2-core machine it ran 9x slower (6.3 s against 0.69 s
    for 40 iterations on a 20 s road, load 12).
    """
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # optional: only the speed depends on it
        return contextlib.nullcontext()
    return threadpool_limits(limits=1, user_api='blas')


class SequenceError(ValueError):
    """A sequence problem that cannot be posed (road too short, bad limit, bad model)."""


@dataclass(frozen=True)
class Problem:
    """One road and the plant's step matrices for the sequence optimisation.

    ``road`` (N + 1,) heights (m); ``keep`` the slice of kept samples; ``sos`` the digital
    Wk filter; the rest are the step's matrices and rows (quarter car: n = 4, m = 1).
    """

    plant: object
    dt: float
    road: np.ndarray
    keep: slice
    sos: np.ndarray
    c_ref: float
    Phi: np.ndarray
    G0: np.ndarray
    G1: np.ndarray
    Gf: np.ndarray
    x0: np.ndarray

    @property
    def n_steps(self):
        """N, the number of samples (and of commands)."""
        return self.road.shape[0] - 1

    @property
    def n_kept(self):
        """Number of samples the figures average over."""
        return len(range(self.n_steps)[self.keep])


def make_problem(plant, dt, road, discard_s, tail_s=None, c_ref=None):
    """Pose the sequence problem on ``road (N + 1,)``: ``-> Problem``.

    ``discard_s`` (s) dropped at the start (filter and plant transients), ``tail_s`` at the
    end (the horizon's end effect: a sequence that knows the road stops mattering; default
    ``discard_s``). SequenceError if the road is too short to keep a sample.
    """
    if plant.n_dampers != 1 or plant.n_road != 1 or not plant.hardware.ideal \
            or plant.actuator_time_constant != 0:
        raise SequenceError('the sequence limit is for the ideal quarter car (one damper, '
                            'no lag, no map; the vehicle configuration: '
                            'optim/vehicle_sequence.py)')
    return pose(plant, dt, road, discard_s, tail_s, c_ref)


def pose(plant, dt, road, discard_s, tail_s=None, c_ref=None):
    """Build the :class:`Problem` of any one-damper plant (no model check): ``-> Problem``."""
    road = np.ascontiguousarray(np.asarray(road, dtype=np.float64).reshape(-1))
    tail_s = discard_s if tail_s is None else tail_s
    for name, val in (('discard_s', discard_s), ('tail_s', tail_s)):
        if not (math.isfinite(val) and val >= 0):
            raise SequenceError(f'{name}: expected seconds >= 0, got {val!r}')
    n = road.shape[0] - 1
    k0, k1 = int(round(discard_s / dt)), n - int(round(tail_s / dt))
    if k1 - k0 < 1:
        raise SequenceError(f'road of {n * dt:g} s too short for the discard of {discard_s:g} '
                            f'+ {tail_s:g} s at both ends')
    c_ref = 0.5 * (plant.c_min + plant.c_max) if c_ref is None else float(c_ref)
    disc = simulate.discretize(plant, dt, np.array([[c_ref]]))
    return Problem(plant, float(dt), road, slice(k0, k1), metrics.weighting_sos('Wk', 1 / dt),
                   c_ref, disc.Phi[0], disc.G_road0[0, :, 0], disc.G_road1[0, :, 0],
                   disc.G_force[0, :, 0], simulate.initial_state(plant, road[:, None]))


def _rows(prob):
    pl = prob.plant
    cb = pl.C_body[0]
    return (pl.C_vd[0], pl.C_defl[0], cb @ pl.A, float(cb @ pl.B_road[:, 0]),
            float(cb @ pl.B_force[:, 0]), pl.C_vd[0] @ pl.A, float(pl.C_vd[0] @ pl.B_road[:, 0]),
            float(pl.C_vd[0] @ pl.B_force[:, 0]))


@njit
def _forward_semi(Phi, G0, G1, Gf, cvd, cdefl, ca, car, caf, h, e, beta, road, c, c0, cref,
                  dt, x0, X, V, ACC, TR):
    n = x0.shape[0]
    N = c.shape[0]
    x = x0.copy()
    xn = np.empty(n)
    c_prev = c0
    for k in range(N):
        v = 0.0
        a = 0.0
        t = 0.0
        hv = 0.0
        for j in range(n):
            v += cvd[j] * x[j]
            a += ca[j] * x[j]
            t += cdefl[j] * x[j]
            hv += h[j] * x[j]
            X[k, j] = x[j]
        V[k] = v
        ACC[k] = a + car * road[k] + caf * c_prev * v
        TR[k] = t
        dv = hv + e * road[k] + beta * c[k] * v
        d = (c[k] - cref) * (v + 0.5 * dt * dv)
        for j in range(n):
            s = 0.0
            for q in range(n):
                s += Phi[j, q] * x[q]
            xn[j] = s + G0[j] * road[k] + G1[j] * (road[k + 1] - road[k]) + Gf[j] * d
        for j in range(n):
            x[j] = xn[j]
        c_prev = c[k]


@njit
def _adjoint_semi(Phi, Gf, cvd, cdefl, ca, caf, h, e, beta, road, c, c0, cref, dt, X, V,
                  g_acc, g_tr, grad):
    n = X.shape[1]
    N = c.shape[0]
    lam = np.zeros(n)
    lam_new = np.empty(n)
    for k in range(N - 1, -1, -1):
        p = 0.0
        for j in range(n):
            p += Gf[j] * lam[j]
        v = V[k]
        hv = 0.0
        for j in range(n):
            hv += h[j] * X[k, j]
        dv = hv + e * road[k] + beta * c[k] * v
        g = p * ((v + 0.5 * dt * dv) + (c[k] - cref) * 0.5 * dt * beta * v)
        if k + 1 < N:
            g += g_acc[k + 1] * caf * V[k + 1]
        grad[k] = g
        c_prev = c0 if k == 0 else c[k - 1]
        w = c[k] - cref
        for j in range(n):
            s = 0.0
            for q in range(n):
                s += Phi[q, j] * lam[q]
            s += p * w * (cvd[j] + 0.5 * dt * (h[j] + beta * c[k] * cvd[j]))
            s += g_acc[k] * (ca[j] + caf * c_prev * cvd[j]) + g_tr[k] * cdefl[j]
            lam_new[j] = s
        for j in range(n):
            lam[j] = lam_new[j]


@njit
def _forward_active(Phi, G0, G1, Gf, cvd, cdefl, ca, car, caf, cref, road, d, x0, ACC, TR):
    n = x0.shape[0]
    N = d.shape[0]
    x = x0.copy()
    xn = np.empty(n)
    for k in range(N):
        v = 0.0
        a = 0.0
        t = 0.0
        for j in range(n):
            v += cvd[j] * x[j]
            a += ca[j] * x[j]
            t += cdefl[j] * x[j]
        prev = d[k - 1] if k > 0 else 0.0
        ACC[k] = a + car * road[k] + caf * (cref * v + prev)
        TR[k] = t
        for j in range(n):
            s = 0.0
            for q in range(n):
                s += Phi[j, q] * x[q]
            xn[j] = s + G0[j] * road[k] + G1[j] * (road[k + 1] - road[k]) + Gf[j] * d[k]
        for j in range(n):
            x[j] = xn[j]


@njit
def _adjoint_active(Phi, Gf, cvd, cdefl, ca, caf, cref, g_acc, g_tr, grad):
    n = Phi.shape[0]
    N = g_acc.shape[0]
    lam = np.zeros(n)
    lam_new = np.empty(n)
    for k in range(N - 1, -1, -1):
        g = 0.0
        for j in range(n):
            g += Gf[j] * lam[j]
        if k + 1 < N:
            g += g_acc[k + 1] * caf
        grad[k] = g
        for j in range(n):
            s = 0.0
            for q in range(n):
                s += Phi[q, j] * lam[q]
            lam_new[j] = s + g_acc[k] * (ca[j] + caf * cref * cvd[j]) + g_tr[k] * cdefl[j]
        for j in range(n):
            lam[j] = lam_new[j]


@dataclass(frozen=True)
class Outcome:
    """Figures of one sequence on the road: a_w and travel RMS over the kept samples.

    ``accel`` (N,) the sampled body acceleration, ``travel`` (N,) the deflection.
    """

    a_w: float
    travel_rms: float
    accel: np.ndarray
    travel: np.ndarray


def kept_figures(prob, acc, tr):
    """Wk-weighted acceleration (N,), a_w and travel RMS over the kept samples."""
    aw = signal.sosfilt(prob.sos, acc)
    kept_aw, kept_tr = aw[prob.keep], tr[prob.keep]
    return aw, math.sqrt(float(np.mean(kept_aw ** 2))), math.sqrt(float(np.mean(kept_tr ** 2)))


def evaluate(prob, c, c0=None):
    """Figures of the damper sequence ``c (N,)`` (N s/m) on the road: ``-> Outcome``."""
    c = np.ascontiguousarray(c, dtype=np.float64)
    if c.shape != (prob.n_steps,):
        raise SequenceError(f'sequence: shape {c.shape}, expected ({prob.n_steps},)')
    n = prob.x0.shape[0]
    N = prob.n_steps
    X, V, ACC, TR = np.empty((N, n)), np.empty(N), np.empty(N), np.empty(N)
    cvd, cdefl, ca, car, caf, h, e, beta = _rows(prob)
    _forward_semi(prob.Phi, prob.G0, prob.G1, prob.Gf, cvd, cdefl, ca, car, caf, h, e, beta,
                  prob.road, c, float(prob.plant.c_min if c0 is None else c0), prob.c_ref,
                  prob.dt, prob.x0, X, V, ACC, TR)
    _, a_w, t = kept_figures(prob, ACC, TR)
    return Outcome(a_w, t, ACC, TR)


def loss_grads(prob, acc, tr, travel_limit, lam, mu):
    """AL loss and its gradients wrt the acceleration and travel samples (N,) each."""
    aw, a_w, t_rms = kept_figures(prob, acc, tr)
    K = prob.n_kept
    g_aw = np.zeros_like(aw)
    g_aw[prob.keep] = 2.0 * aw[prob.keep] / K
    # The adjoint of a causal filter from rest: the same filter over the reversed signal.
    g_acc = np.ascontiguousarray(signal.sosfilt(prob.sos, g_aw[::-1])[::-1])
    loss = a_w ** 2
    g_tr = np.zeros_like(tr)
    if travel_limit is not None:
        hval = t_rms ** 2 / travel_limit ** 2 - 1.0
        act = max(0.0, hval + lam / mu)
        loss += 0.5 * mu * act ** 2 - lam ** 2 / (2.0 * mu)
        g_tr[prob.keep] = mu * act * 2.0 * tr[prob.keep] / (K * travel_limit ** 2)
    return loss, g_acc, g_tr, hval if travel_limit is not None else 0.0


def semi_loss(prob, c, travel_limit=None, lam=0.0, mu=10.0, c0=None):
    """Loss (AL) and gradient of the sequence ``c (N,)``: ``-> (loss, grad (N,), h)``.

    ``h`` = travel_rms^2 / T^2 - 1 (<= 0: the limit is met).
    """
    c = np.ascontiguousarray(c, dtype=np.float64)
    n, N = prob.x0.shape[0], prob.n_steps
    X, V, ACC, TR = np.empty((N, n)), np.empty(N), np.empty(N), np.empty(N)
    cvd, cdefl, ca, car, caf, h, e, beta = _rows(prob)
    c0 = float(prob.plant.c_min if c0 is None else c0)
    _forward_semi(prob.Phi, prob.G0, prob.G1, prob.Gf, cvd, cdefl, ca, car, caf, h, e, beta,
                  prob.road, c, c0, prob.c_ref, prob.dt, prob.x0, X, V, ACC, TR)
    loss, g_acc, g_tr, hval = loss_grads(prob, ACC, TR, travel_limit, lam, mu)
    grad = np.empty(N)
    _adjoint_semi(prob.Phi, prob.Gf, cvd, cdefl, ca, caf, h, e, beta, prob.road, c, c0,
                  prob.c_ref, prob.dt, X, V, g_acc, g_tr, grad)
    return loss, grad, hval


def active_loss(prob, d, travel_limit=None, lam=0.0, mu=10.0):
    """Loss and gradient of the free force ``d (N,)`` (N): ``-> (loss, grad (N,), h)``."""
    d = np.ascontiguousarray(d, dtype=np.float64)
    N = prob.n_steps
    ACC, TR = np.empty(N), np.empty(N)
    cvd, cdefl, ca, car, caf, *_ = _rows(prob)
    _forward_active(prob.Phi, prob.G0, prob.G1, prob.Gf, cvd, cdefl, ca, car, caf, prob.c_ref,
                    prob.road, d, prob.x0, ACC, TR)
    loss, g_acc, g_tr, hval = loss_grads(prob, ACC, TR, travel_limit, lam, mu)
    grad = np.empty(N)
    _adjoint_active(prob.Phi, prob.Gf, cvd, cdefl, ca, caf, prob.c_ref, g_acc, g_tr, grad)
    return loss, grad, hval


def active_outcome(prob, d):
    """Figures of the free force ``d (N,)``: ``-> Outcome``."""
    N = prob.n_steps
    ACC, TR = np.empty(N), np.empty(N)
    cvd, cdefl, ca, car, caf, *_ = _rows(prob)
    _forward_active(prob.Phi, prob.G0, prob.G1, prob.Gf, cvd, cdefl, ca, car, caf, prob.c_ref,
                    prob.road, np.ascontiguousarray(d, dtype=np.float64), prob.x0, ACC, TR)
    _, a_w, t = kept_figures(prob, ACC, TR)
    return Outcome(a_w, t, ACC, TR)


@dataclass(frozen=True)
class Result:
    """An optimised sequence: ``x`` (N,), its figures, the start it came from.

    ``starts`` maps each start's name to its a_w (m/s^2) and travel RMS (m) before the
    optimisation; ``iterations`` the L-BFGS-B iterations summed over the AL rounds.
    """

    x: np.ndarray
    outcome: Outcome
    start: str
    starts: dict
    iterations: int
    feasible: bool


def _al_solve(loss_fn, x0, bounds, travel_limit, scale, maxiter, rounds):
    # Minimise loss_fn(x) (AL rounds if travel_limit); x scaled by `scale` for the optimiser.
    lam, mu, x, its = 0.0, 10.0, np.array(x0, dtype=np.float64), 0
    sb = None if bounds is None else [(bounds[0] / scale, bounds[1] / scale)] * x.size
    for _ in range(rounds if travel_limit is not None else 1):
        def fun(z, lam=lam, mu=mu):
            f, g, _ = loss_fn(z * scale, travel_limit, lam, mu)
            return f, g * scale
        with one_blas_thread():
            res = optimize.minimize(fun, x / scale, jac=True, method='L-BFGS-B', bounds=sb,
                                    options={'maxiter': maxiter, 'maxcor': 10, 'ftol': 1e-12,
                                             'gtol': 1e-10})
        x, its = res.x * scale, its + res.nit
        if travel_limit is None:
            break
        _, _, hval = loss_fn(x, travel_limit, lam, mu)
        if hval <= 1e-4 and abs(lam * hval) < 1e-6:
            break
        lam = max(0.0, lam + mu * hval)
        mu *= 4.0
    return x, its


def check_travel_limit(travel_limit):
    """Refuse a travel limit that is not a number > 0 m (None: no limit)."""
    if travel_limit is None:
        return
    if isinstance(travel_limit, bool) or not isinstance(
            travel_limit, (int, float, np.floating)) or not (
                math.isfinite(travel_limit) and travel_limit > 0):
        raise SequenceError(f'travel_limit: expected a travel RMS > 0 m, got {travel_limit!r}')


def optimize_sequence(prob, starts, travel_limit=None, maxiter=300, rounds=6, n_best=None):
    """Optimise the damper sequence from each start: ``starts`` maps names to ``(N,)``.

    Every start is evaluated; the optimisation runs from the ``n_best`` best of them (None:
    all; feasible first, then by a_w). Returns the :class:`Result` of the best feasible
    candidate, the starts themselves included. SequenceError naming the travel limit if
    no candidate meets it.
    """
    pl = prob.plant
    return optimize_box(lambda c: evaluate(prob, c),
                        lambda z, T, lam, mu: semi_loss(prob, z, T, lam, mu),
                        (pl.c_min, pl.c_max), starts, travel_limit, maxiter, rounds, n_best)


def optimize_box(evaluate_fn, loss_fn, box, starts, travel_limit=None, maxiter=300, rounds=6,
                 n_best=None):
    """Optimise a sequence in ``box`` (lo, hi) from each start (:func:`optimize_sequence`).

    ``evaluate_fn(x) -> Outcome`` and ``loss_fn(x, T, lam, mu) -> (loss, grad, h)`` pose the
    problem (the ideal damper's coefficient, or the vehicle's valve current).
    """
    check_travel_limit(travel_limit)
    lo, hi = box
    cands, before, its = [], {}, 0
    for name, c in starts.items():
        c = np.clip(np.asarray(c, dtype=np.float64), lo, hi)
        out = evaluate_fn(c)
        before[name] = (out.a_w, out.travel_rms)
        cands.append((name + ' (start)', c, out))

    def rank(cd):
        over = travel_limit is not None and cd[2].travel_rms > travel_limit
        return (over, cd[2].a_w)
    chosen = sorted(cands, key=rank)[:n_best]
    for label, c, _ in chosen:
        name = label[:-len(' (start)')]
        x, n_it = _al_solve(loss_fn, c, (lo, hi), travel_limit, hi, maxiter, rounds)
        its += n_it
        x = np.clip(x, lo, hi)
        cands.append((name, x, evaluate_fn(x)))
    ok = [cd for cd in cands if travel_limit is None
          or cd[2].travel_rms <= travel_limit * (1 + 1e-3)]
    if not ok:
        best_t = min(cd[2].travel_rms for cd in cands)
        raise SequenceError(f'travel_limit {travel_limit:g} m: infeasible, the least travel '
                            f'RMS any sequence reached is {best_t:.4g} m')
    name, x, out = min(ok, key=lambda cd: cd[2].a_w)
    return Result(x, out, name, before, its, True)


def active_optimum(prob, travel_limit=None, d0=None, maxiter=3000, rounds=8):
    """Solve the non-causal active optimum on the same road: ``-> Result`` (x the force d, N)."""
    check_travel_limit(travel_limit)
    d0 = np.zeros(prob.n_steps) if d0 is None else np.asarray(d0, dtype=np.float64)
    scale = prob.plant.c_max * 0.1   # forces of ~ c v_d: 2000 N s/m x 0.1 m/s
    x, its = _al_solve(lambda z, T, lam, mu: active_loss(prob, z, T, lam, mu), d0, None,
                       travel_limit, scale, maxiter, rounds)
    out = active_outcome(prob, x)
    feasible = travel_limit is None or out.travel_rms <= travel_limit * (1 + 1e-3)
    return Result(x, out, 'zero force', {}, its, feasible)


def semi_active_force(prob, c):
    """Return the damper force ``c_k v_d,k`` (N) and v_d at the samples: ``(N,) -> 2 x (N,)``."""
    n, N = prob.x0.shape[0], prob.n_steps
    X, V, ACC, TR = np.empty((N, n)), np.empty(N), np.empty(N), np.empty(N)
    cvd, cdefl, ca, car, caf, h, e, beta = _rows(prob)
    c = np.ascontiguousarray(c, dtype=np.float64)
    _forward_semi(prob.Phi, prob.G0, prob.G1, prob.Gf, cvd, cdefl, ca, car, caf, h, e, beta,
                  prob.road, c, float(prob.plant.c_min), prob.c_ref, prob.dt, prob.x0, X, V,
                  ACC, TR)
    return c * V, V
