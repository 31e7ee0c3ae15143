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
