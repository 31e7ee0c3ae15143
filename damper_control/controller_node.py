"""controller_node: the semi-active damper controller as a ROS 2 node (a thin adapter).

Subscribes to ``/suspension/ride_height`` (JointState: position = deflection, velocity = v_d
per damper), answers every sample with one ``/suspension/damping_cmd`` (JointState, effort =
damping coefficient in N s/m per damper, header stamp copied from the sample). All dampers
travel in one message. In the body-measurement modes (skyhook, add, sh_add, groundhook) it
also subscribes to ``/suspension/body_motion`` and pairs it with the ride-height sample of the
same stamp. The law itself is :func:`damper_control.laws.commands` (numba-compiled, warmed
up at start); nothing of it is written here.

Parameters (each declared with a descriptor; ``ros2 param describe`` shows the ranges):

- ``mode``: curve, passive, skyhook, add, sh_add, groundhook;
- ``dampers``: damper names (as in the ride_height message);
- ``c_min``, ``c_max`` (read-only): hard limits, N s/m, from the curve file;
- ``curve.form``, ``curve.velocities``, ``curve.coefficients`` (multipoint),
  ``curve.compression``, ``curve.rebound`` (empirical, polynomial): the curve, as written by
  optimize_curve / shipped in config/curves/ (load with ``--ros-args --params-file``);
- ``passive_c``, ``failsafe_c`` (N s/m, in [c_min, c_max]), ``sh_add_alpha`` (rad/s),
  ``sensor_timeout`` (s), ``velocity_cutoff_hz`` (the differentiator's corner, Hz);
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

Failsafe: a sample with a NaN/inf value is rejected and answered with ``failsafe_c``; when no
valid sample arrives for ``sensor_timeout`` (node clock: simulation time with use_sim_time)
one ``failsafe_c`` command is published; the next valid sample ends the failsafe state.

Ride height only: when the message carries positions but no velocities, v_d is estimated by
:class:`VelocityEstimator` (a filtered differentiator).
"""

import math
import sys
import time

import numpy as np
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from damper_control import curves, laws, ros_msgs
from damper_control.paths import config_path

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

# Used when config/controller.yaml cannot be read (an odd install): the shipped values.
_FALLBACK = {'mode': 'curve', 'dampers': ['qc'], 'passive_c': 1250.0, 'failsafe_c': 1250.0,
             'sensor_timeout': 0.02, 'sh_add_alpha': 9.27}


def default_curve_file():
    """Return the shipped default curve: config/curves/quarter_car_D.yaml."""
    return config_path('curves', f'{DEFAULT_MODEL}_{DEFAULT_GRADE}.yaml')


def _defaults():
    try:
        found = curves.read_node_params(config_path('controller.yaml'), NODE_NAME)
    except (FileNotFoundError, curves.CurveError):
        found = {}
    out = dict(_FALLBACK)
    out.update({k: v for k, v in found.items() if k in _FALLBACK})
    return out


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


class _State:
    """What the per-sample path reads: swapped as one object between two samples."""

    __slots__ = ('law', 'buf', 'failsafe_c')

    def __init__(self, law, buf, failsafe_c):
        self.law = law
        self.buf = buf
        self.failsafe_c = float(failsafe_c)


# ---------------------------------------------------------------------------- the node

def _descriptor(description, *, read_only=False, lo=None, hi=None, dynamic=False,
                constraints=''):
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    d = ParameterDescriptor(description=description, read_only=read_only,
                            dynamic_typing=dynamic, additional_constraints=constraints)
    if lo is not None and isinstance(lo, float):
        d.floating_point_range = [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]
    elif lo is not None:
        d.integer_range = [IntegerRange(from_value=lo, to_value=hi, step=1)]
    return d


class ControllerNode(Node):
    """The controller; ``executor_name`` is only reported in the diagnostics."""

    def __init__(self, executor_name='single', **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._executor_name = executor_name
        self._declare()
        values = self._values()
        try:
            law = build_law(values)
        except ValueError as exc:
            raise ValueError(f'{NODE_NAME}: invalid parameters: {exc}') from None
        self._state = _State(law, _Buffers(law.dampers, values['velocity_cutoff_hz']),
                             values['failsafe_c'])
        self._pending = None
        self._warm_up()
        # Counters (executor thread only).
        self.handled = 0
        self.rejected = 0
        self.failsafe_sent = 0
        self.body_stale = 0
        self.estimated = 0
        self.failsafe = ''
        self._last_stamp = -1
        self._last_answer = -1
        self._body_stamp = -1
        self._pending_stamp = None
        self._rx = 0
        self._rx_seen = 0
        self._quiet_ticks = 0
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
                                               ros_msgs.qos_profile('reliable', 10))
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
        self._make_watchdog(values['sensor_timeout'])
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
        self.declare_parameter('mode', d['mode'], _descriptor(
            'control law', constraints='one of ' + ', '.join(MODES)))
        self.declare_parameter('dampers', list(d['dampers']), _descriptor(
            'damper names, as in /suspension/ride_height (one command per name)',
            constraints='non-empty, unique, no "/"'))
        c_min = self.declare_parameter('c_min', curve.c_min, _descriptor(
            'hard lower limit of the damping coefficient, N s/m', read_only=True)).value
        c_max = self.declare_parameter('c_max', curve.c_max, _descriptor(
            'hard upper limit of the damping coefficient, N s/m', read_only=True)).value
        if not 0.0 <= c_min < c_max:
            raise ValueError(f'{NODE_NAME}: c_min, c_max: need 0 <= c_min < c_max, '
                             f'got {c_min}, {c_max}')
        given = curve.to_params()
        self.declare_parameter('curve.form', given['form'], _descriptor(
            'damping curve form', constraints='one of ' + ', '.join(curves.FORMS)))
        docs = {'velocities': 'multipoint breakpoints v_d, m/s, strictly increasing',
                'coefficients': 'multipoint coefficients, N s/m, within [c_min, c_max]',
                'compression': 'empirical/polynomial coefficients for v_d < 0 (4 values)',
                'rebound': 'empirical/polynomial coefficients for v_d >= 0 (4 values)'}
        for key, doc in docs.items():
            self.declare_parameter(f'curve.{key}', given.get(key),
                                   _descriptor(doc, dynamic=True))

        def mid(v):
            return float(min(max(float(v), c_min), c_max))
        self.declare_parameter('passive_c', mid(d['passive_c']), _descriptor(
            'coefficient of mode passive, N s/m', lo=float(c_min), hi=float(c_max)))
        self.declare_parameter('failsafe_c', mid(d['failsafe_c']), _descriptor(
            'fixed coefficient on a sensor fault, N s/m', lo=float(c_min), hi=float(c_max)))
        self.declare_parameter('sensor_timeout', float(d['sensor_timeout']), _descriptor(
            'time without a valid sample before failsafe, s (node clock)', lo=0.001, hi=10.0))
        self.declare_parameter('sh_add_alpha', float(d['sh_add_alpha']), _descriptor(
            'SH-ADD frequency selector alpha, rad/s', lo=0.0, hi=1.0e4))
        self.declare_parameter('velocity_cutoff_hz', 100.0, _descriptor(
            'corner frequency of the v_d estimator (used when velocity is absent), Hz',
            lo=1.0, hi=1.0e4))
        self.declare_parameter('qos', 'sensor', _descriptor(
            'subscription QoS: sensor (best effort) or reliable', read_only=True,
            constraints='sensor or reliable'))
        self.declare_parameter('qos_depth', ros_msgs.DEFAULT_DEPTH, _descriptor(
            'history depth of the reliable QoS (subscriptions and the command publisher)',
            read_only=True, lo=1, hi=100000))
        self.declare_parameter('sensor_depth', ros_msgs.SENSOR_DEPTH, _descriptor(
            'history depth of the best-effort (sensor) subscriptions', read_only=True,
            lo=1, hi=100000))
        self.declare_parameter('wait_cmd_subscribers', 0, _descriptor(
            'listen only once damping_cmd has this many subscribers', read_only=True,
            lo=0, hi=100))
        if self.get_parameter('qos').value not in ('sensor', 'reliable'):
            raise ValueError(f"{NODE_NAME}: qos: expected 'sensor' or 'reliable', got "
                             f'{self.get_parameter("qos").value!r}')

    def _values(self):
        names = ('mode', 'dampers', 'c_min', 'c_max', 'passive_c', 'failsafe_c',
                 'sensor_timeout', 'sh_add_alpha', 'velocity_cutoff_hz') + CURVE_KEYS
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
            VelocityEstimator(1, values['velocity_cutoff_hz'])
        except (ValueError, TypeError) as exc:
            self.get_logger().warn(f'rejected parameter change: {exc}')
            return SetParametersResult(successful=False, reason=str(exc))
        self._pending = (law, values)
        return SetParametersResult(successful=True)

    def _post_set(self, params):
        if self._pending is None:
            return
        law, values = self._pending
        self._pending = None
        old = self._state
        buf = old.buf
        names = {p.name for p in params}
        if law.dampers != old.law.dampers or 'velocity_cutoff_hz' in names:
            buf = _Buffers(law.dampers, values['velocity_cutoff_hz'])
            self._body_stamp = -1
            self._pending_stamp = None
        self._state = _State(law, buf, values['failsafe_c'])  # the one atomic swap
        if self._ride_sub is not None:
            self._sync_body_sub(law)
        if 'sensor_timeout' in names:
            self._make_watchdog(values['sensor_timeout'])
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

    def _make_watchdog(self, timeout):
        if self._watchdog is not None:
            self._watchdog.cancel()
            self.destroy_timer(self._watchdog)
        self._watchdog = self.create_timer(0.5 * float(timeout), self._check_sensor)

    # -- per-sample path
    def _on_ride(self, data):
        t0 = time.perf_counter_ns()
        st = self._state
        b = st.buf
        if self._pending_stamp is not None:
            # The body data of the previous sample never came: answer it with what we have.
            self.body_stale += 1
            self._answer(self._pending_stamp, st, t0)
        r = b.ride_pv.unpack(data)
        if r is not None:
            stamp = r[0]
            b.v[:] = r[1][b.m:]
        else:
            stamp = self._parse_ride_slow(data, st)
            if stamp is None:
                return
        if stamp <= self._last_stamp:
            self._reject(f'sample stamp {stamp} ns not after the previous {self._last_stamp}')
            return
        self._last_stamp = stamp
        if not math.isfinite(b.v.sum()):
            self.rejected += 1
            self._set_failsafe('invalid sample (NaN/inf)')
            self._send_failsafe(stamp, st, t0)
            return
        self._rx += 1
        if self.failsafe:
            self.failsafe = ''
        if st.law.needs_body and self._body_stamp != stamp:
            self._pending_stamp = stamp
            return
        self._answer(stamp, st, t0)

    def _parse_ride_slow(self, data, st):
        b = st.buf
        r = b.ride_p.unpack(data)
        try:
            if r is not None:
                stamp, pos = r[0], r[1]
                b.pos[:] = pos
                vel = None
            else:
                stamp, pos, vel, _ = ros_msgs.read_joint_state(data, st.law.dampers)
                if vel is None and pos is None:
                    raise ValueError('ride_height carries neither position nor velocity')
                if pos is not None:
                    b.pos[:] = pos
        except ValueError as exc:
            self._reject(str(exc))
            return None
        if vel is not None:
            b.v[:] = vel
            b.estimator.reset()
        else:
            if not math.isfinite(b.pos.sum()):
                b.v.fill(math.nan)
            else:
                b.estimator.update(b.pos, stamp, b.v)
                self.estimated += 1
        return stamp

    def _on_body(self, data):
        t0 = time.perf_counter_ns()
        st = self._state
        b = st.buf
        r = b.body_layout.unpack(data)
        m = b.m
        if r is not None:
            stamp = r[0]
            b.body[2 * m:] = r[1]
        else:
            try:
                stamp, _, vel, eff = ros_msgs.read_joint_state(data, b.body_names)
                if vel is None or eff is None:
                    raise ValueError('body_motion needs velocity and effort')
            except ValueError as exc:
                self._reject(f'body_motion: {exc}')
                return
            b.body[2 * m:4 * m] = vel
            b.body[4 * m:] = eff
        if not math.isfinite(b.body[2 * m:].sum()):
            self._reject('body_motion: NaN/inf')
            return
        b.zs[:] = b.body[2 * m:4 * m:2]
        b.zu[:] = b.body[2 * m + 1:4 * m:2]
        b.zsa[:] = b.body[4 * m::2]
        self._body_stamp = stamp
        if self._pending_stamp == stamp:
            self._answer(stamp, st, t0)

    def _answer(self, stamp, st, t0):
        self._pending_stamp = None
        if stamp <= self._last_answer:
            return
        b = st.buf
        law = st.law
        laws.commands(law.code, law.params, b.v, b.zs, b.zsa, b.zu, law.c_min, law.c_max,
                      b.out)
        self._cmd_pub.publish(b.cmd.encode(stamp, (), (), b.out))
        self._last_answer = stamp
        self.handled += 1
        n = self._lat_n
        self._lat[n & (_LAT_SIZE - 1)] = time.perf_counter_ns() - t0
        self._lat_n = n + 1

    def _send_failsafe(self, stamp, st, t0=None):
        b = st.buf
        b.out.fill(st.failsafe_c)
        self._cmd_pub.publish(b.cmd.encode(stamp, (), (), b.out))
        self._last_answer = max(self._last_answer, stamp)
        self.failsafe_sent += 1

    def _set_failsafe(self, reason):
        if self.failsafe != reason:
            self.get_logger().warn(f'failsafe: {reason}; commanding failsafe_c',
                                   throttle_duration_sec=1.0)
        self.failsafe = reason

    def _reject(self, reason):
        self.rejected += 1
        self.get_logger().warn(f'rejected sample: {reason}', throttle_duration_sec=1.0)

    def _check_sensor(self):
        if self._rx != self._rx_seen or self._rx == 0:
            self._rx_seen = self._rx
            self._quiet_ticks = 0
            return
        self._quiet_ticks += 1
        if self._quiet_ticks >= 2 and self.failsafe != 'sensor timeout':
            self._set_failsafe('sensor timeout')
            self._send_failsafe(self.get_clock().now().nanoseconds, self._state)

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

    def status(self, latency_window=_LAT_SIZE):
        """Diagnostic key/values (str -> str); latencies over the last ``latency_window``."""
        st = self._state
        law = st.law
        out = {'mode': law.mode, 'law': law.identity,
               'curve_id': f'{law.curve.form}:{law.curve.identity}',
               'dampers': ','.join(law.dampers), 'samples_handled': str(self.handled),
               'samples_rejected': str(self.rejected),
               'failsafe': 'true' if self.failsafe else 'false',
               'failsafe_reason': self.failsafe, 'failsafe_commands': str(self.failsafe_sent),
               'body_stale': str(self.body_stale), 'velocity_estimated': str(self.estimated),
               'executor': self._executor_name,
               'curve_placeholder': 'true' if law.curve.identity == self._placeholder_id
               else 'false'}
        out['latency_samples'] = str(min(self._lat_n, _LAT_SIZE, latency_window))
        for k, v in self.latency_percentiles(latency_window).items():
            out[f'callback_latency_{k}_us'] = f'{v:.1f}'
        return out

    def publish_diagnostics(self):
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        msg = DiagnosticArray()
        msg.header.stamp = ros_msgs.to_time(max(self._last_stamp, 0))
        status = DiagnosticStatus(name=f'{self.get_name()}: damper control',
                                  hardware_id='damper_control')
        if self.failsafe:
            status.level = DiagnosticStatus.WARN
            status.message = f'failsafe: {self.failsafe}'
        else:
            status.level = DiagnosticStatus.OK
            status.message = f'{self._state.law.mode}: {self.handled} samples'
        status.values = [KeyValue(key=k, value=v)
                         for k, v in self.status(_LAT_RECENT).items()]
        msg.status = [status]
        self._diag_pub.publish(msg)

    def finish(self, timeout=2.0):
        """Before destroying: let the last commands reach every subscriber (bounded)."""
        ros_msgs.emit('done', node=NODE_NAME, cpu_time=time.process_time(), **self.status())
        try:
            self.publish_diagnostics()
            ros_msgs.wait_acked((self._cmd_pub, self._diag_pub), timeout)
        except Exception:  # the context may already be gone; nothing more to deliver
            pass


def main(args=None):
    """Console script ``controller_node``: ``[--executor single|events] [--ros-args ...]``."""
    argv = sys.argv if args is None else args
    opts, ros_argv = ros_msgs.split_cli(argv, 'damper_control controller node')
    executor_name = opts.executor or DEFAULT_EXECUTOR
    rclpy.init(args=ros_argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = ros_msgs.StopFlag()
    node = None
    executor = None
    try:
        node = ControllerNode(executor_name)
        executor = ros_msgs.make_executor(executor_name)
        executor.add_node(node)
        ros_msgs.settle_heap()
        while rclpy.ok() and not stop.is_set():
            executor.spin_once(timeout_sec=0.1)
        node.finish()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except ValueError as exc:
        print(f'controller_node: {exc}', file=sys.stderr)
        return 1
    finally:
        ros_msgs.shutdown_executor(executor)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
