"""Tests of damper_control.optim.pso: closed forms, known optima, recorded evaluations."""

import dataclasses
import math

import numpy as np
import pytest

from damper_control.optim.pso import (
    ConstantInertia, ExponentialInertia, IMPROVED_OPTIONS, LinearInertia, minimize,
    PsoOptions, PsoResult, PsoSolver, PsoState,
)

D = 10


def sphere(x):
    """Sphere, (m, d) -> (m,); minimum 0 at the origin."""
    return np.sum(x ** 2, axis=1)


def rastrigin(x):
    """Rastrigin, (m, d) -> (m,); minimum 0 at the origin."""
    return 10.0 * x.shape[1] + np.sum(x ** 2 - 10.0 * np.cos(2.0 * np.pi * x), axis=1)


def rosenbrock(x):
    """Rosenbrock, (m, d) -> (m,); minimum 0 at (1, ..., 1)."""
    return np.sum(100.0 * (x[:, 1:] - x[:, :-1] ** 2) ** 2 + (1.0 - x[:, :-1]) ** 2, axis=1)


class Recorder:
    """Objective wrapper keeping a copy of every batch evaluated and its costs."""

    def __init__(self, func):
        self.func = func
        self.batches = []
        self.costs = []

    def __call__(self, x):
        """Evaluate and record, (m, d) -> (m,)."""
        self.batches.append(np.array(x, copy=True))
        c = np.asarray(self.func(x), dtype=float)
        self.costs.append(np.array(c, copy=True))
        return c

    @property
    def points(self):
        """All evaluated positions, (nfev, d)."""
        return np.concatenate(self.batches)


def box(half, d=D, centre=0.0):
    """Return (lower, upper) of a cube [centre - half, centre + half]^d."""
    return np.full(d, centre - half), np.full(d, centre + half)


# ---------------------------------------------------------------------------------------------
# Known optima.
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize('seed', [0, 1, 2, 3, 4])
def test_sphere_10d_improved_options_reach_origin(seed):
    # Table 4 budget (10 particles, 500 iterations, ~5000 evaluations) with our restarts.
    lo, hi = box(5.12)
    r = minimize(sphere, lo, hi, np.random.default_rng(seed), IMPROVED_OPTIONS)
    assert r.fun < 1e-8
    assert np.max(np.abs(r.x)) < 1e-3
    assert r.nfev < 5100


def test_sphere_10d_paper_options_reach_origin():
    # The paper's algorithm (no restarts), Table 4, seeds 0..9: all within 1e-5, at least 8
    # within 1e-8 (the swarm sometimes stagnates early; seed 0 ends at 3.5e-7).
    lo, hi = box(5.12)
    funs = [minimize(sphere, lo, hi, np.random.default_rng(s), PsoOptions()).fun
            for s in range(10)]
    assert max(funs) < 1e-5
    assert sum(f < 1e-8 for f in funs) >= 8


@pytest.mark.slow
def test_rastrigin_10d_reaches_global_minimum_with_larger_swarm():
    # Rastrigin needs more than Table 4: 50 particles, 2000 iterations, restarts on.
    # Seeds 0..9: at least 8 must reach the global minimum; the others must at least be in
    # a local minimum of value < 2.5 (one or two coordinates at +-1 give ~1 or ~2).
    lo, hi = box(5.12)
    opts = dataclasses.replace(IMPROVED_OPTIONS, n_particles=50, max_iter=2000)
    hits = 0
    for seed in range(10):
        r = minimize(rastrigin, lo, hi, np.random.default_rng(seed), opts)
        assert r.fun < 2.5
        hits += r.fun < 1e-4 and np.max(np.abs(r.x)) < 1e-2
    assert hits >= 8


@pytest.mark.parametrize('seed', [0, 1])
def test_rosenbrock_10d_reaches_valley_minimum_with_larger_budget(seed):
    # PSO crawls along the Rosenbrock valley: 40 particles, 5000 iterations, restarts on;
    # tolerance stated loosely as the flat valley allows: f < 0.01, max |x - 1| < 0.15.
    lo, hi = np.full(D, -5.0), np.full(D, 10.0)
    opts = dataclasses.replace(IMPROVED_OPTIONS, n_particles=40, max_iter=5000)
    r = minimize(rosenbrock, lo, hi, np.random.default_rng(seed), opts)
    assert r.fun < 0.01
    assert np.max(np.abs(r.x - 1.0)) < 0.15


# ---------------------------------------------------------------------------------------------
# Inertia schedules.
# ---------------------------------------------------------------------------------------------

def test_exponential_inertia_eq27_hand_values():
    w = ExponentialInertia(w_ini=0.9, w_des=0.4, T=25.0)
    # e^-4 = 0.0183156389, e^-3 = 0.0497870684, e^-1 = 0.3678794412 (tables).
    assert w(0) == pytest.approx(0.9 - 0.5 * 0.0183156389, abs=1e-9)       # 0.8908421806
    assert w(0) == pytest.approx(0.982 * 0.9 + 0.018 * 0.4, abs=3e-4)      # paper, rounded
    assert w(25) == pytest.approx(0.8751064658, abs=1e-9)
    assert w(75) == pytest.approx(0.7160602794, abs=1e-9)
    assert w(100) == pytest.approx(0.4, abs=1e-15)
    assert w(101) == 0.4
    assert w(500) == 0.4
    values = [w(t) for t in range(101)]
    assert all(a > b for a, b in zip(values, values[1:]))


def test_linear_and_constant_inertia_values():
    lin = LinearInertia(w_start=0.9, w_end=0.4, n_iter=500)
    assert lin(0) == pytest.approx(0.9)
    assert lin(250) == pytest.approx(0.65)
    assert lin(500) == pytest.approx(0.4)
    assert lin(800) == pytest.approx(0.4)
    assert ConstantInertia()(0) == ConstantInertia()(1000) == 0.7298


def test_inertia_history_follows_schedule_and_result_is_frozen():
    lo, hi = box(1.0, d=3)
    r = minimize(sphere, lo, hi, np.random.default_rng(0), PsoOptions(max_iter=30))
    assert r.inertia_history.shape == (30,)
    assert r.inertia_history[0] == pytest.approx(0.8908421806, abs=1e-9)
    assert r.inertia_history[25] == pytest.approx(0.8751064658, abs=1e-9)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.fun = 0.0
    with pytest.raises(ValueError):
        r.x[0] = 1.0
    assert isinstance(r, PsoResult)


def test_default_options_are_immutable_table4():
    a, b = PsoOptions(), PsoOptions()
    assert a == b and a.inertia == ExponentialInertia(0.9, 0.4, 25.0)
    assert (a.n_particles, a.c1, a.c2, a.max_iter) == (10, 2.0, 2.0, 500)
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.inertia.T = 10.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        a.c1 = 1.0


# ---------------------------------------------------------------------------------------------
# Bounds, bookkeeping, non-finite costs.
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize('boundary', ['clip', 'reflect', 'random'])
def test_every_evaluated_position_is_inside_the_box(boundary):
    # Optimum outside the box (at -3 in every dim) and fast particles press on the bounds.
    lo = np.array([-1.0, 0.0, 2.0, -2.0])
    hi = np.array([1.0, 0.5, 2.001, 10.0])
    rec = Recorder(lambda x: np.sum((x + 3.0) ** 2, axis=1))
    opts = PsoOptions(v_max_fraction=1.0, max_iter=60, boundary=boundary, restarts=3,
                      restart_stall_iter=10)
    r = minimize(rec, lo, hi, np.random.default_rng(3), opts)
    pts = rec.points
    assert pts.shape == (r.nfev, 4)
    assert np.all(pts >= lo) and np.all(pts <= hi)
    # The test is meaningful: positions reached the lower bound region hard.
    assert np.min(pts[:, 0]) < -0.99
    # The optimum on the box is the corner lo; 'clip' lands on it, the others approach it.
    np.testing.assert_allclose(r.x, lo, atol=1e-2 if boundary == 'clip' else 0.2)
    if boundary == 'clip':
        assert np.any(pts == lo)


def test_velocity_clamp_bounds_every_step():
    # v_max = 0.01 * 200 = 2 per dim; the box is far away from the minimum at 90 so the
    # clamp is active and no boundary is hit.
    lo, hi = box(100.0, d=3)
    rec = Recorder(lambda x: np.sum((x - 90.0) ** 2, axis=1))
    minimize(rec, lo, hi, np.random.default_rng(0), x0=np.full((10, 3), -90.0),
             options=PsoOptions(v_max_fraction=0.01, max_iter=30))
    steps = np.abs(np.diff(np.stack(rec.batches), axis=0))
    assert steps.max() <= 2.0 * (1 + 1e-12)
    assert steps.max() > 1.99


def test_nfev_history_and_best_match_recorded_evaluations():
    rec = Recorder(rastrigin)
    lo, hi = box(5.12, d=4)
    r = minimize(rec, lo, hi, np.random.default_rng(7), PsoOptions(max_iter=40, n_particles=6))
    assert r.nfev == sum(len(c) for c in rec.costs) == 6 * 41
    assert r.nit == 40 and r.history.shape == (41,)
    # history[k] = best cost over batches 0..k (one batch per iteration without restarts).
    running = np.minimum.accumulate([c.min() for c in rec.costs])
    np.testing.assert_array_equal(r.history, running)
    all_costs = np.concatenate(rec.costs)
    i = int(np.argmin(all_costs))
    assert r.fun == all_costs[i]
    np.testing.assert_array_equal(r.x, rec.points[i])
    assert r.reason == 'max_iter' and r.success


def test_non_finite_costs_are_never_chosen():
    def objective(x):
        c = sphere(x)
        c[x[:, 0] < 0.0] = np.nan      # the better half of the box is NaN
        c[x[:, 1] < 0.0] = -np.inf
        return c
    lo, hi = box(1.0, d=2)
    r = minimize(objective, lo, hi, np.random.default_rng(0), PsoOptions(max_iter=50))
    assert math.isfinite(r.fun)
    assert r.x[0] >= 0.0 and r.x[1] >= 0.0
    assert np.all(np.isfinite(r.history))

    r = minimize(lambda x: np.full(len(x), np.nan), lo, hi, np.random.default_rng(0),
                 PsoOptions(max_iter=5))
    assert r.fun == math.inf and not r.success
    assert 'no finite cost' in r.message


def test_x0_seeds_the_initial_swarm():
    lo, hi = box(5.0, d=3)
    x0 = np.array([[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])
    rec = Recorder(sphere)
    r = minimize(rec, lo, hi, np.random.default_rng(0), PsoOptions(max_iter=3), x0=x0)
    np.testing.assert_array_equal(rec.batches[0][:2], x0)
    assert r.history[0] == 0.0 and r.fun == 0.0
    np.testing.assert_array_equal(x0, [[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]])   # not mutated


# ---------------------------------------------------------------------------------------------
# End conditions.
# ---------------------------------------------------------------------------------------------

def test_end_condition_max_iter():
    lo, hi = box(1.0, d=2)
    r = minimize(sphere, lo, hi, np.random.default_rng(0), PsoOptions(max_iter=17))
    assert (r.reason, r.nit, r.nfev) == ('max_iter', 17, 10 * 18)
    r = minimize(sphere, lo, hi, np.random.default_rng(0), PsoOptions(max_iter=0))
    assert (r.reason, r.nit, r.nfev, r.history.shape) == ('max_iter', 0, 10, (1,))


def test_end_condition_stall_on_flat_objective():
    # A constant cost never improves: the stall window closes exactly after stall_iter.
    lo, hi = box(1.0, d=3)
    flat = lambda x: np.ones(len(x))  # noqa: E731
    r = minimize(flat, lo, hi, np.random.default_rng(0), PsoOptions(stall_iter=12))
    assert (r.reason, r.nit) == ('stall', 12)
    assert r.success and 'stall' in r.message


@pytest.mark.parametrize('offset, step, plateau_from, expected_nit', [
    (1.0, 1.0, 10, 15),       # 1, 0, -1, ..., -9 (negative costs), then flat
    (1.0, 1e-6, 10, 15),      # improves by 5e-6 relative per window until 10, then flat
    (1.0, 1e-12, 1000, 5),    # improves all the time, but by only 5e-12 relative per window
    (-1.0, 1e-12, 1000, 5),   # the same around -1: the tolerance is relative to |cost|
])
def test_stall_window_and_relative_tolerance(offset, step, plateau_from, expected_nit):
    # Every row of batch k costs offset - step * min(k, plateau_from) (batch 0 = initial
    # swarm); stall_iter = 5, stall_tol = 1e-9: the window closes 5 iterations after the
    # plateau starts.
    lo, hi = box(1.0, d=2)
    batch = iter(range(10 ** 6))

    def objective(x):
        return np.full(len(x), offset - step * min(next(batch), plateau_from))

    r = minimize(objective, lo, hi, np.random.default_rng(0),
                 PsoOptions(stall_iter=5, max_iter=100))
    assert (r.reason, r.nit) == ('stall', expected_nit)


def test_learning_factors_act_on_their_own_terms():
    # With w = 0 every particle starts at its personal best, so with c2 = 0 nothing moves;
    # with c1 = 0 only the particle holding the global best stays put.
    lo, hi = box(1.0, d=3)
    rec = Recorder(sphere)
    minimize(rec, lo, hi, np.random.default_rng(0),
             PsoOptions(c1=2.0, c2=0.0, inertia=ConstantInertia(0.0), max_iter=3))
    for b in rec.batches[1:]:
        np.testing.assert_array_equal(b, rec.batches[0])
    rec = Recorder(sphere)
    minimize(rec, lo, hi, np.random.default_rng(0),
             PsoOptions(c1=0.0, c2=2.0, inertia=ConstantInertia(0.0), max_iter=1))
    first, second = rec.batches
    g = int(np.argmin(sphere(first)))
    moved = np.any(first != second, axis=1)
    assert not moved[g] and moved.sum() == len(first) - 1
    # w = 1, c2 = 0, all particles start at the minimum: with c1 = 0 they fly straight on
    # (equal steps), with c1 = 2 the cognitive term pulls them back to their start.
    lo, hi = box(10.0, d=3)
    steps = {}
    for c1 in (0.0, 2.0):
        rec = Recorder(sphere)
        minimize(rec, lo, hi, np.random.default_rng(0), x0=np.zeros((10, 3)),
                 options=PsoOptions(c1=c1, c2=0.0, inertia=ConstantInertia(1.0), max_iter=2))
        b0, b1, b2 = rec.batches
        steps[c1] = (b1 - b0, b2 - b1)
    np.testing.assert_allclose(steps[0.0][1], steps[0.0][0], rtol=1e-12)
    assert np.all(np.abs(steps[2.0][1] - steps[2.0][0]) > 1e-6)


def test_stall_does_not_trigger_while_improving():
    # Cost falls by 1 each evaluation round, far more than stall_tol relative.
    lo, hi = box(1.0, d=2)
    counter = iter(range(10 ** 6))
    r = minimize(lambda x: np.full(len(x), 1e6 - next(counter)), lo, hi,
                 np.random.default_rng(0), PsoOptions(stall_iter=5, max_iter=40))
    assert r.reason == 'max_iter' and r.nit == 40


def test_end_condition_spread_checked_from_recorded_personal_bests():
    n = 8
    lo, hi = np.array([-2.0, -1.0, 0.0]), np.array([2.0, 3.0, 1.0])
    rec = Recorder(lambda x: np.sum((x - [0.5, 0.5, 0.5]) ** 2, axis=1))
    opts = PsoOptions(n_particles=n, spread_tol=1e-3, max_iter=2000)
    r = minimize(rec, lo, hi, np.random.default_rng(5), opts)
    assert r.reason == 'spread' and r.nit < 2000
    # Rebuild personal bests from the evaluations (batch k row i = particle i).
    pb, pc = rec.batches[0].copy(), rec.costs[0].copy()
    spreads = []
    for xb, cb in zip(rec.batches[1:], rec.costs[1:]):
        better = cb < pc
        pb[better], pc[better] = xb[better], cb[better]
        spreads.append(np.max((pb.max(axis=0) - pb.min(axis=0)) / (hi - lo)))
    assert spreads[-1] < 1e-3 <= min(spreads[:-1])
    np.testing.assert_allclose(r.x, [0.5, 0.5, 0.5], atol=1e-2)


def test_end_condition_callback_and_snapshot():
    states = []

    def cb(state):
        states.append(state)
        return state.iteration == 7

    lo, hi = box(1.0, d=2)
    r = minimize(sphere, lo, hi, np.random.default_rng(0), PsoOptions(), callback=cb)
    assert (r.reason, r.nit, len(states)) == ('callback', 7, 7)
    assert not r.success
    s = states[-1]
    assert isinstance(s, PsoState)
    assert (s.iteration, s.nfev) == (7, 80)
    assert s.best_cost == r.fun and np.array_equal(s.best_x, r.x)
    assert s.inertia == r.inertia_history[-1] and s.elapsed >= 0.0
    assert not s.best_x.flags.writeable


def test_keyboard_interrupt_propagates_and_best_so_far_is_in_last_snapshot():
    rec = Recorder(sphere)
    calls = iter(range(10 ** 6))

    def objective(x):
        if next(calls) == 20:
            raise KeyboardInterrupt
        return rec(x)

    states = []
    lo, hi = box(2.0, d=3)
    with pytest.raises(KeyboardInterrupt):
        minimize(objective, lo, hi, np.random.default_rng(1), PsoOptions(),
                 callback=states.append)
    last = states[-1]
    assert last.iteration == 19
    assert last.best_cost == np.concatenate(rec.costs).min()
    assert sphere(last.best_x[None, :])[0] == last.best_cost


def test_restarts_on_flat_objective():
    # Stalled swarm: every stall window triggers a restart until they run out, then stops.
    lo, hi = box(1.0, d=3)
    rec = Recorder(lambda x: np.ones(len(x)))
    opts = PsoOptions(stall_iter=5, restarts=2, restart_stall_iter=None)
    r = minimize(rec, lo, hi, np.random.default_rng(0), opts)
    assert (r.reason, r.nit, r.n_restarts) == ('stall', 15, 2)
    assert [len(b) for b in rec.batches].count(9) == 2
    assert r.nfev == 10 + 15 * 10 + 2 * 9


def test_improved_options_restart_but_keep_the_global_best():
    lo, hi = box(5.12)
    rec = Recorder(rastrigin)
    r = minimize(rec, lo, hi, np.random.default_rng(0), IMPROVED_OPTIONS)
    assert r.n_restarts >= 1
    assert np.all(np.diff(r.history) <= 0.0)
    assert r.fun == np.concatenate(rec.costs).min()


# ---------------------------------------------------------------------------------------------
# The polish (local search at the end of the budget).
# ---------------------------------------------------------------------------------------------

def shifted_quadratic(x):
    """Ill-conditioned quadratic, (m, 6) -> (m,); minimum 0 at (0.3, ..., 0.3), axes 1..1e4."""
    scale = 10.0 ** np.linspace(0.0, 4.0, x.shape[1])
    return np.sum(scale * (x - 0.3) ** 2, axis=1)


def test_polish_reaches_the_closed_form_minimum_that_the_swarm_alone_misses():
    lo, hi = box(2.0, d=6)
    # Condition number 1e4 in 6-D: L-BFGS-B needs some 40 steps of 7 points.
    swarm = dataclasses.replace(IMPROVED_OPTIONS, polish=0.0, max_iter=100)
    polished = dataclasses.replace(IMPROVED_OPTIONS, polish=0.5, max_iter=100)
    a = minimize(shifted_quadratic, lo, hi, np.random.default_rng(5), swarm)
    b = minimize(shifted_quadratic, lo, hi, np.random.default_rng(5), polished)
    assert a.fun > 1e-4
    assert b.fun < 1e-7 and np.max(np.abs(b.x - 0.3)) < 1e-3
    assert b.n_polish > 0 and b.polish_nfev == 7 * b.n_polish


def test_polish_keeps_the_evaluation_budget_and_the_box():
    # The minimum sits in the upper corner: the forward differences must step inwards.
    lo, hi = box(1.0, d=4)
    rec = Recorder(lambda x: -np.sum(x, axis=1))
    opts = dataclasses.replace(IMPROVED_OPTIONS, max_iter=50, polish=0.5)
    r = minimize(rec, lo, hi, np.random.default_rng(0), opts)
    pts = rec.points
    assert r.nfev == len(pts) <= 10 * 51
    assert np.all(pts >= lo) and np.all(pts <= hi)
    assert r.fun == pytest.approx(-4.0, abs=1e-9) and r.fun == np.concatenate(rec.costs).min()
    # Polish steps evaluate n_dims + 1 points (swarm batches 10, restarts 9); they are the
    # iterations with a NaN inertia.
    assert sum(len(b) == 5 for b in rec.batches) == r.n_polish > 0
    assert np.sum(np.isnan(r.inertia_history)) == r.n_polish
    assert r.history.shape == (r.nit + 1,) and np.all(np.diff(r.history) <= 0.0)


def test_polish_budget_counts_restarts_too():
    lo, hi = box(1.0, d=3)
    rec = Recorder(lambda x: np.ones(len(x)))
    opts = PsoOptions(max_iter=100, restarts=50, restart_stall_iter=5, polish=0.1)
    states = []
    r = minimize(rec, lo, hi, np.random.default_rng(0), opts, callback=states.append)
    assert r.n_restarts > 5
    assert r.nfev == len(rec.points) <= 10 * 101
    # The first swarm phase left the reserve (101 evaluations) for the polish.
    first = next(s for s in states if s.phase == 'polish')
    assert first.nfev - 4 <= 10 * 101 - 101


def test_polish_never_worse_and_callback_sees_its_steps():
    lo, hi = box(5.12)
    states = []
    opts = dataclasses.replace(IMPROVED_OPTIONS, max_iter=100, polish=0.2)
    r = minimize(rastrigin, lo, hi, np.random.default_rng(3), opts, callback=states.append)
    phases = [s.phase for s in states]
    first = phases.index('polish')
    assert set(phases[:first]) == {'swarm'} and set(phases[first:]) == {'polish'}
    assert r.fun <= states[first - 1].best_cost
    assert [s.iteration for s in states] == list(range(1, r.nit + 1))
    assert states[-1].nfev == r.nfev and math.isnan(states[-1].inertia)


def test_callback_can_stop_the_polish():
    lo, hi = box(2.0, d=6)
    opts = dataclasses.replace(IMPROVED_OPTIONS, max_iter=40, polish=0.5)
    r = minimize(shifted_quadratic, lo, hi, np.random.default_rng(0), opts,
                 callback=lambda s: s.phase == 'polish')
    assert (r.reason, r.n_polish, r.success) == ('callback', 1, False)


@pytest.mark.slow
def test_rosenbrock_10d_improved_options_reach_its_minima_at_table4_budget():
    # The swarm alone ends in the valley at f ~ 6 (bench_pso_schedules); the polish walks it
    # to the global minimum 0 at (1, ..., 1) or, from the wrong end of the valley, to the
    # known local minimum near (-1, 1, ..., 1) of value 3.98662 (10-D).
    lo, hi = np.full(D, -5.0), np.full(D, 10.0)
    hits = 0
    for seed in range(10):
        r = minimize(rosenbrock, lo, hi, np.random.default_rng(seed), IMPROVED_OPTIONS)
        assert r.nfev <= 10 * 501
        if r.fun < 1e-5:
            hits += 1
            assert np.max(np.abs(r.x - 1.0)) < 1e-2
        else:
            assert r.fun == pytest.approx(3.98662, abs=1e-4)
            assert r.x[0] == pytest.approx(-1.0, abs=0.01)
    assert hits >= 8


# ---------------------------------------------------------------------------------------------
# Determinism.
# ---------------------------------------------------------------------------------------------

def test_same_seed_bit_identical_different_seed_differs():
    lo, hi = box(5.12, d=5)
    opts = dataclasses.replace(IMPROVED_OPTIONS, max_iter=200, boundary='random')
    a = minimize(rastrigin, lo, hi, np.random.default_rng(42), opts)
    b = minimize(rastrigin, lo, hi, np.random.default_rng(42), opts)
    c = minimize(rastrigin, lo, hi, np.random.default_rng(43), opts)
    assert a.x.tobytes() == b.x.tobytes() and a.history.tobytes() == b.history.tobytes()
    assert (a.fun, a.nfev, a.nit, a.n_restarts) == (b.fun, b.nfev, b.nit, b.n_restarts)
    assert a.x.tobytes() != c.x.tobytes()


# ---------------------------------------------------------------------------------------------
# Bad inputs.
# ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize('lower, upper, match', [
    ([0.0, 1.0], [1.0, 1.0], 'lower must be < upper.*dims \\[1\\]'),
    ([0.0, 2.0], [1.0, 1.0], 'lower must be < upper'),
    ([0.0, 0.0], [1.0, 1.0, 1.0], 'upper shape'),
    ([[0.0, 0.0]], [[1.0, 1.0]], 'lower must have shape'),
    ([], [], 'lower must have shape'),
    ([0.0, np.nan], [1.0, 1.0], 'lower must be finite'),
    ([0.0, 0.0], [1.0, np.inf], 'upper must be finite'),
])
def test_bad_bounds(lower, upper, match):
    with pytest.raises(ValueError, match=match):
        minimize(sphere, lower, upper, np.random.default_rng(0))


@pytest.mark.parametrize('kwargs, match', [
    ({'n_particles': 0}, 'n_particles'),
    ({'n_particles': 2.5}, 'n_particles'),
    ({'n_particles': True}, 'n_particles'),
    ({'c1': -1.0}, 'c1'),
    ({'c2': np.nan}, 'c2'),
    ({'max_iter': -1}, 'max_iter'),
    ({'inertia': 0.7}, 'inertia'),
    ({'v_max_fraction': 0.0}, 'v_max_fraction'),
    ({'boundary': 'wrap'}, 'boundary'),
    ({'stall_iter': 0}, 'stall_iter'),
    ({'spread_tol': -1e-3}, 'spread_tol'),
    ({'restarts': -1}, 'restarts'),
    ({'polish': 1.0}, 'polish'),
    ({'polish': -0.1}, 'polish'),
    ({'polish_step': 0.0}, 'polish_step'),
])
def test_bad_options(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PsoOptions(**kwargs)


def test_bad_schedules_and_other_arguments():
    with pytest.raises(ValueError, match='ExponentialInertia.T'):
        ExponentialInertia(T=0.0)
    with pytest.raises(ValueError, match='LinearInertia.n_iter'):
        LinearInertia(n_iter=0)
    lo, hi = box(1.0, d=2)
    with pytest.raises(ValueError, match='rng must be a numpy.random.Generator'):
        minimize(sphere, lo, hi, np.random.RandomState(0))
    with pytest.raises(ValueError, match='x0 must have shape'):
        minimize(sphere, lo, hi, np.random.default_rng(0), x0=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match='x0 must lie within'):
        minimize(sphere, lo, hi, np.random.default_rng(0), x0=[0.0, 2.0])
    with pytest.raises(ValueError, match='x0 has 11 rows'):
        minimize(sphere, lo, hi, np.random.default_rng(0), x0=np.zeros((11, 2)))
    with pytest.raises(ValueError, match='objective must return shape'):
        minimize(lambda x: np.sum(x), lo, hi, np.random.default_rng(0))


def test_a_polish_without_gain_gives_the_rest_of_the_budget_back_to_the_swarm():
    # Feasibility first with a flat feasible part (x0 <= 0.2 costs 0, beyond 1e6 + x0):
    # nothing beats the best, L-BFGS-B gains nothing, and the swarm goes on without a
    # restart until the evaluation budget is spent.
    lo, hi = box(1.0, d=3)

    def jump(x):
        return np.where(x[:, 0] > 0.2, 1e6 + x[:, 0], 0.0)

    rec = Recorder(jump)
    opts = PsoOptions(max_iter=60, polish=0.2)
    r = minimize(rec, lo, hi, np.random.default_rng(1), opts)
    sizes = [len(b) for b in rec.batches]
    first = sizes.index(4)
    assert r.n_polish >= 1 and r.n_restarts == 0
    # After the polish: swarm batches of 10 only, up to the budget of 10 * 61 evaluations.
    tail = sizes[first + r.n_polish:]
    assert tail and set(tail) == {10}
    assert r.nfev == len(rec.points) <= 610 and r.nfev > 610 - 10
    assert r.fun == np.concatenate(rec.costs).min() < 1e6


# ---------------------------------------------------------------------------------------------
# The solver object: step by step, the same bits as minimize.
# ---------------------------------------------------------------------------------------------

def _states(recorded):
    """Return the fields of recorded PsoStates that do not depend on the clock."""
    return [(s.iteration, s.best_cost, s.best_x.tobytes(), np.float64(s.inertia).tobytes(),
             s.nfev, s.spread, s.n_restarts, s.phase) for s in recorded]


def _same_result(a, b):
    for k in ('fun', 'nit', 'nfev', 'reason', 'n_restarts', 'success', 'message', 'n_polish',
              'polish_nfev'):
        assert getattr(a, k) == getattr(b, k), k
    for k in ('x', 'history', 'inertia_history'):
        assert getattr(a, k).tobytes() == getattr(b, k).tobytes(), k


@pytest.mark.parametrize('func, options', [
    (sphere, dataclasses.replace(IMPROVED_OPTIONS, max_iter=120)),
    (rosenbrock, dataclasses.replace(IMPROVED_OPTIONS, max_iter=60, n_particles=6)),
    (rastrigin, PsoOptions(max_iter=80, restarts=4, restart_stall_iter=10)),
    (sphere, PsoOptions(max_iter=300, stall_iter=10, stall_tol=1e-3, polish=0.3)),
    (rosenbrock, PsoOptions(max_iter=40, boundary='random', v_max_fraction=0.8)),
])
def test_the_solver_driven_by_next_is_minimize_bit_for_bit(func, options):
    lo, hi = box(5.0, d=4)
    seen_min, seen_obj = [], []
    ref = minimize(func, lo, hi, np.random.default_rng(5), options, callback=seen_min.append)
    with PsoSolver(func, lo, hi, np.random.default_rng(5), options,
                   callback=seen_obj.append) as solver:
        returned = []
        for state in solver:
            returned.append(state)
        res = solver.result()
    _same_result(ref, res)
    assert _states(seen_obj) == _states(seen_min)
    # next() returns every swarm iteration's state and a polish phase's last step.
    swarm = [s for s in seen_obj if s.phase == 'swarm']
    assert _states([s for s in returned if s.phase == 'swarm']) == _states(swarm)
    assert ref.n_polish == 0 or returned[-1].phase == 'polish' or swarm[-1] is returned[-1]
    with pytest.raises(StopIteration):
        next(solver)


def test_step_is_one_swarm_iteration_and_a_manual_restart_keeps_the_best():
    lo, hi = box(3.0, d=3)
    options = PsoOptions(n_particles=8, max_iter=30)
    rec = Recorder(sphere)
    solver = PsoSolver(rec, lo, hi, np.random.default_rng(2), options)
    assert solver.nfev == 8 and len(rec.batches) == 1
    ref = minimize(sphere, lo, hi, np.random.default_rng(2), options)
    while solver.swarm_room:
        state = solver.step()
        assert state.nfev == solver.nfev == 8 * (state.iteration + 1)
        assert state.best_cost == float(np.min(np.concatenate(rec.costs)))
    with pytest.raises(StopIteration):
        solver.step()
    _same_result(ref, solver.result())
    assert solver.result().nit == 30 and not solver.polish_due

    # A restart re-draws the others inside the box and keeps the global best particle.
    solver = PsoSolver(rec, lo, hi, np.random.default_rng(2), options)
    for _ in range(5):
        solver.step()
    g, best, nfev = solver.g, solver.pbest[solver.g].copy(), solver.nfev
    before = solver.x.copy()
    solver.restart()
    assert solver.nfev == nfev + 7 and solver.n_restarts == 1
    assert np.array_equal(solver.x[g], before[g]) and np.array_equal(solver.pbest[g], best)
    others = np.arange(8) != g
    assert not np.any(np.all(solver.x[others] == before[others], axis=1))
    assert np.all((solver.x >= lo) & (solver.x <= hi))
    assert np.array_equal(solver.pbest[others], solver.x[others])


def test_polish_runs_the_local_search_from_the_best():
    # The swarm stops early (a spread tolerance) and polish() takes the sphere to ~0.
    lo, hi = box(2.0, d=3)
    options = PsoOptions(max_iter=50, polish=0.5)
    solver = PsoSolver(sphere, lo, hi, np.random.default_rng(9), options)
    while solver.swarm_room:
        solver.step()
    assert solver.polish_due
    f_swarm = solver.result().fun
    state = solver.polish()
    assert state.phase == 'polish' and solver.n_polish > 0
    assert solver.result().fun < 1e-3 * f_swarm and solver.nfev <= solver.budget
