"""controller_node over DDS: parameters through the services, lifecycle, reset, start-up.

The node runs in this process on the test session's own ROS_DOMAIN_ID (conftest); samples
go over DDS from a test node, parameters and transitions through the node's real services
(``ros2 param set`` types: each value is parsed as YAML, so arrays arrive as array.array).
Expected commands come from the curve values themselves (numpy.interp of the breakpoints,
the multipoint curve's definition). The stage machine is tested without ROS in
test_guard.py.
"""

import json
import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import uuid

import numpy as np
import pytest
import yaml

rclpy = pytest.importorskip('rclpy')

from lifecycle_msgs.msg import Transition  # noqa: E402, I100, I202 (after the importorskip)
from lifecycle_msgs.srv import ChangeState, GetState  # noqa: E402
from rcl_interfaces.srv import SetParameters, SetParametersAtomically  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402
from std_srvs.srv import Trigger  # noqa: E402

from conftest import NodeRig  # noqa: E402
from damper_control.core import control_params, curves  # noqa: E402
from damper_control.core.paths import config_path  # noqa: E402
from damper_control.ros import controller_node as cn  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402
from sim_plant.scenario import default_curve_path  # noqa: E402

DEFAULT = curves.load_curve(default_curve_path('quarter_car'))[0]


# ---------------------------------------------------------------- the node over DDS

class _Rig(NodeRig):
    """A controller node plus a test node that sends samples, calls services, collects."""

    def __init__(self, overrides=()):
        # A 10 s sensor timeout: on a loaded machine this process may pause for more than the
        # 20 ms default between samples, and a watchdog failsafe would change the answers.
        # The watchdog has its own tests (test/ros/test_faults.py, test/core/test_guard.py).
        overrides = [Parameter('sensor_timeout', value=10.0)] + list(overrides)
        # A namespace of its own: a rig's services never share a name with the services of
        # an earlier rig whose graph entries DDS may still hold (change_state was reported
        # not ready for 30 s, now and then, right after get_state had answered).
        ns = f'/rig_{uuid.uuid4().hex[:8]}'
        super().__init__(lambda ctx: cn.ControllerNode(context=ctx, parameter_overrides=overrides,
                                                       namespace=ns), 'controller_test_peer')
        qos = ros_msgs.qos_profile('reliable')
        self.ride = self.peer.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, qos)
        self.body = self.peer.create_publisher(JointState, ros_msgs.TOPIC_BODY_MOTION, qos)
        self.cmds = []
        self.peer.create_subscription(JointState, ros_msgs.TOPIC_DAMPING_CMD,
                                      lambda m: self.cmds.append(ros_msgs.joint_arrays(m)),
                                      qos)
        name = f'{ns}/{cn.NODE_NAME}'
        assert self.node.get_fully_qualified_name() == name
        self.set_client = self.peer.create_client(SetParameters, f'{name}/set_parameters')
        self.atomic_client = self.peer.create_client(SetParametersAtomically,
                                                     f'{name}/set_parameters_atomically')
        self.change_client = self.peer.create_client(ChangeState, f'{name}/change_state')
        self.state_client = self.peer.create_client(GetState, f'{name}/get_state')
        self.reset_client = self.peer.create_client(Trigger, f'{name}/reset_failsafe')
        self.k = 0
        if self.node.state_label == 'active':
            self.wait_matched()

    def wait_matched(self):
        self.spin_until(lambda: self.ride.get_subscription_count() >= 1
                        and self.peer.count_publishers(ros_msgs.TOPIC_DAMPING_CMD) >= 1)

    def call(self, client, request):
        # Spinning while discovery matches the service (a blocking 10 s wait_for_service
        # failed now and then on change_state, right after get_state had answered).
        self.spin_until(client.service_is_ready, timeout=30.0)
        fut = client.call_async(request)
        self.spin_until(fut.done)
        return fut.result()

    def param_set(self, name, text):
        """As ``ros2 param set /controller_node NAME TEXT``: -> (successful, reason)."""
        req = SetParameters.Request()
        req.parameters = [Parameter(name, value=yaml.safe_load(text)).to_parameter_msg()]
        res = self.call(self.set_client, req).results[0]
        return res.successful, res.reason

    def param_set_atomically(self, **texts):
        req = SetParametersAtomically.Request()
        req.parameters = [Parameter(k.replace('__', '.'), value=yaml.safe_load(v))
                          .to_parameter_msg() for k, v in texts.items()]
        res = self.call(self.atomic_client, req).result
        return res.successful, res.reason

    def transition(self, tid, label=''):
        req = ChangeState.Request()
        req.transition = Transition(id=tid, label=label)
        return self.call(self.change_client, req).success

    def state(self):
        return self.call(self.state_client, GetState.Request()).current_state.label

    def publish(self, v=None, pos=None, names=('qc',), body=None):
        stamp = ros_msgs.stamp_ns(self.k, 0.001)
        self.k += 1
        if body is not None:
            self.body.publish(ros_msgs.joint_state_msg(
                stamp, ros_msgs.body_motion_names(names), None, body[0], body[1]))
        self.ride.publish(ros_msgs.joint_state_msg(stamp, names, pos, v))
        return stamp

    def sample(self, v=None, pos=None, names=('qc',), body=None):
        """Send sample k (velocity / position lists or None) and return its command."""
        n = len(self.cmds)
        stamp = self.publish(v, pos, names, body)
        self.spin_until(lambda: len(self.cmds) > n)
        cmd = self.cmds[-1]
        assert cmd['stamp_ns'] == stamp
        return cmd['effort']


@pytest.fixture
def rig():
    r = _Rig()
    yield r
    r.close()


def _interp(v, vel, coef):
    return float(np.interp(v, vel, coef))


def _default(v):
    return _interp(v, DEFAULT.velocities, DEFAULT.coefficients)


def test_no_arguments_means_curve_mode_on_the_shipped_default_curve(rig):
    assert rig.node.get_parameter('mode').value == 'curve'
    assert rig.node.status()['curve_id'] == f'multipoint:{DEFAULT.identity}'
    assert rig.state() == 'active'
    for v in (-0.5, -0.2, 0.0, 0.03, 0.2, 0.5):
        assert rig.sample([v])[0] == pytest.approx(_default(v), abs=1e-9)


def test_a_curve_change_through_the_parameter_service_takes_effect_at_the_next_sample(rig):
    # Issue 14, case 1: ros2 param set hands the arrays over as array.array.
    assert rig.sample([0.0])[0] == pytest.approx(_default(0.0))
    new_c = [2000.0, 1800.0, 1500.0, 600.0, 600.0, 1500.0, 1800.0, 2000.0]
    ok, reason = rig.param_set('curve.coefficients', str(new_c))
    assert ok, reason
    assert rig.sample([0.0])[0] == pytest.approx(600.0)
    new_v = [-0.5, -0.3, -0.2, -0.1, 0.1, 0.2, 0.3, 0.5]
    ok, reason = rig.param_set('curve.velocities', str(new_v))
    assert ok, reason
    assert rig.sample([0.25])[0] == pytest.approx(_interp(0.25, new_v, new_c))
    # Another length: one atomic call with both arrays.
    ok, reason = rig.param_set_atomically(curve__velocities='[-0.4, 0.0, 0.4]',
                                          curve__coefficients='[2000.0, 600.0, 1800.0]')
    assert ok, reason
    assert rig.sample([0.2])[0] == pytest.approx(_interp(0.2, [-0.4, 0, 0.4],
                                                         [2000, 600, 1800]))


# Every parameter set at run time as ros2 param set sends it: a valid value and an invalid
# one. (name, valid text, invalid text, the word the refusal must name.)
RUNTIME = [
    ('mode', 'passive', 'turbo', 'mode'),
    ('dampers', '[fl, fr]', '[fl, fl]', 'unique'),
    ('curve.form', 'multipoint', 'polynomial', 'missing'),
    ('curve.velocities', '[-0.5, -0.3, -0.2, -0.1, 0.1, 0.2, 0.3, 0.5]',
     '[0.4, 0.3, 0.2, 0.1, 0.0, -0.1, -0.2, -0.3]', 'increasing'),
    ('curve.coefficients', '[900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0]',
     '[.nan, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0, 900.0]', 'finite'),
    ('curve.compression', '[1.0, 2.0, 3.0, 4.0]', '[a, b]', 'numbers'),
    ('curve.rebound', '[1.0, 2.0, 3.0, 4.0]', 'abc', 'list of numbers'),
    ('passive_c', '700.0', '5000.0', 'passive_c'),
    ('failsafe_c', '900.0', '100.0', 'failsafe_c'),
    ('sh_add_alpha', '5.0', '-1.0', 'sh_add_alpha'),
    ('velocity_cutoff_hz', '50.0', '0.5', 'velocity_cutoff_hz'),
    ('max_velocity', '0.2', '0.0', 'max_velocity'),
    ('max_deflection', '0.2', '-1.0', 'max_deflection'),
    ('max_accel', '50.0', '.inf', 'max_accel'),
    ('sensor_timeout', '5.0', '0.002', 'watchdog_period'),
    ('watchdog_period', '0.01', '20.0', 'watchdog_period'),
    ('recovery_samples', '3', '-1', 'recovery_samples'),
    ('substitute_time', '0.0', '11.0', 'substitute_time'),
    ('latch_count', '1', '-1', 'latch_count'),
    ('latch_window', '2.0', '0.0', 'latch_window'),
    ('stuck_samples', '3', '-1', 'stuck_samples'),
    # A value of another type (an integer where a double is declared) is refused too.
    ('passive_c', '800.0', '800', 'type'),
]
READ_ONLY = [('c_min', '600.0'), ('c_max', '1900.0'), ('model', 'truck'), ('qos', 'reliable'),
             ('qos_depth', '5'), ('sensor_depth', '5'), ('wait_cmd_subscribers', '1'),
             ('autostart', 'false'), ('rt_priority', '10'), ('rt_mlockall', 'true'),
             ('rt_cpus', '0'), ('lq_file', 'limit/other.yaml')]


def _effect(rig, name):
    """Check the valid change of ``name`` shows in the next samples (independent truth)."""
    node = rig.node
    g = node._guard
    if name == 'mode':
        assert rig.sample([0.3])[0] == node.get_parameter('passive_c').value
    elif name == 'dampers':
        c = rig.sample([0.1, -0.1], names=('fl', 'fr'))
        np.testing.assert_allclose(c, [_default(0.1), _default(-0.1)], atol=1e-9)
    elif name == 'curve.velocities':
        want = _interp(0.25, [-0.5, -0.3, -0.2, -0.1, 0.1, 0.2, 0.3, 0.5],
                       DEFAULT.coefficients)
        assert rig.sample([0.25])[0] == pytest.approx(want)
    elif name == 'curve.coefficients':
        assert rig.sample([0.25])[0] == pytest.approx(900.0)
    elif name == 'passive_c':
        assert g.law.mode == 'curve'
        node.set_parameters([Parameter('mode', value='passive')])
        assert rig.sample([0.3])[0] == node.get_parameter('passive_c').value
    elif name in ('failsafe_c', 'substitute_time'):
        # NaN samples: after the substitute stage (5 ms, or none) failsafe_c = 900 / 1250.
        fs = node.get_parameter('failsafe_c').value
        got = [rig.sample([math.nan])[0] for _ in range(7)]
        assert got[-1] == fs
        if name == 'substitute_time':
            assert got[0] == fs  # no substitute stage: at once
    elif name == 'max_velocity':
        rig.sample([0.3])
        assert node.status()['fault.out_of_range'] == '1'
    elif name == 'max_deflection':
        rig.sample([0.1], pos=[0.3])
        assert node.status()['fault.out_of_range'] == '1'
    elif name == 'stuck_samples':
        # the same sample 3 times more after the one before: stuck, then moving again
        fs = node.get_parameter('failsafe_c').value
        got = [rig.sample([0.123])[0] for _ in range(12)]
        assert node.status()['fault.stuck'] != '0' and got[-1] == fs
        node.set_parameters([Parameter('stuck_samples', value=0)])
        got = [rig.sample([0.1 + 0.01 * k])[0] for k in range(12)]
        assert got[-1] == pytest.approx(_default(0.21))
    else:
        key = name if name != 'sh_add_alpha' else None
        if key is not None and key in control_params.GUARD_KEYS:
            assert getattr(g.config, key) == node.get_parameter(name).value
        elif name == 'sh_add_alpha':
            node.set_parameters([Parameter('mode', value='sh_add')])
            assert node._guard.law.params[0] == 5.0
            return  # sh_add needs body data; its law has its own tests (test_laws.py)
        rig.sample([0.1])


@pytest.mark.parametrize('name, valid, invalid, words', RUNTIME)
def test_each_parameter_at_run_time_valid_and_invalid_through_the_service(
        rig, name, valid, invalid, words):
    before = rig.sample([0.1])[0]
    ok, reason = rig.param_set(name, invalid)
    assert not ok and words in reason, reason
    assert rig.sample([0.1])[0] == before  # the running law is unchanged
    ok, reason = rig.param_set(name, valid)
    assert ok, reason
    _effect(rig, name)


@pytest.mark.parametrize('name, text', READ_ONLY)
def test_read_only_parameters_are_refused_at_run_time(rig, name, text):
    before = rig.sample([0.1])[0]
    ok, reason = rig.param_set(name, text)
    assert not ok and 'read-only' in reason, reason
    assert rig.sample([0.1])[0] == before


def test_mode_change_to_skyhook_with_body_data(rig):
    assert rig.param_set('mode', 'skyhook')[0]
    rig.spin_until(lambda: rig.body.get_subscription_count() >= 1)
    # Skyhook (paper eq. 10): c_max when v_d * zs_dot > 0, else c_min.
    assert rig.sample([0.2], body=([0.1, 0.0], [0.0, 0.0]))[0] == 2000.0
    assert rig.sample([0.2], body=([-0.1, 0.0], [0.0, 0.0]))[0] == 500.0
    assert rig.sample([-0.2], body=([-0.1, 0.0], [0.0, 0.0]))[0] == 2000.0


def _lq_file_at(tmp_path, **change):
    doc = yaml.safe_load(config_path('limit', 'quarter_car_clipped_lq_D.yaml').read_text())
    doc.update(change)
    path = tmp_path / 'lq.yaml'
    path.write_text(yaml.safe_dump(doc))
    return str(path)


def test_mode_clipped_lq_through_the_service_runs_the_guards_law(rig):
    # Its truth is the node's own per-sample code without ROS: a SampleGuard built from
    # the node's parameters and fed the same messages (what a replay of its bag does).
    from damper_control.core.guard import SampleGuard
    ok, reason = rig.param_set('mode', 'clipped_lq')
    assert ok, reason
    rig.spin_until(lambda: rig.body.get_subscription_count() >= 1)
    assert rig.node.status()['law'].startswith('clipped_lq:')
    law, cfg = control_params.validate(rig.node._values(), rig.node._damper_limits)
    want = []
    guard = SampleGuard(law, cfg, lambda s, o: want.append(float(o[0])))
    got = []
    for k in range(40):
        t = k * 1e-3
        pos, v, acc = 0.01 * math.sin(8 * t), 0.08 * math.cos(8 * t), 2 * math.sin(7 * t + 1)
        stamp = ros_msgs.stamp_ns(rig.k, 0.001)
        got.append(rig.sample([v], pos=[pos], body=([0.0, 0.0], [acc, 0.0]))[0])
        guard.body(stamp, None, [0.0, 0.0], [acc, 0.0])
        guard.ride_fixed(stamp, [pos], [v], stamp)
    assert got == want and all(500.0 <= c <= 2000.0 for c in got)
    assert len(set(got)) >= 2  # it switches with the samples


def test_a_clipped_lq_file_for_another_rate_is_refused_with_its_reason(tmp_path):
    path = _lq_file_at(tmp_path, dt=0.0005)
    r = _Rig([Parameter('lq_file', value=path)])
    try:
        before = r.sample([0.1])[0]
        ok, reason = r.param_set('mode', 'clipped_lq')
        assert not ok and 'lq_file' in reason and 'dt = 0.0005 s (2000 Hz)' in reason, reason
        assert r.node.get_parameter('mode').value == 'curve'
        assert r.sample([0.1])[0] == before  # the running law is unchanged
    finally:
        r.close()


def test_position_only_sensor_uses_the_estimated_velocity(rig):
    # Deflection ramp at 0.2 m/s: after the estimator settles, the command is c(0.2 m/s).
    for k in range(60):
        c = rig.sample(pos=[0.2 * k * 0.001])
    assert c[0] == pytest.approx(_default(0.2), abs=1e-6)
    assert int(rig.node.status()['velocity_estimated']) >= 59


def test_four_dampers_in_one_message_answered_by_name():
    r = _Rig([Parameter('dampers', value=['fl', 'fr', 'rl', 'rr'])])
    try:
        v = [-0.3, -0.05, 0.05, 0.3]
        c = r.sample(v, names=('fl', 'fr', 'rl', 'rr'))
        want = [_default(x) for x in v]
        np.testing.assert_allclose(c, want, atol=1e-9)
        # Another order on the wire (general decoder): the answer follows the node's order.
        c = r.sample(v[::-1], names=('rr', 'rl', 'fr', 'fl'))
        np.testing.assert_allclose(c, want, atol=1e-9)
    finally:
        r.close()


def test_diagnostics_carry_the_required_keys(rig):
    for v in (0.1, 0.2, 0.3):
        rig.sample([v])
    st = rig.node.status()
    for key in ('mode', 'curve_id', 'samples_handled', 'samples_rejected', 'failsafe',
                'callback_latency_p50_us', 'callback_latency_p99_us', 'stage.qc',
                'lifecycle_state', 'realtime'):
        assert key in st
    assert st['samples_handled'] == '3' and st['stage.qc'] == 'ok'


# ---------------------------------------------------------------------- lifecycle

def test_lifecycle_every_transition_through_the_services():
    r = _Rig([Parameter('autostart', value=False)])
    T = Transition
    try:
        assert r.state() == 'unconfigured' and r.node._cmd_pub is None
        r.publish([0.1])
        for _ in range(10):
            r.ex.spin_once(timeout_sec=0.02)
        assert r.transition(T.TRANSITION_CONFIGURE) and r.state() == 'inactive'
        r.spin_until(lambda: r.peer.count_publishers(ros_msgs.TOPIC_DAMPING_CMD) >= 1)
        for _ in range(5):
            r.publish([0.1])
            for _ in range(4):
                r.ex.spin_once(timeout_sec=0.02)
        assert r.cmds == []  # no command before activate
        assert r.transition(T.TRANSITION_ACTIVATE) and r.state() == 'active'
        r.wait_matched()
        assert r.sample([0.2])[0] == pytest.approx(_default(0.2))
        n = len(r.cmds)
        assert r.transition(T.TRANSITION_DEACTIVATE) and r.state() == 'inactive'
        r.spin_until(lambda: len(r.cmds) > n)
        for _ in range(5):  # no answer while inactive
            r.publish([0.1])
            for _ in range(4):
                r.ex.spin_once(timeout_sec=0.02)
        fs = r.node.get_parameter('failsafe_c').value
        assert [c['effort'].tolist() for c in r.cmds[n:]] == [[fs]]  # exactly failsafe, once
        assert r.transition(T.TRANSITION_CLEANUP) and r.state() == 'unconfigured'
        assert r.node._guard is None
        # A bad configuration is refused and leaves it unconfigured with the reason.
        assert r.node.set_parameters([Parameter('curve.coefficients', value=[900.0] * 8)])[
            0].successful
        assert r.transition(T.TRANSITION_CONFIGURE) and r.transition(T.TRANSITION_ACTIVATE)
        r.wait_matched()
        assert r.sample([0.2])[0] == 900.0
        n = len(r.cmds)
        assert r.transition(T.TRANSITION_ACTIVE_SHUTDOWN) and r.state() == 'finalized'
        r.spin_until(lambda: len(r.cmds) > n)
        assert [c['effort'].tolist() for c in r.cmds[n:]] == [[fs]]
    finally:
        r.close()


def _diag_values(rig):
    return rig.node.status()


# Issue 25: each (state, request) that rclpy would raise on (ros2/rclpy#1209).
T = Transition
BAD_REQUESTS = {
    'unconfigured': [(T.TRANSITION_ACTIVATE, ''), (T.TRANSITION_DEACTIVATE, ''),
                     (T.TRANSITION_CLEANUP, ''), (T.TRANSITION_ACTIVE_SHUTDOWN, ''),
                     (99, ''), (255, ''), (0, ''), (T.TRANSITION_ON_CONFIGURE_SUCCESS, ''),
                     (0, 'activate'), (0, 'no_such')],
    'inactive': [(T.TRANSITION_CONFIGURE, ''), (T.TRANSITION_DEACTIVATE, ''),
                 (T.TRANSITION_UNCONFIGURED_SHUTDOWN, ''), (200, ''), (0, 'configure')],
    'active': [(T.TRANSITION_CONFIGURE, ''), (T.TRANSITION_ACTIVATE, ''),
               (T.TRANSITION_CLEANUP, ''), (T.TRANSITION_INACTIVE_SHUTDOWN, ''), (77, ''),
               (T.TRANSITION_ON_ACTIVATE_SUCCESS, ''), (0, 'cleanup')],
}


def test_invalid_transitions_answer_false_and_the_node_stays_in_its_state():
    # Activate before configure, a second configure, unknown ids: rclpy raised "Transition
    # is not registered" out of the executor and the node died; rclcpp answers false.
    r = _Rig([Parameter('autostart', value=False)])
    try:
        steps = {'unconfigured': T.TRANSITION_CONFIGURE, 'inactive': T.TRANSITION_ACTIVATE}
        refused = 0
        for state in ('unconfigured', 'inactive', 'active'):
            assert r.state() == state
            if state == 'active':
                r.wait_matched()
            for tid, label in BAD_REQUESTS[state]:
                assert r.transition(tid, label) is False, (state, tid, label)
                refused += 1
                assert r.state() == state
                st = r.node.status()
                assert st['lifecycle_refused'] == str(refused)
                assert (label or str(tid)) in st['lifecycle_last_refused']
                assert state in st['lifecycle_last_refused']
                if state == 'active':  # still commanding, from the curve, no failsafe
                    assert r.sample([0.2])[0] == pytest.approx(_default(0.2))
                else:
                    assert r.cmds == []
            if state in steps:
                assert r.transition(steps[state]) and r.state() != state
        # A valid request by label still works after all that.
        assert r.transition(0, 'deactivate') and r.state() == 'inactive'
        assert r.transition(0, 'shutdown') and r.state() == 'finalized'
        assert r.transition(0, 'configure') is False and r.state() == 'finalized'
        assert r.transition(T.TRANSITION_CONFIGURE) is False
    finally:
        r.close()


def test_a_refused_transition_is_reported_in_the_diagnostics():
    from diagnostic_msgs.msg import DiagnosticArray
    r = _Rig()
    try:
        got = []
        r.peer.create_subscription(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS, got.append,
                                   ros_msgs.qos_profile('reliable', 10))
        r.wait_matched()
        assert r.transition(T.TRANSITION_CONFIGURE) is False
        r.spin_until(lambda: any(
            kv.key == 'lifecycle_refused' and kv.value == '1'
            for m in got for s in m.status for kv in s.values))
        assert r.state() == 'active'
    finally:
        r.close()


def test_a_refused_configure_stays_unconfigured_with_the_reason():
    r = _Rig([Parameter('autostart', value=False), Parameter('c_min', value=100.0)])
    try:
        assert not r.transition(Transition.TRANSITION_CONFIGURE)
        assert r.state() == 'unconfigured' and 'damper' in r.node.config_error
    finally:
        r.close()


def test_the_reset_service_clears_a_latch():
    r = _Rig([Parameter('latch_count', value=1), Parameter('recovery_samples', value=2)])
    try:
        fs = r.node.get_parameter('failsafe_c').value
        r.sample([0.1])
        got = [r.sample([math.nan])[0] for _ in range(7)]
        assert got[-1] == fs and r.node.status()['stage.qc'] == 'latched'
        assert [r.sample([0.1])[0] for _ in range(20)] == [fs] * 20  # stays latched
        res = r.call(r.reset_client, Trigger.Request())
        assert res.success and 'qc' in res.message
        got = [r.sample([0.1])[0] for _ in range(3)]
        assert got == [fs, fs, pytest.approx(_default(0.1))]
        res = r.call(r.reset_client, Trigger.Request())
        assert res.success and 'no damper' in res.message
    finally:
        r.close()


# -------------------------------------------------------------- as a process

def _env():
    env = dict(os.environ)
    env['PYTHONPATH'] = os.pathsep.join(
        [str(Path(cn.__file__).resolve().parents[2]), env.get('PYTHONPATH', '')])
    return env


def test_node_imports_no_scipy_beyond_what_numba_itself_loads():
    code = ('import sys; import numba; base = {m for m in sys.modules if m.startswith("scipy")};'
            'import damper_control.ros.controller_node;'
            'print(sorted(m for m in sys.modules if m.startswith("scipy") and m not in base))')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         env=_env(), timeout=60, check=True)
    assert out.stdout.strip() == '[]'


@pytest.mark.parametrize('args, words', [
    (['-p', 'sensor_timeout:=-1.0'], 'sensor_timeout'),
    (['-p', 'passive_c:=5000.0'], 'passive_c'),
    (['-p', 'c_min:=100'], 'c_min: expected a double'),
    (['-p', 'dampers:=qc'], 'dampers: expected a list of strings'),
    (['-p', 'c_min:=100.0'], "damper's own [500, 2000]"),
    (['-p', 'rt_cpus:=x'], 'rt_cpus'),
    (['-p', 'rt_cpus:=4095'], 'CPU 4095 does not exist'),  # a typo, not a privilege
    (['-p', 'mode:=clipped_lq', '-p', 'model:=truck'],
     "made for model 'quarter_car', not 'truck'"),
    (['-p', 'mode:=clipped_lq', '-p', 'lq_file:=/nonexistent/lq.yaml'], 'lq_file: '),
])
def test_bad_start_up_parameters_give_one_line_and_exit_2(args, words):
    p = subprocess.run([sys.executable, '-m', 'damper_control.ros.controller_node',
                        '--ros-args', *args], capture_output=True, text=True, env=_env(),
                       timeout=60)
    assert p.returncode == 2  # node_main's exit code for refused parameters
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and 'Traceback' not in p.stderr, p.stderr


# Run a node's main with os.sched_setaffinity refusing (EPERM): ``.format(module)``.
REFUSING_AFFINITY = '''
import errno, os, sys
def refuse(*a):
    raise PermissionError(errno.EPERM, os.strerror(errno.EPERM))
os.sched_setaffinity = refuse
import importlib
sys.argv[0] = '{0}'
sys.exit(importlib.import_module('{0}').main())
'''


def test_a_refused_real_time_option_is_one_line_and_the_node_runs_on():
    # A CPU set the OS refuses (EPERM, as for a user outside the cpuset: made so here, the
    # tests run as root): one line, and the node still answers.
    p = subprocess.Popen([sys.executable, '-c', REFUSING_AFFINITY.format(
        'damper_control.ros.controller_node'), '--ros-args', '-p', 'rt_cpus:=0'],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env())
    try:
        ready = json.loads(p.stdout.readline())
        assert ready['event'] == 'ready'
        p.send_signal(signal.SIGINT)
        out, err = p.communicate(timeout=10)
        assert p.returncode == 0
        lines = [ln for ln in err.splitlines() if 'real-time' in ln]
        assert len(lines) == 1 and 'CPU set' in lines[0] and 'refused' in lines[0]
        done = [json.loads(ln) for ln in out.splitlines() if ln.startswith('{')][-1]
        assert 'refused' in done['realtime']
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_process_starts_with_no_arguments_and_stops_on_a_signal(sig):
    p = subprocess.Popen([sys.executable, '-m', 'damper_control.ros.controller_node'],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env())
    try:
        line = p.stdout.readline()
        ready = json.loads(line)
        assert ready['event'] == 'ready' and ready['mode'] == 'curve'
        assert ready['law'] == f'multipoint:{DEFAULT.identity}'
        p.send_signal(sig)
        assert p.wait(timeout=10) == 0
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()


def test_the_dampers_stages_are_recorded_in_a_dds_bag(tmp_path):
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.serialization import deserialize_message

    from damper_control.bag import BagReader
    from damper_control.ros import transport as ros_transport
    from sim_plant.scenario import Scenario
    out = tmp_path / 'bag'
    ros_transport.run_ros(Scenario(strategy='curve', duration=2.5, seed=3), out)
    stages = []
    for m in BagReader(out).messages():
        if m.topic == ros_msgs.TOPIC_DIAGNOSTICS:
            for st in deserialize_message(m.data, DiagnosticArray).status:
                if st.name == 'controller_node: damper qc':
                    stages.append({kv.key: kv.value for kv in st.values}['stage'])
    # Clean input: the damper is ok once its first sample came (stale before).
    assert stages and stages[-1] == 'ok' and set(stages) <= {'stale', 'ok'}


# ------------------------------------------------------------- road-adaptive curve sets

def _two_class_set(tmp_path):
    from damper_control.core import curve_set as cs_mod
    rows = tuple((curves.load_curve(default_curve_path('quarter_car', g))[0],) for g in 'BC')
    path = tmp_path / 'bc.yaml'
    cs_mod.save_curve_set(str(path), cs_mod.CurveSet(('B', 'C'), (50.0,), rows, 'C'))
    return path, rows


def test_a_curve_set_is_scheduled_and_reported(tmp_path, capsys):
    """A curve set: the default curve until an estimate exists, reported, twist taken.

    During the warm-up the node answers with the set's default curve (class C here) and
    reports road_class / road_gq / road_switches / road_fallback; a broken speed on
    /vehicle/twist is a fallback, not a failure. Its ready line names the set.
    """
    from geometry_msgs.msg import TwistStamped
    path, rows = _two_class_set(tmp_path)
    r = _Rig([Parameter('curve_set_file', value=str(path)),
              Parameter('speed_kmh', value=50.0)])
    try:
        ready = [json.loads(ln) for ln in capsys.readouterr().out.splitlines()
                 if ln.startswith('{"event": "ready"')]
        assert ready and ready[-1]['curve_set'] == str(path)
        e = rows[1][0]
        for v in (0.1, -0.2, 0.05):
            got = r.sample([v], [0.01])
            assert got[0] == pytest.approx(float(e(v)), rel=1e-12)
        st = r.node.status()
        assert st['road_class'] == 'C' and st['road_fallback'] == 'warmup'
        assert st['road_switches'] == '0' and st['road_gq'] == 'nan'
        pub = r.peer.create_publisher(TwistStamped, ros_msgs.TOPIC_VEHICLE_TWIST,
                                      ros_msgs.qos_profile('sensor'))
        r.spin_until(lambda: pub.get_subscription_count() >= 1)
        msg = TwistStamped()
        msg.twist.linear.x = float('nan')  # a broken speed: the default curve, reported
        pub.publish(msg)
        r.spin_until(lambda: r.node._road.speed_seen)
        r.sample([0.1], [0.01])
        assert r.node.status()['road_fallback'] == 'speed_missing'
    finally:
        r.close()


def test_a_curve_set_that_the_node_cannot_schedule_is_refused(tmp_path):
    from damper_control.core import curve_set as cs_mod
    poly = curves.PolynomialCurve(500.0, 2000.0, [1000.0, 0, 0, 0], [1000.0, 0, 0, 0])
    path = tmp_path / 'poly.yaml'
    cs_mod.save_curve_set(str(path), cs_mod.CurveSet(('C', 'D'), (50.0,),
                                                     ((poly,), (poly,))))
    with pytest.raises(ValueError, match='multipoint'):
        _Rig([Parameter('curve_set_file', value=str(path))])


def test_while_a_curve_set_schedules_curve_changes_are_refused_not_ignored(tmp_path):
    # Issue 25: curve.coefficients answered successful=True and /diagnostics showed the new
    # law id, while the commands still came from the set.
    path, rows = _two_class_set(tmp_path)
    r = _Rig([Parameter('curve_set_file', value=str(path)),
              Parameter('speed_kmh', value=50.0)])
    try:
        e = rows[1][0]
        law_before = r.node.status()['law']
        for name, text in (('curve.coefficients', str([900.0] * len(DEFAULT.coefficients))),
                           ('mode', 'skyhook'), ('dampers', '[fl, fr]'),
                           ('curve.form', 'polynomial')):
            ok, reason = r.param_set(name, text)
            assert not ok and name in reason and 'curve set' in reason, (name, reason)
        ok, reason = r.param_set_atomically(curve__velocities=str(list(DEFAULT.velocities)),
                                            curve__coefficients=str([900.0] * 8))
        assert not ok and 'curve set' in reason
        assert r.node.status()['law'] == law_before
        assert r.sample([0.1], [0.01])[0] == pytest.approx(float(e(0.1)), rel=1e-12)
        # What the set does not decide still changes; the same value is no change.
        assert r.param_set('failsafe_c', '1300.0') == (True, '')
        assert r.param_set('mode', 'curve')[0]
    finally:
        r.close()


@pytest.mark.parametrize('param, value, words', [
    ('damper_map', 'dampers/truck_cab_cdc.yaml', 'a map of another damper'),
    ('curve_set_file', 'TRUCK_SET', 'made for the model truck'),
])
def test_a_map_or_set_of_another_model_is_refused_at_configure(param, value, words):
    # Issue 25: the truck cabin's map (500..3000 N s/m) and the truck's set were accepted on
    # the quarter car (500..2000): the limits fit, the damper does not.
    from damper_control.core.paths import config_path
    if value == 'TRUCK_SET':
        value = str(config_path('curves', 'truck_set.yaml'))
    with pytest.raises(ValueError, match=words):
        _Rig([Parameter(param, value=value)])


def test_a_mistyped_parameter_name_is_named_in_the_answer(rig):
    # Issue 25: rclpy answered "Invalid access to undeclared parameter(s): []".
    ok, reason = rig.param_set('curve.coefficent', '[900.0]')
    assert not ok and 'curve.coefficent' in reason and 'curve.coefficients' in reason, reason
    assert '[]' not in reason
