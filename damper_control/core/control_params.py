"""The controller's parameter model: defaults, the law, the guard's limits, the valve (ROS-free).

What a parameter set (name -> value, as the node declares it and config/controller.yaml
writes its defaults) becomes before a sample is served: :func:`default_values` (the YAML
defaults, the one place they are written down), :func:`build_law` (-> :class:`ControlLaw`:
mode, packed law parameters, hard limits, damper names), :meth:`GuardConfig.from_values`
(the limits and stage parameters of :class:`damper_control.core.guard.SampleGuard`) and
:func:`build_valve` (a damper map's valve command, or None). Each validates the whole set
and raises ValueError naming the parameter; the node's configure and its set-parameters
callback, and a replay of a recorded bag, build the same objects from the same values
(:func:`validate`: the law and the guard's config of a whole set, within the model's
damper, :func:`damper_limits`). :data:`PARAMETERS` is the node's declaration table: name,
default, description and range of every parameter.
"""

from dataclasses import dataclass
import math
import os

import numpy as np

from damper_control.core import curves, laws, lq as lq_law
from damper_control.core.dampers import check_damper_names
from damper_control.core.paths import config_path

NODE_NAME = 'controller_node'
MODES = tuple(laws.LAW_CODES)
CURVE_KEYS = ('curve.form', 'curve.velocities', 'curve.coefficients', 'curve.compression',
              'curve.rebound')
# The valve parameters of a damper map (build_valve; '' for damper_map: no currents).
VALVE_KEYS = ('damper_map', 'failsafe_current')
GUARD_KEYS = ('failsafe_c', 'max_velocity', 'max_deflection', 'max_accel', 'sensor_timeout',
              'watchdog_period', 'recovery_samples', 'substitute_time', 'latch_count',
              'latch_window', 'velocity_cutoff_hz', 'stuck_samples')


def default_values():
    """Return the controller defaults of config/controller.yaml (name -> value).

    The one place they are written down; ValueError naming what is wrong or missing.
    """
    path = config_path('controller.yaml')
    try:
        found = curves.read_node_params(path, NODE_NAME)
    except (FileNotFoundError, curves.CurveError) as exc:
        raise ValueError(f'the controller defaults (config/controller.yaml): {exc}') from None
    return found


# The declaration table: (name, default, description, options). A default written as
# 'yaml' comes from config/controller.yaml, 'curve' from the curve file; 'depth',
# 'sensor_depth' and 'priority_max' are the ROS layer's (the node resolves them). A lo of
# 'limits' is [c_min, c_max] (the range of passive_c and failsafe_c). Options: lo/hi (the
# range), read_only, dynamic (typing), constraints.
PARAMETERS = (
    ('mode', 'yaml', 'control law', {'constraints': 'one of ' + ', '.join(MODES)}),
    ('dampers', 'yaml', 'damper names, as in /suspension/ride_height (one command per name)',
     {'constraints': 'non-empty, unique, no "/"'}),
    ('model', 'yaml', 'vehicle model of config/<model>.yaml whose damper bounds c_min, c_max',
     {'read_only': True}),
    ('c_min', 'curve', 'hard lower limit of the damping coefficient, N s/m',
     {'read_only': True}),
    ('c_max', 'curve', 'hard upper limit of the damping coefficient, N s/m',
     {'read_only': True}),
    ('curve.form', 'curve', 'damping curve form',
     {'constraints': 'one of ' + ', '.join(curves.FORMS)}),
    ('curve.velocities', 'curve', 'multipoint breakpoints v_d, m/s, strictly increasing',
     {'dynamic': True}),
    ('curve.coefficients', 'curve', 'multipoint coefficients, N s/m, within [c_min, c_max]',
     {'dynamic': True}),
    ('curve.compression', 'curve', 'empirical/polynomial coefficients for v_d < 0 (4 values)',
     {'dynamic': True}),
    ('curve.rebound', 'curve', 'empirical/polynomial coefficients for v_d >= 0 (4 values)',
     {'dynamic': True}),
    ('passive_c', 'yaml', 'coefficient of mode passive, N s/m', {'lo': 'limits'}),
    ('failsafe_c', 'yaml', 'coefficient of the failsafe and latched stages, N s/m',
     {'lo': 'limits'}),
    ('damper_map', 'yaml', 'damper map file (config/dampers/*.yaml, under config/ or '
     "absolute): also publish valve currents on damper_current; '': coefficients only",
     {'read_only': True}),
    ('failsafe_current', 'yaml', 'valve current of the failsafe stage with a damper map, A '
     "(within the map's range; a medium-hard setting)",
     {'read_only': True, 'lo': 0.0, 'hi': 100.0}),
    ('sh_add_alpha', 'yaml', 'SH-ADD frequency selector alpha, rad/s',
     {'lo': 0.0, 'hi': 1.0e4}),
    ('lq_file', 'yaml', 'clipped-LQ law file of mode clipped_lq (gains and Kalman filter, '
     'damper_limit --write-lq-law; under config/ or absolute), made for the model and its '
     'sample rate', {'read_only': True}),
    ('velocity_cutoff_hz', 'yaml', 'corner frequency of the v_d estimator (used when '
     'velocity is absent), Hz', {'lo': 1.0, 'hi': 1.0e4}),
    ('max_velocity', 'yaml', 'plausible |v_d| and |body velocity|, m/s; beyond: invalid',
     {'lo': 0.001, 'hi': 1.0e3}),
    ('max_deflection', 'yaml', 'plausible |deflection| (ride_height position), m',
     {'lo': 0.001, 'hi': 1.0e2}),
    ('max_accel', 'yaml', 'plausible |sprung acceleration| (body_motion), m/s^2',
     {'lo': 0.01, 'hi': 1.0e5}),
    ('sensor_timeout', 'yaml', 'time without a valid sample before failsafe, s (node clock)',
     {'lo': 0.001, 'hi': 10.0}),
    ('watchdog_period', 'yaml', 'repetition of the watchdog failsafe command, s; at most '
     'sensor_timeout', {'lo': 0.0005, 'hi': 10.0}),
    ('recovery_samples', 'yaml', 'valid samples still answered with failsafe_c after a '
     'failsafe', {'lo': 0, 'hi': 1000000}),
    ('substitute_time', 'yaml', 'longest service of an invalid damper from its last valid '
     'values, s (sensor time; 0: no substitute stage); below sensor_timeout',
     {'lo': 0.0, 'hi': 10.0}),
    ('latch_count', 'yaml', 'failsafe entries of a damper within latch_window that latch it '
     '(0: never)', {'lo': 0, 'hi': 1000}),
    ('latch_window', 'yaml', 'window of latch_count, s (sensor time)',
     {'lo': 0.001, 'hi': 1.0e6}),
    ('stuck_samples', 'yaml', 'samples in a row with bit-identical raw position and velocity '
     'that make a damper invalid (stuck), while another damper moves (0: off)',
     {'lo': 0, 'hi': 1000000}),
    ('qos', 'sensor', 'subscription QoS: sensor (best effort) or reliable',
     {'read_only': True, 'constraints': 'sensor or reliable'}),
    ('qos_depth', 'depth', 'history depth of the reliable QoS (subscriptions '
     'and the command publisher)', {'read_only': True, 'lo': 1, 'hi': 100000}),
    ('sensor_depth', 'sensor_depth', 'history depth of the best-effort (sensor) '
     'subscriptions', {'read_only': True, 'lo': 1, 'hi': 100000}),
    ('wait_cmd_subscribers', 0, 'listen only once damping_cmd (with a map: damper_current) '
     'has this many subscribers',
     {'read_only': True, 'lo': 0, 'hi': 100}),
    ('autostart', 'yaml', 'configure and activate at start (false: wait for a lifecycle '
     'manager)', {'read_only': True}),
    ('failsafe_on_stop', 'yaml', 'on SIGINT/SIGTERM leave the active state with failsafe_c '
     'once (false: stop without a command, as a recorded run that must equal inproc)',
     {'read_only': True}),
    ('rt_priority', 'yaml', 'SCHED_FIFO priority of the process, applied at start (0: off)',
     {'read_only': True, 'lo': 0, 'hi': 'priority_max'}),
    ('curve_set_file', 'yaml', 'curve-set file scheduled by the online road estimate (mode '
     "curve, multipoint cells on one breakpoint set); '' for the curve.* parameters",
     {'read_only': True}),
    ('road_response_file', 'yaml', "the road estimate's plant response (config/road_response "
     "file, under config/ or absolute): one made for this vehicle's payload with python -m "
     "damper_control.tools.road_response --set ...; '': the model's", {'read_only': True}),
    ('speed_kmh', 'yaml', 'vehicle speed used until /vehicle/twist arrives, km/h (0: no '
     'speed, the default curve)', {'read_only': True, 'lo': 0.0, 'hi': 300.0}),
    ('rt_mlockall', 'yaml', 'lock current and future memory pages at start',
     {'read_only': True}),
    ('rt_cpus', 'yaml', "CPU set of the process at start: a CPU list like taskset's ('1', "
     "'0,2', '0-3'; '': all), an integer or an integer array",
     {'read_only': True, 'dynamic': True}),
)


def declaration(name, default, opts, defaults, from_curve, limits, outer=None):
    """Resolve one row of :data:`PARAMETERS` -> ``(default, options)`` to declare.

    ``defaults``: :func:`default_values`; ``from_curve``: the default curve's parameters
    (``curve.to_params()`` with c_min, c_max); ``limits``: the declared ``(c_min, c_max)``
    (None before c_max is declared); ``outer``: the values of the names the ROS layer
    resolves (``depth``, ``sensor_depth``, ``priority_max``). ValueError if the YAML
    defaults lack the parameter.
    """
    outer = outer or {}
    opts = {k: outer.get(v, v) if isinstance(v, str) else v for k, v in opts.items()}
    if default in outer:
        default = outer[default]
    elif default == 'yaml':
        if name not in defaults:
            raise ValueError(f'config/controller.yaml: {NODE_NAME}.ros__parameters lacks '
                             f'{name}')
        default = defaults[name]
        if isinstance(default, list):
            default = list(default)
    elif default == 'curve':
        default = from_curve.get(name.split('.', 1)[-1])
    if opts.get('lo') == 'limits':
        opts['lo'], opts['hi'] = limits
        default = float(min(max(float(default), limits[0]), limits[1]))
    elif isinstance(opts.get('lo'), float) and isinstance(default, int):
        default = float(default)
    return default, opts


def damper_limits(model):
    """Return the damper's own ``(c_min, c_max)`` of config/<model>.yaml (N s/m)."""
    if not (isinstance(model, str) and model.replace('_', '').isalnum()):
        raise ValueError(f'model: {model!r} is not a model name like quarter_car')
    try:
        section = curves.read_node_params(config_path(f'{model}.yaml'), 'plant_node')[model]
        return float(section['c_min']), float(section['c_max'])
    except (FileNotFoundError, curves.CurveError, KeyError, TypeError):
        raise ValueError(f'model: no damper limits for {model!r} (config/{model}.yaml, '
                         f'plant_node.{model}.c_min/c_max)') from None


# ------------------------------------------------------------------------- the law

class ControlLaw:
    """An immutable, validated law: mode, packed parameters, limits, damper names.

    Build with :func:`build_law`. ``code``/``params`` feed :func:`laws.commands`.
    """

    __slots__ = ('mode', 'code', 'params', 'c_min', 'c_max', 'dampers', 'curve',
                 'identity', 'needs_body', 'lq')

    def __init__(self, mode, params, c_min, c_max, dampers, curve=None, lq=None):
        self.mode = mode
        self.code = laws.law_code(mode)
        # A private writable copy: numba compiles one specialization per array flavour,
        # so every law hands laws.commands the same (C-contiguous, writable) kind.
        self.params = np.array(params, dtype=np.float64)
        self.c_min = float(c_min)
        self.c_max = float(c_max)
        self.dampers = tuple(dampers)
        self.curve = curve
        self.needs_body = laws.NEEDS_BODY[mode]
        # The clipped-LQ law file (core/lq.py) in mode clipped_lq, else None.
        self.lq = lq if mode == 'clipped_lq' else None
        if curve is not None and mode == 'curve':
            self.identity = f'{curve.form}:{curve.identity}'
        elif self.lq is not None:
            self.identity = f'clipped_lq:{self.lq.identity}'
        else:
            self.identity = mode


def _numbers(key, val):
    """Return a list of floats from any sequence of numbers (list, array.array, ndarray)."""
    if isinstance(val, (str, bytes)) or not hasattr(val, '__len__'):
        raise curves.CurveError(f'{key}: expected a list of numbers, got {val!r}')
    if any(isinstance(x, (bool, str, bytes, np.bool_)) or not isinstance(
            x, (int, float, np.integer, np.floating)) for x in val):
        raise curves.CurveError(f'{key}: expected numbers, got {list(val)!r}')
    return [float(x) for x in val]


def _curve_params(values):
    cur = {}
    for key in CURVE_KEYS:
        val = values.get(key)
        if val is not None:
            cur[key.split('.', 1)[1]] = val if key == 'curve.form' else _numbers(key, val)
    return {'c_min': values['c_min'], 'c_max': values['c_max'], 'curve': cur}


def build_law(values):
    """Validate a full parameter set (name -> value) and return its :class:`ControlLaw`.

    Raises ValueError (CurveError for the curve) naming the parameter and the problem.
    """
    mode = values.get('mode')
    if mode not in laws.LAW_CODES:
        raise ValueError(f'mode: {mode!r} is not one of {list(MODES)}')
    dampers = check_damper_names(values.get('dampers') or ())
    c_min, c_max = float(values['c_min']), float(values['c_max'])
    if not (0.0 <= c_min < c_max and math.isfinite(c_max)):
        raise ValueError(f'c_min, c_max: need 0 <= c_min < c_max, got {c_min}, {c_max}')
    # The curve is validated in every mode, so that switching back to curve cannot fail.
    curve = curves.curve_from_params(_curve_params(values))
    for key in ('passive_c', 'failsafe_c'):
        v = values.get(key)
        if v is None or not c_min <= float(v) <= c_max:
            raise ValueError(f'{key}: {v} outside the hard limits [{c_min}, {c_max}]')
    alpha = float(values.get('sh_add_alpha', 0.0))
    if not (math.isfinite(alpha) and alpha >= 0.0):
        raise ValueError(f'sh_add_alpha: expected a finite value >= 0, got {alpha}')
    lq = load_lq(values) if mode == 'clipped_lq' else None
    if mode == 'curve':
        params = curve.packed
    elif mode == 'passive':
        params = [float(values['passive_c'])]
    elif mode == 'sh_add':
        params = [alpha]
    else:
        params = [0.0]
    return ControlLaw(mode, params, c_min, c_max, dampers, curve, lq)


def load_lq(values):
    """Return the :class:`~damper_control.core.lq.LqFile` of ``lq_file``, checked for ``model``.

    The file (under config/ or absolute) must be made for the model of config/<model>.yaml:
    its plant parameters and its sample period dt (the model's sensor rate); ValueError
    naming ``lq_file`` and what differs otherwise.
    """
    from damper_control.core.paths import config_dir
    path = values.get('lq_file')
    if not path or not isinstance(path, str):
        raise ValueError('lq_file: mode clipped_lq needs a law file (e.g. '
                         "limit/quarter_car_clipped_lq_D.yaml), got ''")
    file = path if os.path.isabs(path) else os.path.join(config_dir(), path)
    model = values.get('model')
    try:
        dt, plant = lq_law.model_values(model)
        return lq_law.check_lq_file(lq_law.load_lq_file(file), model, dt, plant)
    except ValueError as exc:
        raise ValueError(f'lq_file: {exc}') from None


# ---------------------------------------------------------------------- the config

@dataclass(frozen=True)
class GuardConfig:
    """The guard's limits and stage parameters (SI units; see the module docstring).

    Build with :meth:`from_values` (defaults from config/controller.yaml).
    """

    failsafe_c: float        # N s/m, command of the failsafe and latched stages
    max_velocity: float      # m/s, plausible |v_d| and |body velocity|
    max_deflection: float    # m, plausible |deflection|
    max_accel: float         # m/s^2, plausible |sprung acceleration|
    sensor_timeout: float    # s (node clock) without a valid sample: watchdog failsafe
    watchdog_period: float   # s, repetition of the watchdog command (<= sensor_timeout)
    recovery_samples: int    # valid samples still answered failsafe_c after failsafe
    substitute_time: float   # s (sensor time), longest substitute service of a damper
    latch_count: int         # failsafe entries of a damper within latch_window: latched
    latch_window: float      # s (sensor time)
    velocity_cutoff_hz: float  # Hz, corner of the v_d estimator (position-only sensors)
    stuck_samples: int       # identical raw samples in a row that make a damper stuck (0: off)

    def __post_init__(self):
        """Check every field; ValueError naming the field."""
        for key in ('failsafe_c', 'max_velocity', 'max_deflection', 'max_accel',
                    'sensor_timeout', 'watchdog_period', 'latch_window',
                    'velocity_cutoff_hz'):
            _positive(key, getattr(self, key))
        _positive('substitute_time', self.substitute_time, zero=True)
        for key in ('recovery_samples', 'latch_count', 'stuck_samples'):
            n = getattr(self, key)
            if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
                raise ValueError(f'{key}: expected an integer >= 0, got {n!r}')
        if self.watchdog_period > self.sensor_timeout:
            raise ValueError(f'watchdog_period: {self.watchdog_period} s must not exceed '
                             f'sensor_timeout ({self.sensor_timeout} s)')
        if self.substitute_time >= self.sensor_timeout:
            raise ValueError(f'substitute_time: {self.substitute_time} s must be shorter '
                             f'than sensor_timeout ({self.sensor_timeout} s)')

    @classmethod
    def from_values(cls, values):
        """Build from a name -> value mapping; a missing value comes from the YAML defaults."""
        defaults = None
        kw = {}
        for key in GUARD_KEYS:
            v = values.get(key)
            if v is None:
                defaults = default_values() if defaults is None else defaults
                if key not in defaults:
                    raise ValueError(f'config/controller.yaml: {NODE_NAME}.ros__parameters '
                                     f'lacks {key}')
                v = defaults[key]
            kw[key] = v
        return cls(**kw)


def build_valve(values, limits=None):
    """Return the valve command of ``damper_map`` / ``failsafe_current`` (None without a map).

    ``limits``: the model's damper ``(c_min, c_max)``; a map that is not that damper's
    (:func:`damper_control.core.damper_map.check_reach`: another model's) is refused.

    ``damper_map``: a map file (:func:`damper_control.core.damper_map.load_map`), under
    config/ (e.g. ``dampers/quarter_car_cdc.yaml``) or absolute; '' or None: no map.
    ``failsafe_current`` (A) must lie in the map's valve range; missing, it comes from
    config/controller.yaml. ValueError naming the parameter otherwise.
    """
    from damper_control.core import damper_map
    from damper_control.core.paths import config_dir
    path = values.get('damper_map')
    if not path:
        return None
    fc = values.get('failsafe_current')
    if fc is None:
        fc = default_values().get('failsafe_current')
    file = path if os.path.isabs(path) else os.path.join(config_dir(), path)
    try:
        mp = damper_map.load_map(file)
        if limits is not None:
            c_min, c_max = limits
            damper_map.check_reach(mp, c_min, c_max, file)
    except (OSError, ValueError) as exc:
        raise ValueError(f'damper_map: {exc}') from None
    return damper_map.ValveCommand(mp, fc)


def _positive(key, v, zero=False):
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or \
            not (math.isfinite(v) and (v >= 0 if zero else v > 0)):
        raise ValueError(f'{key}: expected a finite value {">=" if zero else ">"} 0, '
                         f'got {v!r}')


def validate(values, limits):
    """Validate a full parameter set -> ``(law, config)``; ValueError naming the problem.

    ``limits``: the damper's own ``(c_min, c_max)`` (:func:`damper_limits` of the model).
    """
    law = build_law(values)
    lo, hi = limits
    if law.c_min < lo or law.c_max > hi:
        raise ValueError(f'c_min, c_max: [{law.c_min:g}, {law.c_max:g}] N s/m outside the '
                         f'{values.get("model")} damper\'s own [{lo:g}, {hi:g}] (config/'
                         f'{values.get("model")}.yaml; -p model:=... for another vehicle)')
    config = GuardConfig.from_values(values)
    return law, config


def warm_up(values, v, zs, zsa, zu, out):
    """Compile (or load from the cache) every mode's law on a parameter set, off the path.

    ``v, zs, zsa, zu, out`` (m,): the guard's own arrays (numba specializes on them).
    """
    for mode in MODES:
        if mode == 'clipped_lq':
            try:
                law = build_law(dict(values, mode=mode))
            except ValueError:  # no usable lq_file here: the mode is refused when asked
                continue
            st = lq_law.LqState(law.lq, v.shape[0], law.c_min)
            st.command(v, v, zsa, st.use_all, law.c_min, law.c_max, out)
            st.advance(out)
            continue
        law = build_law(dict(values, mode=mode))
        laws.commands(law.code, law.params, v, zs, zsa, zu, law.c_min, law.c_max, out)


# What a scheduled curve set decides: a change of these would be accepted and ignored.
SET_HOLDS = ('mode', 'dampers', 'curve.form', 'curve.velocities', 'curve.coefficients',
             'curve.compression', 'curve.rebound')


def held_by_set(values, params):
    """Return why a change is refused while ``curve_set_file`` schedules ('' if it is not).

    ``values``: the node's parameters (name -> value); ``params``: the requested changes
    (objects with ``name`` and ``value``). A curve set decides the curve (and needs mode
    curve on the set's dampers): a change of a curve.* parameter, the mode or the dampers
    would answer success and change nothing.
    """
    path = values.get('curve_set_file')
    for p in params if path else ():
        old = values.get(p.name)
        new = p.value
        if p.name in SET_HOLDS and not (
                isinstance(old, str) and old == new or
                not isinstance(old, str) and list(old or ()) == list(new or ())):
            return (f'{p.name}: the curve set {path} (curve_set_file) schedules the curve; '
                    'a change here would do nothing. Change the set file and configure '
                    "again, or start with curve_set_file:=''")
    return ''


def check_limits(c_min, c_max):
    """Return the declared hard limits ``(c_min, c_max)``, N s/m (0 <= c_min < c_max, finite).

    ValueError naming both otherwise.
    """
    if not (0.0 <= c_min < c_max and math.isfinite(c_max)):
        raise ValueError(f'c_min, c_max: need 0 <= c_min < c_max, got {c_min}, {c_max}')
    return float(c_min), float(c_max)


class _Change:
    """One requested parameter change (what :func:`held_by_set` reads)."""

    __slots__ = ('name', 'value')

    def __init__(self, name, value):
        self.name, self.value = name, value


def check_change(values, change, limits):
    """Validate a run-time parameter change: ``-> (ControlLaw, GuardConfig)`` to apply.

    ``values``: the node's parameters (name -> value); ``change``: ``[(name, value)]``, a
    value of None for a request to unset; ``limits``: the model's damper ``(c_min, c_max)``.
    ValueError naming the problem: a change a scheduled curve set would ignore
    (:func:`held_by_set`), an unset parameter, or what :func:`validate` refuses.
    """
    held = held_by_set(values, [_Change(n, v) for n, v in change])
    if held:
        raise ValueError(held)
    new = dict(values)
    for name, value in change:
        if value is None:
            raise ValueError(f'{name}: cannot be unset')
        new[name] = value
    return validate(new, limits)


def curve_defaults(path):
    """Return ``(parameters, placeholder_id)`` of a curve file as the node's defaults.

    ``parameters``: ``curve.to_params()`` with c_min and c_max; ``placeholder_id``: the
    curve's identity when its provenance marks it a placeholder (the diagnostics say so),
    else None.
    """
    curve, prov = curves.load_curve(str(path))
    return (dict(curve.to_params(), c_min=curve.c_min, c_max=curve.c_max),
            curve.identity if prov.get('placeholder') else None)


def check_qos(qos):
    """Refuse a ``qos`` that is neither 'sensor' nor 'reliable' (ValueError naming it)."""
    if qos not in ('sensor', 'reliable'):
        raise ValueError(f"qos: expected 'sensor' or 'reliable', got {qos!r}")
