"""The fused figures kernel against the batch kernel's time series scored by core.metrics.

The reference is the general batch kernel (:func:`sim_plant.simulate.simulate_batch`, held to
the per-step PlantStepper by test_simulate) with the figures computed from its series by
:mod:`damper_control.core.metrics` (held to ISO 2631 and closed forms by their tests): the
objective's figures of 100 random particles must agree with it within 1e-10 relative, for
both models, all three curve forms, with and without constraints.
"""

import dataclasses
import os
import subprocess
import sys

import numpy as np
import pytest

from damper_control.core import curves, laws
from damper_control.optim import objective as ob
from sim_plant import fused

REL = 1e-10


@pytest.fixture(scope='module', params=['quarter_car', 'truck'])
def evaluators(request):
    model = request.param
    duration = 8.0 if model == 'quarter_car' else 9.0
    return {form: ob.build_evaluator(ob.CurveProblem(model=model, form=form, duration=duration,
                                                     road_seeds=(4,)))
            for form in curves.FORMS}


def _random_designs(ev, n, seed):
    lo, hi = ev.bounds
    return np.random.default_rng(seed).uniform(lo, hi, (n, lo.size))


def _reference(ev, packed, size=25):
    parts = [ev.evaluate_packed_series(packed[i:i + size])
             for i in range(0, packed.shape[0], size)]
    return ob.Figures.concat(parts)


def _rel(a, b):
    return np.max(np.abs(a - b) / np.abs(b))


@pytest.mark.parametrize('form', curves.FORMS)
@pytest.mark.slow
def test_100_random_particles_agree_with_the_series_kernel(evaluators, form):
    ev = evaluators[form]
    packed = ev.pack(_random_designs(ev, 100, seed=len(form)))
    new, ref = ev.evaluate_packed(packed), _reference(ev, packed)
    for name in ('comfort', 'travel_rms', 'tyre_load_rms'):
        assert _rel(getattr(new, name), getattr(ref, name)) < REL, name
    # Constraints binding for about half of the particles: the feasibility-first costs.
    cons = ob.Constraints(max_travel_rms=float(np.median(ref.travel_rms)),
                          max_tyre_load_rms=float(np.quantile(ref.tyre_load_rms, 0.7)))
    cost_new, cost_ref = cons.cost(new), cons.cost(ref)
    feasible = cost_ref < ob.INFEASIBLE_OFFSET
    assert 10 < feasible.sum() < 90
    assert np.array_equal(feasible, cost_new < ob.INFEASIBLE_OFFSET)
    assert _rel(cost_new, cost_ref) < REL
    # The violation (value / limit - 1) loses the figures' relative precision near 0: hold
    # it to what the figures' agreement implies, REL of value / limit.
    viol_new, viol_ref = cons.violation(new), cons.violation(ref)
    assert np.all(np.abs(viol_new - viol_ref) < 2 * REL * (1.0 + viol_ref))


@pytest.mark.slow
def test_constant_dampers_agree_and_a_particle_ignores_its_chunk(evaluators):
    ev = evaluators['multipoint']
    c = np.linspace(ev.plant.c_min, ev.plant.c_max, 7)
    new = ev.evaluate_constants(c)
    packed = curves.pack_batch('multipoint', np.repeat(c[:, None], 8, axis=1), ev.velocities)
    ref = ev.evaluate_packed_series(packed)
    assert _rel(new.comfort, ref.comfort) < REL
    # Alone, in a chunk of one, or among others: the same bits (no lane shares arithmetic).
    n_drop = int(round(ev.problem.discard_s / ev.dt))
    runs = [fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, packed, n_drop,
                                n_chunks=k) for k in (1, 3, 7)]
    alone = fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, packed[4:5], n_drop)
    for r in runs[1:]:
        assert np.array_equal(r.axes, runs[0].axes)
        assert np.array_equal(r.tyre_load, runs[0].tyre_load)
    assert np.array_equal(alone.deflection[0], runs[0].deflection[4])


@pytest.mark.parametrize('model,kind', [('quarter_car', '1111'), ('truck', 'modal_24_4_6_3')])
@pytest.mark.slow
def test_fast_paths_give_the_general_steps_bits(model, kind):
    ev = ob.build_evaluator(ob.CurveProblem(model=model, form='empirical', duration=7.0))
    assert ev.fused.fast_path == kind
    packed = ev.pack(_random_designs(ev, 12, seed=1))
    a, b = (fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, packed, 3000, fast_path=fp)
            for fp in (True, False))
    for name in ('axes', 'deflection', 'tyre_load'):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_bad_input_is_a_clear_error():
    ev = ob.build_evaluator(ob.CurveProblem(duration=5.0))
    with pytest.raises(ValueError, match='n_drop'):
        fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, ev.pack(ev.bounds[0]), 5000)
    with pytest.raises(ValueError, match='fused kernel runs only'):
        fused.figures_batch(ev.fused, ev.roads[0], laws.SKYHOOK, [[0.0]], 10)
    with pytest.raises(ValueError, match='axes'):
        fused.fused_model(ev.plant, ev.dt, 1000.0, axes=('roll',))
    with pytest.raises(ValueError, match='road_rows of this model'):
        fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, ev.pack(ev.bounds[0]), 10,
                            rows=ev.road_rows[0][1:])


def test_road_rows_kept_by_the_evaluator_give_the_same_bits(evaluators):
    # The evaluator forms each road's rows once; per call they are formed again.
    ev = evaluators['multipoint']
    assert ev.road_rows is not None and ev.road_rows.shape[0] == ev.roads.shape[0]
    packed = ev.pack(_random_designs(ev, 7, seed=3))
    kept = fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, packed, 500,
                               rows=ev.road_rows[0])
    fresh = fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, packed, 500)
    for name in ('axes', 'deflection', 'tyre_load'):
        assert np.array_equal(getattr(kept, name), getattr(fresh, name)), name
    # The rows of z without a road term (v_d, deflections) carry none.
    pl = ev.plant
    n, m, b = pl.n_states, pl.n_dampers, len(ev.fused.axes)
    rows = ev.road_rows[0]
    assert not rows[:, n:n + m].any()
    assert not rows[:, n + 2 * m + b:n + 3 * m + b].any()
    # Tyre rows: the road's share of the tyre load, D_tyre r0 (a closed form).
    assert np.array_equal(rows[:, n + 3 * m + b:], ev.roads[0][:-1] * pl.D_tyre)


def test_road_rows_follow_the_roads_when_they_are_replaced():
    # Derived from the roads: an evaluator made with other roads has their rows.
    ev = ob.build_evaluator(ob.CurveProblem(duration=4.0, road_seeds=(1, 2)))
    one = dataclasses.replace(ev, roads=ev.roads[1:2])
    assert one.road_rows.shape[0] == 1
    assert np.array_equal(one.road_rows[0], fused.road_rows(ev.fused, ev.roads[1]))
    assert not np.array_equal(one.road_rows[0], ev.road_rows[0])


_PLAIN = '''
import numpy as np, sys
from damper_control.core import laws
from damper_control.optim import objective as ob
from sim_plant import fused
model = sys.argv[1]
ev = ob.build_evaluator(ob.CurveProblem(model=model, duration=0.3, discard_s=0.1))
lo, hi = ev.bounds
packed = ev.pack(np.random.default_rng(3).uniform(lo, hi, (3, lo.size)))
for fp in (True, False):
    f = fused.figures_batch(ev.fused, ev.roads[0], laws.CURVE, packed, 100, fast_path=fp)
    print(repr(np.concatenate([f.axes.ravel(), f.deflection.ravel(), f.tyre_load.ravel()]
                              ).tolist()))
'''


@pytest.mark.parametrize('model', ['quarter_car', 'truck'])
@pytest.mark.slow
def test_plain_python_runs_the_same_source_to_the_same_bits(model):
    def run(jit):
        env = dict(os.environ, DAMPER_CONTROL_JIT=jit)
        out = subprocess.run([sys.executable, '-c', _PLAIN, model], env=env, check=True,
                             capture_output=True, text=True, timeout=600).stdout
        return out.splitlines()
    plain, jitted = run('0'), run('1')
    assert len(plain) == 2 and plain == jitted


def test_truck_modal_basis_reproduces_phi_and_the_state_basis_figures():
    ev = ob.build_evaluator(ob.CurveProblem(model='truck', duration=7.0))
    modal = ev.fused
    assert modal.basis is not None
    state = fused.fused_model(ev.plant, ev.dt, modal.c_ref, basis='state')
    # T diag-blocks T^-1 is the exact step matrix (an eigen-decomposition property).
    n = ev.plant.n_states
    j = np.arange(n)
    blk = np.zeros((n, n))
    blk[j, j] = modal.blocks[:, 0]
    blk[j, j ^ 1] = modal.blocks[:, 1]
    phi = state.mt[:n, :n].T
    rebuilt = modal.basis @ blk @ np.linalg.inv(modal.basis)
    assert np.max(np.abs(rebuilt - phi)) < 1e-12 * np.max(np.abs(phi))
    packed = ev.pack(_random_designs(ev, 6, seed=9))
    a, b = (fused.figures_batch(m, ev.roads[0], laws.CURVE, packed, 6000)
            for m in (modal, state))
    for name in ('axes', 'deflection', 'tyre_load'):
        assert _rel(getattr(a, name), getattr(b, name)) < REL, name
    with pytest.raises(ValueError, match='basis'):
        fused.fused_model(ev.plant, ev.dt, 1000.0, basis='eigen')
