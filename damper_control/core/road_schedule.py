"""A curve set scheduled on a controller's curve law by the road estimate (ROS-free).

What controller_node does with ``curve_set_file``: :class:`GuardSchedule` checks the set
against the law (mode curve, multipoint cells on one breakpoint set, limits within the
law's, one damper per plant damper), builds the
:class:`~damper_control.core.road_estimate.RoadScheduler` and hands its live packed blend to
the guard's law (:meth:`GuardSchedule.attach`: the guard evaluates the curve law on it, the
per-sample path is unchanged). Each answered sample comes back through
:meth:`GuardSchedule.observe`, each speed through :meth:`GuardSchedule.set_speed`.

What the estimator needs of the plant is plain data in config/, not the simulator:
``config/road_response/<model>.yaml`` holds the model's
:class:`~damper_control.core.road_estimate.ResponseTable` (variances per unit Gq on a
damping x speed grid), written by ``python -m damper_control.tools.road_response`` from
the model (sim_plant) and checked against it by a test; :func:`load_response_table` reads
it. The floats are written in their shortest exact form, so the table read is the table
computed, bit for bit, on the machine that wrote it.
"""

import math
import os

import numpy as np
import yaml

from damper_control.core import control_params, curves, damper_map, road_estimate
from damper_control.core.curve_set import check_schedulable, load_curve_set
from damper_control.core.curves import CurveError, read_node_params
from damper_control.core.fileio import atomic_write_text
from damper_control.core.paths import config_dir, config_path

RESPONSE_DIR = 'road_response'
_FIELDS = ('c', 'u', 'k_defl', 'k_vd')
# Another machine's BLAS/LAPACK kernel changes a computed table in its last bits (the
# frequency response goes through a linear solve): 1e-9 is far above that and far below
# what the estimate could notice (a 1e-9 relative change of Gq).
SAME_RTOL = 1e-9


def response_file(model):
    """Return the path of a model's response table under config/ (it may not exist)."""
    return config_dir() / RESPONSE_DIR / f'{model}.yaml'


def response_document(model, table, overrides=()):
    """Return the YAML text of a response table (floats in their shortest exact form).

    ``overrides``: the plant parameters it was made with beyond the model's (a payload),
    ``((name, value), ...)``, recorded in the file.
    """
    body = {'model': str(model), 'n_dampers': int(table.k_vd.shape[2])}
    if overrides:
        body['overrides'] = {str(k): float(v) for k, v in overrides}
    body.update({k: getattr(table, k).tolist() for k in _FIELDS})
    if table.cv2 is not None:
        body.update(block_s=float(table.block_s), cv2=table.cv2.tolist())
    head = (f'# The response of {model} to the ISO 8608 road per unit Gq, as\n'
            '# core/road_estimate.response_table computes it: c N s/m, u m/s, k_defl\n'
            '# m^2/m^3, k_vd (m/s)^2/m^3 as [c][u][damper]; cv2 [c][u] the scatter of a\n'
            '# block estimate of block_s s (block_clip). Generated, do not edit:\n'
            f'# python -m damper_control.tools.road_response --model {model}\n')
    return head + yaml.safe_dump({'road_response': body}, default_flow_style=None,
                                 sort_keys=False, width=99)


def write_response_table(path, model, table, overrides=()):
    """Write a response table whole or not at all (:func:`response_document`)."""
    atomic_write_text(path, response_document(model, table, overrides))


def response_path(name):
    """Return the path of a response file: '' or None the model's, else under config/."""
    if not name:
        return None
    return name if os.path.isabs(name) else config_dir() / name


def load_response_table(model, path=None):
    """Return a model's :class:`~road_estimate.ResponseTable` (config/road_response/).

    ValueError naming the file and the problem (missing, another model, bad shape).
    """
    path = response_file(model) if path is None else path
    try:
        with open(path, encoding='utf-8') as f:
            doc = yaml.safe_load(f)
        body = doc['road_response']
        if body.get('model') != model:
            raise ValueError(f'holds model {body.get("model")!r}, expected {model!r}')
        arrays = {k: np.array(body[k], dtype=np.float64) for k in _FIELDS}
        shape = (arrays['c'].size, arrays['u'].size, int(body['n_dampers']))
        for k in ('k_defl', 'k_vd'):
            if arrays[k].shape != shape:
                raise ValueError(f'{k}: shape {arrays[k].shape}, expected {shape}')
        block_s, cv2 = 0.0, None
        if 'cv2' in body:
            block_s, cv2 = float(body['block_s']), np.array(body['cv2'], dtype=np.float64)
        return road_estimate.ResponseTable(arrays['c'], arrays['u'], arrays['k_defl'],
                                           arrays['k_vd'], block_s=block_s, cv2=cv2)
    except OSError as exc:
        raise ValueError(f'{path}: {exc.strerror or exc} (write it with python -m '
                         f'damper_control.tools.road_response --model {model})') from None
    except (yaml.YAMLError, KeyError, TypeError, AttributeError, ValueError) as exc:
        raise ValueError(f'{path}: {exc}') from None


def same_table(a, b, rtol=SAME_RTOL):
    """Return True if two response tables agree: same grids and values within ``rtol``.

    The block scatter (cv2) counts where both have it: a table computed without it agrees
    with the same plant's that has it.
    """
    names = _FIELDS + (('cv2',) if a.cv2 is not None and b.cv2 is not None else ())
    if a.cv2 is not None and b.cv2 is not None and a.block_s != b.block_s:
        return False
    return all(getattr(a, k).shape == getattr(b, k).shape
               and np.allclose(getattr(a, k), getattr(b, k), rtol=rtol, atol=0.0)
               for k in names)


def prefer_shipped(model, table):
    """Return the shipped table of ``model`` if it agrees with ``table``, else ``table``.

    A run in one process computes its plant's table; the node reads the shipped one. Where
    they agree (the plant is the model's, to :data:`SAME_RTOL`) both use the shipped table,
    so that their commands agree bit for bit on any machine.
    """
    try:
        shipped = load_response_table(model)
    except ValueError:
        return table
    return shipped if same_table(shipped, table) else table


def model_sample_time(model):
    """Return the sample time dt (s) of config/<model>.yaml (``plant_node.dt``)."""
    try:
        dt = float(read_node_params(config_path(f'{model}.yaml'), 'plant_node')['dt'])
    except (FileNotFoundError, CurveError, KeyError, TypeError, ValueError):
        raise ValueError(f'model: no sample time for {model!r} (config/{model}.yaml, '
                         'plant_node.dt)') from None
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f'config/{model}.yaml: dt must be > 0, got {dt}')
    return dt


def schedule_params():
    """Return the :class:`~road_estimate.ScheduleParams` of config/controller.yaml."""
    return road_estimate.ScheduleParams.from_params(
        dict(control_params.default_values()['road_schedule']))


class GuardSchedule:
    """A curve set scheduled on a guard's curve law (see the module docstring).

    ``cset`` a :class:`~damper_control.core.curve_set.CurveSet`, ``law`` the node's
    :class:`~damper_control.core.control_params.ControlLaw`, ``table`` the model's
    response table, ``dt`` s, ``params`` ScheduleParams, ``speed_mps`` the speed used until
    a measured one arrives (m/s; 0: none, the set's default cell), ``valve`` the law's
    :class:`~damper_control.core.damper_map.ValveCommand` or None. ValueError naming the
    problem, prefixed with ``name`` (the file).
    """

    def __init__(self, cset, law, table, dt, params, speed_mps=0.0, name='curve set',
                 valve=None):
        if law.mode != 'curve':
            raise ValueError(f'{name}: a curve set needs mode curve, not {law.mode}')
        check_schedulable(cset, name)
        if not cset.coefficient_blend:
            raise ValueError(f'{name}: the node schedules multipoint cells on one breakpoint '
                             'set only')
        if cset.c_min < law.c_min or cset.c_max > law.c_max:
            raise ValueError(f'{name}: limits [{cset.c_min}, {cset.c_max}] outside '
                             f'[{law.c_min}, {law.c_max}]')
        n_plant = table.k_vd.shape[2]
        if n_plant != len(law.dampers):
            raise ValueError(f'{name}: the model has {n_plant} dampers, the node '
                             f'{len(law.dampers)}')
        m = len(law.dampers)
        # With a damper map the estimate allows for the force of the map at the valve's
        # lagged current (params.valve_*), not the coefficient commanded.
        damper = None if valve is None else damper_map.ActingDamper(
            valve.map, damper_map.ValveParams(params.valve_time_constant,
                                              int(params.valve_delay)), m, dt)
        self.scheduler = road_estimate.RoadScheduler(cset, table, m, dt, params,
                                                     damper=damper)
        self.name = name
        self.speed_mps = float(speed_mps)
        self.speed_seen = False  # a measured speed arrived: the parameter is no longer used

    @classmethod
    def from_file(cls, path, law, model, speed_kmh=0.0, response_file='', valve=None):
        """Load ``path`` (a curve-set file) for ``law`` on ``model``'s response table.

        ``response_file``: a table made for this vehicle (a payload; under config/ or
        absolute), '' for the model's. ``valve``: the node's
        :class:`~damper_control.core.damper_map.ValveCommand` (a damper map) or None.
        ValueError ``curve_set_file: <reason>`` (the file,
        the set, the model's files) or ``road_response_file: <reason>``.
        """
        try:
            cset = load_curve_set(path)
            curves.check_model(cset.provenance, model, path)  # not another model's set
            if law.mode != 'curve':  # before the model's files: the plainer reason first
                raise ValueError(f'{path}: a curve set needs mode curve, not {law.mode}')
        except (ValueError, OSError) as exc:
            raise ValueError(f'curve_set_file: {exc}') from None
        try:
            table = load_response_table(model, response_path(response_file))
        except ValueError as exc:
            raise ValueError(f'road_response_file: {exc}') from None
        try:
            return cls(cset, law, table, model_sample_time(model), schedule_params(),
                       float(speed_kmh) / 3.6, name=str(path), valve=valve)
        except (ValueError, OSError) as exc:
            raise ValueError(f'curve_set_file: {exc}') from None

    def describe(self, speed_topic):
        """One line of what runs: the set file, its cells and fallback rule, the speed source."""
        speed = self.speed_mps * 3.6
        return (f'{self.name}: {self.scheduler.describe()}; speed from {speed_topic}, until '
                'then ' + (f'speed_kmh {speed:g}' if speed else 'none'))

    def attach(self, law):
        """Make ``law`` evaluate the live blend (its packed parameters are the blend's)."""
        law.params = self.scheduler.packed

    def set_speed(self, stamp_ns, speed_mps):
        """Take a measured speed (m/s) stamped ``stamp_ns`` (ns, sensor time)."""
        self.speed_seen = True
        # Seconds as observe computes a sample's (ns * 1e-9): the same float for one stamp.
        self.scheduler.set_speed(stamp_ns * 1e-9, float(speed_mps))

    def observe(self, stamp_ns, position, v_d, out):
        """Take one answered sample: deflection, v_d and the commands sent ``(m,)``."""
        road = self.scheduler
        t = stamp_ns * 1e-9
        if not self.speed_seen:
            road.set_speed(t, self.speed_mps)
        road.observe(t, position, v_d, out)

    def status(self):
        """Diagnostics values (str -> str): road_class, road_gq, road_switches, road_fallback.

        Also road_cell (the cell the blend aims at), curve_set (the file), road_q (the
        continuous scheduling variable, class units), road_events (events kept out of the
        estimate), road_jolts (jolts found by the v_d increments, each kept out with its
        hold unless the hold ends as the road) and
        ``road_fault.<cause>`` (bad speeds, counted).
        """
        road = self.scheduler
        out = {'road_class': road.grade, 'road_gq': f'{road.gq:.6g}',
               'road_switches': str(road.switches), 'road_fallback': road.fallback,
               'road_cell': road.cell, 'curve_set': self.name}
        if road.continuous:
            out['road_q'] = f'{road.q:.4g}'
        out['road_events'] = str(road.estimator.events)
        out['road_jolts'] = str(road.estimator.jolts)
        out.update((f'road_fault.{k}', str(n)) for k, n in road.faults.items())
        return out
