"""The road scheduler of a curve set as controller_node runs it: one builder, node and replay.

:func:`node_scheduler` loads a curve-set file, checks it against the controller's law and
model (mode curve, multipoint cells on one breakpoint set, limits within the law's, the
set made for this model, the model's damper count) and returns the
:class:`~damper_control.core.road_estimate.RoadScheduler` with config/controller.yaml's
``road_schedule`` parameters. controller_node's configure and the open-loop replay of a
curve-set bag (tools/replay.py) both build it here, so a replay takes what the node took.
Imported only when a set is used (it loads the plant's model, and scipy with it).
"""

from damper_control.core import control_params, curves, road_estimate
from damper_control.core.curve_set import load_curve_set


def node_scheduler(path, law, model):
    """Return ``(scheduler, dt)`` of the curve set ``path`` for ``law`` on ``model``.

    ``law``: the controller's :class:`~damper_control.core.guard.ControlLaw` (mode, limits,
    dampers). ValueError naming the file for a set the controller cannot schedule.
    """
    from sim_plant.models import load_plant
    cset = load_curve_set(path)
    curves.check_model(cset.provenance, model, path)
    if law.mode != 'curve':
        raise ValueError(f'{path}: a curve set needs mode curve, not {law.mode}')
    if not cset.coefficient_blend:
        raise ValueError(f'{path}: the node schedules multipoint cells on one breakpoint '
                         'set only')
    if cset.c_min < law.c_min or cset.c_max > law.c_max:
        raise ValueError(f'{path}: limits [{cset.c_min}, {cset.c_max}] outside '
                         f'[{law.c_min}, {law.c_max}]')
    plant, dt = load_plant(model)
    if plant.n_dampers != len(law.dampers):
        raise ValueError(f'{path}: the model has {plant.n_dampers} dampers, the node '
                         f'{len(law.dampers)}')
    params = road_estimate.ScheduleParams.from_params(
        dict(control_params.default_values()['road_schedule']))
    return road_estimate.RoadScheduler(cset, road_estimate.response_table(plant),
                                       len(law.dampers), dt, params), dt
