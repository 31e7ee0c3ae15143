"""can_bridge_node on python-can's virtual bus: frames to topics, commands to frames, faults."""

import itertools
import math
from pathlib import Path
import subprocess
import sys
import time

import can
import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')
from rclpy.parameter import Parameter  # noqa: E402,I202
from sensor_msgs.msg import JointState  # noqa: E402

from conftest import NodeRig, ParamProbe  # noqa: E402
from damper_control.bag.cdr import decode_joint_state  # noqa: E402
from damper_control.can import contract  # noqa: E402
from damper_control.can.ecu import EcuLink  # noqa: E402
from damper_control.can.port import FaultyBus  # noqa: E402
from damper_control.ros import can_bridge_node as cbn, msgs as ros_msgs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
FD_MAP = ROOT / 'config' / 'can' / 'damper_fd.yaml'
CLASSIC_MAP = ROOT / 'config' / 'can' / 'damper_classic.yaml'
_CH = itertools.count()


class _Rig(NodeRig):
    """The bridge node, a peer node (the controller's side) and the ECU's end of the bus."""

    def __init__(self, map_path=FD_MAP, dampers=('qc',)):
        self.channel = f'bridge_test_{next(_CH)}'
        super().__init__(lambda ctx: cbn.CanBridgeNode(context=ctx, parameter_overrides=[
            Parameter('signal_map', value=str(map_path)),
            Parameter('channel', value=self.channel),
            Parameter('dampers', value=list(dampers)), Parameter('qos', value='reliable')]),
            'bridge_peer')
        self.contract = contract.load(map_path)
        corners = list(self.contract.corners)[:len(dampers)]
        self.ecu = EcuLink(self.contract, corners)
        self.bus = can.Bus(interface='virtual', channel=self.channel)
        qos = ros_msgs.qos_profile('reliable')
        self.rides = []
        self.peer.create_subscription(JointState, ros_msgs.TOPIC_RIDE_HEIGHT,
                                      self.rides.append, qos, raw=True)
        self.cur = self.peer.create_publisher(JointState, ros_msgs.TOPIC_DAMPER_CURRENT, qos)
        self.cmd = self.peer.create_publisher(JointState, ros_msgs.TOPIC_DAMPING_CMD, qos)
        self.names = list(dampers)
        self.spin(lambda: self.cur.get_subscription_count() >= 1
                  and self.peer.count_publishers(ros_msgs.TOPIC_RIDE_HEIGHT) >= 1)

    def spin(self, cond, timeout=30.0):
        self.spin_until(cond, timeout, period=0.01)

    def send_sample(self, k, pos, edit=None):
        for fid, data, fd in self.ecu.sensor_frames(k * 2_000_000, pos):
            if edit is not None:
                data = edit(fid, data)
            self.bus.send(can.Message(arbitration_id=fid, data=data, is_fd=fd,
                                      bitrate_switch=fd, is_extended_id=False))
        n = len(self.rides)
        self.spin(lambda: len(self.rides) > n)
        return decode_joint_state(self.rides[-1])

    def command(self, stamp, current, coef):
        self.cmd.publish(ros_msgs.joint_state_msg(stamp, self.names, effort=coef))
        self.cur.publish(ros_msgs.joint_state_msg(stamp, self.names, effort=current))

    def setpoints(self, n=1, timeout=10.0):
        out, end = [], time.monotonic() + timeout
        while len(out) < n and time.monotonic() < end:
            self.ex.spin_once(timeout_sec=0.01)
            while (m := self.bus.recv(timeout=0)) is not None:
                out.append(m)
        return out

    def close(self):
        self.bus.shutdown()
        self.node.trigger_shutdown()
        super().close()


@pytest.fixture
def rig():
    r = _Rig()
    yield r
    r.close()


def test_frames_to_ride_height_and_currents_to_setpoints(rig):
    pos = np.array([-0.1 + 1234 * 0.2 / 4096])
    m = rig.send_sample(7, pos)
    assert m.names == ('qc',) and m.stamp_ns == 7 * 2_000_000
    assert np.array_equal(m.position, pos) and m.velocity.size == 0
    rig.command(m.stamp_ns, [0.8123], [987.6])
    (frame,) = rig.setpoints(1)
    ecu = EcuLink(rig.contract, ['FL'])
    ecu.on_frame(frame.arbitration_id, frame.data)
    assert ecu.take_setpoint()[0] == pytest.approx(0.8123, abs=0.5e-4)
    assert ecu.coefficient[0] == pytest.approx(987.6, abs=0.05)
    assert ecu.setpoint_stamp_ns == 7 * 2_000_000
    # no command, no frame: the bridge never invents one
    assert rig.setpoints(1, timeout=0.5) == []


def test_a_corrupted_frame_is_that_corners_fault_named_in_diagnostics(rig):
    rig.send_sample(0, np.zeros(1))

    def flip(fid, data):
        return data[:9] + bytes([data[9] ^ 0x10]) + data[10:]
    m = rig.send_sample(1, np.zeros(1), edit=flip)
    assert math.isnan(m.position[0])
    level, text = rig.node.publish_diagnostics()
    assert 'qc' not in text and 'FL: crc' in text
    assert rig.node.status()['Sensors.crc'] == '1'
    m = rig.send_sample(2, np.zeros(1))
    assert m.position[0] == 0.0


def test_diagnostics_are_the_nodes_one_status_on_the_topic_stamped_now(rig):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
    got = []
    rig.peer.create_subscription(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS, got.append,
                                 ros_msgs.qos_profile('reliable', ros_msgs.DIAGNOSTICS_DEPTH))
    rig.spin(lambda: rig.node.count_subscribers(ros_msgs.TOPIC_DIAGNOSTICS) >= 1)
    before = rig.node.get_clock().now().nanoseconds
    level, text = rig.node.publish_diagnostics()
    after = rig.node.get_clock().now().nanoseconds
    rig.spin(lambda: any(ros_msgs.from_time(m.header.stamp) >= before for m in got))
    msg = next(m for m in got if ros_msgs.from_time(m.header.stamp) >= before)
    assert before <= ros_msgs.from_time(msg.header.stamp) <= after
    [st] = msg.status
    assert (st.name, st.hardware_id) == (f'{cbn.NODE_NAME}: can bridge', 'damper_control')
    assert (st.level, st.message) == (level, text) == (DiagnosticStatus.OK, 'frames flowing')
    values = {kv.key: kv.value for kv in st.values}
    assert values.keys() == rig.node.status().keys() and values['bus.state'] == 'active'


def test_bus_off_is_reported_retried_and_never_fatal(rig):
    faulty = FaultyBus(rig.node._port.bus)
    rig.node._port.bus = faulty
    faulty.bus_off(10_000)
    for k in range(12):
        rig.command(k * 2_000_000, [0.5], [800.0])
        rig.spin(lambda: rig.node._commands > k)
    st = rig.node.status()
    assert st['bus.state'] == 'bus_off' and int(st['bus.dropped']) == 12
    assert rig.node.publish_diagnostics()[1] == 'bus-off'
    faulty.bus_off(0)
    time.sleep(0.12)  # the recovery period
    rig.command(99 * 2_000_000, [0.5], [800.0])
    assert len(rig.setpoints(1)) == 1
    assert rig.node.status()['bus.state'] == 'active'


def test_parameters_through_the_services(rig):
    probe = ParamProbe(context=rig.ctx, executor=rig.ex)
    got = probe.get('/can_bridge_node', ['signal_map', 'interface', 'dampers'])
    assert got['interface'] == 'virtual' and list(got['dampers']) == ['qc']
    assert got['signal_map'] == str(FD_MAP)


@pytest.mark.parametrize('arg, text', [
    ('interface:=nosuch', "interface 'nosuch': not a python-can interface"),
    ('signal_map:=/nowhere/map.yaml', '/nowhere/map.yaml: cannot read'),
    ('interface:=socketcan', "interface 'socketcan', channel 'damper_control': cannot open")])
def test_bad_configuration_is_one_line_and_exit_2(arg, text):
    res = subprocess.run([sys.executable, '-m', 'damper_control.ros.can_bridge_node',
                          '--ros-args', '-p', arg], capture_output=True, text=True,
                         timeout=120, cwd=ROOT)
    assert res.returncode == 2, res.stderr
    lines = [ln for ln in res.stderr.splitlines() if ln.startswith('can_bridge_node:')]
    assert len(lines) == 1 and text in lines[0], res.stderr


def test_the_controllers_status_frame_from_its_diagnostics(rig):
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    pub = rig.peer.create_publisher(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS,
                                    ros_msgs.qos_profile('reliable', 10))
    rig.spin(lambda: pub.get_subscription_count() >= 1)
    assert rig.setpoints(1, timeout=0.3) == []  # nothing heard: no status invented
    msg = DiagnosticArray(status=[
        DiagnosticStatus(name='controller_node: damper control', level=DiagnosticStatus.ERROR,
                         values=[KeyValue(key='mode', value='curve'),
                                 KeyValue(key='failsafe', value='true')]),
        DiagnosticStatus(name='controller_node: damper qc', level=DiagnosticStatus.ERROR,
                         values=[KeyValue(key='stage', value='failsafe')])])
    pub.publish(msg)
    frames = rig.setpoints(1, timeout=2.0)
    sid = rig.contract.messages['ControllerStatus'].frame_id
    (frame,) = [f for f in frames if f.arbitration_id == sid][:1]
    dec = rig.contract.db.decode_message(sid, frame.data, decode_choices=False)
    assert dec['Mode'] == 1 and dec['Stage_FL'] == 2 and dec['Faults'] == 1 | 2 << 2
