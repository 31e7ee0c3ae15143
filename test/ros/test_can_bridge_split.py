"""can_bridge_node with a production-split map: the curve to the ECU simulator, heights back."""

import itertools
from pathlib import Path
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')
from rclpy.parameter import Parameter  # noqa: E402,I202
from sensor_msgs.msg import JointState  # noqa: E402

from damper_control.bag.cdr import decode_joint_state  # noqa: E402
from damper_control.core import curves, laws  # noqa: E402
from damper_control.ros import can_bridge_node as cbn, msgs as ros_msgs  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
CURVE = ROOT / 'config' / 'curves' / 'quarter_car_D.yaml'
_CH = itertools.count()


def _node(ctx, **params):
    base = {'signal_map': 'can/damper_split.yaml', 'channel': f'split_test_{next(_CH)}',
            'dampers': ['qc'], 'qos': 'reliable', 'curve': str(CURVE), 'road_class': 'D',
            'ecu_simulator': 'quarter_car_vehicle.yaml', 'ecu_duration': 30.0}
    base.update(params)
    return cbn.CanBridgeNode(context=ctx, parameter_overrides=[
        Parameter(k, value=v) for k, v in base.items()])


def test_the_bridge_sends_the_curve_and_the_ecu_runs_it():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = _node(ctx)
        peer = rclpy.create_node('split_peer', context=ctx)
        rides = []
        peer.create_subscription(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, rides.append,
                                 ros_msgs.qos_profile('reliable'), raw=True)
        ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        ex.add_node(peer)
        end = time.monotonic() + 60.0
        while node.status().get('split.ecu_curve') != '1' or len(rides) < 20:
            assert time.monotonic() < end, node.status()
            ex.spin_once(timeout_sec=0.01)
        ecu = node._ecu.vehicle.ecu
        want, _ = curves.load_curve(CURVE)
        assert ecu.curve_version == 1 and ecu.curve.identity == want.identity
        assert ecu.road_class == 3 and ecu.mode == 1
        assert set(ecu.refused()) <= {'curve.stale'}  # segments sent before the report
        # the ECU's own loop: the curve law on its own v_d estimate
        expect = laws.evaluate(laws.CURVE, np.asarray(want.packed), ecu.v, c_min=500.0,
                               c_max=2000.0)
        assert np.array_equal(ecu.coefficient, expect)
        sent = int(node.status()['split.segments_sent'])
        for _ in range(50):
            ex.spin_once(timeout_sec=0.01)
        assert int(node.status()['split.segments_sent']) == sent  # reported: no more
        # the ECU's heights at the link's period (10 ms of the ECU's clock)
        stamps = np.array([decode_joint_state(r).stamp_ns for r in rides])
        assert np.all(np.diff(stamps) % 10_000_000 == 0) and np.all(np.diff(stamps) > 0)
        node.destroy_node()
        peer.destroy_node()
    finally:
        rclpy.try_shutdown(context=ctx)


@pytest.mark.parametrize('params, text', [
    ({'curve': ''}, 'set curve'),
    ({'road_class': 'Z'}, 'road_class'),
    ({'split_mode': 'skyhook'}, 'split_mode'),
    ({'ecu_pace': 'lockstep'}, "runs 'realtime' only"),
])
def test_a_bad_split_configuration_is_refused(params, text):
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        with pytest.raises(ValueError, match=text):
            _node(ctx, **params)
    finally:
        rclpy.try_shutdown(context=ctx)
