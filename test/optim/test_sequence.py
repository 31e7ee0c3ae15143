"""The semi-active limit on a known road: adjoint, ordering of the limits, re-simulation.

The optimisation runs on a 20 s class D road at 50 km/h (20 000 commands): the ordering
test (sequence from two starts, the active optimum, the re-simulation) took 17 s at load
12 on the 2-core machine.
"""

import math

import numpy as np
import pytest

from damper_control.core import metrics
from damper_control.optim import sequence as sq
from sim_plant import road as roads, scenario, simulate
from sim_plant.models import load_plant

LAWS = ('passive_min', 'passive_max', 'skyhook', 'add', 'sh_add', 'groundhook', 'curve')


@pytest.fixture(scope='module')
def case():
    plant, dt = load_plant('quarter_car')
    road = roads.white_noise_road('D', 50 / 3.6, 20.0, dt, np.random.default_rng(5))
    prob = sq.make_problem(plant, dt, road, 3.0, 1.0)
    runs = {}
    for name in LAWS:
        law, params, _ = scenario.strategy_law(scenario.Scenario(strategy=name), plant)
        # The problem's reference damping (mid-range; a passive law's own run uses its c).
        runs[name] = simulate.simulate_batch(plant, dt, road, law, params[None, :],
                                             c_ref=np.full((1, 1), prob.c_ref))
    return plant, dt, road, prob, runs


def _kept_figures(prob, res):
    aw = metrics.weight(res.sprung_accel[0], 1 / prob.dt)[prob.keep]
    tr = res.deflection[0, :, 0][prob.keep]
    return math.sqrt(np.mean(aw ** 2)), math.sqrt(np.mean(tr ** 2))


def test_forward_is_the_simulator(case):
    _, _, _, prob, runs = case
    for name, res in runs.items():
        out = sq.evaluate(prob, res.command[0, :, 0])
        a_w, t = _kept_figures(prob, res)
        assert out.a_w == pytest.approx(a_w, rel=1e-10), name
        assert out.travel_rms == pytest.approx(t, rel=1e-10), name


def test_adjoint_gradient_matches_finite_differences(case):
    _, _, _, prob, runs = case
    c = runs['sh_add'].command[0, :, 0]
    _, g, _ = sq.semi_loss(prob, c, 0.02, 0.3, 10.0)
    for k in (3100, 9000, 15000):
        e = np.zeros_like(c)
        e[k] = 1.0
        fd = (sq.semi_loss(prob, c + e, 0.02, 0.3, 10.0)[0]
              - sq.semi_loss(prob, c - e, 0.02, 0.3, 10.0)[0]) / 2
        assert g[k] == pytest.approx(fd, rel=1e-4, abs=1e-14)
    d = np.random.default_rng(2).normal(size=c.size) * 100
    _, g, _ = sq.active_loss(prob, d, 0.02, 0.3, 10.0)
    for k in (3100, 9000, 15000):
        e = np.zeros_like(d)
        e[k] = 1.0
        fd = (sq.active_loss(prob, d + e, 0.02, 0.3, 10.0)[0]
              - sq.active_loss(prob, d - e, 0.02, 0.3, 10.0)[0]) / 2
        assert g[k] == pytest.approx(fd, rel=1e-5)


@pytest.mark.slow
def test_semi_active_limit_lies_between_the_active_optimum_and_every_law(case):
    plant, dt, road, prob, runs = case
    starts = {name: res.command[0, :, 0] for name, res in runs.items()}
    figs = {name: _kept_figures(prob, res) for name, res in runs.items()}
    limit_t = figs['sh_add'][1] * 1.2       # SH-ADD's travel and 20 % more
    best = sq.optimize_sequence(prob, starts, travel_limit=limit_t, maxiter=150, rounds=3,
                                n_best=2)
    assert best.outcome.travel_rms <= limit_t * 1.001
    for name, (a_w, t) in figs.items():
        if t <= limit_t:
            assert best.outcome.a_w <= a_w, name
    assert best.outcome.a_w < 0.95 * min(a for a, t in figs.values() if t <= limit_t)
    # Within the damper's range, dissipative.
    assert np.all(best.x >= plant.c_min) and np.all(best.x <= plant.c_max)
    force, v = sq.semi_active_force(prob, best.x)
    assert np.all(force * v >= 0)
    active = sq.active_optimum(prob, travel_limit=limit_t, maxiter=600, rounds=4)
    assert active.feasible
    assert active.outcome.a_w < best.outcome.a_w
    # The ordinary plant stepper, fed the optimised sequence, gives the same figures.
    st = simulate.PlantStepper(plant, dt, road)
    acc, defl = np.empty(prob.n_steps), np.empty(prob.n_steps)
    for k in range(prob.n_steps):
        s = st.sample()
        acc[k], defl[k] = s.zs_ddot[0], s.deflection[0]
        st.step(best.x[k:k + 1])
    aw = metrics.weight(acc, 1 / dt)[prob.keep]
    assert math.sqrt(np.mean(aw ** 2)) == pytest.approx(best.outcome.a_w, rel=1e-9)
    assert math.sqrt(np.mean(defl[prob.keep] ** 2)) == pytest.approx(
        best.outcome.travel_rms, rel=1e-9)


def test_bad_input(case):
    plant, dt, road, prob, runs = case
    with pytest.raises(sq.SequenceError, match='too short for the discard'):
        sq.make_problem(plant, dt, road[:3001], 3.0)
    with pytest.raises(sq.SequenceError, match='travel_limit'):
        sq.optimize_sequence(prob, {'c_min': runs['passive_min'].command[0, :, 0]},
                             travel_limit=-0.01)
    # 0.1 mm travel RMS: no damper in [c_min, c_max] holds it (c_max gives ~16 mm).
    with pytest.raises(sq.SequenceError, match='travel_limit 0.0001 m: infeasible'):
        sq.optimize_sequence(prob, {'c_max': runs['passive_max'].command[0, :, 0]},
                             travel_limit=1e-4, maxiter=20, rounds=2)
