"""The shipped curve sets: their cells keep the design limit, the fallback is never softer.

Each cell is evaluated again on its own training roads through the reference path (the
time series of :func:`sim_plant.simulate.simulate_batch` scored by core.metrics, not the
fused kernel the optimizer used): its travel RMS must lie within the design limit of its
provenance, which lies below the set's working-space limit. The fallback cell (the set's
default class at its default speed) is run on the roughest class at every speed of the
grid: it must travel no more than that class's own cell at that speed, so that no
fallback softens below what the limit needs.
"""

import numpy as np
import pytest

from damper_control.core.curve_set import load_curve_set
from damper_control.core.paths import config_path
from damper_control.optim import objective as ob

MODELS = ('quarter_car', 'truck')


def _evaluator(model, prov, grade, speed):
    problem = ob.CurveProblem(model=model, road_grade=grade, speed_kmh=float(speed),
                              duration=float(prov['duration_s']),
                              road_seeds=tuple(prov['road_seeds']),
                              discard_s=float(prov['discard_s']))
    return ob.build_evaluator(problem)


@pytest.mark.parametrize('model', MODELS)
@pytest.mark.slow
def test_roughest_cells_keep_their_design_limit_on_their_training_roads(model):
    cset = load_curve_set(str(config_path('curves', f'{model}_set.yaml')))
    limit = cset.constraint['max_travel_rms']
    rough = cset.grades[-1]
    for speed in cset.speeds_kmh:
        prov = cset.cell_provenance[f'{rough}_{speed:g}']
        design = prov['design_max_travel_rms']
        assert design < limit and prov['travel_margin_z'] == 2.0
        ev = _evaluator(model, prov, rough, speed)
        fig = ev.evaluate_packed_series(np.asarray(cset.curve(rough, speed).packed)[None, :])
        # The series path sums in another order: agreement to ~1e-12 relative.
        assert fig.travel_rms[0] <= design * (1 + 1e-9)


@pytest.mark.parametrize('model', MODELS)
def test_the_fallback_cell_is_never_softer_than_the_roughest_class_needs(model):
    cset = load_curve_set(str(config_path('curves', f'{model}_set.yaml')))
    rough = cset.grades[-1]
    assert cset.default_grade == rough
    assert cset.default_speed_kmh == cset.speeds_kmh[-1]
    fallback = np.asarray(cset.curve(cset.default_grade, cset.default_speed_kmh).packed)
    for speed in cset.speeds_kmh:
        prov = cset.cell_provenance[f'{rough}_{speed:g}']
        ev = _evaluator(model, prov, rough, speed)
        own = np.asarray(cset.curve(rough, speed).packed)
        fig = ev.evaluate_packed(np.stack([fallback, own]))
        assert fig.travel_rms[0] <= fig.travel_rms[1] * (1 + 1e-9)


def _travel_windows(model, cset, q, speed, seeds, duration=23.0, discard=3.0):
    """Travel RMS (m, worst damper) of the set's blend at (q, speed) on fresh roads."""
    from damper_control.core import laws, metrics
    from sim_plant.road import build_road
    from sim_plant.scenario import load_scenario_plant, Scenario
    from sim_plant.simulate import simulate_batch
    k = int(np.floor(q + 0.5))
    packed = cset.blended_packed(cset.class_weights(q, speed))[None, :]
    out = []
    for seed in seeds:
        scn = Scenario(model=model, strategy='passive', passive_c=1000.0,
                       road_grade='ABCDEFGH'[k],
                       speed_kmh=float(speed), duration=duration, seed=seed)
        plant, filled = load_scenario_plant(scn)
        z = build_road(filled, plant) * 2.0 ** (q - k)  # a road of class coordinate q
        res = simulate_batch(plant, filled.dt, z, laws.CURVE, packed)
        lo = int(round(discard / filled.dt))
        out.append(float(np.max(metrics.rms(res.deflection[0, lo:], axis=0))))
    return np.array(out)


@pytest.mark.parametrize('model', MODELS)
@pytest.mark.slow
def test_the_travel_limit_holds_between_cells_as_at_the_cells(model):
    """Between the cells the blend travels no more than at the cells around it.

    On fresh roads (seeds 6700-6703, 20 s windows after 3 s) at the midpoints in class
    coordinate and speed between the grid's cells, the blend of the continuous schedule
    (what the oracle runs there) keeps the working-space limit in as many windows as the
    worst of the four cells around it, and its mean travel RMS is no larger than theirs:
    the limit the cells were designed for holds between them too.
    """
    cset = load_curve_set(str(config_path('curves', f'{model}_set.yaml')))
    limit = cset.constraint['max_travel_rms']
    seeds = range(6700, 6704)
    qs = [float(i) for i in range(1, len(cset.grades) + 1)]
    speeds = [float(s) for s in cset.speeds_kmh]
    cells = {(q, s): _travel_windows(model, cset, q, s, seeds) for q in qs for s in speeds}
    for q0, q1 in zip(qs, qs[1:]):
        for s0, s1 in zip(speeds, speeds[1:]):
            mid = _travel_windows(model, cset, 0.5 * (q0 + q1), 0.5 * (s0 + s1), seeds)
            around = [cells[(q, s)] for q in (q0, q1) for s in (s0, s1)]
            assert np.sum(mid <= limit) >= min(np.sum(c <= limit) for c in around)
            assert mid.mean() <= max(c.mean() for c in around)
