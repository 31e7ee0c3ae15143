"""controller_node: validation, atomic law changes, failsafe, v_d estimation, defaults.

The node runs in this process on the test session's own ROS_DOMAIN_ID (conftest); samples
go over DDS from a test node. Expected commands come from the curve values themselves
(:class:`damper_control.core.curves.MultipointCurve` evaluated independently by interpolation).
"""

import json
import math
import os
from pathlib import Path
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.parameter import Parameter  # noqa: E402
from sensor_msgs.msg import JointState  # noqa: E402

from damper_control.ros import controller_node as cn  # noqa: E402
from damper_control.core import curves  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402
from damper_control.tools.scenario import default_curve_path  # noqa: E402

DEFAULT = curves.load_curve(default_curve_path('quarter_car'))[0]


# ------------------------------------------------------------------ velocity estimator

def test_estimator_recovers_a_ramp_slope_exactly_even_with_irregular_stamps():
    # The derivative of a ramp is its slope; a first-order filtered differentiator reaches
    # it exactly once the transient (tau = 1/(2 pi 100 Hz)) has decayed.
    est = cn.VelocityEstimator(2, 100.0)
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.0008, 0.0012, 400))
    out = np.empty(2)
    slope = np.array([0.25, -1.5])
    for ti in t:
        ns = int(round(ti * 1e9))
        est.update(slope * (ns * 1e-9) + 0.01, ns, out)
    np.testing.assert_allclose(out, slope, rtol=1e-9)


def test_estimator_on_a_sine_has_the_first_order_gain_and_phase():
    # x = A sin(w t): steady state of s/(tau s + 1) is A w / sqrt(1 + (w tau)^2) times
    # cos(w t - atan(w tau)). Tustin at 1 kHz warps 10 Hz by (w T / 2) / tan(w T / 2) - 1,
    # about 3e-4, hence the tolerance.
    f, fc, a, dt = 10.0, 100.0, 0.02, 0.001
    w, tau = 2 * math.pi * f, 1 / (2 * math.pi * fc)
    est = cn.VelocityEstimator(1, fc)
    out = np.empty(1)
    got, want = [], []
    for k in range(3000):
        t = k * dt
        est.update(np.array([a * math.sin(w * t)]), int(round(t * 1e9)), out)
        if k >= 1000:
            got.append(out[0])
            want.append(a * w / math.hypot(1, w * tau) * math.cos(w * t - math.atan(w * tau)))
    err = np.max(np.abs(np.array(got) - np.array(want)))
    assert err <= 2e-3 * a * w


def test_estimator_restarts_after_a_gap_instead_of_spiking():
    est = cn.VelocityEstimator(1, 100.0)
    out = np.empty(1)
    est.update(np.array([0.0]), 0, out)
    est.update(np.array([0.001]), 1_000_000, out)
    assert out[0] > 0
    est.update(np.array([0.5]), 2_000_000_000, out)  # 2 s later, a jump: no 500 m/s spike
    assert out[0] == 0.0


# --------------------------------------------------------------------- pure validation

def _values(**over):
    v = {'mode': 'curve', 'dampers': ['qc'], 'c_min': 500.0, 'c_max': 2000.0,
         'passive_c': 1250.0, 'failsafe_c': 1250.0, 'sh_add_alpha': 9.27,
         'sensor_timeout': 0.02, 'velocity_cutoff_hz': 100.0, 'curve.form': 'multipoint',
         'curve.velocities': list(curves.STANDARD_VELOCITIES),
         'curve.coefficients': [800.0, 1000, 1300, 1600, 1600, 1300, 1000, 800],
         'curve.compression': None, 'curve.rebound': None}
    v.update(over)
    return v


@pytest.mark.parametrize('over, words', [
    ({'curve.coefficients': [1000.0] * 7}, 'expected 8'),
    ({'curve.velocities': [-0.3, -0.2, -0.25, 0.0, 0.1, 0.2, 0.3, 0.4]}, 'increasing'),
    ({'curve.coefficients': [1000.0, math.nan] + [1000.0] * 6}, 'finite'),
    ({'curve.coefficients': [1000.0] * 7 + [2500.0]}, 'c_min, c_max'),
    ({'curve.coefficients': [400.0] + [1000.0] * 7}, 'c_min, c_max'),
    ({'curve.coefficients': ['a'] * 8}, 'numbers'),
    ({'curve.form': 'spline'}, 'curve.form'),
    ({'mode': 'magic'}, 'mode'),
    ({'dampers': []}, 'dampers'),
    ({'dampers': ['fl', 'fl']}, 'unique'),
    ({'passive_c': 3000.0}, 'passive_c'),
])
def test_build_law_rejects_bad_parameters_with_a_reason(over, words):
    with pytest.raises(ValueError, match=words):
        cn.build_law(_values(**over))


def test_build_law_accepts_integer_lists_from_yaml():
    law = cn.build_law(_values(**{'curve.coefficients': [800, 1000, 1300, 1600, 1600, 1300,
                                                         1000, 800]}))
    assert law.mode == 'curve' and law.params.dtype == np.float64


# ---------------------------------------------------------------- the node over DDS

class _Rig:
    """A controller node plus a test node that sends samples and collects commands."""

    def __init__(self, overrides=()):
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx)
        # A 10 s sensor timeout: on a loaded machine this process may pause for more than the
        # 20 ms default between samples, and a watchdog failsafe would change the answers.
        # The watchdog has its own tests (test_faults.py).
        overrides = [Parameter('sensor_timeout', value=10.0)] + list(overrides)
        self.node = cn.ControllerNode(context=self.ctx, parameter_overrides=overrides)
        self.peer = rclpy.create_node('controller_test_peer', context=self.ctx)
        qos = ros_msgs.qos_profile('reliable')
        self.ride = self.peer.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, qos)
        self.body = self.peer.create_publisher(JointState, ros_msgs.TOPIC_BODY_MOTION, qos)
        self.cmds = []
        self.peer.create_subscription(JointState, ros_msgs.TOPIC_DAMPING_CMD,
                                      lambda m: self.cmds.append(ros_msgs.joint_arrays(m)),
                                      qos)
        self.ex = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.ex.add_node(self.peer)
        self.spin_until(lambda: self.ride.get_subscription_count() >= 1
                        and self.peer.count_publishers(ros_msgs.TOPIC_DAMPING_CMD) >= 1)
        self.k = 0

    def spin_until(self, cond, timeout=10.0):
        end = time.monotonic() + timeout
        while not cond():
            assert time.monotonic() < end, 'timed out waiting'
            self.ex.spin_once(timeout_sec=0.05)

    def sample(self, v=None, pos=None, names=('qc',), body=None):
        """Send sample k (velocity / position lists or None) and return its command."""
        stamp = ros_msgs.stamp_ns(self.k, 0.001)
        self.k += 1
        if body is not None:
            self.body.publish(ros_msgs.joint_state_msg(
                stamp, ros_msgs.body_motion_names(names), None, body[0], body[1]))
        self.ride.publish(ros_msgs.joint_state_msg(stamp, names, pos, v))
        n = len(self.cmds)
        self.spin_until(lambda: len(self.cmds) > n)
        cmd = self.cmds[-1]
        assert cmd['stamp_ns'] == stamp
        return cmd['effort']

    def close(self):
        self.ex.shutdown()
        self.node.destroy_node()
        self.peer.destroy_node()
        rclpy.shutdown(context=self.ctx)


@pytest.fixture
def rig():
    r = _Rig()
    yield r
    r.close()


def _interp(v, vel, coef):
    return float(np.interp(v, vel, coef))


def test_no_arguments_means_curve_mode_on_the_shipped_default_curve(rig):
    assert rig.node.get_parameter('mode').value == 'curve'
    assert rig.node.status()['curve_id'] == f'multipoint:{DEFAULT.identity}'
    for v in (-0.5, -0.2, 0.0, 0.03, 0.2, 0.5):
        c = rig.sample([v])
        assert c[0] == pytest.approx(_interp(v, DEFAULT.velocities, DEFAULT.coefficients),
                                     abs=1e-9)


def test_valid_curve_change_takes_effect_at_the_next_sample(rig):
    assert rig.sample([0.0])[0] == pytest.approx(
        _interp(0.0, DEFAULT.velocities, DEFAULT.coefficients))
    new_v = [-0.4, 0.0, 0.4]
    new_c = [2000.0, 600.0, 1800.0]
    res = rig.node.set_parameters_atomically([
        Parameter('curve.velocities', value=new_v),
        Parameter('curve.coefficients', value=new_c)])
    assert res.successful, res.reason
    assert rig.sample([0.0])[0] == pytest.approx(600.0)
    assert rig.sample([0.2])[0] == pytest.approx(_interp(0.2, new_v, new_c))


@pytest.mark.parametrize('params, words', [
    ([Parameter('curve.coefficients', value=[1000.0] * 5)], 'expected 8'),
    ([Parameter('curve.velocities', value=[0.4, 0.3, 0.2, 0.1, 0.0, -0.1, -0.2, -0.3])],
     'increasing'),
    ([Parameter('curve.coefficients', value=[math.nan] * 8)], 'finite'),
    ([Parameter('curve.coefficients', value=[3000.0] * 8)], 'c_min, c_max'),
    ([Parameter('c_max', value=5000.0)], 'read-only'),
    ([Parameter('failsafe_c', value=100.0)], 'range'),
    ([Parameter('mode', value='turbo')], 'mode'),
    ([Parameter('curve.form', value='polynomial')], 'missing'),
])
def test_invalid_changes_are_rejected_with_a_reason_and_the_old_law_stays(
        rig, params, words):
    before = rig.sample([0.1])[0]
    res = rig.node.set_parameters_atomically(params)
    assert not res.successful
    assert words in res.reason
    assert rig.sample([0.1])[0] == before
    assert rig.node.get_parameter('curve.coefficients').value == list(DEFAULT.coefficients)


def test_mode_change_to_passive_and_to_skyhook_with_body_data(rig):
    assert rig.node.set_parameters_atomically([Parameter('mode', value='passive'),
                                               Parameter('passive_c', value=700.0)]).successful
    assert rig.sample([0.3])[0] == 700.0
    assert rig.node.set_parameters([Parameter('mode', value='skyhook')])[0].successful
    rig.spin_until(lambda: rig.body.get_subscription_count() >= 1)
    # Skyhook (paper eq. 10): c_max when v_d * zs_dot > 0, else c_min.
    assert rig.sample([0.2], body=([0.1, 0.0], [0.0, 0.0]))[0] == 2000.0
    assert rig.sample([0.2], body=([-0.1, 0.0], [0.0, 0.0]))[0] == 500.0
    assert rig.sample([-0.2], body=([-0.1, 0.0], [0.0, 0.0]))[0] == 2000.0


def test_position_only_sensor_uses_the_estimated_velocity(rig):
    # Deflection ramp at 0.2 m/s: after the estimator settles, the command is c(0.2 m/s).
    for k in range(60):
        c = rig.sample(pos=[0.2 * k * 0.001])
    assert c[0] == pytest.approx(_interp(0.2, DEFAULT.velocities, DEFAULT.coefficients),
                                 abs=1e-6)
    assert int(rig.node.status()['velocity_estimated']) >= 59


def test_nan_sample_gets_the_failsafe_command_and_is_counted(rig):
    rig.sample([0.1])
    assert rig.sample([math.nan])[0] == rig.node.get_parameter('failsafe_c').value
    st = rig.node.status()
    assert st['samples_rejected'] == '1' and st['failsafe'] == 'true'
    rig.sample([0.1])
    assert rig.node.status()['failsafe'] == 'false'


def test_four_dampers_in_one_message_answered_by_name():
    r = _Rig([Parameter('dampers', value=['fl', 'fr', 'rl', 'rr'])])
    try:
        v = [-0.3, -0.05, 0.05, 0.3]
        c = r.sample(v, names=('fl', 'fr', 'rl', 'rr'))
        want = [_interp(x, DEFAULT.velocities, DEFAULT.coefficients) for x in v]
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
                'callback_latency_p50_us', 'callback_latency_p99_us'):
        assert key in st
    assert st['samples_handled'] == '3'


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
