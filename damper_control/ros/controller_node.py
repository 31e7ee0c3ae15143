"""controller_node: the semi-active damper controller as a managed ROS 2 node.

Subscribes to ``/suspension/ride_height`` (JointState: position = deflection, velocity = v_d
per damper), answers every sample with one ``/suspension/damping_cmd`` (JointState, effort =
damping coefficient in N s/m per damper, header stamp copied from the sample); all dampers
travel in one message. With ``damper_map`` it also publishes ``/suspension/damper_current``
(effort = valve current, A). The body-measurement modes (skyhook, add, sh_add, groundhook)
also subscribe to ``/suspension/body_motion``; a curve set (``curve_set_file``) to
``/vehicle/twist`` (TwistStamped, linear.x = speed, m/s). The node subscribes, decodes,
publishes, holds the parameters and the lifecycle; the decisions live in the core:
:class:`~damper_control.core.guard.SampleGuard` (checks, graded fail-safe, watchdog,
hysteresis, the law), :class:`~damper_control.core.road_schedule.GuardSchedule` (the road
estimate scheduling the set on the guard's curve law), :mod:`~damper_control.core.
controller_status` (the /diagnostics values and levels), :mod:`~damper_control.core.
control_params` (the parameter table, validation); :mod:`~damper_control.ros.watchdog`
meets the sensor timeout on time.

Lifecycle (``ros2 lifecycle set /controller_node <transition>``): *configure* loads and
validates everything (law, curve, limits, damper map, curve set, guard parameters) and
builds the guard; a failure stays unconfigured with the reason logged. *activate* starts
listening and commanding (after ``wait_cmd_subscribers`` readers of the command topic
matched) and the watchdog. *deactivate*, *shutdown* and an error, when they leave the active
state, stop listening and command ``failsafe_c`` (with a map ``failsafe_current``) on every
damper once; *cleanup* drops the guard (a later configure starts afresh: the reconfigure
that also clears a latch). ``autostart`` (default true) configures and activates at start;
false waits for a lifecycle manager. On SIGINT/SIGTERM the node deactivates first when
``failsafe_on_stop`` (run_scenario and the launch file set it false, so that a recorded run
ends as the inproc one does). No command leaves before activate; an exception in a sample
callback is counted (``fault.internal_error``) and answered with ``failsafe_c``. A transition
request that is not valid from the current state (or an unknown id) is answered ``success:
false``; the node stays in its state, logs it and counts it in /diagnostics
(``lifecycle_refused``, ``lifecycle_last_refused``), as rclcpp nodes do
(:mod:`~damper_control.ros.lifecycle_guard`; rclpy itself would raise, ros2/rclpy#1209).

Parameters (:data:`~damper_control.core.control_params.PARAMETERS`: default, description,
range, read-only; ``ros2 param describe`` shows them; defaults from config/controller.yaml
and the curve file): ``mode``, ``dampers``, ``model`` (its config/<model>.yaml damper bounds
``c_min``, ``c_max``), ``curve.*``, ``passive_c``, ``failsafe_c``, ``damper_map``,
``failsafe_current``, ``sh_add_alpha``, ``velocity_cutoff_hz``, the guard's limits and stages
(``max_velocity`` ... ``latch_window``), ``curve_set_file``, ``speed_kmh`` (the speed until
/vehicle/twist arrives), ``road_response_file`` (the plant response for a payload), QoS
(``qos``, ``qos_depth``, ``sensor_depth``, ``wait_cmd_subscribers``), ``autostart``,
``failsafe_on_stop`` and real-time (``rt_priority``, ``rt_mlockall``, ``rt_cpus``; a refusal
is one log line and the ``realtime`` diagnostic).
A bad value at start gives one line naming it and exit code 2 (:mod:`~damper_control.ros.
node_main`). Run-time changes are validated in the set-parameters callback (the whole new
set, arrays as ``array.array`` or lists) and applied between two samples; an invalid change
is refused with its reason, and so is a change that a scheduled curve set would ignore
(:func:`~damper_control.core.control_params.held_by_set`). A curve change that alters
lengths or the form must come in one ``set_parameters_atomically`` call; a change of
``dampers`` or ``velocity_cutoff_hz`` builds a new guard.

Service ``~/reset_failsafe`` (std_srvs/Trigger) clears the latched dampers (they recover
through the hysteresis). /diagnostics (1 Hz, and at once after a stage change): the node's
status and one per damper (:mod:`~damper_control.core.controller_status`); the recorder
writes them into the bag.
"""

import math
import sys
import time

import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from rclpy.parameter import Parameter

from damper_control.bag.guard_input import GuardInput, readable_stamp
from damper_control.core import control_params, controller_status, curves, guard as core_guard
from damper_control.core.control_params import (build_valve, damper_limits, held_by_set,
                                                PARAMETERS, validate)
from damper_control.core.guard import SampleGuard
from damper_control.core.paths import config_path
from damper_control.core.road_schedule import GuardSchedule
from damper_control.ros import lifecycle_guard, msgs as ros_msgs, node_main, realtime
from damper_control.ros.node_main import declare_checked, descriptor
from damper_control.ros.watchdog import MIN_TICK_NS, spin, WatchdogMixin

NODE_NAME = control_params.NODE_NAME
DEFAULT_MODEL = 'quarter_car'
DEFAULT_GRADE = 'D'
# The executor main() uses; bench/bench_controller.py measures both (see its docstring).
DEFAULT_EXECUTOR = 'events'
_LAT_SIZE = 1 << 16  # ring of callback latencies (ns): 65 s at 1 kHz
_LAT_RECENT = 4096  # the 1 Hz diagnostics report the latest ones only (cheap, and current)
_STAMP_LIMIT = core_guard.STAMP_LIMIT
# The declaration table's defaults and bounds that belong to the ROS layer.
_ROS_VALUES = {'depth': ros_msgs.DEFAULT_DEPTH, 'sensor_depth': ros_msgs.SENSOR_DEPTH,
               'priority_max': realtime.PRIORITY_MAX}

__all__ = ['ControllerNode', 'main']


def default_curve_file():
    """Return the shipped default curve: config/curves/quarter_car_D.yaml."""
    return config_path('curves', f'{DEFAULT_MODEL}_{DEFAULT_GRADE}.yaml')


class ControllerNode(WatchdogMixin, LifecycleNode):
    """The controller; ``executor_name`` is only reported in the diagnostics."""

    _check_undeclared_parameters = node_main.check_undeclared  # names them

    def __init__(self, executor_name='single', **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        # A transition not valid from the current state: success=false, no crash.
        self._refused = (0, '')  # lifecycle requests refused: the count, the last reason
        lifecycle_guard.install(self, self._refuse_transition)
        self._executor_name = executor_name
        self.state_label = 'unconfigured'
        self.config_error = ''
        self._guard = None
        # The guard while active, else None: the sample callbacks answer through it only
        # (a message the executor had queued before a deactivate gets no command).
        self._live = None
        self._road = None  # the road scheduler of a curve set (None: a single curve)
        self._twist_sub = None
        self._pending = None
        self._cmd_pub = None
        self._cur_pub = None  # valve currents, with a damper map
        self._valve = None
        self._ride_sub = None
        self._body_sub = None
        self._gate = None
        self._watchdog = None
        self._period_ns = 0
        self._deadline = 0  # a sensor timeout within EARLY_NS (node clock, ns; 0: none)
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
            default, opts = control_params.declaration(name, default, opts, d, from_curve,
                                                       limits, _ROS_VALUES)
            value = declare_checked(self, name, default, descriptor(doc, **opts))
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

    def _values(self):
        names = [name for name, _, _, _ in PARAMETERS]
        out = {}
        for p in self.get_parameters(names):
            out[p.name] = None if p.type_ == Parameter.Type.NOT_SET else p.value
        return out

    def _on_set(self, params):
        from rcl_interfaces.msg import SetParametersResult
        values = self._values()
        held = held_by_set(values, params)
        if held:
            self.get_logger().warn(f'rejected parameter change: {held}')
            return SetParametersResult(successful=False, reason=held)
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
            self._road.attach(self._guard.law)  # the set's blend stays in charge
        if self._ride_sub is not None:
            self._sync_body_sub(law)
        if self._watchdog is not None:
            now = self._clock.now().nanoseconds
            self._schedule(now, now + MIN_TICK_NS)  # the guard tells the next time then
        if law.identity != old.identity or law.dampers != old.dampers:
            self.get_logger().info(f'law now {law.identity} (mode {law.mode}), dampers '
                                   f'{list(law.dampers)}')

    # -- lifecycle
    def _refuse_transition(self, why):
        self._refused = (self._refused[0] + 1, why)
        # In the 1 Hz diagnostics, not at once: a flood of requests is no flood of reports.
        self.get_logger().warn(f'lifecycle request refused: {why}')

    def on_configure(self, state):
        """Load and validate everything, build the guard and the command publisher."""
        values = self._values()
        try:
            law, config = validate(values, self._damper_limits)
            valve = build_valve(values, self._damper_limits)
            road = GuardSchedule.from_file(
                values['curve_set_file'], law, values['model'], values['speed_kmh'],
                values['road_response_file']) if values['curve_set_file'] else None
        except (ValueError, TypeError, OSError) as exc:
            self.config_error = str(exc)
            if not self._autostarting:  # else main() prints it: one line
                self.get_logger().error(f'configure refused: {exc}')
            return TransitionCallbackReturn.FAILURE
        self._valve, self._road = valve, road
        self._make_guard(law, config)
        if road is not None:
            road.attach(self._guard.law)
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
        runs = f'law {law.identity}'
        if self._road is not None:  # what a set runs, not the law id of its default cell
            speed = self.get_parameter('speed_kmh').value
            runs = (f'{self.get_parameter("curve_set_file").value}: '
                    f'{self._road.scheduler.describe()}; '
                    f'speed from {ros_msgs.TOPIC_VEHICLE_TWIST}, until then '
                    + (f'speed_kmh {speed:g}' if speed else 'none'))
        self.get_logger().info(f'configured: mode {law.mode}, {runs}, dampers '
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

    def _on_twist(self, msg):
        """Take the vehicle speed (geometry_msgs/TwistStamped linear.x, m/s)."""
        if self._road is not None:  # else queued before a cleanup
            st = msg.header.stamp
            self._road.set_speed(st.sec * 1_000_000_000 + st.nanosec, msg.twist.linear.x)

    def _make_guard(self, law, config):
        self._guard = SampleGuard(law, config, self._publish, valve=self._valve)
        if self._live is not None:  # a new guard while active (dampers changed)
            self._live = self._guard
        self._io = GuardInput(self._guard)

    def _warm_up(self):
        """Compile (or load from cache) the law for every mode, off the sample path."""
        g = self._guard
        control_params.warm_up(self._values(), g.v, g.zs, g.zsa, g.zu, g.out)
        self._io.warm_up()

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
        self._cmd_pub.publish(self._io.encode(stamp, out))
        if self._cur_pub is not None:
            self._cur_pub.publish(self._io.encode(stamp, self._guard.current))
        if self._road is not None:
            self._road.observe(stamp, self._guard.position, self._guard.v, out)

    def _rx(self):
        # The node clock of the watchdog: the system clock unless simulation time runs
        # (time.time_ns is rcl's system clock at a 50th of Clock.now()'s cost).
        return self._clock.now().nanoseconds if self._sim else time.time_ns()

    def _on_ride(self, data):
        t0 = time.perf_counter_ns()
        if self._live is None:  # queued before a deactivate: no command leaves while inactive
            return
        try:
            self._io.ride(data, self._rx)
        except Exception as exc:  # never silence: failsafe, counted, logged off the path
            self._internal_error(data, exc)
        n = self._lat_n
        self._lat[n & (_LAT_SIZE - 1)] = time.perf_counter_ns() - t0
        self._lat_n = n + 1

    def _on_body(self, data):
        if self._live is None:
            return
        try:
            self._io.body(data)
        except Exception as exc:
            self._internal_error(None, exc)

    def _internal_error(self, data, exc):
        """Count a bug or a broken guard and command failsafe_c with the stamp."""
        stamp = readable_stamp(data) if data is not None else None
        try:
            self._guard.reject('internal_error', f'{type(exc).__name__}: {exc}', stamp)
        except Exception:  # the guard itself is broken: encode the failsafe here
            if stamp is not None and -_STAMP_LIMIT <= stamp < _STAMP_LIMIT:
                self._publish(stamp, self._io.failsafe())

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
        return controller_status.latency_percentiles(self._lat, self._lat_n, last)

    def failsafe_reason(self):
        """Return why a damper is in failsafe now ('' when none is)."""
        return self._guard.failsafe_reason() if self._guard is not None else ''

    def status(self, latency_window=_LAT_SIZE):
        """Diagnostic key/values (str -> str); latencies over the last ``latency_window``."""
        out = {'lifecycle_state': self.state_label, 'executor': self._executor_name,
               'realtime': realtime.summary(self.realtime),
               'lifecycle_refused': str(self._refused[0]),
               'lifecycle_last_refused': self._refused[1]}
        if self._guard is not None:
            out.update(controller_status.status_values(
                self._guard, self._road, self._placeholder_id, self._timeout_late_ns,
                self.latency_percentiles(latency_window),
                min(self._lat_n, _LAT_SIZE, latency_window)))
        return out

    def publish_diagnostics(self):
        """Publish the node's status and one per damper (DiagnosticArray); return the first."""
        from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
        g = self._guard
        msg = DiagnosticArray()
        last = g.last_stamp if g is not None else 0
        msg.header.stamp = ros_msgs.to_time(min(max(last, 0), _STAMP_LIMIT - 1))
        entries, self._faults_reported = controller_status.statuses(
            g, self.status(_LAT_RECENT), self.state_label, self._faults_reported)
        msg.status = [DiagnosticStatus(
            name=f'{self.get_name()}: {suffix}', hardware_id='damper_control',
            level=getattr(DiagnosticStatus, level), message=text,
            values=[KeyValue(key=k, value=v) for k, v in values.items()])
            for suffix, level, text, values in entries]
        self._diag_pub.publish(msg)
        return msg.status[0]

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


def main(args=None):
    """Console script ``controller_node``: ``[--executor single|events] [--ros-args ...]``."""
    return node_main.run_node(args, name=NODE_NAME,
                              description='damper_control controller node',
                              make_node=ControllerNode, body=spin,
                              default_executor=DEFAULT_EXECUTOR)


if __name__ == '__main__':
    sys.exit(main())
