"""The controller's parameter model: defaults, the law, the guard's limits, the valve (ROS-free).

What a parameter set (name -> value, as the node declares it and config/controller.yaml
writes its defaults) becomes before a sample is served: :func:`default_values` (the YAML
defaults, the one place they are written down), :func:`build_law` (-> :class:`ControlLaw`:
mode, packed law parameters, hard limits, damper names), :meth:`GuardConfig.from_values`
(the limits and stage parameters of :class:`damper_control.core.guard.SampleGuard`) and
:func:`build_valve` (a damper map's valve command, or None). Each validates the whole set
and raises ValueError naming the parameter; the node's configure and its set-parameters
callback, and a replay of a recorded bag, build the same objects from the same values.
"""

from dataclasses import dataclass
import math
import os

import numpy as np

from damper_control.core import curves, laws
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
              'latch_window', 'velocity_cutoff_hz')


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


# ------------------------------------------------------------------------- the law

class ControlLaw:
    """An immutable, validated law: mode, packed parameters, limits, damper names.

    Build with :func:`build_law`. ``code``/``params`` feed :func:`laws.commands`.
    """

    __slots__ = ('mode', 'code', 'params', 'c_min', 'c_max', 'dampers', 'curve',
                 'identity', 'needs_body')

    def __init__(self, mode, params, c_min, c_max, dampers, curve=None):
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
        if curve is not None and mode == 'curve':
            self.identity = f'{curve.form}:{curve.identity}'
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
    if mode == 'curve':
        params = curve.packed
    elif mode == 'passive':
        params = [float(values['passive_c'])]
    elif mode == 'sh_add':
        params = [alpha]
    else:
        params = [0.0]
    return ControlLaw(mode, params, c_min, c_max, dampers, curve)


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

    def __post_init__(self):
        """Check every field; ValueError naming the field."""
        for key in ('failsafe_c', 'max_velocity', 'max_deflection', 'max_accel',
                    'sensor_timeout', 'watchdog_period', 'latch_window',
                    'velocity_cutoff_hz'):
            _positive(key, getattr(self, key))
        _positive('substitute_time', self.substitute_time, zero=True)
        for key in ('recovery_samples', 'latch_count'):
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


def build_valve(values):
    """Return the valve command of ``damper_map`` / ``failsafe_current`` (None without a map).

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
    except (OSError, ValueError) as exc:
        raise ValueError(f'damper_map: {exc}') from None
    return damper_map.ValveCommand(mp, fc)


def _positive(key, v, zero=False):
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or \
            not (math.isfinite(v) and (v >= 0 if zero else v > 0)):
        raise ValueError(f'{key}: expected a finite value {">=" if zero else ">"} 0, '
                         f'got {v!r}')
