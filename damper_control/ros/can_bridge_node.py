"""can_bridge_node: the vehicle bus as ROS topics (a thin adapter over damper_control.can).

Frames to topics and commands to frames on the schedule of a signal map
(:mod:`damper_control.can.contract`): the sensor frames become ``/suspension/ride_height``
(a refused or missing corner NaN: that corner's fault for the controller's graded fail-safe)
and ``/suspension/body_accel``; each ``/suspension/damper_current`` (with the
``/suspension/damping_cmd`` of the same stamp) becomes the setpoint frame(s). The node never
invents a command: when the controller falls silent it stops sending and the ECU's timeout
takes over. Bus errors are reported on /diagnostics, retried with a bound and never fatal
(:class:`damper_control.can.port.BusPort`). Everything per frame is
:class:`damper_control.can.bridge.ControllerLink`.

Lifecycle like controller_node: *configure* loads and checks the map (one line naming the
file, message or signal on a bad one) and opens the bus (an unknown interface or a channel
that cannot be opened is refused the same way); *activate* starts polling the bus and
listening to the commands; *deactivate* stops both (no frame leaves while inactive);
*cleanup* closes the bus. ``autostart`` (read-only, default true) configures and activates
at start; the car launch file sets it false and drives the transitions in order.

Parameters (read-only): ``signal_map`` (a map under config/ or absolute, default
``can/damper_fd.yaml``), ``interface`` and ``channel`` (python-can; SocketCAN takes its
bitrates from ``ip link``, other interfaces get ``bitrate`` / ``data_bitrate`` from the map
unless set here), ``dampers`` and ``corners`` (the map's corner of each damper; empty: the
same-named corner, else in order), ``poll_period`` (s), ``retries``, ``bus_off_after``,
``recovery_period`` (s), ``qos``, ``autostart``, ``can_log`` (a CAN log of every frame
received and sent, '' none); and ``ecu_simulator``: a vehicle plant
configuration (e.g. ``quarter_car_vehicle.yaml``) to run the damper-ECU simulator in this
process on the same bus (python-can's ``virtual`` bus does not leave the process), for a
car-less test of the chain; '' (default) for a real ECU.

With a production-split map (``curve_segment``, ``config/can/damper_split.yaml``) the node
is the package's end of the split (:class:`damper_control.can.split.SplitSender`): every
link period it sends the mode (``split_mode``), the road class (``road_class``) and, until
the ECU reports it active, the next segment of ``curve``; the ECU's sensor frames still
become ``/suspension/ride_height`` (at the link's rate, for monitoring and the bag); no
command is taken from the controller (the ECU runs the curve itself). /diagnostics adds the
offered version, the ECU's active one and the segments sent.
"""

import os
import sys
import time

import can
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn

from damper_control.bag.cdr import decode_joint_state, encode_accel_stamped, JointStateEncoder
from damper_control.can import contract as can_contract
from damper_control.can.bridge import ControllerLink, MODES, STAGES
from damper_control.can.port import BusError, BusPort, open_bus, open_log
from damper_control.core.paths import config_dir
from damper_control.ros import msgs as ros_msgs, node_main
from damper_control.ros.node_main import descriptor

NODE_NAME = 'can_bridge_node'

PARAMETERS = (
    ('signal_map', 'can/damper_fd.yaml', 'the signal map (YAML) and through it the DBC, '
     'under config/ or absolute', {}),
    ('interface', 'virtual', 'python-can interface (socketcan, pcan, vector, kvaser, '
     'virtual, ...)', {}),
    ('channel', 'damper_control', 'python-can channel (e.g. can0)', {}),
    ('bitrate', 0, "nominal bit rate, bit/s (0: the map's; SocketCAN: set by ip link)",
     {'lo': 0, 'hi': 1000000}),
    ('data_bitrate', 0, "CAN FD data bit rate, bit/s (0: the map's)",
     {'lo': 0, 'hi': 12000000}),
    ('dampers', ['qc'], 'damper names, as in /suspension/ride_height', {}),
    ('corners', [''], "the map's corner of each damper ([''] : by name, else in order)", {}),
    ('poll_period', 0.0005, 'bus polling period, s', {'lo': 1e-5, 'hi': 0.1}),
    ('retries', 2, 'immediate retries of a frame that cannot be sent', {'lo': 0, 'hi': 10}),
    ('bus_off_after', 10, 'failed frames in a row before the port is bus-off',
     {'lo': 1, 'hi': 10000}),
    ('recovery_period', 0.1, 'bus-off: one probe per period, s', {'lo': 1e-3, 'hi': 10.0}),
    ('qos', 'sensor', "ride_height subscribers' QoS: 'sensor' or 'reliable' (lockstep)", {}),
    ('autostart', True, 'configure and activate at start (false: a lifecycle manager does)',
     {}),
    ('ecu_simulator', '', 'a vehicle plant configuration: run the ECU simulator in this '
     "process on the same bus ('' : a real ECU)", {}),
    ('ecu_duration', 3600.0, "the ECU simulator's road length, s", {'lo': 0.1, 'hi': 1e6}),
    ('ecu_scenario', '', "the ECU simulator runs this scenario (its JSON, as a bag's "
     "provenance holds it; the map then runs at its rate) ('': the vehicle configuration "
     'on the default road for ecu_duration)', {}),
    ('ecu_lockstep_timeout', 1.0, 'lockstep ECU simulator: s a cycle waits for the setpoint '
     "of the last sample before it goes on without (the ECU's own fallback)",
     {'lo': 0.01, 'hi': 60.0}),
    ('wait_subscribers', 1, 'lockstep ECU simulator: ride_height subscribers (controller, '
     'recorder) to wait for before its first cycle', {'lo': 0, 'hi': 100}),
    ('ecu_pace', 'realtime', "the ECU simulator's pace: 'realtime' or 'lockstep' (every "
     'cycle waits for the setpoint of the last sample)', {}),
    ('can_log', '', 'write every frame received and sent to this CAN log (.log, .asc, .blf, '
     '.mf4; empty: none)', {}),
    ('curve', '', 'a production-split map: the curve file to send the ECU (under config/ '
     'or absolute)', {}),
    ('split_mode', 'curve', "a production-split map: the ECU's mode ('curve', 'passive', "
     "'off')", {}),
    ('road_class', '', "a production-split map: the road class sent (ISO 8608 'A'-'H'; '': "
     'unknown)', {}),
)


class CanBridgeNode(LifecycleNode):
    """The bridge (see the module docstring)."""

    def __init__(self, executor_name='single', **kwargs):
        super().__init__(NODE_NAME, **kwargs)
        for name, default, doc, opts in PARAMETERS:
            self.declare_parameter(name, default, descriptor(doc, read_only=True, **opts))
        self.state_label = 'unconfigured'
        self.config_error = ''
        self._link = self._port = self._ecu = self._log = None
        self._split = self._split_curve = self._split_timer = self._split_curve_path = None
        self._split_cmd = (0, 15)
        self._poll = self._cmd_sub = self._cur_sub = None
        self._ride_pub = self._acc_pub = None
        self._last_cmd = None
        self._diag_sub = self._status_timer = None
        self._stages = None
        self._ctrl_mode = 0
        self._ctrl_faults = 0
        self._commands = 0
        self._published = 0
        from diagnostic_msgs.msg import DiagnosticArray
        self._diag_pub = self.create_publisher(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS,
                                               ros_msgs.qos_profile('reliable',
                                                                    ros_msgs.DIAGNOSTICS_DEPTH))
        self._diag_timer = self.create_timer(1.0, self.publish_diagnostics,
                                             clock=Clock(clock_type=ClockType.STEADY_TIME))
        if self.get_parameter('autostart').value:
            if self.trigger_configure() != TransitionCallbackReturn.SUCCESS:
                raise ValueError(self.config_error)
            if self.trigger_activate() != TransitionCallbackReturn.SUCCESS:
                raise ValueError(f'activate failed: {self.config_error}')

    def _p(self, name):
        return self.get_parameter(name).value

    # -- lifecycle
    def on_configure(self, state):
        """Load and check the map, open the bus (and the ECU simulator), make publishers."""
        try:
            self._configure()
        except (ValueError, OSError) as exc:
            self.config_error = ' '.join(str(exc).split())
            if not self._p('autostart'):
                self.get_logger().error(f'configure refused: {self.config_error}')
            self._close()
            return TransitionCallbackReturn.FAILURE
        c = self._link.contract
        self.get_logger().info(
            f'{NODE_NAME}: configured: map {c.path}, {self._p("interface")} '
            f'{self._p("channel")}, {c.rate:g} Hz, corners {self._link.corners}'
            + (', ECU simulator' if self._ecu is not None else ''))
        self.state_label = 'inactive'
        return TransitionCallbackReturn.SUCCESS

    def _configure(self):
        path = self._p('signal_map')
        path = path if os.path.isabs(path) else os.path.join(config_dir(), path)
        scenario = self._ecu_scenario()
        contract = can_contract.load(path, rate=None if scenario is None
                                     else 1.0 / scenario.dt)
        dampers = list(self._p('dampers'))
        ros_msgs.check_damper_names(dampers)
        corners = [c for c in self._p('corners') if c]
        if not corners:
            names = list(contract.corners)
            corners = dampers if all(d in names for d in dampers) else names[:len(dampers)]
        if len(corners) != len(dampers):
            raise ValueError(f'corners: {len(corners)} for {len(dampers)} dampers')
        self._link = ControllerLink(contract, corners)
        self._names = tuple(dampers)
        self._split = self._split_curve_path = None
        if contract.curve_segment is not None:
            self._configure_split(contract)
        bus = contract.bus
        bitrate = self._p('bitrate') or int(bus.bitrate)
        dbitrate = self._p('data_bitrate') or (int(bus.data_bitrate) if bus.fd else None)
        try:
            raw = open_bus(self._p('interface'), self._p('channel'), fd=bus.fd,
                           bitrate=bitrate, data_bitrate=dbitrate)
        except BusError as exc:
            raise ValueError(str(exc)) from None
        self._port = BusPort(raw, retries=self._p('retries'),
                             bus_off_after=self._p('bus_off_after'),
                             recovery_period=self._p('recovery_period'))
        if self._p('can_log'):
            self._log = open_log(self._p('can_log'))
        if self._p('ecu_simulator'):
            from damper_control.ros.can_ecu_sim import EcuSimulator
            self._ecu = EcuSimulator(self, contract, corners, self._p('ecu_simulator'),
                                     self._p('interface'), self._p('channel'),
                                     self._p('ecu_duration'), pace=self._p('ecu_pace'),
                                     lockstep_timeout=self._p('ecu_lockstep_timeout'),
                                     scenario=scenario, curve=self._split_curve_path)
        from geometry_msgs.msg import AccelStamped
        from sensor_msgs.msg import JointState
        self._JointState = JointState
        depth = ros_msgs.DEFAULT_DEPTH
        self._ride_pub = self.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT,
                                               ros_msgs.qos_profile('reliable', depth))
        if any(a in contract.fields for a in ('heave', 'roll', 'pitch')):
            self._acc_pub = self.create_publisher(AccelStamped, ros_msgs.TOPIC_BODY_ACCEL,
                                                  ros_msgs.qos_profile('reliable', depth))
        self._ride_pv = JointStateEncoder(ros_msgs.FRAME_ID, self._names)
        self._ride_p = JointStateEncoder(ros_msgs.FRAME_ID, self._names, n_velocity=0)

    def _ecu_scenario(self):
        """Return the ECU simulator's scenario of ``ecu_scenario`` (None: '')."""
        raw = self._p('ecu_scenario')
        if not raw:
            return None
        if not self._p('ecu_simulator'):
            raise ValueError('ecu_scenario: only with ecu_simulator (the simulated ECU)')
        from sim_plant.scenario import load_scenario_plant, scenario_from_json, ScenarioError
        try:
            return load_scenario_plant(scenario_from_json(raw))[1]
        except (ScenarioError, TypeError, ValueError) as exc:
            raise ValueError(f'ecu_scenario: {exc}') from None

    def _configure_split(self, contract):
        """Load the production split's curve and command (ValueError naming what is wrong)."""
        from damper_control.can.split import ROAD_CLASSES, ROAD_UNKNOWN, SplitSender
        from damper_control.core import curves
        path = self._p('curve')
        if not path:
            raise ValueError(f'{contract.path}: a production-split map: set curve (the '
                             'curve file to send the ECU)')
        path = path if os.path.isabs(path) else os.path.join(config_dir(), path)
        self._split_curve, _ = curves.load_curve(path)
        self._split_curve_path = path
        mode = self._p('split_mode')
        if mode not in ('curve', 'passive', 'off'):
            raise ValueError(f"split_mode: expected 'curve', 'passive' or 'off', got {mode!r}")
        grade = self._p('road_class')
        if grade and grade not in ROAD_CLASSES:
            raise ValueError(f"road_class: expected one of {ROAD_CLASSES} or '', got "
                             f'{grade!r}')
        rc = ROAD_CLASSES.index(grade) if grade else ROAD_UNKNOWN
        self._split_cmd = (MODES.index(mode), rc)
        self._split = SplitSender(contract)

    def on_activate(self, state):
        """Poll the bus and listen to the commands (split: send mode and curve)."""
        qos = ros_msgs.qos_profile(self._p('qos'), ros_msgs.DEFAULT_DEPTH)
        if self._split is None:
            self._cmd_sub = self.create_subscription(
                self._JointState, ros_msgs.TOPIC_DAMPING_CMD, self._on_cmd, qos, raw=True)
            self._cur_sub = self.create_subscription(
                self._JointState, ros_msgs.TOPIC_DAMPER_CURRENT, self._on_current, qos,
                raw=True)
        else:
            if not self._split.version:
                self._split.offer(self._split_curve)
            self._split_timer = self.create_timer(
                self._link.contract.period, self._split_tick,
                clock=Clock(clock_type=ClockType.STEADY_TIME))
        self._poll = self.create_timer(self._p('poll_period'), self._on_poll,
                                       clock=Clock(clock_type=ClockType.STEADY_TIME))
        # the controller's status frame: its stages from its /diagnostics, at the map's period
        status = self._status_period()
        if status is not None:
            from diagnostic_msgs.msg import DiagnosticArray
            self._diag_sub = self.create_subscription(
                DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS, self._on_diagnostics,
                ros_msgs.qos_profile('reliable', ros_msgs.DIAGNOSTICS_DEPTH))
            self._status_timer = self.create_timer(
                status, self._send_status, clock=Clock(clock_type=ClockType.STEADY_TIME))
        if self._ecu is not None:
            self._ecu.start()
        self.state_label = 'active'
        self.get_logger().info(f'{NODE_NAME}: active: polling the bus, sending setpoints')
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state):
        """Stop polling and listening: no frame leaves while inactive."""
        self._stop()
        self.state_label = 'inactive'
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state):
        """Close the bus."""
        self._close()
        self.state_label = 'unconfigured'
        return TransitionCallbackReturn.SUCCESS

    def on_shutdown(self, state):
        """Stop and close."""
        self._stop()
        self._close()
        self.state_label = 'finalized'
        return TransitionCallbackReturn.SUCCESS

    def on_error(self, state):
        """Handle a raising transition: stop sending, close, unconfigured."""
        self._stop()
        self._close()
        self.state_label = 'unconfigured'
        return TransitionCallbackReturn.SUCCESS

    def _stop(self):
        for attr in ('_cmd_sub', '_cur_sub', '_diag_sub'):
            sub = getattr(self, attr)
            if sub is not None:
                self.destroy_subscription(sub)
                setattr(self, attr, None)
        for attr in ('_poll', '_status_timer', '_split_timer'):
            timer = getattr(self, attr)
            if timer is not None:
                timer.cancel()
                self.destroy_timer(timer)
                setattr(self, attr, None)
        if self._ecu is not None:
            self._ecu.stop()

    def _close(self):
        if self._log is not None:
            self._log.stop()
            self._log = None
        if self._ecu is not None:
            self._ecu.close()
            self._ecu = None
        if self._port is not None:
            self._port.shutdown()
            self._port = None
        self._split = None
        for attr in ('_ride_pub', '_acc_pub'):
            pub = getattr(self, attr)
            if pub is not None:
                self.destroy_publisher(pub)
                setattr(self, attr, None)
        self._link = None

    def chain_ready(self):
        """Return True once the controller listens to ride_height and answers with currents.

        Counted on this node's own endpoints (matched, not merely seen in the graph): the
        ride_height writer has its ``wait_subscribers`` readers and the command readers have
        a writer each. A message sent before its writer matched a reader never reaches that
        reader, so the controller (``wait_cmd_subscribers``) subscribes to ride_height only
        once its current writer has matched this node's reader: the first sample's answer
        cannot be lost (the car launch sets both counts).
        """
        need = self._p('wait_subscribers')
        return (self._ride_pub is not None and self._cur_sub is not None
                and self._ride_pub.get_subscription_count() >= need
                and self._cur_sub.get_publisher_count() >= 1
                and self._cmd_sub.get_publisher_count() >= 1)

    # -- frames to topics
    def _on_poll(self):
        port, link = self._port, self._link
        if port is None or link is None:
            return
        now = self.get_clock().now().nanoseconds
        for msg in port.recv_all():
            if self._log is not None:
                self._log.on_message_received(msg)
            if self._split is not None:
                self._split.on_frame(msg.arbitration_id, msg.data)
            s = link.on_frame(msg.arbitration_id, msg.data, now)
            if s is None:
                continue
            if s.velocity is None:
                self._ride_pub.publish(self._ride_p.encode(s.stamp_ns, s.position))
            else:
                self._ride_pub.publish(self._ride_pv.encode(s.stamp_ns, s.position,
                                                            s.velocity))
            if self._acc_pub is not None and s.accel is not None:
                a = np.nan_to_num(s.accel)
                self._acc_pub.publish(encode_accel_stamped(
                    s.stamp_ns, ros_msgs.FRAME_ID, (0.0, 0.0, a[0]), (a[1], a[2], 0.0)))
            self._published += 1

    # -- commands to frames
    def _decode(self, data):
        try:
            m = decode_joint_state(data)
        except ValueError:
            return None
        if tuple(m.names) != self._names or m.effort.shape[0] != len(self._names):
            return None
        return m

    def _on_cmd(self, data):
        m = self._decode(data)
        if m is not None:
            self._last_cmd = (m.stamp_ns, m.effort)
            if self._cur_sub is not None and not self._has_current():
                self._send(m.stamp_ns, m.effort, None)

    def _has_current(self):
        return any('current' in self._link.contract.corners[c] for c in self._link.corners)

    def _on_current(self, data):
        m = self._decode(data)
        if m is None:
            return
        coef = None
        if self._last_cmd is not None and self._last_cmd[0] == m.stamp_ns:
            coef = self._last_cmd[1]
        self._send(m.stamp_ns, coef, m.effort)

    def _send(self, stamp, coef, current):
        link, port = self._link, self._port
        if link is None or port is None:
            return
        ext = link.contract.bus.extended
        for fid, data, is_fd in link.setpoints(stamp, coef, current, mode=1):
            self._tx(can.Message(timestamp=time.time(), arbitration_id=fid, data=data,
                                 is_fd=is_fd, bitrate_switch=is_fd, is_extended_id=ext))
        self._commands += 1

    def _split_tick(self):
        """Send one link period's split frames: the command, a segment while in transfer."""
        if self._port is None or self._split is None:
            return
        ext = self._link.contract.bus.extended
        for fid, data, is_fd in self._split.tick(*self._split_cmd):
            self._tx(can.Message(timestamp=time.time(), arbitration_id=fid, data=data,
                                 is_fd=is_fd, bitrate_switch=is_fd, is_extended_id=ext))

    def _tx(self, msg):
        if self._port.send(msg) and self._log is not None:
            self._log.on_message_received(msg)

    # -- the controller's status frame
    def _status_period(self):
        c = self._link.contract
        refs = [c.corners[k].get('stage') for k in self._link.corners]
        names = {r.message for r in refs if r is not None}
        periods = [c.messages[n].period for n in names]
        return min(periods) if periods and all(p == p for p in periods) else None

    def _on_diagnostics(self, msg):
        prefix = 'controller_node: damper '
        stages = dict()
        for st in msg.status:
            if st.name == 'controller_node: damper control':
                values = {kv.key: kv.value for kv in st.values}
                if values.get('mode') in MODES:
                    self._ctrl_mode = MODES.index(values['mode'])
                # the fault bits: bit 0 a damper in failsafe, bit 1 a latch, 2-3 the level
                self._ctrl_faults = ((values.get('failsafe') == 'true')
                                     | (values.get('latches', '0') != '0') << 1
                                     | min(int(st.level[0] if isinstance(st.level, bytes)
                                               else st.level), 3) << 2)
            elif st.name.startswith(prefix):
                values = {kv.key: kv.value for kv in st.values}
                if values.get('stage') in STAGES:
                    stages[st.name[len(prefix):]] = STAGES.index(values['stage'])
        if stages:
            self._stages = [stages.get(n, 2) for n in self._names]

    def _send_status(self):
        link, port = self._link, self._port
        if link is None or port is None or self._stages is None:
            return  # nothing heard from the controller: no status is invented either
        ext = link.contract.bus.extended
        for fid, data, is_fd in link.status_frames(self._ctrl_mode, self._stages,
                                                   self._ctrl_faults):
            self._tx(can.Message(timestamp=time.time(), arbitration_id=fid, data=data,
                                 is_fd=is_fd, bitrate_switch=is_fd, is_extended_id=ext))

    # -- diagnostics
    def status(self):
        """Return the counters as ``{key: str}``."""
        out = {'state': self.state_label, 'samples_published': str(self._published),
               'commands_sent': str(self._commands)}
        if self.config_error:
            out['config_error'] = self.config_error
        if self._link is not None:
            out.update(self._link.diagnostics())
            if self._link.ecu_state is not None:
                out['ecu_state'] = str(self._link.ecu_state)
                out['dtc'] = f'{self._link.dtc:#06x}'
        if self._port is not None:
            out.update(self._port.diagnostics())
        if self._ecu is not None:
            out.update({'ecu.cycles': str(self._ecu.k), 'ecu.pace': self._ecu.pace,
                        'ecu.lockstep_timeouts': str(self._ecu.waited_out)})
        if self._split is not None:
            out['split.offered_curve'] = str(self._split.version)
            out['split.ecu_curve'] = ('none' if self._split.acked is None
                                      else str(self._split.acked))
            out['split.segments_sent'] = str(self._split.sent_segments)
        return out

    def publish_diagnostics(self):
        """Publish one DiagnosticArray: ERROR on bus-off or a corner fault, WARN on stale."""
        values = self.status()
        level, text = 'OK', 'frames flowing'
        causes = {k: v for k, v in values.items() if k.startswith('corner.')
                  and k.endswith('.cause') and v != 'ok'}
        if self.state_label != 'active':
            level, text = 'STALE', f'{self.state_label}'
        elif values.get('bus.state') == 'bus_off':
            level, text = 'ERROR', 'bus-off'
        elif causes:
            level = 'ERROR'
            text = ', '.join(f'{k.split(".")[1]}: {v}' for k, v in sorted(causes.items()))
        elif values.get('bus.state') == 'error_passive':
            level, text = 'WARN', 'error-passive'
        msg = ros_msgs.diagnostic_array(NODE_NAME, [('can bridge', level, text, values)],
                                        self.get_clock().now().nanoseconds)
        self._diag_pub.publish(msg)
        return msg.status[0].level, text


def _spin(node, executor, stop):
    end = None
    ecu = None
    report = time.monotonic() + 0.5
    while not stop.is_set():
        executor.spin_once(timeout_sec=0.01)
        ecu = node._ecu or ecu  # made at configure (a lifecycle manager's, maybe later)
        if ecu is None:
            continue
        if ecu.pace == 'lockstep' and time.monotonic() > report:  # for run_scenario
            ros_msgs.emit('progress', node=NODE_NAME, k=ecu.k, n=ecu.n_samples)
            report = time.monotonic() + 0.5
        if end is None and ecu.done:
            # the simulator's road ended: the last sample and its answer still pass
            end = time.monotonic() + 1.0
        if end is not None and time.monotonic() > end:
            break
    if ecu is not None:
        ros_msgs.emit('done', node=NODE_NAME, state='done' if ecu.done else 'stopped',
                      samples=ecu.k, n_samples=ecu.n_samples, commands=node._commands,
                      published=node._published, timeouts=ecu.waited_out)


def main(args=None):
    """Console script ``can_bridge_node``: ``[--executor single|events] [--ros-args ...]``."""
    return node_main.run_node(args, name=NODE_NAME, description='damper_control CAN bridge',
                              make_node=CanBridgeNode, body=_spin, default_executor='single',
                              close=_release)


def _release(node):
    """Stop and close at the process's end, on every path.

    The CAN log's last frames are buffered until its writer stops; then the ECU simulator
    and the bus.
    """
    node._stop()
    node._close()


if __name__ == '__main__':
    sys.exit(main())
