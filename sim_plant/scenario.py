"""A run's description: :class:`Scenario`, checked whole, and what it makes (no ROS here).

A :class:`Scenario` names the model, road, strategy and timing; :func:`load_scenario_plant`
loads and checks it against its model, :func:`strategy_law` gives its control law and
:func:`reference_for` the reference damping every transport uses, :func:`sensor_noise` and
:func:`vehicle_speed` its sensor noise and speed; its road is
:func:`sim_plant.road.build_road`. A curve-set scenario's schedule loads here too
(:func:`load_schedule`). Running it is above: ``damper_control.tools.inproc`` in this
process, ``damper_control.ros.transport`` over DDS.

The fields are the one mirror of a run: their metadata says which node takes each
(:meth:`Scenario.to_params` / :meth:`Scenario.from_params`, the plant_node parameters and
their descriptors, :func:`plant_param_specs`) and what a bag's provenance keeps
(:func:`provenance`). A new field is one edit here (plus its docs): test/plant/
test_scenario_mirror.py holds the mirror to the fields.
"""

from dataclasses import dataclass, field, fields, replace
import json
import math
import numbers
import os
from typing import Optional

import numpy as np

from damper_control.core import curves, laws, lq as lq_law
from damper_control.core.curve_set import check_schedulable, is_curve_set_file, load_curve_set
from damper_control.core.curves import read_node_params
from damper_control.core.faults import FaultError, parse_fault
from damper_control.core.paths import config_path
from sim_plant import road as roads
from sim_plant.models import load_plant, MODELS, read_plant_params

STRATEGIES = ('passive', 'passive_min', 'passive_max', 'skyhook', 'add', 'sh_add',
              'groundhook', 'curve', 'clipped_lq')


class ScenarioError(ValueError):
    """A scenario value out of range, of a wrong type, or in a combination that does nothing.

    ``field`` is the :class:`Scenario` field (the plant_node parameter of the same name); the
    message names it as the option of the command-line tools as well.
    """

    def __init__(self, field, message):
        super().__init__(f'{option_name(field)}: {message}')
        self.field = field


def _file_name(field, value):
    """Return a file-name field as str; :class:`ScenarioError` unless a non-empty path."""
    if not isinstance(value, (str, os.PathLike)) or not os.fspath(value):
        raise ScenarioError(field, f'{value!r}: expected a file name')
    return os.fspath(value)


def _override_pairs(overrides):
    """Return plant overrides as ``((dotted name, float), ...)``; ScenarioError if bad."""
    try:
        pairs = tuple((str(k), float(v)) for k, v in overrides)
    except (TypeError, ValueError):
        raise ScenarioError('plant_overrides', 'expected (dotted name, number) pairs, got '
                            f'{overrides!r}') from None
    for key, value in pairs:
        if not math.isfinite(value):
            raise ScenarioError('plant_overrides', f'{key}={value!r}: expected a finite '
                                'number')
    return pairs


def _fault_texts(faults):
    """Return a faults list in its canonical texts (None if empty); ScenarioError if bad."""
    if isinstance(faults, str):
        raise ScenarioError('faults', f'{faults!r}: expected a list of faults')
    try:
        texts = tuple(parse_fault(f).text() for f in faults if f != '')
    except (FaultError, TypeError) as exc:
        raise ScenarioError('faults', str(exc)) from None
    return texts or None


def option_name(field):
    """Name a scenario field as the tools' option and the node's parameter: ``'--dt (dt)'``."""
    flag = '--set' if field == 'plant_overrides' else '--' + field.replace('_', '-')
    return f'{flag} ({field})'


@dataclass(frozen=True)
class Range:
    """The accepted closed interval of a numeric scenario field (and its unit)."""

    lo: float
    hi: float
    unit: str = ''
    integer: bool = False

    def check(self, field, value):
        """Return ``value`` as float (int for integer fields) or raise :class:`ScenarioError`."""
        unit = f' {self.unit}' if self.unit else ''
        fmt = 'd' if self.integer else 'g'
        want = (f'expected {"an integer" if self.integer else "a number"} in '
                f'[{self.lo:{fmt}}, {self.hi:{fmt}}]{unit}')
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or (
                self.integer and not isinstance(value, numbers.Integral)):
            raise ScenarioError(field, f'{value!r}: {want}')
        value = math.trunc(value) if self.integer else float(value)  # trunc: int of an Integral
        if not self.lo <= value <= self.hi:  # also refuses NaN
            raise ScenarioError(field, f'{value!r}{unit}: {want}')
        return value


# The one table of ranges: Scenario checks it, plant_node's parameter descriptors carry it.
# The upper limits keep a run finite and physical; combinations (duration against dt, the
# sweep against the Nyquist frequency of dt, the memory a run needs) are checked once the
# model's dt is known (check_scenario).
RANGES = {
    'speed_kmh': Range(0.1, 500.0, 'km/h'),
    'duration': Range(0.01, 1.0e6, 's'),
    'seed': Range(0, 2 ** 31 - 1, integer=True),
    'dt': Range(1.0e-5, 0.01, 's'),
    'sweep_amplitude': Range(1.0e-6, 1.0, 'm'),
    'sweep_f_start': Range(0.001, 1.0e3, 'Hz'),
    'sweep_f_end': Range(0.001, 1.0e3, 'Hz'),
    'passive_c': Range(0.0, 1.0e6, 'N s/m'),
}
ROADS = ('iso', 'sweep')
# The share of this machine's memory one run may plan to use (the rest: the OS, the bag).
MEMORY_SHARE = 0.5


# Which node takes a Scenario field as a parameter of its own.
PLANT = 'plant_node'
CONTROLLER = 'controller_node'


def _run_field(default, doc='', *, node=PLANT, unset=None, constraints='', path=False,
               provenance_if_set=False):
    """Declare a :class:`Scenario` field with how it travels (its metadata).

    ``node``: the node that takes it as a parameter (:data:`PLANT`: plant_node, declared
    from here by :func:`plant_param_specs`; :data:`CONTROLLER`: controller_node, through
    :func:`strategy_law`). ``doc``: the parameter's description (with its unit);
    ``unset``: the parameter value that stands for None; ``constraints``: the free text of
    its descriptor (a range comes from :data:`RANGES`); ``path``: a file name, passed on
    absolute; ``provenance_if_set``: kept in a bag's provenance only when not None.
    """
    return field(default=default, metadata={
        'node': node, 'doc': doc, 'unset': unset, 'constraints': constraints, 'path': path,
        'provenance_if_set': provenance_if_set})


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run. SI units except speed_kmh; road 'sweep' uses the sweep_* fields.

    Every field is checked on construction (types and :data:`RANGES`, raising
    :class:`ScenarioError`); :func:`check_scenario` checks what needs the model as well.
    ``passive_c`` is for strategy passive only and ``curve`` for strategy curve only: given
    with another strategy they would do nothing, and are refused. ``plant_config``: a plant
    parameter file in place of config/<model>.yaml (e.g. config/quarter_car_vehicle.yaml,
    a vehicle configuration); None the model's own.
    """

    model: str = _run_field('quarter_car', 'vehicle model: config/<model>.yaml')
    # The controller's: they reach controller_node as mode, passive_c and curve parameters
    # (strategy_law), not as parameters of their own.
    strategy: str = _run_field('curve', node=CONTROLLER)
    passive_c: Optional[float] = _run_field(None, node=CONTROLLER)
    curve: Optional[str] = _run_field(None, node=CONTROLLER)
    road: str = _run_field('iso', 'road: iso (ISO 8608 random) or sweep (sine sweep)',
                           constraints='iso or sweep')
    road_grade: str = _run_field('D', 'ISO 8608 road class', constraints='A..H')
    speed_kmh: float = _run_field(50.0, 'vehicle speed, km/h')
    duration: float = _run_field(50.0, 'simulated time, s')
    seed: int = _run_field(1, 'road and noise seed')
    # 0 is not a step: it means the model's config value.
    dt: Optional[float] = _run_field(None, 'time step, s (0: the model config value)',
                                     unset=0.0)
    sweep_amplitude: float = _run_field(0.01, 'sine sweep amplitude, m')
    sweep_f_start: float = _run_field(0.5, 'sine sweep start frequency, Hz')
    sweep_f_end: float = _run_field(20.0, 'sine sweep end frequency, Hz (below 1 / (2 dt))')
    # An empty list has no type in a parameter file: [''] means none.
    plant_overrides: tuple = _run_field(
        (), 'SECTION.NAME=NUMBER overrides of config/<model>.yaml (run_scenario --set)',
        unset=('',))
    route: Optional[str] = _run_field(
        None, 'route file (road class and speed per segment; sets road, speed and '
        "duration), '' for none", unset='', path=True)
    # Joined later: left out of the provenance when unset, so that the bags of the ideal
    # configuration keep their bytes (a new field should do the same).
    plant_config: Optional[str] = _run_field(
        None, 'plant parameter file in place of config/<model>.yaml, e.g. '
        'config/quarter_car_vehicle.yaml (run_scenario --plant-config); with a damper map '
        'the plant takes damper_current (A)', unset='', path=True, provenance_if_set=True)
    # None (in the provenance only when set): plant values must lie within core/physical.py's
    # plausible ranges; True: outside them they are run, each with a warning.
    allow_implausible: Optional[bool] = _run_field(
        None, 'accept plant values outside what vehicles have (docs/models.md; impossible '
        'ones are always refused)', unset=False, provenance_if_set=True)
    # Sensor faults as text, KIND[:DAMPER]@START+DURATION (core/faults.py; run_scenario
    # --fault); None for none, and then left out of the provenance (old bags keep bytes).
    faults: Optional[tuple] = _run_field(
        None, "sensor faults KIND[:DAMPER]@START+DURATION (run_scenario --fault); [''] none",
        unset=('',), provenance_if_set=True)
    # The controller's too: the clipped-LQ law file of strategy clipped_lq (run_scenario
    # --lq-file; None: config/controller.yaml's lq_file), to controller_node as lq_file.
    lq_file: Optional[str] = _run_field(None, node=CONTROLLER, path=True,
                                        provenance_if_set=True)

    def __post_init__(self):
        def choice(name, options):
            value = getattr(self, name)
            if not isinstance(value, str) or value not in options:
                raise ScenarioError(name, f'{value!r}: expected one of {list(options)}')
        choice('model', tuple(MODELS))
        choice('strategy', STRATEGIES)
        choice('road', ROADS)
        try:
            roads.gq(self.road_grade)
        except ValueError as exc:
            raise ScenarioError('road_grade', str(exc)) from None
        for name, rng in RANGES.items():
            value = getattr(self, name)
            if value is not None or name not in ('dt', 'passive_c'):
                object.__setattr__(self, name, rng.check(name, value))
        self._check_strategy_fields()
        if self.road == 'sweep' and not self.sweep_f_start < self.sweep_f_end:
            raise ScenarioError('sweep_f_end', f'{self.sweep_f_end!r} Hz: must be above '
                                f'sweep_f_start {self.sweep_f_start!r} Hz')
        object.__setattr__(self, 'plant_overrides', _override_pairs(self.plant_overrides))
        if self.plant_config is not None:
            object.__setattr__(self, 'plant_config', _file_name('plant_config', self.plant_config))
        if self.faults is not None:
            object.__setattr__(self, 'faults', _fault_texts(self.faults))
        if self.route is not None:
            try:
                spec = roads.load_route(_file_name('route', self.route))
            except ValueError as exc:
                raise ScenarioError('route', str(exc)) from None
            for k, seg in enumerate(spec.segments):  # named as the route's, not --speed-kmh
                try:
                    RANGES['speed_kmh'].check('speed_kmh', seg.speed_kmh)
                except ScenarioError as exc:
                    why = str(exc).split(': ', 1)[1]  # without the option's name
                    raise ScenarioError('route', f'{self.route}: segment {k + 1}: speed_kmh '
                                        f'{why}') from None
            # A route sets the road: its duration, first class and speed (for the reports).
            first = spec.segments[0]
            object.__setattr__(self, 'route', os.fspath(self.route))
            object.__setattr__(self, 'road', 'iso')
            object.__setattr__(self, 'duration', spec.duration)
            object.__setattr__(self, 'road_grade', first.grade)
            object.__setattr__(self, 'speed_kmh', first.speed_kmh)

    def _check_strategy_fields(self):
        # passive_c, curve and lq_file belong to one strategy each: refused with another.
        if self.strategy == 'passive' and self.passive_c is None:
            raise ScenarioError('passive_c', 'strategy passive needs passive_c (N s/m)')
        for name, owner in (('passive_c', 'passive'), ('curve', 'curve'),
                            ('lq_file', 'clipped_lq')):
            if self.strategy != owner and getattr(self, name) is not None:
                raise ScenarioError(name, f'only used with strategy {owner}, not with '
                                    f'{self.strategy!r}')
        if self.curve is not None:
            _file_name('curve', self.curve)
        if self.lq_file is not None:
            object.__setattr__(self, 'lq_file', _file_name('lq_file', self.lq_file))

    @property
    def route_spec(self):
        """The :class:`sim_plant.road.Route` of the route file (None without a route)."""
        return None if self.route is None else roads.load_route(self.route)

    @property
    def speed(self):
        """Vehicle speed in m/s."""
        return self.speed_kmh / 3.6

    def with_defaults(self, plant_dt):
        """Return a copy with dt filled from the model config where it was not given."""
        return self if self.dt is not None else replace(self, dt=plant_dt)

    def to_params(self):
        """Return the plant_node parameters of this scenario: ``{name: parameter value}``.

        One entry per field of node :data:`PLANT`, in field order: None as the field's
        ``unset`` value, numbers as float (int for an integer range), file names absolute,
        plant_overrides as ``SECTION.NAME=VALUE`` strings (read back by
        :func:`parse_overrides`). The controller's fields travel through
        :func:`strategy_law`; :meth:`from_params` is the inverse.
        """
        out = {}
        for f in plant_fields():
            value, meta = getattr(self, f.name), f.metadata
            if f.name == 'plant_overrides':
                value = list(format_overrides(value)) or list(meta['unset'])
            elif f.name == 'faults':
                value = list(value or meta['unset'])
            elif value is None:
                value = meta['unset']
            elif meta['path']:
                value = os.path.abspath(value)
            elif f.name in RANGES:
                value = int(value) if RANGES[f.name].integer else float(value)
            out[f.name] = value
        return out

    @classmethod
    def from_params(cls, params, **given):
        """Return the scenario of plant_node parameters (:meth:`to_params`'s inverse).

        ``params``: a mapping with every :data:`PLANT` field (other keys are ignored);
        ``given``: the controller's fields, if any. Raises :class:`ScenarioError`.
        """
        kw = {}
        for f in plant_fields():
            value = params[f.name]
            if f.name == 'plant_overrides':
                value = parse_overrides(item for item in value if item)
            elif f.name == 'faults':
                value = tuple(item for item in value if item) or None
            elif value == f.metadata['unset']:
                value = None
            kw[f.name] = value
        return cls(**kw, **given)


def plant_fields():
    """Return the :class:`Scenario` fields plant_node takes as parameters (field order)."""
    return tuple(f for f in fields(Scenario) if f.metadata['node'] == PLANT)


def plant_param_specs():
    """Return plant_node's scenario parameters: ``((name, default, description, opts), ...)``.

    ``default``: the default scenario's :meth:`Scenario.to_params` value; ``opts``: the
    descriptor's range (``lo``, ``hi``: :data:`RANGES`, ``lo`` down to the unset value,
    e.g. dt 0) and ``constraints``.
    """
    defaults = Scenario().to_params()
    out = []
    for f in plant_fields():
        opts = {'constraints': f.metadata['constraints']} if f.metadata['constraints'] else {}
        rng = RANGES.get(f.name)
        if rng is not None:
            kind = int if rng.integer else float
            lo = rng.lo if f.metadata['unset'] is None else min(rng.lo, f.metadata['unset'])
            opts.update(lo=kind(lo), hi=kind(rng.hi))
        out.append((f.name, defaults[f.name], f.metadata['doc'], opts))
    return tuple(out)


def format_overrides(pairs):
    """Write ``(name, number)`` pairs as ``SECTION.NAME=VALUE`` items (:func:`parse_overrides`).

    ``repr`` of the float: read back, the same number bit for bit.
    """
    return tuple(f'{k}={v!r}' for k, v in pairs)


def parse_overrides(items):
    """Parse ``SECTION.NAME=VALUE`` items: ``-> ((name, float), ...)`` (ScenarioError).

    The one reader of plant overrides: run_scenario's ``--set`` and plant_node's
    ``plant_overrides`` parameter (:meth:`Scenario.to_params` writes them so).
    """
    out = []
    for item in items:
        key, sep, value = str(item).partition('=')
        if not sep or not key.strip():
            raise ScenarioError('plant_overrides', f'{item!r} is not SECTION.NAME=NUMBER')
        try:
            out.append((key.strip(), float(value)))
        except ValueError:
            raise ScenarioError('plant_overrides', f'{item!r}: {value!r} is not a '
                                'number') from None
    return tuple(out)


def default_curve_path(model, grade='D'):
    """Return the shipped curve of a model: ``config/curves/<model>_<grade>.yaml``."""
    return config_path('curves', f'{model}_{str(grade).upper()}.yaml')


def controller_defaults():
    """Return the controller_node parameters of config/controller.yaml."""
    return read_node_params(config_path('controller.yaml'), 'controller_node')


def memory_budget():
    """Return the bytes a run may plan to use: :data:`MEMORY_SHARE` of the physical memory."""
    try:
        total = os.sysconf('SC_PHYS_PAGES') * os.sysconf('SC_PAGE_SIZE')
    except (AttributeError, OSError, ValueError):
        total = 8 * 2 ** 30
    return MEMORY_SHARE * total


def run_bytes(plant, n_steps, n_particles=1, n_roads=1):
    """Estimate the peak memory of simulating ``n_particles`` over ``n_roads`` roads, bytes.

    The batch kernel keeps x and x' (n states) and command and applied damping (m) of every
    particle and sample; the figures and the bag derive as much again. The roads (r tracks)
    and the sensor noise (2 m) are kept whole.
    """
    n, m = plant.n_states, plant.n_dampers
    per_step = 2 * n_particles * (2 * n + 2 * m) + n_roads * plant.n_road + 8 * m + 3
    return 8.0 * (n_steps + 1) * per_step


def size_error(need, budget):
    """Describe a size past the memory budget: ``'needs ~X GiB, more than Y GiB (half ...)'``."""
    return (f'needs ~{need / 2 ** 30:.3g} GiB of memory, more than the '
            f'{budget / 2 ** 30:.3g} GiB a run may use here ({MEMORY_SHARE:.0%} of the RAM)')


def n_steps_of(scn):
    """Return the number of samples of a scenario with dt filled: ``round(duration / dt)``."""
    return int(round(scn.duration / scn.dt))


def check_scenario(scn, plant):
    """Check what needs the model (dt filled): raise :class:`ScenarioError` or return ``scn``.

    At least one sample; a sweep below the Nyquist frequency 1 / (2 dt); a passive damping
    coefficient within the damper's [c_min, c_max] (never clamped without a word); a run
    that fits in memory (:func:`run_bytes` against :func:`memory_budget`).
    """
    n_steps = n_steps_of(scn)
    if n_steps < 1:
        raise ScenarioError('duration', f'{scn.duration!r} s: shorter than one step (dt '
                            f'{scn.dt!r} s)')
    nyquist = 0.5 / scn.dt
    if scn.road == 'sweep' and not scn.sweep_f_end < nyquist:
        raise ScenarioError('sweep_f_end', f'{scn.sweep_f_end!r} Hz: must be below the '
                            f'Nyquist frequency {nyquist:g} Hz of dt {scn.dt!r} s')
    if scn.strategy == 'passive' and not plant.c_min <= scn.passive_c <= plant.c_max:
        raise ScenarioError('passive_c', f'{scn.passive_c!r} N s/m: outside the damper of '
                            f'{scn.model}, [{plant.c_min:g}, {plant.c_max:g}] N s/m (use '
                            'strategy passive_min or passive_max for its limits)')
    need, budget = run_bytes(plant, n_steps), memory_budget()
    if need > budget:
        raise ScenarioError('duration', f'{scn.duration!r} s at dt {scn.dt!r} s '
                            f'({n_steps} samples) {size_error(need, budget)}')
    return scn


def load_scenario_plant(scn):
    """Return ``(plant, scenario with dt filled)`` for a scenario, checked whole.

    Raises :class:`ScenarioError` (see :func:`check_scenario`; a bad plant override or
    plant config names its option); every transport calls this before it starts anything.
    """
    if not isinstance(scn, Scenario):
        raise TypeError(f'expected a Scenario, got {type(scn).__name__}')
    try:
        plant, dt = load_plant(scn.model, path=scn.plant_config,
                               overrides=dict(scn.plant_overrides),
                               allow_implausible=bool(scn.allow_implausible))
    except (ValueError, OSError) as exc:
        if scn.plant_overrides:
            raise ScenarioError('plant_overrides', str(exc)) from None
        if scn.plant_config is not None:
            raise ScenarioError('plant_config', str(exc)) from None
        raise
    scn = scn.with_defaults(dt)
    return plant, check_scenario(scn, plant)


def plant_config_model(path):
    """Return the model a plant config file names (its ``model`` parameter)."""
    return str(read_plant_params(os.fspath(path)).get('model', 'quarter_car'))


def strategy_law(scn, plant):
    """Return the law of a scenario: ``-> (law_code, params (n_p,), description dict)``."""
    if scn.strategy in ('passive', 'passive_min', 'passive_max'):
        # check_scenario refused a passive_c outside [c_min, c_max]: no clamp here.
        c = float({'passive_min': plant.c_min, 'passive_max': plant.c_max}.get(
            scn.strategy, scn.passive_c))
        return laws.PASSIVE, np.array([c]), {'mode': 'passive', 'passive_c': c}
    if scn.strategy == 'curve':
        path = scn.curve or default_curve_path(scn.model)
        curve, prov = curves.load_curve(path)
        curves.check_model(prov, scn.model, path)
        if curve.c_min < plant.c_min or curve.c_max > plant.c_max:
            raise ValueError(f'{path}: curve limits [{curve.c_min}, {curve.c_max}] exceed the '
                             f'damper of {scn.model} [{plant.c_min}, {plant.c_max}]')
        desc = {'mode': 'curve', 'curve_file': str(path), 'curve_id': curve.identity,
                'curve_form': curve.form}
        if prov.get('placeholder'):
            desc['curve_placeholder'] = 'true'
        # optimize_curve's marks of a result not to use as a controller's curve unawares.
        for key in ('complete', 'feasible'):
            if prov.get(key) is False:
                desc[f'curve_{key}'] = 'false'
        return laws.CURVE, np.array(curve.packed), desc
    if scn.strategy == 'clipped_lq':
        lq = load_lq(scn)
        return laws.CLIPPED_LQ, np.zeros(1), {'mode': 'clipped_lq', 'lq_file': lq.path,
                                              'lq_id': lq.identity}
    if scn.strategy == 'sh_add':
        alpha = float(controller_defaults()['sh_add_alpha'])
        return laws.SH_ADD, np.array([alpha]), {'mode': 'sh_add', 'sh_add_alpha': alpha}
    return laws.law_code(scn.strategy), np.zeros(1), {'mode': scn.strategy}


def load_lq(scn):
    """Return the clipped-LQ law file of a scenario (dt filled), checked for its plant.

    The file is the scenario's ``lq_file``, else config/controller.yaml's (what
    controller_node loads by default); it must
    be made for the scenario's model, plant parameters (its overrides included) and step
    dt (:func:`damper_control.core.lq.check_lq_file`), else :class:`ScenarioError`.
    """
    if scn.lq_file is not None:
        path = os.path.abspath(scn.lq_file)
    else:
        rel = controller_defaults()['lq_file']
        path = rel if os.path.isabs(rel) else str(config_path(*rel.split('/')))
    params = read_plant_params(os.fspath(scn.plant_config or config_path(f'{scn.model}.yaml')))
    values = dict(params.get(scn.model, {}), **params.get('road', {}))
    for key, value in scn.plant_overrides:
        section, _, name = key.partition('.')
        if section in (scn.model, 'road'):
            values[name] = value
    try:
        return lq_law.check_lq_file(lq_law.load_lq_file(path), scn.model, scn.dt, values)
    except ValueError as exc:
        raise ScenarioError('strategy', f'clipped_lq: {exc}') from None


def vehicle_speed(scn, n_steps):
    """Vehicle speed at every sample (m/s): ``-> (n_steps,)`` (the route's, else constant)."""
    if scn.route is None:
        return np.full(n_steps, scn.speed)
    route = scn.route_spec
    seg = route.segment_index(np.arange(n_steps) * scn.dt)
    return np.array([s.speed for s in route.segments])[seg]


def sensor_noise(scn, plant, n_steps):
    """Return ride-height sensor noise ``(n_steps, m)`` for velocity and position (zeros if off).

    Drawn from a generator seeded by (seed, 1) so that the road stays the same with or
    without noise: all the velocity noise first, then all the position noise.
    """
    return roads.NoiseParts(scn, plant, n_steps).window(0, n_steps)


def reference_for(plant, law, params):
    """c_ref (1, m) of the exact part: the passive value itself, else mid-range.

    Every transport must use the same value so that their series agree.
    """
    c = params[0] if law == laws.PASSIVE else 0.5 * (plant.c_min + plant.c_max)
    return np.full((1, plant.n_dampers), float(c))


def is_scheduled(scn):
    """Return True if a scenario runs a curve set (its curve file holds ``curve_set``)."""
    return scn.strategy == 'curve' and scn.curve is not None and is_curve_set_file(scn.curve)


def load_schedule(scn, plant):
    """Return the scenario's curve set, checked against the plant's damper range."""
    path = scn.curve or default_curve_path(scn.model)
    cset = check_schedulable(load_curve_set(path), str(path))
    curves.check_model(cset.provenance, scn.model, scn.curve)
    if cset.c_min < plant.c_min or cset.c_max > plant.c_max:
        raise ValueError(f'{scn.curve}: curve set limits [{cset.c_min}, {cset.c_max}] exceed '
                         f'the damper of {scn.model} [{plant.c_min}, {plant.c_max}]')
    return cset


def schedule_description(scn, cset, oracle=False):
    """Return the law description of a scheduled run before it runs (bag provenance)."""
    return {'mode': 'curve', 'curve_file': str(scn.curve), 'curve_set_id': cset.identity,
            'curve_set_grades': ''.join(cset.grades),
            'curve_set_speeds_kmh': cset.speeds_kmh.tolist(),
            'schedule': 'estimate' if oracle is False else 'oracle'}


# --------------------------------------------------------------- a bag's provenance

def provenance(scenario, description, plant, transport, pace=None):
    """Return the provenance strings of a run's bag (rosbag2 ``custom_data``), str -> str.

    The same keys for every transport: ``damper_control.scenario`` (the scenario's fields as
    JSON), ``.law`` (the law's description as JSON), ``.model``, ``.transport`` (``inproc``
    or ``ros``), ``.c_limits`` (JSON ``[c_min, c_max]``) and, over DDS, ``.pace``.
    Every field is kept; one marked ``provenance_if_set`` (``plant_config``: it joined the
    scenario later) only when not None, so that older bags keep their bytes.
    :func:`scenario_from_provenance` reads the scenario back.
    """
    data = {'damper_control.scenario': scenario_json(scenario),
            'damper_control.law': json.dumps(description, sort_keys=True),
            'damper_control.model': plant.name, 'damper_control.transport': transport,
            'damper_control.c_limits': json.dumps([float(plant.c_min), float(plant.c_max)])}
    if pace is not None:
        data['damper_control.pace'] = pace
    return data


def scenario_from_provenance(custom):
    """Return the scenario of a bag's provenance (``custom_data``; None: not simulated).

    Raises ValueError or TypeError if the recorded scenario is unusable.
    """
    raw = custom.get('damper_control.scenario')
    return None if raw is None else scenario_from_json(raw)


def scenario_json(scenario):
    """Return a scenario's fields as JSON (a bag's provenance, a node parameter).

    Every field is kept; one marked ``provenance_if_set`` only when not None.
    :func:`scenario_from_json` is the inverse.
    """
    kept = {f.name: getattr(scenario, f.name) for f in fields(scenario)
            if not (f.metadata['provenance_if_set'] and getattr(scenario, f.name) is None)}
    return json.dumps(kept, sort_keys=True)


def scenario_from_json(raw):
    """Return the scenario of :func:`scenario_json`'s text (ValueError, TypeError)."""
    kept = json.loads(raw)
    kept['plant_overrides'] = tuple(tuple(p) for p in kept.get('plant_overrides', ()))
    return Scenario(**kept)
