"""plant_node: plays a vehicle model from config/ on a road, over DDS (a thin adapter).

The only module of sim_plant that imports rclpy (the numeric core stays ROS-free): it wraps
:class:`sim_plant.simulate.PlantStepper` and the scenario helpers, so that a run over DDS
produces exactly the series of ``--transport inproc``
(:func:`damper_control.tools.inproc.run_inproc`): the road is
:func:`sim_plant.road.build_road`, the sensor noise :func:`sim_plant.scenario.sensor_noise`,
the reference damping of the exact part the ``reference_damping`` parameter (run_ros passes
:func:`sim_plant.scenario.reference_for` of the law). The scenario's parameters are
declared from the :class:`~sim_plant.scenario.Scenario` fields
(:func:`sim_plant.scenario.plant_param_specs`, ranges and all) and read back by
:meth:`Scenario.from_params <sim_plant.scenario.Scenario.from_params>`: a new field needs
no edit here.

Each sample k (stamp ``round(k dt 1e9)`` ns) publishes ``/suspension/ride_height``,
``/suspension/body_motion`` (the other way round with ``publish_first:=body_motion``),
``/suspension/body_accel`` and ``/clock`` (on a route, ``/vehicle/twist`` first: the
segment's speed in linear.x, m/s, the stamp of the sample), then

- ``pace:=lockstep`` waits (at most ``command_timeout`` s) for the ``/suspension/damping_cmd``
  that answers it (same stamp) and steps; a missing answer is counted, the latest command
  received is held, and the run goes on;
- ``pace:=realtime`` steps on the wall clock at 1/dt with the latest command, counting those
  that were late (not the answer of the previous sample). ``rt_priority`` (SCHED_FIFO),
  ``rt_mlockall`` and ``rt_cpus`` are applied at start as in controller_node
  (:mod:`damper_control.ros.realtime`; a refusal is one line and the ``realtime`` value on
  /diagnostics, the plant runs on).

Counts (in the ``done`` line and on /diagnostics, which the recorder keeps in the bag's
metadata): ``timeouts`` (lockstep answers that did not come in time), ``late`` (realtime: the
command applied was not the answer of the previous sample), ``missed`` (samples no command
answered at all by the end), ``overruns`` (realtime steps that started a period late).

A vehicle configuration (``plant_config``, e.g. config/quarter_car_vehicle.yaml) runs the
real damper and sensors (:func:`sim_plant.hardware.make_stepper`): with a damper map the
plant takes the valve currents of ``/suspension/damper_current`` (A) in place of the
coefficients, and a position-only ride-height sensor publishes no velocity.

It stops after ``duration`` (N = duration / dt samples), or with a clear error when the state
diverges (NaN, absurd amplitude: PlantStepper's FloatingPointError, exit code 3; the
``inject_divergence_at`` parameter makes it happen at a given time, for tests). Before it
starts it waits (at most ``startup_timeout`` s) until ``wait_ride_height_subscribers``
readers (controller, recorder) and ``wait_record_subscribers`` readers of the other topics
are matched, and in lockstep a command publisher. Status lines (JSON) go to stdout:
``started``, ``progress``, ``done`` (with counts) or ``error``.
"""

import math
import sys
import time

import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
from rclpy.node import Node

from damper_control.bag.cdr import encode_accel_stamped, encode_clock
from damper_control.core.faults import FaultPlan, parse_fault
from damper_control.ros import msgs as ros_msgs, node_main, realtime
from damper_control.ros.node_main import descriptor
from sim_plant.hardware import initial_command, make_stepper
from sim_plant.road import build_road
from sim_plant.scenario import (load_scenario_plant, plant_param_specs, RANGES, Scenario,
                                sensor_noise, vehicle_speed)

NODE_NAME = 'plant_node'
PACES = ('lockstep', 'realtime')
# Measured in bench/bench_lockstep.py (see the report there).
DEFAULT_EXECUTOR = 'events'


class Stopped(Exception):
    """A stop was requested (SIGINT/SIGTERM) in the middle of a run."""


# The node's own parameters (name, default, description, descriptor options); the
# scenario's come from its fields (sim_plant.scenario.plant_param_specs).
NODE_PARAMETERS = (
    ('pace', 'lockstep', 'lockstep (wait for each answer) or realtime (1/dt clock)',
     {'constraints': 'lockstep or realtime'}),
    ('reference_damping', [-1.0], 'c_ref of the exact step per damper (or one for '
     'all), N s/m; run_ros passes scenario.reference_for; negative: mid-range', {}),
    ('command_timeout', 1.0, 'lockstep: longest wait for an answer, s (wall)',
     {'lo': 0.0001, 'hi': 60.0}),
    ('startup_timeout', 60.0, 'longest wait for the peers to match, s',
     {'lo': 0.0, 'hi': 3600.0}),
    ('wait_ride_height_subscribers', 1, 'ride_height readers to wait for',
     {'lo': 0, 'hi': 100}),
    ('wait_record_subscribers', 0, 'readers of every other topic to wait for',
     {'lo': 0, 'hi': 100}),
    ('wait_twist_subscribers', 0, 'route: /vehicle/twist readers to wait for (the '
     "controller's road scheduler)", {'lo': 0, 'hi': 100}),
    ('max_consecutive_timeouts', 0, 'abort after this many missing answers in a row '
     '(0: never)', {'lo': 0, 'hi': 10 ** 9}),
    ('progress_interval', 0.0, 'seconds between progress lines on stdout (0: off)',
     {'lo': 0.0, 'hi': 3600.0}),
    ('qos_depth', ros_msgs.DEFAULT_DEPTH, 'publisher history depth',
     {'lo': 1, 'hi': 100000}),
    ('publish_first', 'ride_height', 'topic sent first each sample: ride_height, or '
     'body_motion for the modes that need it (run_ros chooses)',
     {'constraints': 'ride_height or body_motion'}),
    ('cmd_qos', 'reliable', 'damping_cmd subscription QoS: reliable or sensor',
     {'constraints': 'reliable or sensor'}),
    ('inject_divergence_at', -1.0, 'fault injection for tests: make the state NaN at '
     'this simulated time, s (negative: off)', {'lo': -1.0, 'hi': 1.0e6}),
    # Real-time options (ros/realtime.py; they matter in pace realtime).
    ('rt_priority', 0, 'SCHED_FIFO priority of the process, applied at start (0: off)',
     {'lo': 0, 'hi': realtime.PRIORITY_MAX}),
    ('rt_mlockall', False, 'lock current and future memory pages at start', {}),
    ('rt_cpus', '', "CPU set of the process at start, like taskset's list ('': all)",
     {'dynamic': True}),
)


class PlantNode(Node):
    """The plant; build, then :meth:`run` with an executor holding it."""

    def __init__(self, **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        p = self._declare()
        self.realtime = realtime.apply_at_start(NODE_NAME, p['rt_priority'], p['rt_mlockall'],
                                                p['rt_cpus'])
        self.pace = p['pace']
        if self.pace not in PACES:
            raise ValueError(f'pace: {self.pace!r} is not one of {list(PACES)}')
        scn = Scenario.from_params(p)
        plant, scn = load_scenario_plant(scn)
        self.plant, self.scenario = plant, scn
        m = plant.n_dampers
        ref = list(p['reference_damping'])
        if not ref:
            c_ref = np.full((1, m), 0.5 * (plant.c_min + plant.c_max))
        elif len(ref) in (1, m) and all(math.isfinite(x) and x >= 0 for x in ref):
            c_ref = np.broadcast_to(np.asarray(ref, dtype=np.float64), (1, m)).copy()
        else:
            raise ValueError(f'reference_damping: expected [] or 1 or {m} values >= 0, '
                             f'got {ref}')
        road = build_road(scn, plant)
        n_steps = road.shape[0] - 1
        v_noise, p_noise = sensor_noise(scn, plant, n_steps)
        # The ideal PlantStepper, or with a real damper and sensors (plant_config) the
        # HardwareStepper: with a map it takes valve currents (A).
        self.stepper = make_stepper(plant, scn.dt, road, seed=scn.seed, c_ref=c_ref,
                                    v_noise=v_noise, p_noise=p_noise)
        # Load the compiled step (numba cache) now rather than inside the first sample.
        warm = make_stepper(plant, scn.dt, road[:2], c_ref=c_ref)
        warm.sample()
        warm.step(np.full(m, initial_command(plant)))
        self.n_samples = n_steps
        self.dampers = tuple(plant.damper_names)
        # Sensor faults (run_scenario --fault): what the controller is sent instead.
        self.faults = FaultPlan(tuple(parse_fault(f) for f in scn.faults or ()),
                                self.dampers, n_steps * scn.dt)
        self.ride_sent = 0
        self.command_timeout = p['command_timeout']
        self.startup_timeout = p['startup_timeout']
        self.wait_ride = p['wait_ride_height_subscribers']
        self.wait_record = p['wait_record_subscribers']
        self.max_consecutive = p['max_consecutive_timeouts']
        self.progress_interval = p['progress_interval']
        t_div = p['inject_divergence_at']
        self.diverge_at = int(round(t_div / scn.dt)) if t_div >= 0 else -1
        if p['publish_first'] not in ('ride_height', 'body_motion'):
            raise ValueError(f"publish_first: expected 'ride_height' or 'body_motion', got "
                             f"{p['publish_first']!r}")
        self.body_first = p['publish_first'] == 'body_motion'
        depth = p['qos_depth']
        pub_qos = ros_msgs.qos_profile('reliable', depth)
        cmd_qos = ros_msgs.qos_profile(p['cmd_qos'], ros_msgs.SENSOR_DEPTH
                                       if p['cmd_qos'] == 'sensor' else depth)

        from diagnostic_msgs.msg import DiagnosticArray
        from geometry_msgs.msg import AccelStamped
        from rosgraph_msgs.msg import Clock as ClockMsg
        from sensor_msgs.msg import JointState
        self._ride_pub = self.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, pub_qos)
        self._body_pub = self.create_publisher(JointState, ros_msgs.TOPIC_BODY_MOTION, pub_qos)
        self._accel_pub = self.create_publisher(AccelStamped, ros_msgs.TOPIC_BODY_ACCEL,
                                                pub_qos)
        self._clock_pub = self.create_publisher(ClockMsg, ros_msgs.TOPIC_CLOCK, pub_qos)
        # A route's vehicle speed (m/s) per sample, for the road scheduler of a curve set.
        self._speed = None
        if scn.route is not None:
            from geometry_msgs.msg import TwistStamped
            self._speed = vehicle_speed(scn, n_steps)
            self._twist_pub = self.create_publisher(TwistStamped, ros_msgs.TOPIC_VEHICLE_TWIST,
                                                    pub_qos)
        self.wait_twist = p['wait_twist_subscribers']
        self._diag_pub = self.create_publisher(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS,
                                               ros_msgs.qos_profile('reliable',
                                                                    ros_msgs.DIAGNOSTICS_DEPTH))
        # With a damper map the plant takes valve currents (A), else coefficients (N s/m).
        hw = plant.hardware
        self._cmd_sub = self.create_subscription(
            JointState, ros_msgs.TOPIC_DAMPER_CURRENT if hw.damper_map is not None
            else ros_msgs.TOPIC_DAMPING_CMD, self._on_cmd, cmd_qos, raw=True)
        self._ride = ros_msgs.JointLayout(self.dampers, m, m if hw.ride_height_velocity
                                          else 0, 0)
        self._body = ros_msgs.JointLayout(ros_msgs.body_motion_names(self.dampers),
                                          0, 2 * m, 2 * m)
        self._cmd_layout = ros_msgs.JointLayout(self.dampers, 0, 0, m)
        self._body_vals = np.zeros(6 * m)
        self._cmd = np.full(m, initial_command(plant))  # held until the first command
        self._cmd_stamp = -1
        self._expect = -1
        self._got = False
        self._dt_ns = scn.dt * 1e9
        self._answered = bytearray(self.n_samples)
        self.answered = 0
        self.k = 0
        self.commands = 0
        self.bad_commands = 0
        self.timeouts = 0
        self.late = 0
        self.overruns = 0
        self.t_publish = 0.0  # s spent measuring + publishing, and waiting for answers
        self.t_wait = 0.0
        self.state = 'waiting'
        self.error = ''
        self._t_start = None
        self._diag_timer = self.create_timer(1.0, self.publish_diagnostics,
                                             clock=Clock(clock_type=ClockType.STEADY_TIME))
        self.get_logger().info(
            f'{scn.model}, road {scn.road} {scn.road_grade} at {scn.speed_kmh} km/h, seed '
            f'{scn.seed}, dt {scn.dt} s, {self.n_samples} samples, pace {self.pace}')

    def _declare(self):
        specs = list(plant_param_specs()) + list(NODE_PARAMETERS)
        out = {}
        for name, default, doc, opts in specs:
            out[name] = self._declare_one(name, default, doc, opts)
        if any(x < 0 for x in out['reference_damping']):
            out['reference_damping'] = []
        if out['cmd_qos'] not in ('reliable', 'sensor'):
            raise ValueError(f"cmd_qos: expected 'reliable' or 'sensor', got {out['cmd_qos']!r}")
        return out

    def _declare_one(self, name, default, doc, opts):
        """Declare a parameter; a refused start-up value raises ValueError naming it."""
        try:
            return self.declare_parameter(name, default,
                                          descriptor(doc, read_only=True, **opts)).value
        except InvalidParameterTypeException as exc:
            raise ValueError(f'{name}: expected a {type(default).__name__}, got a value of '
                             f'another type ({exc})') from None
        except InvalidParameterValueException:
            pass
        # Out of its range: read the value without the range to say it as run_scenario does.
        value = self.declare_parameter(name, default, descriptor(doc, read_only=True)).value
        if name in RANGES:
            RANGES[name].check(name, value)
        raise ValueError(f'{name}: {value!r} is outside its range {opts}')

    # -- commands
    def _on_cmd(self, data):
        r = self._cmd_layout.unpack(data)
        if r is not None:
            stamp = r[0]
            vals = r[1]
        else:
            try:
                stamp, _, _, vals = ros_msgs.read_joint_state(data, self.dampers)
                if vals is None:
                    raise ValueError('no effort')
            except ValueError as exc:
                self.bad_commands += 1
                self.get_logger().warn(f'ignored damping_cmd: {exc}',
                                       throttle_duration_sec=1.0)
                return
        self._cmd[:] = vals
        self._cmd_stamp = stamp
        self.commands += 1
        if stamp == self._expect:
            self._got = True
        k = int(stamp / self._dt_ns + 0.5) if stamp >= 0 else -1
        if 0 <= k < self.n_samples and not self._answered[k]:
            if ros_msgs.stamp_ns(k, self.scenario.dt) == stamp:
                self._answered[k] = 1
                self.answered += 1

    # -- the run
    def _peers_ready(self):
        if self._ride_pub.get_subscription_count() < self.wait_ride:
            return False
        if self._speed is not None and (self._twist_pub.get_subscription_count()
                                        < self.wait_twist):
            return False
        for pub in (self._body_pub, self._accel_pub, self._clock_pub, self._diag_pub):
            if pub.get_subscription_count() < self.wait_record:
                return False
        return self.pace != 'lockstep' or self._cmd_sub.get_publisher_count() >= 1

    def wait_for_peers(self, executor, stop):
        """Spin until the readers and (lockstep) a controller are matched, or raise."""
        end = time.monotonic() + self.startup_timeout
        while not self._peers_ready():
            if stop.is_set():
                raise Stopped()
            if time.monotonic() > end:
                raise TimeoutError(
                    f'peers not matched within {self.startup_timeout} s: '
                    f'ride_height has {self._ride_pub.get_subscription_count()} readers '
                    f'(want {self.wait_ride}), clock {self._clock_pub.get_subscription_count()}'
                    f' (want {self.wait_record}), damping_cmd '
                    f'{self._cmd_sub.get_publisher_count()} writers (want 1 in lockstep)')
            executor.spin_once(timeout_sec=0.02)

    def _publish_sample(self, k):
        s = self.stepper.sample()
        stamp = ros_msgs.stamp_ns(k, self.scenario.dt)
        m = len(self.dampers)
        bv = self._body_vals
        bv[2 * m:4 * m:2] = s.zs_dot
        bv[2 * m + 1:4 * m:2] = s.zu_dot
        bv[4 * m::2] = s.zs_ddot
        bv[4 * m + 1::2] = s.zu_ddot  # C_zu_vel x' of this very sample, summed as inproc
        if self._speed is not None:
            # Before the sample: the scheduler takes the speed of sample k with sample k, as
            # drive.run_scheduled does. TwistStamped has AccelStamped's layout (a Header,
            # then linear and angular Vector3): the same encoder, linear.x = speed.
            self._twist_pub.publish(encode_accel_stamped(
                stamp, ros_msgs.FRAME_ID, (float(self._speed[k]), 0.0, 0.0), (0.0, 0.0, 0.0)))
        t = k * self.scenario.dt
        sent = self.faults.ride(t, s.deflection, s.v_d)
        body_sent = self.faults.body_sent(t)
        ride = self._ride.encode(stamp, s.deflection, () if s.v_d is None else s.v_d)
        body = self._body.encode(stamp, (), bv[2 * m:4 * m], bv[4 * m:])
        # What the controller needs goes out first; the rest while it computes.
        for first in ((True, False) if self.body_first else (False, True)):
            if first and body_sent:
                self._body_pub.publish(body)
            elif not first and sent:
                self._ride_pub.publish(ride)
        self.ride_sent += sent
        # No answer to wait for: a sample not sent, or held by the controller for its body
        # data (the body sensor lost in a body mode).
        self._no_answer = not sent or (self.body_first and not body_sent)
        lin, ang = ros_msgs.accel_vectors(s.body_accel)
        self._accel_pub.publish(encode_accel_stamped(stamp, ros_msgs.FRAME_ID, lin, ang))
        self._clock_pub.publish(encode_clock(stamp))
        return stamp

    def _wait_answer(self, stamp, executor, stop):
        if self._cmd_stamp == stamp:
            return True
        self._expect = stamp
        self._got = False
        deadline = time.perf_counter() + self.command_timeout
        while not self._got:
            rem = deadline - time.perf_counter()
            if rem <= 0.0:
                return False
            executor.spin_once(timeout_sec=rem)
            if stop.is_set():
                raise Stopped()
        return True

    def run(self, executor, stop):
        """Play the whole run; returns the summary dict (raises on divergence/timeouts)."""
        try:
            self.wait_for_peers(executor, stop)
        except Stopped:  # a signal before the start is a clean stop too (exit code 0)
            self.state = 'stopped'
            return self.summary()
        time.sleep(0.1)  # let the last discovery handshakes settle
        self.state = 'running'
        ros_msgs.emit('started', node=NODE_NAME, samples=self.n_samples, pace=self.pace)
        self._t_start = time.perf_counter()
        next_progress = self._t_start + self.progress_interval
        dt = self.scenario.dt
        consecutive = 0
        try:
            for k in range(self.n_samples):
                self.k = k
                if self.pace == 'lockstep':
                    t1 = time.perf_counter()
                    stamp = self._publish_sample(k)
                    t2 = time.perf_counter()
                    if self._no_answer:  # the controller's watchdog answers, if anything
                        executor.spin_once(timeout_sec=0.0)
                        answered = True
                    else:
                        answered = self._wait_answer(stamp, executor, stop)
                    self.t_publish += t2 - t1
                    self.t_wait += time.perf_counter() - t2
                    if answered:
                        consecutive = 0
                    else:
                        self.timeouts += 1
                        consecutive += 1
                        if self.max_consecutive and consecutive >= self.max_consecutive:
                            raise TimeoutError(
                                f'{NODE_NAME}: {consecutive} samples in a row without an '
                                f'answer (last at t = {k * dt:.3f} s): is controller_node '
                                'running?')
                else:
                    stamp = self._publish_sample(k)
                    self._sleep_until(self._t_start + (k + 1) * dt, executor, stop)
                    if self._cmd_stamp != stamp:
                        self.late += 1
                if k == self.diverge_at:
                    self.stepper.x[:] = math.nan  # inject_divergence_at (a test's fault)
                self.stepper.step(self._cmd)
                if self.progress_interval and time.perf_counter() >= next_progress:
                    next_progress += self.progress_interval
                    ros_msgs.emit('progress', node=NODE_NAME, k=k + 1, n=self.n_samples,
                                  timeouts=self.timeouts, late=self.late)
            self.k = self.n_samples
            self.state = 'done'
            if self.pace == 'realtime':
                # The last answer is still on its way: give it one more period or two.
                end = time.perf_counter() + 5 * dt
                last = ros_msgs.stamp_ns(self.n_samples - 1, dt)
                while self._cmd_stamp != last and time.perf_counter() < end:
                    executor.spin_once(timeout_sec=dt)
        except FloatingPointError as exc:
            self.state = 'diverged'
            self.error = str(exc)
            raise
        except Stopped:
            self.state = 'stopped'
        return self.summary()

    def _sleep_until(self, t, executor, stop):
        now = time.perf_counter()
        if now > t + self.scenario.dt:
            self.overruns += 1
        while now < t:
            executor.spin_once(timeout_sec=t - now)
            if stop.is_set():
                raise Stopped()
            now = time.perf_counter()

    def summary(self):
        """Return the counts of the run so far (dict of plain values)."""
        wall = (time.perf_counter() - self._t_start) if self._t_start else 0.0
        return {'node': NODE_NAME, 'state': self.state, 'pace': self.pace,
                'samples': self.k, 'n_samples': self.n_samples, 'dt': self.scenario.dt,
                'commands': self.commands, 'bad_commands': self.bad_commands,
                'timeouts': self.timeouts, 'late': self.late,
                'missed': max(self.k - self.answered, 0), 'overruns': self.overruns,
                'ride_sent': self.ride_sent,
                'wall_time': wall, 'cpu_time': time.process_time(),
                'publish_time': self.t_publish, 'wait_time': self.t_wait, 'error': self.error}

    def publish_diagnostics(self):
        level = {'diverged': 'ERROR'}.get(self.state,
                                          'WARN' if self.timeouts or self.late else 'OK')
        values = {k: str(v) for k, v in self.summary().items()}
        values['realtime'] = realtime.summary(self.realtime)
        self._diag_pub.publish(ros_msgs.diagnostic_array(
            self.get_name(), [('plant', level, self.error or self.state, values)],
            ros_msgs.stamp_ns(self.k, self.scenario.dt)))

    def finish(self, timeout=5.0):
        """Publish the last diagnostics and wait (bounded) until every reader has it all."""
        try:
            self.publish_diagnostics()
            ros_msgs.wait_acked((self._ride_pub, self._body_pub, self._accel_pub,
                                 self._clock_pub, self._diag_pub), timeout)
        except Exception:  # context gone: nothing more can be delivered
            pass


def _play(node, executor, stop):
    """Run the scenario; a diverged plant or a peer that never came is reported, not raised."""
    try:
        summary = node.run(executor, stop)
    except FloatingPointError as exc:
        node.get_logger().error(f'the plant diverged, run stopped: {exc}')
        node.finish(timeout=1.0)
        ros_msgs.emit('error', node=NODE_NAME, kind='FloatingPointError', message=str(exc),
                      summary=node.summary())
        return node_main.EXIT_DIVERGED
    except TimeoutError as exc:
        print(f'{NODE_NAME}: {exc}', file=sys.stderr)
        ros_msgs.emit('error', node=NODE_NAME, kind='TimeoutError', message=str(exc),
                      summary=node.summary())
        return node_main.EXIT_FAILURE
    node.finish()
    ros_msgs.emit('done', **summary)
    return node_main.EXIT_OK


def _report_startup_error(node, exc):
    ros_msgs.emit('error', node=NODE_NAME, kind=type(exc).__name__, message=str(exc),
                  summary=node.summary() if node is not None else {})


def main(args=None):
    """Console script ``plant_node``: ``[--executor single|events] [--ros-args ...]``."""
    return node_main.run_node(args, name=NODE_NAME, description='damper_control plant node',
                              make_node=lambda _executor: PlantNode(), body=_play,
                              default_executor=DEFAULT_EXECUTOR,
                              on_startup_error=_report_startup_error)


if __name__ == '__main__':
    sys.exit(main())
