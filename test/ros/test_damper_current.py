"""controller_node with a damper map: valve currents on /suspension/damper_current.

Expected currents come from the map's own table: the force the current gives at the sample's
v_d must be the law's c v_d (bilinear table evaluated independently by np.interp).
"""

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.parameter import Parameter  # noqa: E402, I202 (after the skip)
from sensor_msgs.msg import JointState  # noqa: E402

from conftest import NodeRig  # noqa: E402
from damper_control.core import damper_map as dm  # noqa: E402
from damper_control.core.paths import config_path  # noqa: E402
from damper_control.ros import controller_node as cn  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402

MAP = config_path('dampers', 'quarter_car_cdc.yaml')


def _force(mp, v, current):
    col = [np.interp(v, mp.velocities, row) for row in mp.forces]
    return float(np.interp(current, mp.currents, col))


class _Rig(NodeRig):
    def __init__(self, overrides):
        super().__init__(lambda ctx: cn.ControllerNode(context=ctx, parameter_overrides=[
            Parameter('sensor_timeout', value=10.0),
            Parameter('substitute_time', value=0.0)] + overrides), 'damper_current_peer')
        qos = ros_msgs.qos_profile('reliable')
        self.ride = self.peer.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, qos)
        self.cmds, self.currents = [], []
        self.peer.create_subscription(JointState, ros_msgs.TOPIC_DAMPING_CMD,
                                      lambda m: self.cmds.append(ros_msgs.joint_arrays(m)),
                                      qos)
        self.peer.create_subscription(JointState, ros_msgs.TOPIC_DAMPER_CURRENT,
                                      lambda m: self.currents.append(ros_msgs.joint_arrays(m)),
                                      qos)
        self.spin_until(lambda: self.ride.get_subscription_count() >= 1
                        and self.peer.count_publishers(ros_msgs.TOPIC_DAMPER_CURRENT) >= 1,
                        timeout=30.0)
        self.k = 0

    def sample(self, v):
        stamp = ros_msgs.stamp_ns(self.k, 0.001)
        self.k += 1
        n = len(self.currents)
        self.ride.publish(ros_msgs.joint_state_msg(stamp, ('qc',), [0.0], [v]))
        self.spin_until(lambda: len(self.currents) > n and len(self.cmds) > n, timeout=30.0)
        assert self.currents[-1]['stamp_ns'] == stamp == self.cmds[-1]['stamp_ns']
        return self.cmds[-1]['effort'][0], self.currents[-1]['effort'][0]


def test_currents_make_the_commanded_force_and_failsafe_is_failsafe_current():
    mp = dm.load_map(MAP)
    rig = _Rig([Parameter('damper_map', value=str(MAP)), Parameter('mode', value='passive'),
                Parameter('passive_c', value=900.0), Parameter('failsafe_current', value=1.2)])
    try:
        for v in (0.1, -0.2, 0.3, -0.06):
            c, current = rig.sample(v)
            assert c == 900.0
            assert mp.current_min <= current <= mp.current_max
            assert _force(mp, v, current) == pytest.approx(900.0 * v, rel=1e-9)
        # Near v_d = 0: the blended current, inside the range and close to the neighbours'.
        _, i_small = rig.sample(1e-4)
        _, i_neg = rig.sample(-1e-4)
        assert abs(i_small - i_neg) < 0.01
        # A NaN sample: failsafe_c on damping_cmd, failsafe_current on damper_current.
        c, current = rig.sample(float('nan'))
        assert c == rig.node.get_parameter('failsafe_c').value and current == 1.2
    finally:
        rig.close()


def test_bad_map_or_failsafe_current_refuses_to_start(tmp_path):
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        with pytest.raises(ValueError, match='failsafe_current'):
            cn.ControllerNode(context=ctx, parameter_overrides=[
                Parameter('damper_map', value=str(MAP)),
                Parameter('failsafe_current', value=5.0)])
        with pytest.raises(ValueError, match='damper_map'):
            cn.ControllerNode(context=ctx, parameter_overrides=[
                Parameter('damper_map', value=str(tmp_path / 'missing.yaml'))])
    finally:
        rclpy.shutdown(context=ctx)


@pytest.fixture(scope='module')
def identified_softening(tmp_path_factory):
    """Identify a softening valve on the virtual dyno; write it as identify_damper does."""
    from damper_control.ident import damper_file
    from damper_control.ident.dynofile import data_from_record
    from damper_control.ident.identify import identify
    from sim_plant import dyno
    d = dyno.DynoDamper(dyno.Characteristic(dm.load_map(MAP), 'softening'))
    recs = dyno.run_campaign(d, dyno.Protocol(), np.random.default_rng(3))
    ident = identify([data_from_record(recs['characteristic'])],
                     data_from_record(recs['gas']), [data_from_record(recs['steps'])])
    path = tmp_path_factory.mktemp('soft') / 'soft_id.yaml'
    damper_file.write_map(ident, [], path)
    return path


def test_an_identified_softening_map_through_the_node(identified_softening):
    mp = dm.load_map(identified_softening)
    assert mp.softening
    rig = _Rig([Parameter('damper_map', value=str(identified_softening)),
                Parameter('mode', value='passive'), Parameter('passive_c', value=900.0),
                Parameter('failsafe_current', value=0.5)])
    try:
        got = {}
        for v in (0.1, -0.2, 0.3, -0.06):
            c, current = rig.sample(v)
            assert c == 900.0
            assert mp.current_min <= current <= mp.current_max
            assert _force(mp, v, current) == pytest.approx(900.0 * v, rel=1e-9)
            got[v] = current
        # More damping asked, less current: the valve softens with current.
        assert rig.node.set_parameters([Parameter('passive_c', value=1200.0)])[0].successful
        for v in (0.1, -0.2):
            c, current = rig.sample(v)
            assert c == 1200.0 and current < got[v]
            assert _force(mp, v, current) == pytest.approx(1200.0 * v, rel=1e-9)
        # Beyond the hardest setting (c_max, above the map's secant at 0.3 m/s): the hard
        # end of a softening valve, I_min.
        assert mp.coefficient_range(0.3)[1] < 2000.0
        assert rig.node.set_parameters([Parameter('passive_c', value=2000.0)])[0].successful
        assert rig.sample(0.3)[1] == mp.current_min
        c, current = rig.sample(float('nan'))
        assert c == rig.node.get_parameter('failsafe_c').value and current == 0.5
    finally:
        rig.close()
