"""controller_node: the semi-active damper controller as a managed ROS 2 node (an adapter).

Subscribes to ``/suspension/ride_height`` (JointState: position = deflection, velocity = v_d
per damper), answers every sample with one ``/suspension/damping_cmd`` (JointState, effort =
damping coefficient in N s/m per damper, header stamp copied from the sample). All dampers
travel in one message. In the body-measurement modes (skyhook, add, sh_add, groundhook) it
also subscribes to ``/suspension/body_motion``. Everything between a decoded message and
its command (checks, graded fail-safe, watchdog, hysteresis, the law) is
:class:`damper_control.core.guard.SampleGuard`; this node subscribes, decodes, publishes,
holds the parameters and reports diagnostics.

Lifecycle (``rclpy.lifecycle``; ``ros2 lifecycle set /controller_node <transition>``):

- *configure* loads and validates everything (law, curve, limits, damper map, guard
  parameters) and builds the guard; a failure stays unconfigured with the reason logged;
- *activate* starts listening and commanding (after ``wait_cmd_subscribers`` readers of
  the command topic matched) and starts the watchdog;
- *deactivate* stops listening and commands ``failsafe_c`` on every damper once; so do
  *shutdown* and an error, when they leave the active state; *cleanup* drops the guard (a
  later configure starts with fresh stages: the reconfigure that also clears a latch);
- ``autostart`` (read-only, default true): configure and activate at start, as a plain
  node did (``ros2 run``, run_scenario); ``autostart:=false`` waits unconfigured for a
  lifecycle manager. A signal (SIGINT/SIGTERM) deactivates the node first (failsafe_c
  once) when ``failsafe_on_stop`` (read-only, default true); run_scenario and the launch
  file set it false, so that a recorded run ends as the inproc one does (no extra command).

No command leaves before activate. An exception in a sample callback is counted
(``fault.internal_error``) and answered with ``failsafe_c``, never with silence.

Parameters: one declaration table (:data:`PARAMETERS`: name, default, description, range,
read-only), defaults from config/controller.yaml and the curve file; ``ros2 param describe``
shows the ranges. A bad value at start gives one line naming it and exit code 2
(:mod:`damper_control.ros.node_main`).
Run-time changes are validated in the set-parameters callback (the whole new set, with
arrays as rclpy hands them: ``array.array`` or lists) and applied between two samples; an
invalid change is refused with its reason and the running law stays. A curve change that
alters lengths or the form must be sent in one ``set_parameters_atomically`` call. A
change of ``dampers`` or ``velocity_cutoff_hz`` builds a new guard (stages start afresh).

- ``mode``: curve, passive, skyhook, add, sh_add, groundhook; ``dampers``: damper names;
- ``model`` (read-only): the vehicle whose damper bounds the hard limits: c_min and c_max
  must lie within config/<model>.yaml's c_min, c_max (the damper cannot do more);
- ``c_min``, ``c_max`` (read-only): hard limits, N s/m, from the curve file;
- ``curve.*``: the curve as optimize_curve writes it; ``passive_c``, ``failsafe_c``
  (N s/m, in [c_min, c_max]), ``sh_add_alpha`` (rad/s), ``velocity_cutoff_hz`` (Hz);
- the guard (core/guard.py documents the stage machine): ``max_velocity``,
  ``max_deflection``, ``max_accel``, ``sensor_timeout``, ``watchdog_period``,
  ``recovery_samples``, ``substitute_time``, ``latch_count``, ``latch_window``;
- ``qos``, ``qos_depth``, ``sensor_depth``, ``wait_cmd_subscribers`` (read-only);
- real-time (read-only, applied at start; a refusal is one log line and the
  ``realtime`` value of /diagnostics, the node runs on): ``rt_priority`` (SCHED_FIFO
  1..98, 0 off), ``rt_mlockall``, ``rt_cpus`` (a CPU list like ``1`` or ``0-1``).

Service ``~/reset_failsafe`` (std_srvs/Trigger): clears the latched dampers (they then
recover through the failsafe hysteresis).

/diagnostics (1 Hz, and at once after a stage change): one status ``controller_node:
damper control`` (ERROR while a damper is in failsafe, WARN with substitutes or new faults,
OK, STALE when not active) with the counters, and one ``controller_node: damper <name>``
per damper: OK (ok), WARN (substitute), ERROR (failsafe, latched), STALE (no valid sample
yet or not active). The recorder writes them into the bag. ``watchdog_late_us``: how long
after the sensor timeout the failsafe of the last timeout left (the watchdog's own delay).

Watchdog: a timer on the node clock that the guard reschedules by the moment the sensor
timeout would expire (``SampleGuard.tick`` returns it). The timer fires 1 ms before that
moment (about once per timeout while samples flow); within the last millisecond the node's
spin loop polls the executor without blocking and runs the watchdog at the timeout itself,
so failsafe leaves within the poll's latency (tens of us), not the timer's (0.2-0.8 ms
here), and samples are served up to the last moment. The sample path pays nothing for it
beyond reading the system clock (the spin loop reads one attribute per event).
"""

import math
import struct
import sys
import time

import numpy as np
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from rclpy.parameter import Parameter

from damper_control.bag.cdr import decode_joint_state
from damper_control.core import control_params, curves, guard as core_guard, laws
from damper_control.core.control_params import build_law, build_valve, GuardConfig, MODES
from damper_control.core.guard import SampleGuard
from damper_control.core.paths import config_path
from damper_control.ros import msgs as ros_msgs, node_main, realtime
from damper_control.ros.node_main import descriptor

NODE_NAME = control_params.NODE_NAME
DEFAULT_MODEL = 'quarter_car'
DEFAULT_GRADE = 'D'
# The executor main() uses; bench/bench_controller.py measures both (see its docstring).
DEFAULT_EXECUTOR = 'events'
_LAT_SIZE = 1 << 16  # ring of callback latencies (ns): 65 s at 1 kHz
_LAT_RECENT = 4096  # the 1 Hz diagnostics report the latest ones only (cheap, and current)
_STAMP_LIMIT = core_guard.STAMP_LIMIT
_MIN_TICK_NS = 100_000  # the watchdog timer never runs more often than every 0.1 ms
# The watchdog timer wakes this long before the sensor timeout; the node's spin loop then
# polls the executor up to the timeout itself (:meth:`ControllerNode.poll_deadline`).
# Measured here (2 cores, load ~5): an EventsExecutor timer fires 0.2 ms late at the median
# and up to 0.75 ms at p99 even at SCHED_FIFO (spin_once's own timeout 0.15 / 0.3 ms); the
# poll lands within 0.05 ms (p99). 1 ms covers the timer's p99 with room; it costs at most
# 1 ms of polling per sensor timeout, and nothing while samples flow.
_EARLY_NS = 1_000_000

__all__ = ['ControllerNode', 'main']


def default_curve_file():
    """Return the shipped default curve: config/curves/quarter_car_D.yaml."""
    return config_path('curves', f'{DEFAULT_MODEL}_{DEFAULT_GRADE}.yaml')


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


def _readable_stamp(data):
    """Return the stamp of a message too broken to decode (None without 12 bytes)."""
    try:
        return ros_msgs.stamp_of(data)
    except (TypeError, ValueError, struct.error):
        return None


# The declaration table: (name, default, description, options). A default written as
# 'yaml' comes from config/controller.yaml, 'curve' from the curve file, 'limits' is
# [c_min, c_max] (the range of passive_c and failsafe_c). Options: lo/hi (the range),
# read_only, dynamic (typing), constraints.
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
    ('qos', 'sensor', 'subscription QoS: sensor (best effort) or reliable',
     {'read_only': True, 'constraints': 'sensor or reliable'}),
    ('qos_depth', ros_msgs.DEFAULT_DEPTH, 'history depth of the reliable QoS (subscriptions '
     'and the command publisher)', {'read_only': True, 'lo': 1, 'hi': 100000}),
    ('sensor_depth', ros_msgs.SENSOR_DEPTH, 'history depth of the best-effort (sensor) '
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
     {'read_only': True, 'lo': 0, 'hi': realtime.PRIORITY_MAX}),
    ('curve_set_file', 'yaml', 'curve-set file scheduled by the online road estimate (mode '
     "curve, multipoint cells on one breakpoint set); '' for the curve.* parameters",
     {'read_only': True}),
    ('speed_kmh', 'yaml', 'vehicle speed used until /vehicle/twist arrives, km/h (0: no '
     'speed, the default curve)', {'read_only': True, 'lo': 0.0, 'hi': 300.0}),
    ('rt_mlockall', 'yaml', 'lock current and future memory pages at start',
     {'read_only': True}),
    ('rt_cpus', 'yaml', "CPU set of the process at start: a CPU list like taskset's ('1', "
     "'0,2', '0-3'; '': all), an integer or an integer array",
     {'read_only': True, 'dynamic': True}),
)
_RUNTIME = tuple(name for name, _, _, opts in PARAMETERS if not opts.get('read_only'))
_TYPE_WORDS = {Parameter.Type.BOOL: 'a boolean', Parameter.Type.INTEGER: 'an integer',
               Parameter.Type.DOUBLE: 'a double (write 100.0, not 100)',
               Parameter.Type.STRING: 'a string', Parameter.Type.STRING_ARRAY:
               'a list of strings like [fl, fr]', Parameter.Type.DOUBLE_ARRAY:
               'a list of doubles like [1.0, 2.0]', Parameter.Type.INTEGER_ARRAY:
               'a list of integers'}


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


class ControllerNode(LifecycleNode):
    """The controller; ``executor_name`` is only reported in the diagnostics."""

    def __init__(self, executor_name='single', **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        self._executor_name = executor_name
        self.state_label = 'unconfigured'
        self.config_error = ''
        self._guard = None
        # The guard while active, else None: the sample callbacks answer through it only
        # (a message the executor had queued before a deactivate gets no command).
        self._live = None
        self._road = None  # the road scheduler of a curve set (None: a single curve)
        self._twist_sub = None
        self._twist_seen = False
        self._pending = None
        self._cmd_pub = None
        self._cur_pub = None  # valve currents, with a damper map
        self._valve = None
        self._ride_sub = None
        self._body_sub = None
        self._gate = None
        self._watchdog = None
        self._period_ns = 0
        self._deadline = 0  # a sensor timeout within _EARLY_NS (node clock, ns; 0: none)
        self._timeout_late_ns = None  # the last timeout's failsafe after the timeout, ns
        self._faults_reported = 0
        self._lat = np.zeros(_LAT_SIZE, dtype=np.int64)
        self._lat_n = 0
        self._clock = self.get_clock()
        self._sim = False
        self._autostarting = False
        self._declare()
        self.realtime = realtime.apply_at_start(
            NODE_NAME, *(self.get_parameter(k).value
                         for k in ('rt_priority', 'rt_mlockall', 'rt_cpus')))
        from diagnostic_msgs.msg import DiagnosticArray
        from sensor_msgs.msg import JointState
        from std_srvs.srv import Trigger
        self._JointState = JointState
        self._diag_pub = self.create_publisher(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS,
                                               ros_msgs.qos_profile('reliable',
                                                                    ros_msgs.DIAGNOSTICS_DEPTH))
        self._diag_timer = self.create_timer(1.0, self.publish_diagnostics,
                                             clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._reset_srv = self.create_service(Trigger, '~/reset_failsafe', self._on_reset)
        self.add_on_set_parameters_callback(self._on_set)
        self.add_post_set_parameters_callback(self._post_set)
        self._autostarting = bool(self.get_parameter('autostart').value)
        if self._autostarting:
            if self.trigger_configure() != TransitionCallbackReturn.SUCCESS:
                raise ValueError(f'invalid parameters: {self.config_error}')
            if self.trigger_activate() != TransitionCallbackReturn.SUCCESS:
                raise ValueError(f'activate failed: {self.config_error}')
        self._autostarting = False

    # -- parameters
    def _declare(self):
        """Declare the table; a refused start-up value is one ValueError naming it."""
        d = control_params.default_values()
        curve, prov = curves.load_curve(default_curve_file())
        # The shipped curve may be a marked placeholder: say so in the diagnostics.
        self._placeholder_id = curve.identity if prov.get('placeholder') else None
        from_curve = dict(curve.to_params(), c_min=curve.c_min, c_max=curve.c_max)
        limits = None
        for name, default, doc, opts in PARAMETERS:
            opts = dict(opts)
            if default == 'yaml':
                if name not in d:
                    raise ValueError(f'config/controller.yaml: {NODE_NAME}.ros__parameters '
                                     f'lacks {name}')
                default = d[name]
                if isinstance(default, list):
                    default = list(default)
            elif default == 'curve':
                default = from_curve.get(name.split('.', 1)[-1])
            if opts.get('lo') == 'limits':
                opts['lo'], opts['hi'] = limits
                default = float(min(max(float(default), limits[0]), limits[1]))
            elif isinstance(opts.get('lo'), float) and isinstance(default, int):
                default = float(default)
            value = self._declare_one(name, default, descriptor(doc, **opts))
            if name == 'c_max':
                c_min = self.get_parameter('c_min').value
                if not (0.0 <= c_min < value and math.isfinite(value)):
                    raise ValueError('c_min, c_max: need 0 <= c_min < c_max, '
                                     f'got {c_min}, {value}')
                limits = (float(c_min), float(value))
        # model is read-only: its damper's limits are read once, not at every change.
        self._damper_limits = damper_limits(self.get_parameter('model').value)
        if self.get_parameter('qos').value not in ('sensor', 'reliable'):
            raise ValueError(f"qos: expected 'sensor' or 'reliable', got "
                             f'{self.get_parameter("qos").value!r}')

    def _declare_one(self, name, default, descriptor):
        from rclpy.exceptions import (InvalidParameterTypeException,
                                      InvalidParameterValueException)
        try:
            return self.declare_parameter(name, default, descriptor).value
        except InvalidParameterTypeException:
            given = self._overrides_type(name)
            want = Parameter.Type.from_parameter_value(default) if default is not None \
                else None
            raise ValueError(f'{name}: expected {_TYPE_WORDS.get(want, want)}, '
                             f'got {given}') from None
        except InvalidParameterValueException:
            rng = descriptor.floating_point_range or descriptor.integer_range
            text = f'[{rng[0].from_value}, {rng[0].to_value}]' if rng else 'its range'
            raise ValueError(f'{name}: {self._overrides_type(name)} outside '
                             f'{text}') from None

    def _overrides_type(self, name):
        p = self._parameter_overrides.get(name)
        if p is None:
            return 'an invalid value'
        return f'{p.type_.name.lower()} {p.value!r}'

    def _values(self):
        names = [name for name, _, _, _ in PARAMETERS]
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
            law, config = validate(values, self._damper_limits)
        except (ValueError, TypeError) as exc:
            self.get_logger().warn(f'rejected parameter change: {exc}')
            return SetParametersResult(successful=False, reason=str(exc))
        self._pending = (law, config)
        return SetParametersResult(successful=True)

    def _post_set(self, params):
        if self._pending is None:
            return
        law, config = self._pending
        self._pending = None
        g = self._guard
        if g is None:
            return  # not configured: configure reads the parameters
        old = g.law
        if law.dampers != g.names or config.velocity_cutoff_hz != g.config.velocity_cutoff_hz:
            self._make_guard(law, config)
        else:
            g.replace(law, config)  # between two samples: the executor runs one callback
        if self._road is not None:
            self._guard.law.params = self._road.packed  # the set's blend stays in charge
        if self._ride_sub is not None:
            self._sync_body_sub(law)
        if self._watchdog is not None:
            now = self._clock.now().nanoseconds
            self._schedule(now, now + _MIN_TICK_NS)  # the guard tells the next time then
        if law.identity != old.identity or law.dampers != old.dampers:
            self.get_logger().info(f'law now {law.identity} (mode {law.mode}), dampers '
                                   f'{list(law.dampers)}')

    # -- lifecycle
    def on_configure(self, state):
        """Load and validate everything, build the guard and the command publisher."""
        try:
            law, config = validate(self._values(), self._damper_limits)
        except (ValueError, TypeError) as exc:
            self.config_error = str(exc)
            if not self._autostarting:  # else main() prints it: one line
                self.get_logger().error(f'configure refused: {exc}')
            return TransitionCallbackReturn.FAILURE
        try:
            self._valve = build_valve(self._values())
        except (ValueError, TypeError) as exc:
            self.config_error = str(exc)
            if not self._autostarting:
                self.get_logger().error(f'configure refused: {exc}')
            return TransitionCallbackReturn.FAILURE
        self._make_guard(law, config)
        try:
            self._road = self._make_road(law)
        except (ValueError, OSError) as exc:
            self.config_error = f'curve_set_file: {exc}'
            if not self._autostarting:
                self.get_logger().error(f'configure refused: {self.config_error}')
            self._guard = None
            return TransitionCallbackReturn.FAILURE
        self._warm_up()
        qos = self.get_parameter('qos').value
        depth = self.get_parameter('qos_depth').value
        sub_depth = self.get_parameter('sensor_depth').value if qos == 'sensor' else depth
        self._sub_qos = ros_msgs.qos_profile(qos, sub_depth)
        self._cmd_pub = self.create_publisher(self._JointState, ros_msgs.TOPIC_DAMPING_CMD,
                                              ros_msgs.qos_profile('reliable', depth))
        if self._valve is not None:
            self._cur_pub = self.create_publisher(
                self._JointState, ros_msgs.TOPIC_DAMPER_CURRENT,
                ros_msgs.qos_profile('reliable', depth))
        self.state_label = 'inactive'
        self.get_logger().info(f'configured: mode {law.mode}, law {law.identity}, dampers '
                               f'{list(law.dampers)}, limits [{law.c_min}, {law.c_max}] N s/m')
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state):
        """Start listening (after the command readers matched) and the watchdog."""
        self._wait_subs = self.get_parameter('wait_cmd_subscribers').value
        if self._wait_subs > 0:
            # Steady clock: with use_sim_time the node clock stands still until /clock runs.
            self._gate = self.create_timer(0.01, self._check_gate,
                                           clock=Clock(clock_type=ClockType.STEADY_TIME))
        else:
            self._start_listening()
        self._period_ns = int(round(self._guard.config.watchdog_period * 1e9))
        self._watchdog = self.create_timer(self._period_ns * 1e-9, self._tick)
        self._live = self._guard
        self.state_label = 'active'
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state):
        """Stop listening and the watchdog; command failsafe_c once."""
        self._leave_active()
        self.state_label = 'inactive'
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state):
        """Drop the guard and the command publisher (back to unconfigured)."""
        self._teardown()
        self.state_label = 'unconfigured'
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state):
        """From active: failsafe_c once; then release everything."""
        if state.label == 'active':
            self._leave_active()
        self._teardown()
        self.state_label = 'finalized'
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state):
        """Handle a raising transition: failsafe_c (if a publisher exists), unconfigured."""
        self.get_logger().error(f'error in a transition from {state.label}: failsafe')
        try:
            self._leave_active()
        finally:
            self._teardown()
        self.state_label = 'unconfigured'
        return TransitionCallbackReturn.SUCCESS

    def _leave_active(self):
        self._live = None
        self._stop_listening()
        self._deadline = 0
        if self._watchdog is not None:
            self._watchdog.cancel()
            self.destroy_timer(self._watchdog)
            self._watchdog = None
        if self._guard is not None and self._cmd_pub is not None:
            self._guard.command_failsafe(self._clock.now().nanoseconds)
            self._write_logs()

    def _teardown(self):
        self._stop_listening()
        if self._cmd_pub is not None:
            # The failsafe command of the transition must reach its readers first.
            ros_msgs.wait_acked(tuple(p for p in (self._cmd_pub, self._cur_pub)
                                      if p is not None), 0.5)
            self.destroy_publisher(self._cmd_pub)
            self._cmd_pub = None
        self._live = None
        if self._cur_pub is not None:
            self.destroy_publisher(self._cur_pub)
            self._cur_pub = None
        self._guard = None
        self._road = None

    def _make_road(self, law):
        """Return the road scheduler of ``curve_set_file`` (None if ''), its curve in law.

        The guard evaluates the curve law on the scheduler's live blend (its packed array is
        the law's parameters): the sample path is unchanged; :meth:`_publish` feeds it back.
        """
        path = self.get_parameter('curve_set_file').value
        if not path:
            return None
        # Here only, so that a node without a set loads no simulator module (nor scipy).
        from damper_control.core import road_estimate
        from damper_control.core.curve_set import load_curve_set
        from sim_plant.models import load_plant
        cset = load_curve_set(path)
        if law.mode != 'curve':
            raise ValueError(f'{path}: a curve set needs mode curve, not {law.mode}')
        if not cset.coefficient_blend:
            raise ValueError(f'{path}: the node schedules multipoint cells on one breakpoint '
                             'set only')
        if cset.c_min < law.c_min or cset.c_max > law.c_max:
            raise ValueError(f'{path}: limits [{cset.c_min}, {cset.c_max}] outside '
                             f'[{law.c_min}, {law.c_max}]')
        plant, dt = load_plant(self.get_parameter('model').value)
        if plant.n_dampers != len(law.dampers):
            raise ValueError(f'{path}: the model has {plant.n_dampers} dampers, the node '
                             f'{len(law.dampers)}')
        params = road_estimate.ScheduleParams.from_params(
            dict(control_params.default_values()['road_schedule']))
        sched = road_estimate.RoadScheduler(cset, road_estimate.response_table(plant),
                                            len(law.dampers), dt, params)
        self._guard.law.params = sched.packed
        return sched

    def _on_twist(self, msg):
        """Take the vehicle speed (geometry_msgs/TwistStamped linear.x, m/s)."""
        road = self._road
        if road is None:  # queued before a cleanup
            return
        st = msg.header.stamp
        self._twist_seen = True
        # Seconds as _publish computes a sample's (ns * 1e-9): the same float for one stamp.
        road.set_speed((st.sec * 1_000_000_000 + st.nanosec) * 1e-9, float(msg.twist.linear.x))

    def _make_guard(self, law, config):
        self._guard = SampleGuard(law, config, self._publish, valve=self._valve)
        if self._live is not None:  # a new guard while active (dampers changed)
            self._live = self._guard
        m = len(law.dampers)
        self._ride_pv = ros_msgs.JointLayout(law.dampers, m, m, 0)
        self._ride_p = ros_msgs.JointLayout(law.dampers, m, 0, 0)
        self._cmd_layout = ros_msgs.JointLayout(law.dampers, 0, 0, m)
        self._body_layout = ros_msgs.JointLayout(self._guard.body_names, 0, 2 * m, 2 * m)

    def _warm_up(self):
        """Compile (or load from cache) the law for every mode, off the sample path."""
        g = self._guard
        values = self._values()
        for mode in MODES:
            law = build_law(dict(values, mode=mode))
            laws.commands(law.code, law.params, g.v, g.zs, g.zsa, g.zu, law.c_min, law.c_max,
                          g.out)
        self._cmd_layout.encode(0, (), (), g.out)
        self._ride_pv.unpack(self._ride_pv.encode(0, g.v, g.v))

    def _check_gate(self):
        # With a map the plant listens to the currents: count their readers.
        if (self._cur_pub or self._cmd_pub).get_subscription_count() >= self._wait_subs:
            self._gate.cancel()
            self.destroy_timer(self._gate)
            self._gate = None
            self._start_listening()

    def _start_listening(self):
        self._sim = self._clock.ros_time_is_active
        if self._road is not None:
            from geometry_msgs.msg import TwistStamped
            self._speed_param = self.get_parameter('speed_kmh').value / 3.6
            # The sensors' QoS: reliable in a lockstep run, where a lost speed step would
            # change the schedule (best effort, sensor, otherwise).
            self._twist_sub = self.create_subscription(
                TwistStamped, ros_msgs.TOPIC_VEHICLE_TWIST, self._on_twist, self._sub_qos)
        self._ride_sub = self.create_subscription(
            self._JointState, ros_msgs.TOPIC_RIDE_HEIGHT, self._on_ride, self._sub_qos,
            raw=True)
        self._sync_body_sub(self._guard.law)
        ros_msgs.emit('ready', node=NODE_NAME, mode=self._guard.law.mode,
                      law=self._guard.law.identity)

    def _stop_listening(self):
        if self._gate is not None:
            self._gate.cancel()
            self.destroy_timer(self._gate)
            self._gate = None
        for attr in ('_ride_sub', '_body_sub', '_twist_sub'):
            sub = getattr(self, attr)
            if sub is not None:
                self.destroy_subscription(sub)
                setattr(self, attr, None)

    def _sync_body_sub(self, law):
        if law.needs_body and self._body_sub is None:
            self._body_sub = self.create_subscription(
                self._JointState, ros_msgs.TOPIC_BODY_MOTION, self._on_body, self._sub_qos,
                raw=True)
        elif not law.needs_body and self._body_sub is not None:
            self.destroy_subscription(self._body_sub)
            self._body_sub = None

    # -- per-sample path
    def _publish(self, stamp, out):
        """Publish one command message (the guard's emit); with a map its currents too."""
        self._cmd_pub.publish(self._cmd_layout.encode(stamp, (), (), out))
        if self._cur_pub is not None:
            self._cur_pub.publish(self._cmd_layout.encode(stamp, (), (), self._guard.current))
        road = self._road
        if road is not None:
            t = stamp * 1e-9
            if not self._twist_seen:
                road.set_speed(t, self._speed_param)
            g = self._guard
            road.observe(t, g.position, g.v, out)

    def _rx(self):
        # The node clock of the watchdog: the system clock unless simulation time runs
        # (time.time_ns is rcl's system clock at a 50th of Clock.now()'s cost).
        return self._clock.now().nanoseconds if self._sim else time.time_ns()

    def _on_ride(self, data):
        t0 = time.perf_counter_ns()
        g = self._live
        if g is None:  # queued before a deactivate: no command leaves while inactive
            return
        try:
            r = self._ride_pv.unpack(data)
            if r is not None:
                g.ride_fixed(r[0], None, None, self._rx(), values=r[1])
            else:
                self._on_ride_other(data, g)
        except Exception as exc:  # never silence: failsafe, counted, logged off the path
            self._internal_error(data, exc)
        n = self._lat_n
        self._lat[n & (_LAT_SIZE - 1)] = time.perf_counter_ns() - t0
        self._lat_n = n + 1

    def _on_ride_other(self, data, g):
        """Any other ride_height layout (the general decoder, names in any order)."""
        r = self._ride_p.unpack(data)
        if r is not None:
            g.ride(r[0], r[1], None, self._rx())
            return
        try:
            msg = decode_joint_state(data)
        except (ValueError, TypeError) as exc:
            g.reject('undecodable', str(exc), _readable_stamp(data))
            return
        g.ride(msg.stamp_ns, msg.position, msg.velocity, self._rx(), names=msg.names,
               n_effort=msg.effort.size)

    def _on_body(self, data):
        g = self._live
        if g is None:
            return
        try:
            r = self._body_layout.unpack(data)
            m2 = 2 * g.m
            if r is not None:
                g.body(r[0], None, r[1][:m2], r[1][m2:])
                return
            try:
                msg = decode_joint_state(data)
            except (ValueError, TypeError) as exc:
                g._fault('body.undecodable', f'body_motion: {exc}')
                return
            g.body(msg.stamp_ns, msg.names, msg.velocity, msg.effort, msg.position.size)
        except Exception as exc:
            self._internal_error(None, exc)

    def _internal_error(self, data, exc):
        """Count a bug or a broken guard and command failsafe_c with the stamp."""
        g = self._guard
        stamp = _readable_stamp(data) if data is not None else None
        try:
            g.reject('internal_error', f'{type(exc).__name__}: {exc}', stamp)
        except Exception:  # the guard itself is broken: encode the failsafe here
            if stamp is not None and -_STAMP_LIMIT <= stamp < _STAMP_LIMIT:
                out = np.full(len(self._cmd_layout.names), g.config.failsafe_c)
                if g.valve is not None:
                    g.current.fill(g.valve.failsafe_current)
                self._publish(stamp, out)

    def _tick(self):
        """Run the watchdog: the guard's command first, then logs and diagnostics."""
        g = self._guard
        if g is None or self._watchdog is None:
            return
        now = self._clock.now().nanoseconds
        self._sim = self._clock.ros_time_is_active
        was_out = g.timed_out
        due = g.tick(now)
        if g.timed_out and not was_out:  # how late the timeout's failsafe left (diagnostics)
            self._timeout_late_ns = now - g.rx_last - int(round(g.config.sensor_timeout * 1e9))
        self._schedule(now, due)
        if g.events:
            self._write_logs()
            self.publish_diagnostics()

    def poll_deadline(self, executor):
        """Spin ``executor`` without blocking up to the pending sensor timeout, then tick.

        The spin loop calls this while :attr:`_deadline` is set (the watchdog timer woke
        ``_EARLY_NS`` before the timeout): samples are still served as they come, and the
        failsafe leaves at the timeout itself, not a timer latency after it. A valid sample
        ends the wait at once (the tick then re-arms the timer for the new timeout).
        """
        deadline, g = self._deadline, self._guard
        rx = g.rx_last if g is not None else None
        while (time.time_ns() < deadline and self._guard is g and g is not None
               and g.rx_last == rx):
            executor.spin_once(timeout_sec=0.0)
        self._deadline = 0
        self._tick()

    def _schedule(self, now, due):
        """Set the watchdog timer to fire at ``due`` (node clock, ns).

        The first failsafe of a sensor timeout is the one that must be on time: the timer
        is set ``_EARLY_NS`` before it, and within that the deadline is handed to the spin
        loop (:meth:`poll_deadline`) while the timer stays armed for the timeout itself
        (another executor than the node's own loop still gets the watchdog on time, less
        its latency). Under simulation time the timer alone runs (it follows /clock).
        """
        g = self._guard
        if not self._sim and g.rx_last is not None and not g.timed_out:
            if due - now > _EARLY_NS:
                due -= _EARLY_NS
            else:
                self._deadline = due
        period = max(int(due - now), _MIN_TICK_NS)
        if period != self._period_ns:
            self._watchdog.timer_period_ns = period
            self._period_ns = period
        self._watchdog.reset()

    def _write_logs(self):
        g = self._guard
        if g is None:
            return
        queue, g.events = g.events, []
        logger = self.get_logger()
        for level, text in queue:  # one call site per level: rclpy insists
            if level == 'error':
                logger.error(text)
            elif level == 'warn':
                logger.warn(text)
            else:
                logger.info(text)

    def _on_reset(self, request, response):
        g = self._guard
        if g is None:
            response.success = False
            response.message = f'not configured (state {self.state_label})'
            return response
        freed = g.reset()
        response.success = True
        response.message = (f'unlatched {", ".join(freed)}: failsafe until '
                            f'{g.config.recovery_samples} valid samples' if freed else
                            'no damper was latched')
        self._write_logs()
        self.publish_diagnostics()
        return response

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
        return self._guard.failsafe_reason() if self._guard is not None else ''

    def status(self, latency_window=_LAT_SIZE):
        """Diagnostic key/values (str -> str); latencies over the last ``latency_window``."""
        out = {'lifecycle_state': self.state_label, 'executor': self._executor_name,
               'realtime': realtime.summary(self.realtime)}
        g = self._guard
        if g is None:
            return out
        law = g.law
        reason = g.failsafe_reason()
        out.update({
            'mode': law.mode, 'law': law.identity,
            'curve_id': f'{law.curve.form}:{law.curve.identity}',
            'dampers': ','.join(law.dampers), 'samples_handled': str(g.handled),
            'samples_rejected': str(g.rejected),
            'failsafe': 'true' if reason else 'false',
            'failsafe_reason': reason, 'failsafe_commands': str(g.failsafe_sent),
            'failsafe_entries': str(g.failsafe_entries), 'latches': str(g.latches),
            'failsafe_dampers': ','.join(g.in_failsafe()),
            'failsafe_c': str(g.config.failsafe_c), 'last_fault': g.last_fault,
            'body_stale': str(g.body_stale), 'velocity_estimated': str(g.estimated),
            'curve_placeholder': 'true' if law.curve.identity == self._placeholder_id
            else 'false'})
        if g.valve is not None:
            out.update({'damper_map': g.valve.map.name,
                        'failsafe_current': str(g.valve.failsafe_current)})
        road = self._road
        if road is not None:
            out.update({'road_class': road.grade, 'road_gq': f'{road.gq:.6g}',
                        'road_switches': str(road.switches), 'road_fallback': road.fallback})
        for cause, n in g.faults.items():
            out[f'fault.{cause}'] = str(n)
        for i, (name, stage) in enumerate(g.damper_stages()):
            out[f'stage.{name}'] = stage
            if g.failsafe_samples[i]:
                out[f'failsafe_samples.{name}'] = str(int(g.failsafe_samples[i]))
            if g.substituted[i]:
                out[f'substituted.{name}'] = str(int(g.substituted[i]))
        if self._timeout_late_ns is not None:
            out['watchdog_late_us'] = f'{self._timeout_late_ns * 1e-3:.1f}'
        out['latency_samples'] = str(min(self._lat_n, _LAT_SIZE, latency_window))
        for k, v in self.latency_percentiles(latency_window).items():
            out[f'callback_latency_{k}_us'] = f'{v:.1f}'
        return out

    def publish_diagnostics(self):
        """Publish the node's status and one per damper (DiagnosticArray); return the first."""
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        msg = DiagnosticArray()
        g = self._guard
        last = g.last_stamp if g is not None else 0
        msg.header.stamp = ros_msgs.to_time(min(max(last, 0), _STAMP_LIMIT - 1))
        prefix = self.get_name()
        status = DiagnosticStatus(name=f'{prefix}: damper control', hardware_id='damper_control')
        values = self.status(_LAT_RECENT)
        statuses = [status]
        if g is None or self.state_label != 'active':
            status.level = DiagnosticStatus.STALE
            status.message = f'{self.state_label}: not commanding'
            if g is not None and values.get('failsafe') == 'true':
                status.message += f' ({values["failsafe_reason"]})'
        else:
            n_faults = sum(g.faults.values())
            stages = g.damper_stages()
            if values['failsafe'] == 'true':
                status.level = DiagnosticStatus.ERROR
                status.message = f'failsafe: {values["failsafe_reason"]}'
            elif n_faults != self._faults_reported or any(s == 'substitute' for _, s in stages):
                status.level = DiagnosticStatus.WARN
                status.message = (f'{n_faults - self._faults_reported} input faults since the '
                                  f'last report; last: {g.last_fault}')
            else:
                status.level = DiagnosticStatus.OK
                status.message = f'{g.law.mode}: {g.handled} samples'
            self._faults_reported = n_faults
        if g is not None:
            level = {'ok': DiagnosticStatus.OK, 'substitute': DiagnosticStatus.WARN,
                     'failsafe': DiagnosticStatus.ERROR, 'latched': DiagnosticStatus.ERROR,
                     'stale': DiagnosticStatus.STALE}
            for i, (name, stage) in enumerate(g.damper_stages()):
                if self.state_label != 'active':
                    stage_level, text = DiagnosticStatus.STALE, f'{stage} (not active)'
                else:
                    stage_level, text = level[stage], stage
                statuses.append(DiagnosticStatus(
                    name=f'{prefix}: damper {name}', hardware_id='damper_control',
                    level=stage_level, message=text, values=[
                        KeyValue(key='stage', value=stage),
                        KeyValue(key='failsafe_entries', value=str(int(g.entries[i]))),
                        KeyValue(key='failsafe_samples',
                                 value=str(int(g.failsafe_samples[i]))),
                        KeyValue(key='substituted', value=str(int(g.substituted[i])))]))
        status.values = [KeyValue(key=k, value=v) for k, v in values.items()]
        msg.status = statuses
        self._diag_pub.publish(msg)
        return status

    def stop(self):
        """On SIGINT/SIGTERM: leave the active state (failsafe_c once) if failsafe_on_stop."""
        if self.state_label == 'active' and self.get_parameter('failsafe_on_stop').value:
            self.trigger_deactivate()

    def finish(self, timeout=2.0):
        """Before destroying: let the last commands reach every subscriber (bounded)."""
        ros_msgs.emit('done', node=NODE_NAME, cpu_time=time.process_time(), **self.status())
        try:
            self.publish_diagnostics()
            pubs = [p for p in (self._cmd_pub, self._cur_pub, self._diag_pub)
                    if p is not None]
            ros_msgs.wait_acked(pubs, timeout)
        except Exception:  # the context may already be gone; nothing more to deliver
            pass


def _spin(node, executor, stop):
    while rclpy.ok() and not stop.is_set():
        if node._deadline:  # a sensor timeout is less than _EARLY_NS away
            node.poll_deadline(executor)
        else:
            executor.spin_once(timeout_sec=0.1)
    node.stop()
    node.finish()


def main(args=None):
    """Console script ``controller_node``: ``[--executor single|events] [--ros-args ...]``."""
    return node_main.run_node(args, name=NODE_NAME,
                              description='damper_control controller node',
                              make_node=ControllerNode, body=_spin,
                              default_executor=DEFAULT_EXECUTOR)


if __name__ == '__main__':
    sys.exit(main())
