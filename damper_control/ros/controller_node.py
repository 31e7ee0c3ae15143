"""controller_node: the semi-active damper controller as a ROS 2 node (a thin adapter).

Subscribes to ``/suspension/ride_height`` (JointState: position = deflection, velocity = v_d
per damper), answers every sample with one ``/suspension/damping_cmd`` (JointState, effort =
damping coefficient in N s/m per damper, header stamp copied from the sample). All dampers
travel in one message. In the body-measurement modes (skyhook, add, sh_add, groundhook) it
also subscribes to ``/suspension/body_motion`` and pairs it with the ride-height sample of the
same stamp. The law itself is :func:`damper_control.core.laws.commands` (numba-compiled, warmed
up at start); nothing of it is written here.

Parameters (each declared with a descriptor; ``ros2 param describe`` shows the ranges):

- ``mode``: curve, passive, skyhook, add, sh_add, groundhook;
- ``dampers``: damper names (as in the ride_height message);
- ``c_min``, ``c_max`` (read-only): hard limits, N s/m, from the curve file;
- ``curve.form``, ``curve.velocities``, ``curve.coefficients`` (multipoint),
  ``curve.compression``, ``curve.rebound`` (empirical, polynomial): the curve, as written by
  optimize_curve / shipped in config/curves/ (load with ``--ros-args --params-file``);
- ``passive_c``, ``failsafe_c`` (N s/m, in [c_min, c_max]; failsafe_c defaults to
  config/controller.yaml's 1250 N s/m, mid-range of the shipped curves' [500, 2000]),
  ``sh_add_alpha`` (rad/s), ``velocity_cutoff_hz`` (the differentiator's corner, Hz);
- input checks: ``max_velocity`` (m/s, default 5: the plausible |v_d| and |body velocity|),
  ``max_deflection`` (m, default 0.5: plausible |position|), ``max_accel`` (m/s^2, default
  100: plausible |sprung acceleration| of body_motion);
- watchdog: ``sensor_timeout`` (s, default 0.02), ``watchdog_period`` (s, default 0.005,
  at most sensor_timeout), ``recovery_samples`` (default 10, the hysteresis);
- ``qos`` (read-only): ``sensor`` (best effort, the default; history ``sensor_depth`` = 20)
  or ``reliable`` (lockstep runs; ``qos_depth``);
- ``wait_cmd_subscribers`` (read-only): start listening only once the command topic has
  this many subscribers (run_ros: plant + recorder), so no early command is lost.

With no arguments it runs in curve mode on the shipped default curve
(config/curves/quarter_car_D.yaml, the same file as ``scenario.default_curve_path``) and the
defaults of config/controller.yaml.

Run-time changes are validated in the set-parameters callback and applied atomically between
two samples: the new law replaces the old one in a single assignment in the executor thread.
An invalid change is rejected with its reason (the old law stays). A curve change that
alters lengths or the form must be sent in one ``set_parameters_atomically`` call.

Faults (the per-sample checks; each is counted by cause in the diagnostics):

- per damper: a NaN/inf or implausible value (beyond ``max_velocity`` / ``max_deflection``
  / ``max_accel``), a damper name missing from the message or present twice: that damper
  is answered with ``failsafe_c`` for that sample; the other dampers of the message are
  served normally. Names the node does not know are counted and ignored;
- whole message: undecodable CDR, arrays whose length is neither 0 nor the number of names,
  no position and no velocity, a stamp not after the previous sample's: every damper gets
  ``failsafe_c`` (answered with the message's stamp when it has one). A sensor clock that
  restarts behind the old one is adopted after ``recovery_samples`` (at least 1)
  consecutive samples increasing among themselves.

A sample is *valid* when at least one damper of it is usable. Watchdog (a timer every
``watchdog_period`` on the node clock, armed by the first valid sample): when no valid sample
came for ``sensor_timeout`` every damper is commanded ``failsafe_c``, within one watchdog
period of the timeout, and again at every watchdog period while no valid sample comes
(those commands carry the node clock's stamp). The first ``recovery_samples`` valid samples
after it are still answered with ``failsafe_c``; normal control resumes with the next one
(an invalid sample restarts that count). /diagnostics is ERROR while any damper is in
failsafe (watchdog or the latest sample), with the cause, WARN when faults happened since the
last report. The per-sample checks are a few float comparisons on the fast path; the
general decoder runs only for messages that are not the node's fixed layout.

Whatever arrives, every command is the law's value clamped to [c_min, c_max] or
``failsafe_c`` (validated within them); c_min and c_max are read-only.

Ride height only: when the message carries positions but no velocities, v_d is estimated by
:class:`VelocityEstimator` (a filtered differentiator).
"""

import math
import struct
import sys
import time

import numpy as np
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.parameter import Parameter

from damper_control.core import curves, laws
from damper_control.ros import msgs as ros_msgs, node_main
from damper_control.ros.node_main import descriptor
from damper_control.bag.cdr import decode_joint_state
from damper_control.core.paths import config_path

NODE_NAME = 'controller_node'
DEFAULT_MODEL = 'quarter_car'
DEFAULT_GRADE = 'D'
MODES = tuple(laws.LAW_CODES)
CURVE_KEYS = ('curve.form', 'curve.velocities', 'curve.coefficients', 'curve.compression',
              'curve.rebound')
# The executor main() uses; bench/bench_controller.py measures both (see its docstring).
DEFAULT_EXECUTOR = 'events'
_LAT_SIZE = 1 << 16  # ring of callback latencies (ns): 65 s at 1 kHz
_LAT_RECENT = 4096  # the 1 Hz diagnostics report the latest ones only (cheap, and current)

# The node's defaults: every one of these comes from config/controller.yaml (the one place
# they are written down); the node refuses to start without them.
DEFAULT_KEYS = ('mode', 'dampers', 'passive_c', 'failsafe_c', 'sensor_timeout',
                'sh_add_alpha', 'max_velocity', 'max_deflection', 'max_accel',
                'watchdog_period', 'recovery_samples')
# Fault causes counted in the diagnostics (``fault.<cause>``; body_motion ones as
# ``fault.body.<cause>``).
FAULT_CAUSES = ('nonfinite', 'out_of_range', 'missing_name', 'duplicate_name', 'unknown_name',
                'wrong_length', 'no_data', 'stamp_not_increasing', 'undecodable')
_STAMP_LIMIT = (1 << 31) * 1_000_000_000  # builtin_interfaces/Time: int32 seconds


def default_curve_file():
    """Return the shipped default curve: config/curves/quarter_car_D.yaml."""
    return config_path('curves', f'{DEFAULT_MODEL}_{DEFAULT_GRADE}.yaml')


def _defaults():
    """Return the defaults of config/controller.yaml; ValueError naming what is wrong."""
    try:
        path = config_path('controller.yaml')
        found = curves.read_node_params(path, NODE_NAME)
    except (FileNotFoundError, curves.CurveError) as exc:
        raise ValueError(f'the node defaults (config/controller.yaml): {exc}') from None
    missing = [k for k in DEFAULT_KEYS if k not in found]
    if missing:
        raise ValueError(f'{path}: {NODE_NAME}.ros__parameters lacks {", ".join(missing)}')
    return {k: found[k] for k in DEFAULT_KEYS}


def _readable_stamp(data):
    """Return the stamp of a message too broken to decode (None without 12 bytes)."""
    try:
        return ros_msgs.stamp_of(data)
    except (TypeError, ValueError, struct.error):
        return None


# ------------------------------------------------------------------------ pure parts

class VelocityEstimator:
    """Filtered differentiator ``V(s) = s / (tau s + 1) X(s)``, Tustin-discretized.

    ``tau = 1 / (2 pi f_c)``; each update uses the actual interval between the two sample
    stamps, so a dropped sample does not distort the slope. The first sample after
    :meth:`reset` (or after a gap longer than ``max_gap`` s) gives 0 and primes the filter.
    Works in place on ``(m,)`` arrays; no allocation per update.
    """

    def __init__(self, m, cutoff_hz, max_gap=0.1):
        if not cutoff_hz > 0:
            raise ValueError(f'velocity_cutoff_hz: must be > 0, got {cutoff_hz}')
        self.tau = 1.0 / (2.0 * math.pi * float(cutoff_hz))
        self.max_gap_ns = int(max_gap * 1e9)
        self._x = np.zeros(m)
        self._y = np.zeros(m)
        self._d = np.zeros(m)
        self._t = None

    def reset(self):
        """Forget the history: the next update primes the filter."""
        self._t = None

    def last_position(self, i):
        """Return damper i's last position fed (m; 0 before the first update)."""
        return float(self._x[i])

    def update(self, position, t_ns, out):
        """Feed positions ``(m,)`` (m) at stamp t_ns; write v ``(m,)`` (m/s) into out."""
        if self._t is None or not 0 < t_ns - self._t <= self.max_gap_ns:
            self._x[:] = position
            self._y.fill(0.0)
        else:
            T = (t_ns - self._t) * 1e-9
            den = 2.0 * self.tau + T
            np.subtract(position, self._x, out=self._d)
            self._d *= 2.0 / den
            self._y *= (2.0 * self.tau - T) / den
            self._y += self._d
            self._x[:] = position
        self._t = t_ns
        out[:] = self._y
        return out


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


def _curve_params(values):
    cur = {}
    for key in CURVE_KEYS:
        val = values.get(key)
        if val is not None:
            if key == 'curve.form':
                cur['form'] = val
            else:
                if isinstance(val, (str, bytes)) or not isinstance(val, (list, tuple)):
                    raise curves.CurveError(f'{key}: expected a list of numbers, got {val!r}')
                if any(isinstance(x, (bool, str, bytes)) for x in val):
                    raise curves.CurveError(f'{key}: expected numbers, got {list(val)!r}')
                cur[key.split('.', 1)[1]] = [float(x) for x in val]
    return {'c_min': values['c_min'], 'c_max': values['c_max'], 'curve': cur}


def build_law(values):
    """Validate a full parameter set (name -> value) and return its :class:`ControlLaw`.

    Raises ValueError (CurveError for the curve) naming the parameter and the problem.
    """
    mode = values.get('mode')
    if mode not in laws.LAW_CODES:
        raise ValueError(f'mode: {mode!r} is not one of {list(MODES)}')
    dampers = ros_msgs.check_damper_names(values.get('dampers') or ())
    c_min, c_max = float(values['c_min']), float(values['c_max'])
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


def fault_limits(values):
    """Validate the input-check and watchdog parameters (name -> value).

    A missing value is taken from config/controller.yaml.

    Returns ``(max_velocity, max_deflection, max_accel, sensor_timeout, watchdog_period,
    recovery_samples)``; ValueError naming the parameter otherwise.
    """
    out = []
    keys = ('max_velocity', 'max_deflection', 'max_accel', 'sensor_timeout',
            'watchdog_period', 'recovery_samples')
    defaults = _defaults() if any(values.get(k) is None for k in keys) else None
    for key in keys[:-1]:
        v = values.get(key)
        v = defaults[key] if v is None else v
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (
                math.isfinite(v) and v > 0):
            raise ValueError(f'{key}: expected a finite value > 0, got {v!r}')
        out.append(float(v))
    if out[4] > out[3]:
        raise ValueError(f'watchdog_period: {out[4]} s must not exceed sensor_timeout '
                         f'({out[3]} s)')
    n = values.get('recovery_samples')
    n = defaults['recovery_samples'] if n is None else n
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise ValueError(f'recovery_samples: expected an integer >= 0, got {n!r}')
    out.append(n)
    return tuple(out)


class _Buffers:
    """Per-sample scratch arrays and message layouts for m dampers (owned by one state)."""

    def __init__(self, dampers, cutoff_hz):
        m = len(dampers)
        self.m = m
        self.v = np.zeros(m)
        self.pos = np.zeros(m)
        self.zs = np.zeros(m)
        self.zsa = np.zeros(m)
        self.zu = np.zeros(m)
        self.out = np.zeros(m)
        self.body = np.zeros(6 * m)
        self.ride_pv = ros_msgs.JointLayout(dampers, m, m, 0)
        self.ride_p = ros_msgs.JointLayout(dampers, m, 0, 0)
        self.cmd = ros_msgs.JointLayout(dampers, 0, 0, m)
        self.body_names = ros_msgs.body_motion_names(dampers)
        self.body_layout = ros_msgs.JointLayout(self.body_names, 0, 2 * m, 2 * m)
        self.estimator = VelocityEstimator(m, cutoff_hz)
        self.names = tuple(dampers)


class _State:
    """What the per-sample path reads: swapped as one object between two samples."""

    __slots__ = ('law', 'buf', 'failsafe_c', 'v_lim', 'p_lim', 'a_lim', 'recovery')

    def __init__(self, law, buf, failsafe_c, limits):
        self.law = law
        self.buf = buf
        self.failsafe_c = float(failsafe_c)
        self.v_lim, self.p_lim, self.a_lim = limits[:3]
        self.recovery = limits[5]


# ---------------------------------------------------------------------------- the node

class ControllerNode(Node):
    """The controller; ``executor_name`` is only reported in the diagnostics."""

    def __init__(self, executor_name='single', **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._executor_name = executor_name
        self._declare()
        values = self._values()
        try:
            law = build_law(values)
            limits = fault_limits(values)
        except ValueError as exc:
            raise ValueError(f'{NODE_NAME}: invalid parameters: {exc}') from None
        self._state = _State(law, _Buffers(law.dampers, values['velocity_cutoff_hz']),
                             values['failsafe_c'], limits)
        self._pending = None
        self._warm_up()
        # Counters (executor thread only).
        self.handled = 0
        self.rejected = 0
        self.failsafe_sent = 0
        self.body_stale = 0
        self.estimated = 0
        self.failsafe_entries = 0
        self.faults = dict.fromkeys(FAULT_CAUSES, 0)
        self.faults.update(dict.fromkeys((f'body.{c}' for c in FAULT_CAUSES), 0))
        self.damper_failsafe = {}  # damper name -> samples answered with failsafe_c for it
        self.last_fault = ''
        self._faults_reported = 0
        self._faults_logged = 0
        self._log_queue = []
        self._last_log = -math.inf
        self._t_log0 = time.monotonic()
        self._last_bad = ()  # names of the dampers in failsafe at the latest answer
        self._last_stamp = -1
        self._last_answer = -1
        self._body_stamp = -1
        self._body_bad = None
        self._pending_stamp = None
        self._pending_bad = None
        self._back_stamp = -1  # stamps behind the sensor clock: a restarted clock?
        self._back_run = 0
        self._rx = 0  # valid samples
        self._rx_seen = 0
        self._quiet_ticks = 0
        self._quiet_limit = 1
        self._timed_out = False  # no valid sample for sensor_timeout (watchdog commands)
        self._hold = False  # failsafe until recovery_samples valid samples came
        self._good_run = 0
        self._diag_due = False
        self._lat = np.zeros(_LAT_SIZE, dtype=np.int64)
        self._lat_n = 0
        qos = self.get_parameter('qos').value
        depth = self.get_parameter('qos_depth').value
        sub_depth = self.get_parameter('sensor_depth').value if qos == 'sensor' else depth
        self._sub_qos = ros_msgs.qos_profile(qos, sub_depth)
        from diagnostic_msgs.msg import DiagnosticArray
        from sensor_msgs.msg import JointState
        self._JointState = JointState
        self._cmd_pub = self.create_publisher(JointState, ros_msgs.TOPIC_DAMPING_CMD,
                                              ros_msgs.qos_profile('reliable', depth))
        self._diag_pub = self.create_publisher(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS,
                                               ros_msgs.qos_profile('reliable',
                                                                    ros_msgs.DIAGNOSTICS_DEPTH))
        self._ride_sub = None
        self._body_sub = None
        self._wait_subs = self.get_parameter('wait_cmd_subscribers').value
        self._gate = None
        if self._wait_subs > 0:
            # Steady clock: with use_sim_time the node clock stands still until /clock runs.
            self._gate = self.create_timer(0.01, self._check_gate,
                                           clock=Clock(clock_type=ClockType.STEADY_TIME))
        else:
            self._start_listening()
        self._watchdog = None
        self._make_watchdog(limits[3], limits[4])
        self._diag_timer = self.create_timer(1.0, self.publish_diagnostics,
                                             clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.add_on_set_parameters_callback(self._on_set)
        self.add_post_set_parameters_callback(self._post_set)
        self.get_logger().info(f'mode {law.mode}, law {law.identity}, dampers '
                               f'{list(law.dampers)}, limits [{law.c_min}, {law.c_max}] N s/m')

    # -- parameters
    def _declare(self):
        d = _defaults()
        curve, prov = curves.load_curve(default_curve_file())
        # The shipped curve may be a marked placeholder: say so in the diagnostics.
        self._placeholder_id = curve.identity if prov.get('placeholder') else None
        self.declare_parameter('mode', d['mode'], descriptor(
            'control law', constraints='one of ' + ', '.join(MODES)))
        self.declare_parameter('dampers', list(d['dampers']), descriptor(
            'damper names, as in /suspension/ride_height (one command per name)',
            constraints='non-empty, unique, no "/"'))
        c_min = self.declare_parameter('c_min', curve.c_min, descriptor(
            'hard lower limit of the damping coefficient, N s/m', read_only=True)).value
        c_max = self.declare_parameter('c_max', curve.c_max, descriptor(
            'hard upper limit of the damping coefficient, N s/m', read_only=True)).value
        if not (0.0 <= c_min < c_max and math.isfinite(c_max)):
            raise ValueError(f'{NODE_NAME}: c_min, c_max: need 0 <= c_min < c_max, '
                             f'got {c_min}, {c_max}')
        given = curve.to_params()
        self.declare_parameter('curve.form', given['form'], descriptor(
            'damping curve form', constraints='one of ' + ', '.join(curves.FORMS)))
        docs = {'velocities': 'multipoint breakpoints v_d, m/s, strictly increasing',
                'coefficients': 'multipoint coefficients, N s/m, within [c_min, c_max]',
                'compression': 'empirical/polynomial coefficients for v_d < 0 (4 values)',
                'rebound': 'empirical/polynomial coefficients for v_d >= 0 (4 values)'}
        for key, doc in docs.items():
            self.declare_parameter(f'curve.{key}', given.get(key),
                                   descriptor(doc, dynamic=True))

        def mid(v):
            return float(min(max(float(v), c_min), c_max))
        self.declare_parameter('passive_c', mid(d['passive_c']), descriptor(
            'coefficient of mode passive, N s/m', lo=float(c_min), hi=float(c_max)))
        self.declare_parameter('failsafe_c', mid(d['failsafe_c']), descriptor(
            'fixed coefficient on a sensor fault, N s/m', lo=float(c_min), hi=float(c_max)))
        self.declare_parameter('sensor_timeout', float(d['sensor_timeout']), descriptor(
            'time without a valid sample before failsafe, s (node clock)', lo=0.001, hi=10.0))
        self.declare_parameter('watchdog_period', float(d['watchdog_period']), descriptor(
            'watchdog timer period, s (node clock); at most sensor_timeout', lo=0.0005,
            hi=10.0))
        self.declare_parameter('recovery_samples', int(d['recovery_samples']), descriptor(
            'valid samples still answered with failsafe_c after a sensor timeout', lo=0,
            hi=1000000))
        self.declare_parameter('max_velocity', float(d['max_velocity']), descriptor(
            'plausible |v_d| and |body velocity|, m/s; beyond: that damper in failsafe',
            lo=0.001, hi=1.0e3))
        self.declare_parameter('max_deflection', float(d['max_deflection']), descriptor(
            'plausible |deflection| (ride_height position), m; beyond: failsafe', lo=0.001,
            hi=1.0e2))
        self.declare_parameter('max_accel', float(d['max_accel']), descriptor(
            'plausible |sprung acceleration| (body_motion), m/s^2; beyond: failsafe',
            lo=0.01, hi=1.0e5))
        self.declare_parameter('sh_add_alpha', float(d['sh_add_alpha']), descriptor(
            'SH-ADD frequency selector alpha, rad/s', lo=0.0, hi=1.0e4))
        self.declare_parameter('velocity_cutoff_hz', 100.0, descriptor(
            'corner frequency of the v_d estimator (used when velocity is absent), Hz',
            lo=1.0, hi=1.0e4))
        self.declare_parameter('qos', 'sensor', descriptor(
            'subscription QoS: sensor (best effort) or reliable', read_only=True,
            constraints='sensor or reliable'))
        self.declare_parameter('qos_depth', ros_msgs.DEFAULT_DEPTH, descriptor(
            'history depth of the reliable QoS (subscriptions and the command publisher)',
            read_only=True, lo=1, hi=100000))
        self.declare_parameter('sensor_depth', ros_msgs.SENSOR_DEPTH, descriptor(
            'history depth of the best-effort (sensor) subscriptions', read_only=True,
            lo=1, hi=100000))
        self.declare_parameter('wait_cmd_subscribers', 0, descriptor(
            'listen only once damping_cmd has this many subscribers', read_only=True,
            lo=0, hi=100))
        if self.get_parameter('qos').value not in ('sensor', 'reliable'):
            raise ValueError(f"{NODE_NAME}: qos: expected 'sensor' or 'reliable', got "
                             f'{self.get_parameter("qos").value!r}')

    def _values(self):
        names = ('mode', 'dampers', 'c_min', 'c_max', 'passive_c', 'failsafe_c',
                 'sensor_timeout', 'sh_add_alpha', 'velocity_cutoff_hz', 'watchdog_period',
                 'recovery_samples', 'max_velocity', 'max_deflection',
                 'max_accel') + CURVE_KEYS
        out = {}
        for p in self.get_parameters(names):
            out[p.name] = None if p.type_ == Parameter.Type.NOT_SET else p.value
        return out

    def _on_set(self, params):
        from rcl_interfaces.msg import SetParametersResult
        values = self._values()
        for p in params:
            if p.type_ == Parameter.Type.NOT_SET:
                return SetParametersResult(successful=False,
                                           reason=f'{p.name}: cannot be unset')
            values[p.name] = p.value
        try:
            law = build_law(values)
            limits = fault_limits(values)
            VelocityEstimator(1, values['velocity_cutoff_hz'])
        except (ValueError, TypeError) as exc:
            self.get_logger().warn(f'rejected parameter change: {exc}')
            return SetParametersResult(successful=False, reason=str(exc))
        self._pending = (law, values, limits)
        return SetParametersResult(successful=True)

    def _post_set(self, params):
        if self._pending is None:
            return
        law, values, limits = self._pending
        self._pending = None
        old = self._state
        buf = old.buf
        names = {p.name for p in params}
        if law.dampers != old.law.dampers or 'velocity_cutoff_hz' in names:
            buf = _Buffers(law.dampers, values['velocity_cutoff_hz'])
            self._body_stamp = -1
            self._body_bad = None
            self._pending_stamp = None
            self._pending_bad = None
        self._state = _State(law, buf, values['failsafe_c'], limits)  # the one atomic swap
        if self._ride_sub is not None:
            self._sync_body_sub(law)
        if names & {'sensor_timeout', 'watchdog_period'}:
            self._make_watchdog(limits[3], limits[4])
        if law.identity != old.law.identity or law.dampers != old.law.dampers:
            self.get_logger().info(f'law now {law.identity} (mode {law.mode}), dampers '
                                   f'{list(law.dampers)}')

    # -- start-up
    def _warm_up(self):
        """Compile (or load from cache) the law for every mode, off the sample path."""
        st = self._state
        b = st.buf
        values = self._values()
        for mode in MODES:
            law = build_law(dict(values, mode=mode))
            laws.commands(law.code, law.params, b.v, b.zs, b.zsa, b.zu, law.c_min, law.c_max,
                          b.out)
        b.cmd.encode(0, (), (), b.out)
        b.ride_pv.unpack(b.ride_pv.encode(0, b.v, b.v))

    def _check_gate(self):
        if self._cmd_pub.get_subscription_count() >= self._wait_subs:
            self._gate.cancel()
            self.destroy_timer(self._gate)
            self._gate = None
            self._start_listening()

    def _start_listening(self):
        self._ride_sub = self.create_subscription(
            self._JointState, ros_msgs.TOPIC_RIDE_HEIGHT, self._on_ride, self._sub_qos,
            raw=True)
        self._sync_body_sub(self._state.law)
        ros_msgs.emit('ready', node=NODE_NAME, mode=self._state.law.mode,
                      law=self._state.law.identity)

    def _sync_body_sub(self, law):
        if law.needs_body and self._body_sub is None:
            self._body_sub = self.create_subscription(
                self._JointState, ros_msgs.TOPIC_BODY_MOTION, self._on_body, self._sub_qos,
                raw=True)
        elif not law.needs_body and self._body_sub is not None:
            self.destroy_subscription(self._body_sub)
            self._body_sub = None
            self._pending_stamp = None

    def _make_watchdog(self, timeout, period):
        if self._watchdog is not None:
            self._watchdog.cancel()
            self.destroy_timer(self._watchdog)
        # Quiet ticks before the timeout: >= timeout after the last valid sample, and at
        # most one period more (the sample arrives anywhere between two ticks).
        self._quiet_limit = max(1, math.ceil(timeout / period - 1e-9))
        self.sensor_timeout = timeout
        self._watchdog = self.create_timer(period, self._check_sensor)

    # -- per-sample path
    def _on_ride(self, data):
        t0 = time.perf_counter_ns()
        st = self._state
        b = st.buf
        if self._pending_stamp is not None:
            # The body data of the previous sample never came: answer it with what we have.
            self.body_stale += 1
            self._answer(self._pending_stamp, st, t0, self._pending_bad)
        r = b.ride_pv.unpack(data)
        if r is None:
            self._on_ride_general(data, st, t0)
            return
        stamp, vals = r
        if not self._last_stamp < stamp < _STAMP_LIMIT and self._bad_stamp(stamp, st):
            return
        self._last_stamp = stamp
        if self._back_run:
            self._back_run = 0
            self._back_stamp = -1
        m = b.m
        vl = st.v_lim
        pl = st.p_lim
        bad = None
        # NaN fails every comparison: one chained test per value catches NaN, inf, range.
        for i in range(m):
            if not (-pl <= vals[i] <= pl and -vl <= vals[m + i] <= vl):
                bad = self._check_values(st, range(m), vals[:m], vals[m:])
                break
        b.v[:] = vals[m:]
        self._accept(stamp, st, t0, bad)

    def _accept(self, stamp, st, t0, bad):
        """Handle a sample past the message checks; ``bad``: None or failsafe damper indices."""
        if bad is not None and len(bad) >= st.buf.m:
            self._invalid_sample()
            self._answer(stamp, st, t0, bad)
            return
        self._rx += 1
        self._timed_out = False
        if self._hold:
            self._good_run += 1
            if self._good_run > st.recovery:
                self._hold = False
                self._diag_due = True
                self._later('info', f'{self._good_run - 1} valid samples after the sensor '
                            'timeout: normal control resumes')
        if st.law.needs_body and self._body_stamp != stamp:
            self._pending_stamp = stamp
            self._pending_bad = bad
            return
        self._answer(stamp, st, t0, bad)

    def _invalid_sample(self):
        self._good_run = 0

    def _bad_stamp(self, stamp, st):
        """Handle a stamp not after the previous one (or beyond Time): True if rejected."""
        if stamp >= _STAMP_LIMIT:
            self._whole_fault('undecodable', f'stamp {stamp} ns beyond builtin_interfaces/Time',
                              None, st)
            return True
        if self._stamp_restart(stamp):
            return False
        self._whole_fault('stamp_not_increasing', f'sample stamp {stamp} ns not after the '
                          f'previous {self._last_stamp}', stamp, st)
        return True

    def _stamp_restart(self, stamp):
        """Whether a stamp behind the sensor clock starts a clock we now adopt."""
        if stamp > self._back_stamp >= 0:
            self._back_run += 1
        else:
            self._back_run = 1
        self._back_stamp = stamp
        if self._back_run > max(self._state.recovery, 1):
            self._later('warn', f'sample stamps restarted at {stamp} ns (were '
                        f'{self._last_stamp}): adopting the new clock')
            self._back_run = 0
            self._back_stamp = -1
            self._last_answer = stamp - 1  # answers follow the new clock
            self._pending_stamp = None
            self._state.buf.estimator.reset()
            if not self._hold:
                self._hold = True  # the samples before were answered with failsafe_c
                self.failsafe_entries += 1
            self._good_run = 0
            return True
        return False

    def _fault(self, cause, text):
        self.faults[cause] += 1
        self.last_fault = text
        # Our own 1 s throttle: rclpy's inspects the caller's frame (~1 ms per call), far
        # too slow for a sensor that is bad at every sample.
        now = time.monotonic()
        if now - self._last_log >= 1.0:
            self._last_log = now
            n = sum(self.faults.values()) - self._faults_logged
            self._faults_logged += n
            self._later('warn', f'input fault: {text} ({n} faults in the last '
                        f'{min(now - self._t_log0, 1e9):.1f} s)')
            self._t_log0 = now

    def _later(self, level, text):
        """Queue a log line: the watchdog tick writes it, after its own command."""
        if len(self._log_queue) < 100:
            self._log_queue.append((level, text))

    def _write_logs(self):
        queue, self._log_queue = self._log_queue, []
        logger = self.get_logger()
        for level, text in queue:  # one call site per level: rclpy insists
            if level == 'error':
                logger.error(text)
            elif level == 'warn':
                logger.warn(text)
            else:
                logger.info(text)

    def _whole_fault(self, cause, text, stamp, st):
        """Count an unusable message and answer every damper with failsafe_c."""
        self.rejected += 1
        self._fault(cause, f'ride_height: {text}')
        self._invalid_sample()
        self._last_bad = st.buf.names
        for name in st.buf.names:
            self.damper_failsafe[name] = self.damper_failsafe.get(name, 0) + 1
        if stamp is not None:
            self._send_failsafe(stamp, st)

    def _check_values(self, st, order, pos, vel):
        """Per damper: ``order[i]`` = its index in pos/vel (-1: absent). -> bad list or None."""
        bad = []
        vl = st.v_lim
        pl = st.p_lim
        names = st.buf.names
        for i, j in enumerate(order):
            if j < 0:
                bad.append(i)
                continue
            for what, arr, lim in (('position', pos, pl), ('velocity', vel, vl)):
                if arr is None:
                    continue
                x = float(arr[j])
                if not -lim <= x <= lim:
                    cause = 'out_of_range' if math.isfinite(x) else 'nonfinite'
                    self._fault(cause, f'ride_height {names[i]}: {what} {x} (limit {lim})')
                    bad.append(i)
                    break
        return bad or None

    def _on_ride_general(self, data, st, t0):
        """Any other ride_height layout: names in another order, missing, extra or twice."""
        b = st.buf
        r = b.ride_p.unpack(data)
        if r is not None:
            stamp, pos = r
            names, vel = b.names, None
        else:
            try:
                msg = decode_joint_state(data)
            except (ValueError, TypeError) as exc:
                self._whole_fault('undecodable', str(exc), _readable_stamp(data), st)
                return
            stamp, names = msg.stamp_ns, msg.names
            pos, vel = msg.position, msg.velocity
            n = len(names)
            sizes = (pos.size, vel.size, msg.effort.size)
        if not self._last_stamp < stamp < _STAMP_LIMIT and self._bad_stamp(stamp, st):
            return
        self._last_stamp = stamp
        self._back_run = 0
        self._back_stamp = -1
        if r is None:
            if any(k not in (0, n) for k in sizes):
                self._whole_fault('wrong_length', f'arrays of lengths {sizes} (position, '
                                  f'velocity, effort) for {n} names', stamp, st)
                return
            if not n or not (sizes[0] or sizes[1]):
                self._whole_fault('no_data', f'{n} names, neither position nor velocity',
                                  stamp, st)
                return
            pos = pos if sizes[0] else None
            vel = vel if sizes[1] else None
            order = self._resolve(names, b.names, 'ride_height')
        else:
            order = range(b.m)
        bad = self._check_values(st, order, pos, vel)
        bad_set = () if bad is None else bad
        if vel is not None:
            for i, j in enumerate(order):
                b.v[i] = vel[j] if i not in bad_set else 0.0
            b.estimator.reset()
        else:
            # Position only: estimate v_d; a bad damper's estimator input is held.
            for i, j in enumerate(order):
                b.pos[i] = pos[j] if i not in bad_set else b.estimator.last_position(i)
            b.estimator.update(b.pos, stamp, b.v)
            self.estimated += 1
            vl = st.v_lim
            for i in range(b.m):
                if i not in bad_set and not -vl <= b.v[i] <= vl:
                    self._fault('out_of_range', f'ride_height {b.names[i]}: estimated '
                                f'velocity {b.v[i]} (limit {vl})')
                    bad = (bad or []) + [i]
        self._accept(stamp, st, t0, bad)

    def _resolve(self, names, wanted, topic, prefix=''):
        """``-> order``: per wanted name its index in ``names``, -1 if absent or twice."""
        index = {}
        dup = set()
        for j, n in enumerate(names):
            if n in index:
                dup.add(n)
            index[n] = j
        order = []
        for w in wanted:
            if w in dup:
                self._fault(prefix + 'duplicate_name', f'{topic}: {w!r} appears twice')
                order.append(-1)
            elif w not in index:
                self._fault(prefix + 'missing_name', f'{topic}: no {w!r} in {list(names)}')
                order.append(-1)
            else:
                order.append(index[w])
        known = set(wanted)
        unknown = [n for n in index if n not in known]
        if unknown:
            self._fault(prefix + 'unknown_name', f'{topic}: unknown names {unknown}')
        return order

    def _on_body(self, data):
        t0 = time.perf_counter_ns()
        st = self._state
        b = st.buf
        m = b.m
        r = b.body_layout.unpack(data)
        bad = None
        if r is not None:
            stamp = r[0]
            b.body[2 * m:] = r[1]
        else:
            try:
                msg = decode_joint_state(data)
            except (ValueError, TypeError) as exc:
                self._fault('body.undecodable', f'body_motion: {exc}')
                return
            stamp, names = msg.stamp_ns, msg.names
            n = len(names)
            sizes = (msg.position.size, msg.velocity.size, msg.effort.size)
            if any(k not in (0, n) for k in sizes) or not (sizes[1] and sizes[2]):
                cause = 'body.no_data' if n and all(k in (0, n) for k in sizes) else \
                    'body.wrong_length'
                self._fault(cause, f'body_motion: arrays of lengths {sizes} for {n} names '
                            '(velocity and effort needed)')
                bad = list(range(m))
            else:
                order = self._resolve(names, b.body_names, 'body_motion', 'body.')
                bad = []
                for i in range(m):
                    js, ju = order[2 * i], order[2 * i + 1]
                    if js < 0 or ju < 0:
                        bad.append(i)
                        continue
                    b.body[2 * m + 2 * i] = msg.velocity[js]
                    b.body[2 * m + 2 * i + 1] = msg.velocity[ju]
                    b.body[4 * m + 2 * i] = msg.effort[js]
                    b.body[4 * m + 2 * i + 1] = msg.effort[ju]
        vl = st.v_lim
        al = st.a_lim
        body = b.body
        for i in range(m):
            zs, zu, za = body[2 * m + 2 * i], body[2 * m + 2 * i + 1], body[4 * m + 2 * i]
            if not (-vl <= zs <= vl and -vl <= zu <= vl and -al <= za <= al):
                if bad is None:
                    bad = []
                if i not in bad:
                    ok = math.isfinite(zs) and math.isfinite(zu) and math.isfinite(za)
                    self._fault('body.out_of_range' if ok else 'body.nonfinite',
                                f'body_motion {b.names[i]}: velocities {zs}, {zu}, '
                                f'acceleration {za} (limits {vl}, {al})')
                    bad.append(i)
        b.zs[:] = body[2 * m:4 * m:2]
        b.zu[:] = body[2 * m + 1:4 * m:2]
        b.zsa[:] = body[4 * m::2]
        self._body_stamp = stamp
        self._body_bad = bad or None
        if self._pending_stamp == stamp:
            self._answer(stamp, st, t0, self._pending_bad)

    def _answer(self, stamp, st, t0, bad):
        self._pending_stamp = None
        if stamp <= self._last_answer:
            return
        b = st.buf
        law = st.law
        if self._hold:
            b.out.fill(st.failsafe_c)
            self.failsafe_sent += 1
            self._last_bad = b.names
        else:
            laws.commands(law.code, law.params, b.v, b.zs, b.zsa, b.zu, law.c_min,
                          law.c_max, b.out)
            if law.needs_body and self._body_bad is not None:
                bad = sorted(set(bad or ()) | set(self._body_bad))
            if bad is not None:
                self._failsafe_dampers(st, bad)
            elif self._last_bad:
                self._last_bad = ()
        self._cmd_pub.publish(b.cmd.encode(stamp, (), (), b.out))
        self._last_answer = stamp
        self.handled += 1
        n = self._lat_n
        self._lat[n & (_LAT_SIZE - 1)] = time.perf_counter_ns() - t0
        self._lat_n = n + 1

    def _failsafe_dampers(self, st, bad):
        b = st.buf
        fs = st.failsafe_c
        for i in bad:
            b.out[i] = fs
            name = b.names[i]
            self.damper_failsafe[name] = self.damper_failsafe.get(name, 0) + 1
        self.failsafe_sent += 1
        self.rejected += 1
        self._last_bad = tuple(b.names[i] for i in bad)

    def _send_failsafe(self, stamp, st):
        """Command failsafe_c on every damper with ``stamp`` (not an answer: no bookkeeping)."""
        b = st.buf
        if not -_STAMP_LIMIT <= stamp < _STAMP_LIMIT:
            return
        b.out.fill(st.failsafe_c)
        self._cmd_pub.publish(b.cmd.encode(stamp, (), (), b.out))
        self.failsafe_sent += 1

    def _check_sensor(self):
        """Run the watchdog tick (every watchdog_period on the node clock).

        The failsafe command goes first; logging and diagnostics (each up to a millisecond
        or more) come after it, here and not on the sample path.
        """
        if self._rx != self._rx_seen or self._rx == 0:
            self._rx_seen = self._rx
            self._quiet_ticks = 0
        else:
            self._quiet_ticks += 1
            if self._quiet_ticks >= self._quiet_limit:
                st = self._state
                self._send_failsafe(self.get_clock().now().nanoseconds, st)
                if not self._timed_out:
                    self._timed_out = True
                    self._good_run = 0
                    if not self._hold:
                        self._hold = True
                        self.failsafe_entries += 1
                    self._diag_due = True
                    self._later('error', f'failsafe: no valid sample for '
                                f'{self.sensor_timeout * 1e3:g} ms; commanding failsafe_c = '
                                f'{st.failsafe_c} N s/m on every damper')
        if self._diag_due:
            self._diag_due = False
            self.publish_diagnostics()
        if self._log_queue:
            self._write_logs()

    # -- diagnostics
    def latency_percentiles(self, last=_LAT_SIZE):
        """Return callback latency percentiles (us) of the last samples: p50/p90/p99/max."""
        n = min(self._lat_n, _LAT_SIZE, last)
        if n == 0:
            return {}
        end = self._lat_n & (_LAT_SIZE - 1)
        idx = np.arange(end - n, end) & (_LAT_SIZE - 1)
        lat = self._lat[idx] * 1e-3
        p50, p90, p99 = np.percentile(lat, [50, 90, 99])
        return {'p50': float(p50), 'p90': float(p90), 'p99': float(p99),
                'max': float(lat.max())}

    def failsafe_reason(self):
        """Return why a damper is in failsafe now ('' when none is)."""
        if self._hold:
            if self._timed_out:
                return (f'sensor timeout: no valid sample for more than '
                        f'{self.sensor_timeout * 1e3:g} ms')
            return (f'recovering from a sensor timeout: {self._good_run} of '
                    f'{self._state.recovery} valid samples')
        if self._last_bad:
            return f'dampers {",".join(self._last_bad)}: {self.last_fault}'
        return ''

    def status(self, latency_window=_LAT_SIZE):
        """Diagnostic key/values (str -> str); latencies over the last ``latency_window``."""
        st = self._state
        law = st.law
        reason = self.failsafe_reason()
        out = {'mode': law.mode, 'law': law.identity,
               'curve_id': f'{law.curve.form}:{law.curve.identity}',
               'dampers': ','.join(law.dampers), 'samples_handled': str(self.handled),
               'samples_rejected': str(self.rejected),
               'failsafe': 'true' if reason else 'false',
               'failsafe_reason': reason, 'failsafe_commands': str(self.failsafe_sent),
               'failsafe_entries': str(self.failsafe_entries),
               'failsafe_dampers': ','.join(self._last_bad),
               'failsafe_c': str(st.failsafe_c), 'last_fault': self.last_fault,
               'body_stale': str(self.body_stale), 'velocity_estimated': str(self.estimated),
               'executor': self._executor_name,
               'curve_placeholder': 'true' if law.curve.identity == self._placeholder_id
               else 'false'}
        for cause, n in self.faults.items():
            out[f'fault.{cause}'] = str(n)
        for name, n in self.damper_failsafe.items():
            out[f'failsafe_samples.{name}'] = str(n)
        out['latency_samples'] = str(min(self._lat_n, _LAT_SIZE, latency_window))
        for k, v in self.latency_percentiles(latency_window).items():
            out[f'callback_latency_{k}_us'] = f'{v:.1f}'
        return out

    def publish_diagnostics(self):
        """Publish one DiagnosticArray: ERROR in failsafe, WARN after faults, else OK."""
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        msg = DiagnosticArray()
        msg.header.stamp = ros_msgs.to_time(min(max(self._last_stamp, 0), _STAMP_LIMIT - 1))
        status = DiagnosticStatus(name=f'{self.get_name()}: damper control',
                                  hardware_id='damper_control')
        values = self.status(_LAT_RECENT)
        n_faults = sum(self.faults.values())
        if values['failsafe'] == 'true':
            status.level = DiagnosticStatus.ERROR
            status.message = f'failsafe: {values["failsafe_reason"]}'
        elif n_faults != self._faults_reported:
            status.level = DiagnosticStatus.WARN
            status.message = (f'{n_faults - self._faults_reported} input faults since the '
                              f'last report; last: {self.last_fault}')
        else:
            status.level = DiagnosticStatus.OK
            status.message = f'{self._state.law.mode}: {self.handled} samples'
        self._faults_reported = n_faults
        status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        msg.status = [status]
        self._diag_pub.publish(msg)
        return status

    def finish(self, timeout=2.0):
        """Before destroying: let the last commands reach every subscriber (bounded)."""
        ros_msgs.emit('done', node=NODE_NAME, cpu_time=time.process_time(), **self.status())
        try:
            self.publish_diagnostics()
            ros_msgs.wait_acked((self._cmd_pub, self._diag_pub), timeout)
        except Exception:  # the context may already be gone; nothing more to deliver
            pass


def _spin(node, executor, stop):
    while rclpy.ok() and not stop.is_set():
        executor.spin_once(timeout_sec=0.1)
    node.finish()


def main(args=None):
    """Console script ``controller_node``: ``[--executor single|events] [--ros-args ...]``."""
    return node_main.run_node(args, name='controller_node',
                              description='damper_control controller node',
                              make_node=ControllerNode, body=_spin,
                              default_executor=DEFAULT_EXECUTOR)


if __name__ == '__main__':
    sys.exit(main())
