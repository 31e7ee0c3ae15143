"""Particle swarm optimisation (the paper's "improved PSO", section IV.A): the numeric search.

Modelled on ``scipy.optimize``: :func:`minimize` takes a vectorised objective and box
bounds and returns a frozen :class:`PsoResult`; it is the thin wrapper of
:class:`PsoSolver`, the search as an object with :meth:`~PsoSolver.step`,
:meth:`~PsoSolver.restart` and :meth:`~PsoSolver.polish`, as ``differential_evolution``
wraps ``DifferentialEvolutionSolver``.

The update is the paper's eq. 26 with its misprint corrected (the social term uses ``c2``)::

    v <- w(t) v + c1 r1 (pbest - x) + c2 r2 (gbest - x)      r1, r2 ~ U[0, 1) per component
    v <- clip(v, -v_max, v_max)                              v_max = v_max_fraction (upper - lower)
    x <- x + v, then the boundary rule (``PsoOptions.boundary``)

``w(t)`` is an inertia schedule; :class:`ExponentialInertia` is the paper's eq. 27,
:class:`LinearInertia` and :class:`ConstantInertia` are the classical alternatives.

End conditions (paper section IV.A): the iteration budget (``'max_iter'``), the best cost
unchanged over several iterations (``'stall'``), the swarm's spread within a tolerance
(``'spread'``); and a stop requested by the callback (``'callback'``).

Our improvements over the paper's algorithm, both off by default:

* restarts (``PsoOptions.restarts``): when the swarm has stalled (best cost improved by
  <= 0.1 % over 50 iterations) or collapsed (spread < 1e-6) before the budget is used, every
  particle but the one holding the global best is re-sampled uniformly in the box (their
  personal bests forgotten);
* a polish (``PsoOptions.polish``): the last 20 % of the evaluation budget goes to a bounded
  L-BFGS-B local search from the global best, with forward-difference gradients evaluated
  as one batch of ``n_dims + 1`` points per step. If it converges early with a gain, the
  swarm restarts around the polished best with what is left; without a gain (a best on the
  jump of a feasibility-first cost) the swarm gets the rest as it was. The budget then
  counts evaluations, restarts included, so ours spends no more than the paper's
  ``n_particles * (max_iter + 1)``. Under a binding constraint at a short budget the polish
  costs more than it gains (README, "Tuning a curve offline"): set ``polish=0`` there.

:data:`IMPROVED_OPTIONS` (Table 4 plus both) is what ``optimize_curve`` uses by default. In
``bench/bench_pso_schedules.py`` (10-D, Table 4 budget, 100 seeds) it reaches the Sphere
threshold (1e-8) in 100 % of runs (paper's schedule 92 %, linear 97 %) and Rosenbrock's (4)
in 100 % (paper 12 %, linear 20 %; median final cost 6e-7 against 6.4 for linear); on
Rastrigin it ties the linear schedule (paired Wilcoxon p ~ 0.1, success 17 % against 19 %)
and beats the paper's and the constant one. The price: the finite differences stop Sphere's
refinement at ~1e-12 where the paper's schedule reaches ~1e-19. Tried and not adopted (no gain
outside the noise, or worse): reflect/random boundaries, re-starting the inertia schedule at
a restart, re-sampling around the best, fresh independent restarts, ring topology,
guaranteed-convergence PSO, time-varying acceleration coefficients, Clerc's constriction
values, 20 or 30 particles at the same budget, other w_des / T / c.
:class:`PsoOptions` defaults are the paper's Table 4 (n = 10, c1 = c2 = 2, w 0.9 -> 0.4 with
T = 25, 500 iterations) without restarts or polish.

Only numpy (and scipy.optimize for the polish); randomness only through the
``numpy.random.Generator`` passed in.
"""

from dataclasses import dataclass, field
import math
import numbers
import time
from typing import Callable, Optional

import numpy as np

BOUNDARY_RULES = ('clip', 'reflect', 'random')
REASONS = ('max_iter', 'stall', 'spread', 'callback')


def _check_real(name, value, low=None, high=None, low_open=False, allow_inf=False):
    """Raise ValueError unless ``value`` is a real number in the stated range."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f'{name} must be a real number, got {value!r}')
    value = float(value)
    if math.isnan(value) or (math.isinf(value) and not allow_inf):
        raise ValueError(f'{name} must be finite, got {value!r}')
    if low is not None and (value <= low if low_open else value < low):
        raise ValueError(f'{name} must be {">" if low_open else ">="} {low}, got {value!r}')
    if high is not None and value > high:
        raise ValueError(f'{name} must be <= {high}, got {value!r}')


def _check_int(name, value, low, allow_none=False):
    """Raise ValueError unless ``value`` is an integer >= ``low`` (or None if allowed)."""
    if value is None and allow_none:
        return
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f'{name} must be an integer{" or None" if allow_none else ""}, '
                         f'got {value!r}')
    if value < low:
        raise ValueError(f'{name} must be >= {low}, got {value!r}')


# ---------------------------------------------------------------------------------------------
# Inertia schedules: w(t), t = iteration index from 0.
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class ExponentialInertia:
    """The paper's eq. 27: ``w = exp((t - 4T)/T) (w_des - w_ini) + w_ini`` for t <= 4T.

    ``w_des`` afterwards. ``T`` (iterations) is a quarter of the time the inertia takes to go
    from ~``w_ini`` (t = 0 gives 0.982 w_ini + 0.018 w_des) to exactly ``w_des`` (t = 4T).
    The change is slow at first and fast near t = 4T ("inverted first-order lag").
    """

    w_ini: float = 0.9
    w_des: float = 0.4
    T: float = 25.0

    def __post_init__(self):
        _check_real('ExponentialInertia.w_ini', self.w_ini)
        _check_real('ExponentialInertia.w_des', self.w_des)
        _check_real('ExponentialInertia.T', self.T, low=0.0, low_open=True)

    def __call__(self, t: int) -> float:
        """Return the inertia weight for iteration ``t`` (>= 0)."""
        if t > 4.0 * self.T:
            return float(self.w_des)
        return float(math.exp((t - 4.0 * self.T) / self.T) * (self.w_des - self.w_ini)
                     + self.w_ini)


@dataclass(frozen=True)
class LinearInertia:
    """Linear inertia: ``w_start`` at t = 0 to ``w_end`` at t = ``n_iter``, then held."""

    w_start: float = 0.9
    w_end: float = 0.4
    n_iter: int = 500

    def __post_init__(self):
        _check_real('LinearInertia.w_start', self.w_start)
        _check_real('LinearInertia.w_end', self.w_end)
        _check_int('LinearInertia.n_iter', self.n_iter, 1)

    def __call__(self, t: int) -> float:
        """Return the inertia weight for iteration ``t`` (>= 0)."""
        frac = min(max(t, 0), self.n_iter) / self.n_iter
        return float(self.w_start + (self.w_end - self.w_start) * frac)


@dataclass(frozen=True)
class ConstantInertia:
    """Constant inertia ``w`` (default 0.7298, Clerc's constriction value)."""

    w: float = 0.7298

    def __post_init__(self):
        _check_real('ConstantInertia.w', self.w)

    def __call__(self, t: int) -> float:
        """Return the inertia weight (independent of ``t``)."""
        return float(self.w)


# ---------------------------------------------------------------------------------------------
# Options, state snapshot, result.
# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PsoOptions:
    """Settings of :func:`minimize`. Defaults: the paper's Table 4 (c2 = 2 assumed), no restarts.

    n_particles: swarm size n (>= 1).
    c1, c2: cognitive and social learning factors (>= 0).
    max_iter: iteration budget (end condition 1, reason ``'max_iter'``); 0 evaluates only
        the initial swarm.
    inertia: callable ``t -> w`` (t = iteration index from 0), e.g. :class:`ExponentialInertia`.
    v_max_fraction: per-dimension velocity clamp as a fraction of ``upper - lower`` (> 0).
        Initial velocities are uniform in ``[-v_max, v_max]``.
    boundary: what happens to a coordinate that leaves the box after the position update:
        ``'clip'`` clamps it to the bound and zeroes that velocity component;
        ``'reflect'`` mirrors it back into the box at the bound and reverses that velocity
        component; ``'random'`` re-samples it uniformly in ``[lower, upper]`` and zeroes that
        velocity component.
    stall_iter, stall_tol: end condition 2 (reason ``'stall'``): the best cost improved over
        the last ``stall_iter`` iterations by no more than
        ``stall_tol * |best cost stall_iter iterations ago|`` (the window counts only
        iterations since the last restart). None disables it.
    spread_tol: end condition 3 (reason ``'spread'``): the swarm's spread, i.e. the max over
        dimensions of ``(max - min of the personal-best positions) / (upper - lower)``, is
        below ``spread_tol``. None disables it.
    restarts: our improvement: at most this many restarts (0: the paper's algorithm).
        A restart happens at the end of an iteration, if iterations remain, when

        * the spread is below ``max(restart_spread, spread_tol or 0)``, or
        * the best cost improved by no more than ``restart_stall_tol`` (relative) over the
          last ``restart_stall_iter`` iterations since the last restart, or
        * end condition 2 would stop the run.

        All particles except the one holding the global best are re-sampled uniformly in the
        box with fresh random velocities and their personal bests are replaced by the new
        positions (``n_particles - 1`` extra evaluations in that iteration). The global best
        particle keeps its position, velocity and personal best; the inertia schedule goes on
        with the iteration index. While restarts remain, end conditions 2 and 3 restart
        instead of stopping.
    restart_spread: spread threshold of a restart (> 0).
    restart_stall_iter: stall window of a restart (>= 1, or None for no stall trigger).
    restart_stall_tol: relative improvement threshold of the stall trigger (>= 0).
    polish: our second improvement: the fraction (in [0, 1)) of the evaluation budget
        ``n_particles * (max_iter + 1)`` kept for a local search from the global best at the
        end (0: none, the paper's algorithm). With ``polish > 0`` the budget counts
        evaluations, restarts included: the swarm phase ends as soon as one more iteration
        would eat into the reserve (or by end condition 2 or 3), then L-BFGS-B
        (``scipy.optimize``, box-bounded) runs from the global best with forward-difference
        gradients, one objective call of ``n_dims + 1`` points per step, until it converges
        or the budget is spent. Converged with a gain and budget left: a restart (if any
        remain) and the swarm goes on, the same share kept for a next polish; converged
        without a gain: the swarm goes on as it was with the rest, no more polish. It never
        makes the result worse: the best point evaluated is returned. The callback sees
        these steps as iterations with ``phase='polish'``.
    polish_step: forward-difference step of the polish as a fraction of ``upper - lower``
        (> 0); steps at the upper bound go inwards.
    """

    n_particles: int = 10
    c1: float = 2.0
    c2: float = 2.0
    max_iter: int = 500
    inertia: Callable[[int], float] = field(default_factory=ExponentialInertia)
    v_max_fraction: float = 0.2
    boundary: str = 'clip'
    stall_iter: Optional[int] = None
    stall_tol: float = 1e-9
    spread_tol: Optional[float] = None
    restarts: int = 0
    restart_spread: float = 1e-6
    restart_stall_iter: Optional[int] = 50
    restart_stall_tol: float = 1e-3
    polish: float = 0.0
    polish_step: float = 1e-7

    def __post_init__(self):
        _check_int('n_particles', self.n_particles, 1)
        _check_real('c1', self.c1, low=0.0)
        _check_real('c2', self.c2, low=0.0)
        _check_int('max_iter', self.max_iter, 0)
        if not callable(self.inertia):
            raise ValueError(f'inertia must be callable t -> w, got {self.inertia!r}')
        _check_real('v_max_fraction', self.v_max_fraction, low=0.0, low_open=True)
        if self.boundary not in BOUNDARY_RULES:
            raise ValueError(f'boundary must be one of {BOUNDARY_RULES}, got {self.boundary!r}')
        _check_int('stall_iter', self.stall_iter, 1, allow_none=True)
        _check_real('stall_tol', self.stall_tol, low=0.0)
        if self.spread_tol is not None:
            _check_real('spread_tol', self.spread_tol, low=0.0, low_open=True)
        _check_int('restarts', self.restarts, 0)
        _check_real('restart_spread', self.restart_spread, low=0.0, low_open=True)
        _check_int('restart_stall_iter', self.restart_stall_iter, 1, allow_none=True)
        _check_real('restart_stall_tol', self.restart_stall_tol, low=0.0)
        _check_real('polish', self.polish, low=0.0)
        if self.polish >= 1.0:
            raise ValueError(f'polish must be < 1, got {self.polish!r}')
        _check_real('polish_step', self.polish_step, low=0.0, low_open=True)


# Our recommended option set: the paper's Table 4 plus restarts (effectively unlimited; the
# stall window bounds them to about max_iter / restart_stall_iter) plus the polish on the
# last 20 % of the budget. Figures in bench/bench_pso_schedules.py and the module docstring.
IMPROVED_OPTIONS = PsoOptions(restarts=1000, polish=0.2)


@dataclass(frozen=True, eq=False)
class PsoState:
    """Snapshot passed to the callback once per iteration (arrays are read-only copies).

    iteration: number of completed iterations (1 after the first update).
    best_cost: global best cost so far (+inf if every cost so far was non-finite).
    best_x: (n_dims,) position of the global best; keep the last snapshot to recover the
        best-so-far if the run is interrupted (e.g. KeyboardInterrupt, which propagates).
    inertia: inertia weight used in this iteration.
    nfev: objective evaluations (points) so far.
    elapsed: wall-clock seconds since the start of :func:`minimize`.
    spread: swarm spread (see ``PsoOptions.spread_tol``) after this iteration.
    n_restarts: restarts done so far.
    phase: ``'swarm'``, or ``'polish'`` in the local search (then ``inertia`` is NaN and
        ``spread`` is the swarm's last spread).
    """

    iteration: int
    best_cost: float
    best_x: np.ndarray
    inertia: float
    nfev: int
    elapsed: float
    spread: float
    n_restarts: int
    phase: str = 'swarm'


@dataclass(frozen=True, eq=False)
class PsoResult:
    """Outcome of :func:`minimize` (arrays are read-only).

    x: (n_dims,) best position found. fun: its cost (+inf if no finite cost was seen).
    nit: iterations done. nfev: objective evaluations (points, not calls).
    reason: one of ``REASONS``. history: (nit + 1,) best cost after the initial evaluation
    and after each iteration. inertia_history: (nit,) inertia used in each iteration (NaN for
    the polish steps). n_restarts: restarts done. n_polish: polish steps (the last
    ``n_polish`` iterations; ``polish_nfev`` evaluations). success: True if ``fun`` is finite
    and the run ended by its own end condition (not by the callback). message:
    human-readable reason (of the swarm phase; the polish adds how it ended).
    """

    x: np.ndarray
    fun: float
    nit: int
    nfev: int
    reason: str
    history: np.ndarray
    inertia_history: np.ndarray
    n_restarts: int
    success: bool
    message: str
    n_polish: int = 0
    polish_nfev: int = 0


_MESSAGES = {
    'max_iter': 'maximum number of iterations reached',
    'stall': 'best cost stalled (relative improvement <= stall_tol over stall_iter iterations)',
    'spread': 'swarm spread below spread_tol',
    'callback': 'stop requested by the callback',
}


# ---------------------------------------------------------------------------------------------
# Helpers.
# ---------------------------------------------------------------------------------------------

def _readonly(a):
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def _check_bounds(lower, upper):
    lower = np.array(lower, dtype=float, copy=True)
    upper = np.array(upper, dtype=float, copy=True)
    if lower.ndim != 1 or lower.size == 0:
        raise ValueError(f'lower must have shape (n_dims,) with n_dims >= 1, got {lower.shape}')
    if upper.shape != lower.shape:
        raise ValueError(f'upper shape {upper.shape} does not match lower shape {lower.shape}')
    for name, b in (('lower', lower), ('upper', upper)):
        bad = ~np.isfinite(b)
        if bad.any():
            raise ValueError(f'{name} must be finite; non-finite at dims '
                             f'{np.flatnonzero(bad).tolist()}')
    bad = ~(lower < upper)
    if bad.any():
        raise ValueError(f'lower must be < upper in every dim; violated at dims '
                         f'{np.flatnonzero(bad).tolist()}')
    return lower, upper


def _check_x0(x0, lower, upper, n_particles):
    x0 = np.array(x0, dtype=float, copy=True)
    n_dims = lower.size
    if x0.ndim == 1:
        x0 = x0[None, :]
    if x0.ndim != 2 or x0.shape[1] != n_dims:
        raise ValueError(f'x0 must have shape ({n_dims},) or (k, {n_dims}), got {x0.shape}')
    if x0.shape[0] > n_particles:
        raise ValueError(f'x0 has {x0.shape[0]} rows but n_particles is {n_particles}')
    if not np.isfinite(x0).all():
        raise ValueError('x0 must be finite')
    if ((x0 < lower) | (x0 > upper)).any():
        raise ValueError('x0 must lie within [lower, upper]')
    return x0


def _evaluate(objective, x):
    """Call the objective on a copy of ``x`` (m, n_dims) -> (m,); non-finite -> +inf."""
    cost = np.asarray(objective(x.copy()))
    if cost.shape != (x.shape[0],):
        raise ValueError(f'objective must return shape ({x.shape[0]},) for input shape '
                         f'{x.shape}, got {cost.shape}')
    cost = np.array(cost, dtype=float, copy=True)
    cost[~np.isfinite(cost)] = np.inf
    return cost


def _spread(pbest, span):
    return float(np.max(np.ptp(pbest, axis=0) / span))


def _stalled(old, new, tol):
    """Return True if going from ``old`` to ``new`` improved by <= ``tol * |old|``."""
    if old == new:
        return True
    if not math.isfinite(old):
        return False
    return old - new <= tol * abs(old)


def _apply_boundary(rule, x, v, lower, upper, rng):
    """Return (x, v) with every coordinate of x inside [lower, upper]; inputs not modified."""
    low = x < lower
    high = x > upper
    out = low | high
    if not out.any():
        return x, v
    x = x.copy()
    v = v.copy()
    if rule == 'clip':
        x = np.clip(x, lower, upper)
        v[out] = 0.0
    elif rule == 'reflect':
        span = upper - lower
        y = np.mod(x - lower, 2.0 * span)
        y = np.where(y > span, 2.0 * span - y, y)
        x = np.where(out, lower + y, x)
        v[out] = -v[out]
    else:  # 'random'
        u = lower + rng.random(x.shape) * (upper - lower)
        x[out] = u[out]
        v[out] = 0.0
    return np.clip(x, lower, upper), v


# ---------------------------------------------------------------------------------------------
# The optimiser.
# ---------------------------------------------------------------------------------------------

class PsoSolver:
    """The particle swarm as an object (scipy's DifferentialEvolutionSolver is the model).

    Build it, then :meth:`solve`, or drive it.

    Parameters are those of :func:`minimize`; building the solver draws the initial swarm
    and evaluates it (one objective call of ``n_particles`` rows).

    Driving it: ``next(solver)`` (or ``for state in solver``) advances the whole algorithm
    (:func:`minimize`'s) by one swarm iteration, or by one polish phase when one is due, and
    returns its :class:`PsoState` (the polish's last step); it raises StopIteration at the
    end. :meth:`step` is one swarm iteration (with the restart rule and end conditions),
    :meth:`restart` re-samples the swarm but its best, :meth:`polish` runs the L-BFGS-B
    phase; :meth:`result` is the :class:`PsoResult` so far. ``with PsoSolver(...) as s:``
    is accepted as scipy's solver is (the solver opens nothing: the objective's executor
    belongs to whoever made it). The same seed and calls give the same bits as
    :func:`minimize` (test/optim/test_pso.py).
    """

    def __init__(self, objective, lower, upper, rng, options=None, x0=None, callback=None):
        options = PsoOptions() if options is None else options
        if not isinstance(rng, np.random.Generator):
            raise ValueError(f'rng must be a numpy.random.Generator, got {type(rng).__name__}')
        if not isinstance(options, PsoOptions):
            raise ValueError(f'options must be a PsoOptions, got {type(options).__name__}')
        if not callable(objective):
            raise ValueError('objective must be callable')
        lower, upper = _check_bounds(lower, upper)
        n = options.n_particles
        if x0 is not None:
            x0 = _check_x0(x0, lower, upper, n)
        self.objective, self.rng, self.options, self.callback = objective, rng, options, callback
        self.lower, self.upper = lower, upper
        self._t_start = time.perf_counter()
        self.span = upper - lower
        self.v_max = options.v_max_fraction * self.span

        self.x, self.v = self._sample(n)
        if x0 is not None:
            self.x[:x0.shape[0]] = x0
        cost = _evaluate(objective, self.x)
        self.nfev = n
        self.pbest, self.pbest_cost = self.x.copy(), cost.copy()
        self.g = int(np.argmin(self.pbest_cost))
        self.history = [float(self.pbest_cost[self.g])]
        self.inertia_history = []
        self.reason = 'max_iter'
        self.n_restarts = 0
        self._last_restart_nit = 0   # iteration count at the last restart (its stall window)
        self._restart_spread = max(options.restart_spread, options.spread_tol or 0.0)
        self.budget = n * (options.max_iter + 1)
        self._reserve = int(round(options.polish * self.budget)) if options.polish > 0 else None
        self._polish_on = self._reserve is not None
        self.n_iter = 0        # swarm iterations done: the inertia schedule's index
        self.spread = _spread(self.pbest, self.span)
        self.n_polish = self.polish_nfev = 0
        self._polish_note = None   # how the last polish ended, for the message
        self._polish_state = None
        self._swarm_over = False   # an end condition or the callback ended the swarm phase
        self._done = False

    # --- the pieces ---------------------------------------------------------------------------

    def _sample(self, m):
        pos = self.lower + self.rng.random((m, self.lower.size)) * self.span
        vel = (2.0 * self.rng.random((m, self.lower.size)) - 1.0) * self.v_max
        return np.clip(pos, self.lower, self.upper), vel

    def _room(self, extra):
        # With a polish reserve the swarm phase must leave the reserve untouched.
        return self._reserve is None or self.nfev + extra <= self.budget - self._reserve

    def _can_restart(self):
        n = self.options.n_particles
        return (n > 1 and self.n_restarts < self.options.restarts
                and self.n_iter < self.options.max_iter and self._room(2 * n - 1))

    def _state(self, best_cost, best_x, inertia, nfev, phase='swarm'):
        return PsoState(iteration=len(self.history) - 1, best_cost=best_cost,
                        best_x=_readonly(best_x), inertia=inertia, nfev=nfev,
                        elapsed=time.perf_counter() - self._t_start, spread=self.spread,
                        n_restarts=self.n_restarts, phase=phase)

    @property
    def swarm_room(self):
        """True while the swarm phase can take another iteration (:meth:`step`)."""
        return (not self._swarm_over and self.n_iter < self.options.max_iter
                and self._room(self.options.n_particles))

    def restart(self, at_nit=None):
        """Re-sample every particle but the global best (``n_particles - 1`` evaluations).

        Their personal bests are forgotten; the stall window of the restart rule starts at
        ``at_nit`` (default: now).
        """
        n = self.options.n_particles
        others = np.flatnonzero(np.arange(n) != self.g)
        xr, vr = self._sample(others.size)
        cr = _evaluate(self.objective, xr)
        self.nfev += others.size
        self.x[others], self.v[others] = xr, vr
        self.pbest[others], self.pbest_cost[others] = xr, cr
        self.g = int(np.argmin(self.pbest_cost))
        self.spread = _spread(self.pbest, self.span)
        self.n_restarts += 1
        self._last_restart_nit = len(self.history) - 1 if at_nit is None else at_nit

    def step(self):
        """One swarm iteration (eq. 26), then the end conditions and the restart rule.

        ``-> PsoState`` (also passed to the callback). Raises StopIteration if the swarm
        phase is over (:attr:`swarm_room`).
        """
        if not self.swarm_room:
            raise StopIteration
        o, n = self.options, self.options.n_particles
        w = float(o.inertia(self.n_iter))
        if not math.isfinite(w):
            raise ValueError(f'inertia({self.n_iter}) returned non-finite {w!r}')
        self.inertia_history.append(w)
        r1 = self.rng.random((n, self.lower.size))
        r2 = self.rng.random((n, self.lower.size))
        x, pbest = self.x, self.pbest
        v = w * self.v + o.c1 * r1 * (pbest - x) + o.c2 * r2 * (pbest[self.g] - x)
        v = np.clip(v, -self.v_max, self.v_max)
        self.x, self.v = _apply_boundary(o.boundary, x + v, v, self.lower, self.upper, self.rng)
        cost = _evaluate(self.objective, self.x)
        self.nfev += n
        better = cost < self.pbest_cost
        pbest[better] = self.x[better]
        self.pbest_cost[better] = cost[better]
        self.g = int(np.argmin(self.pbest_cost))
        self.n_iter += 1
        nit = len(self.history)
        self.spread = _spread(pbest, self.span)

        # End conditions 2 and 3, then our restart rule (only if iterations remain).
        best = float(self.pbest_cost[self.g])
        since_restart = nit - self._last_restart_nit
        stop = None
        if (o.stall_iter is not None and since_restart >= o.stall_iter
                and _stalled(self.history[-o.stall_iter], best, o.stall_tol)):
            stop = 'stall'
        if stop is None and o.spread_tol is not None and self.spread < o.spread_tol:
            stop = 'spread'
        want_restart = (stop is not None or self.spread < self._restart_spread
                        or (o.restart_stall_iter is not None
                            and since_restart >= o.restart_stall_iter
                            and _stalled(self.history[-o.restart_stall_iter], best,
                                         o.restart_stall_tol)))
        if want_restart and self._can_restart():
            self.restart(nit)
            stop = None

        self.history.append(float(self.pbest_cost[self.g]))
        state = self._state(self.history[-1], self.pbest[self.g], w, self.nfev)
        if self.callback is not None and self.callback(state):
            self.reason, self._swarm_over = 'callback', True
        elif stop is not None:
            self.reason, self._swarm_over = stop, True
        return state

    @property
    def polish_due(self):
        """True if the swarm phase is over and a polish of the global best comes next."""
        return (not self._done and not self.swarm_room and self._polish_on
                and self.reason != 'callback' and math.isfinite(self.pbest_cost[self.g]))

    def _on_polish_step(self, x_now, f_now, used):
        self.history.append(f_now)
        self.inertia_history.append(math.nan)
        self._polish_state = self._state(f_now, x_now, math.nan, self.nfev + used, 'polish')
        return self.callback is not None and bool(self.callback(self._polish_state))

    def polish(self):
        """Run the L-BFGS-B polish from the global best, then decide how the run goes on.

        Converged with a gain: restart around the polished best (if restarts remain) and
        keep the same share of what is left for a next polish; converged without one: the
        swarm gets the rest, no more polish (``PsoOptions.polish``). ``-> PsoState`` of its
        last step (the current best if it took none).
        """
        o, g = self.options, self.g
        self._polish_state = None
        px, pf, steps, used, ended, self._polish_note = _polish(
            self.objective, self.pbest[g].copy(), float(self.pbest_cost[g]), self.lower,
            self.upper, self.budget - self.nfev, o.polish_step * self.span, self._on_polish_step)
        state = self._polish_state
        if state is None:
            state = self._state(float(self.pbest_cost[g]), self.pbest[g], math.nan, self.nfev,
                                'polish')
        self.nfev += used
        self.n_polish += steps
        self.polish_nfev += used
        improved = pf < self.pbest_cost[g] - 1e-12 * abs(self.pbest_cost[g])
        if pf < self.pbest_cost[g]:
            self.x[g] = self.pbest[g] = px
            self.pbest_cost[g] = pf
        self._done = True
        if ended == 'callback':
            self.reason = 'callback'
            return state
        if ended != 'converged' or self.reason != 'max_iter':
            return state
        if improved:
            # Converged with budget left: back to the swarm, restarted around the polished
            # best if restarts remain, keeping the same share of what is left for the next
            # polish.
            self._reserve = int(round(o.polish * (self.budget - self.nfev)))
            if self._can_restart():
                self.restart()
        else:
            # No gain (e.g. the best sits on a jump of a feasibility-first cost, where finite
            # differences mean nothing): the swarm gets the rest of the budget, no more polish.
            self._reserve = 0
            self._polish_on = False
        self._done = not self.swarm_room
        return state

    # --- driving it -----------------------------------------------------------------------

    def __iter__(self):
        return self

    def __next__(self):
        """Advance by one swarm iteration or one polish phase: ``-> PsoState``."""
        if self._done:
            raise StopIteration
        if self.swarm_room:
            return self.step()
        if self.polish_due:
            return self.polish()
        self._done = True
        raise StopIteration

    def solve(self):
        """Run to the end: ``-> PsoResult``."""
        for _ in self:
            pass
        return self.result()

    def result(self):
        """Return the :class:`PsoResult` so far (final once the iteration has ended)."""
        fun = float(self.pbest_cost[self.g])
        message = _MESSAGES[self.reason]
        if self._polish_note is not None and self.reason != 'callback':
            message += f'; then polish: {self._polish_note}'
        success = math.isfinite(fun) and self.reason != 'callback'
        if not math.isfinite(fun):
            message += '; no finite cost was found'
        return PsoResult(x=_readonly(self.pbest[self.g]), fun=fun, nit=len(self.history) - 1,
                         nfev=self.nfev, reason=self.reason, history=_readonly(self.history),
                         inertia_history=_readonly(self.inertia_history),
                         n_restarts=self.n_restarts, success=success, message=message,
                         n_polish=self.n_polish, polish_nfev=self.polish_nfev)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return None


def minimize(objective, lower, upper, rng, options=PsoOptions(), x0=None, callback=None):
    """Minimise ``objective`` over the box ``[lower, upper]`` with particle swarm optimisation.

    Parameters
    ----------
    objective : callable
        Vectorised cost ``(m, n_dims) -> (m,)``; called with ``m = n_particles`` rows, except
        on a restart (``m = n_particles - 1``) and in the polish (``m = n_dims + 1``). It
        receives a copy it may modify. Non-finite costs count as +inf (never chosen as best).
    lower, upper : array_like, (n_dims,)
        Finite box bounds, ``lower < upper`` in every dim. Every evaluated position lies in
        the closed box.
    rng : numpy.random.Generator
        The only source of randomness: the same seed and inputs give a bit-identical result.
    options : PsoOptions
    x0 : array_like, (n_dims,) or (k, n_dims), optional
        Seed positions (inside the box, k <= n_particles) replacing the first k particles
        of the uniform random initial swarm.
    callback : callable, optional
        ``callback(state: PsoState)`` once per iteration; a true return value stops the run
        (reason ``'callback'``). Exceptions (e.g. KeyboardInterrupt) propagate; the last
        snapshot's ``best_x`` / ``best_cost`` are the best so far.

    Returns
    -------
    PsoResult
        ``PsoSolver(...).solve()``.
    """
    with PsoSolver(objective, lower, upper, rng, options, x0=x0, callback=callback) as solver:
        return solver.solve()


class _PolishEnd(Exception):
    """Raised inside the polish objective to end L-BFGS-B (budget spent or callback)."""


def _polish(objective, x0, f0, lower, upper, max_evals, h0, on_step):
    """Bounded L-BFGS-B from ``x0`` with batched forward differences.

    Every step evaluates ``x`` and ``x + h_i e_i`` (``n_dims + 1`` points) in one objective
    call. ``on_step(best_x, best_cost, evaluations so far)`` runs after each step; a true
    return ends the polish. ``-> (best x, best cost, steps, evaluations, ended, note)``:
    ``ended`` is 'converged' (L-BFGS-B stopped by itself), 'budget' or 'callback', ``note``
    says it in words. The best is over every point evaluated, so it is never worse than
    ``(x0, f0)``.
    """
    from scipy.optimize import minimize as _lbfgsb  # only the polish needs scipy

    d = x0.size
    best = {'x': x0.copy(), 'f': float(f0), 'nfev': 0, 'steps': 0}
    # Fixed pattern of offsets: +h_i inwards (-h_i where +h_i would leave the box).
    eye = np.eye(d)

    def fun_grad(x):
        if best['nfev'] + d + 1 > max_evals:
            raise _PolishEnd('budget')
        x = np.clip(x, lower, upper)
        h = np.where(x + h0 > upper, -h0, h0)
        pts = x[None, :] + np.vstack((np.zeros(d), eye * h))
        pts = np.clip(pts, lower, upper)
        cost = _evaluate(objective, pts)
        best['nfev'] += d + 1
        best['steps'] += 1
        i = int(np.argmin(cost))
        if cost[i] < best['f']:
            best['x'], best['f'] = pts[i].copy(), float(cost[i])
        if on_step(best['x'], best['f'], best['nfev']):
            raise _PolishEnd('callback')
        if not math.isfinite(cost[0]):
            # Outside the finite region: a huge value makes L-BFGS-B's line search back off.
            return 1e300, np.zeros(d)
        grad = (cost[1:] - cost[0]) / (pts[1:] - x).diagonal()
        grad[~np.isfinite(grad)] = 0.0
        return float(cost[0]), grad

    if max_evals < d + 1:
        return best['x'], best['f'], 0, 0, 'budget', 'no budget left'
    try:
        res = _lbfgsb(fun_grad, x0, jac=True, method='L-BFGS-B',
                      bounds=list(zip(lower, upper)),
                      options={'maxfun': max_evals, 'maxiter': max_evals, 'ftol': 0.0,
                               'gtol': 0.0, 'maxls': 8})
        ended, note = 'converged', f'L-BFGS-B ended ({res.message})'
    except _PolishEnd as end:
        ended = str(end)
        note = 'budget spent' if ended == 'budget' else 'callback'
    return best['x'], best['f'], best['steps'], best['nfev'], ended, note
