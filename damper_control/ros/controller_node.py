"""controller_node: the semi-active damper controller as a managed ROS 2 node.

Ride height in (``/suspension/ride_height``; ``/suspension/body_motion`` for the body
modes, ``/vehicle/twist`` with a curve set), one ``/suspension/damping_cmd`` per sample out
(and ``/suspension/damper_current`` with a damper map), ``/diagnostics`` at 1 Hz, the
service ``~/reset_failsafe``. The node subscribes, decodes, publishes, holds the parameters
and the lifecycle; the decisions live in the core:
:class:`~damper_control.core.guard.SampleGuard` (checks, graded fail-safe, the law),
:class:`~damper_control.core.road_schedule.GuardSchedule` (a curve set on the guard's law),
:mod:`~damper_control.core.controller_status` (diagnostics),
:mod:`~damper_control.core.control_params` (parameters, validation, changes a set would
ignore); :mod:`~damper_control.ros.watchdog` meets the sensor timeout on time and
:mod:`~damper_control.ros.lifecycle_guard` answers invalid transitions ``success: false``
(ros2/rclpy#1209). docs/nodes.md ("controller_node"): lifecycle, parameters, diagnostics.
"""

import sys
import time

import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from rclpy.parameter import Parameter

from damper_control.bag.guard_input import GuardInput, readable_stamp
from damper_control.core import control_params, controller_status, guard as core_guard
from damper_control.core.control_params import build_valve, damper_limits, PARAMETERS, validate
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
        self._refused = lifecycle_guard.Refusals(self.get_logger())
        lifecycle_guard.install(self, self._refused)
        self._executor_name = executor_name
        self.state_label = 'unconfigured'
        self.config_error = ''
        # _live is the guard while active, else None: the sample callbacks answer through it
        # only (a message the executor had queued before a deactivate gets no command); _road
        # the GuardSchedule of a curve set; _cur_pub the valve currents, with a damper map.
        (self._guard, self._live, self._road, self._twist_sub, self._pending, self._cmd_pub,
         self._cur_pub, self._valve, self._ride_sub, self._body_sub, self._gate,
         self._watchdog) = (None,) * 12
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
        from_curve, self._placeholder_id = control_params.curve_defaults(default_curve_file())
        limits = None
        for name, default, doc, opts in PARAMETERS:
            default, opts = control_params.declaration(name, default, opts, d, from_curve,
                                                       limits, _ROS_VALUES)
            value = declare_checked(self, name, default, descriptor(doc, **opts))
            if name == 'c_max':
                limits = control_params.check_limits(self.get_parameter('c_min').value, value)
        # model is read-only: its damper's limits are read once, not at every change.
        self._damper_limits = damper_limits(self.get_parameter('model').value)
        control_params.check_qos(self.get_parameter('qos').value)

    def _values(self):
        return node_main.parameter_values(self, [name for name, _, _, _ in PARAMETERS])

    def _on_set(self, params):
        from rcl_interfaces.msg import SetParametersResult
        change = [(p.name, None if p.type_ == Parameter.Type.NOT_SET else p.value)
                  for p in params]
        try:
            self._pending = control_params.check_change(self._values(), change,
                                                        self._damper_limits)
        except (ValueError, TypeError) as exc:
            self.get_logger().warn(f'rejected parameter change: {exc}')
            return SetParametersResult(successful=False, reason=str(exc))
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
    def on_configure(self, state):
        """Load and validate everything, build the guard and the command publisher."""
        values = self._values()
        try:
            law, config = validate(values, self._damper_limits)
            valve = build_valve(values, self._damper_limits)
            road = GuardSchedule.from_file(
                values['curve_set_file'], law, values['model'], values['speed_kmh'],
                values['road_response_file'], valve) if values['curve_set_file'] else None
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
        # What a set runs, not the law id of its default cell.
        runs = (self._road.describe(ros_msgs.TOPIC_VEHICLE_TWIST) if self._road is not None
                else f'law {law.identity}')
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
        self._drop_timer('_watchdog')
        if self._guard is not None and self._cmd_pub is not None:
            self._guard.command_failsafe(
                self._guard.sensor_time(self._clock.now().nanoseconds))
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
        g.warm_up()
        self._io.warm_up()

    def _check_gate(self):
        # With a map the plant listens to the currents: count their readers.
        if (self._cur_pub or self._cmd_pub).get_subscription_count() >= self._wait_subs:
            self._drop_timer('_gate')
            self._start_listening()

    def _drop_timer(self, attr):
        timer = getattr(self, attr)
        if timer is not None:
            timer.cancel()
            self.destroy_timer(timer)
            setattr(self, attr, None)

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
        # A scheduled set answers with its blend, not the law's own curve: name the set.
        extra = {} if self._road is None else {'curve_set': self._road.name}
        ros_msgs.emit('ready', node=NODE_NAME, mode=self._guard.law.mode,
                      law=self._guard.law.identity, **extra)

    def _stop_listening(self):
        self._drop_timer('_gate')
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
        if self._guard is not None:
            self._guard.events = node_main.log_events(self.get_logger(), self._guard.events)

    def _on_reset(self, request, response):
        g = self._guard
        if g is None:
            response.success = False
            response.message = f'not configured (state {self.state_label})'
            return response
        response.success = True
        response.message = controller_status.reset_message(g.reset(), g.config)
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
               **self._refused.values()}
        if self._guard is not None:
            out.update(controller_status.status_values(
                self._guard, self._road, self._placeholder_id, self._timeout_late_ns,
                self.latency_percentiles(latency_window),
                min(self._lat_n, _LAT_SIZE, latency_window)))
        return out

    def publish_diagnostics(self):
        """Publish the node's status and one per damper (DiagnosticArray); return the first."""
        g = self._guard
        last = g.last_stamp if g is not None else 0
        entries, self._faults_reported = controller_status.statuses(
            g, self.status(_LAT_RECENT), self.state_label, self._faults_reported)
        msg = ros_msgs.diagnostic_array(self.get_name(), entries,
                                        min(max(last, 0), _STAMP_LIMIT - 1))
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
