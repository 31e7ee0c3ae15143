"""damper_ctl against a real controller_node process, through the node's own services.

The truth: what the node does (its lifecycle state read with lifecycle_msgs/GetState, the
commands it publishes, its parameters read with a plain parameter client), not the text
damper_ctl prints alone. A damper is driven into the latched stage by real samples over
DDS, damper_ctl shows it, resets it, and the node then answers with failsafe_c and
recovers.
"""

import math
import os
import subprocess
import sys
import time

import pytest

rclpy = pytest.importorskip('rclpy')

from damper_control.cli import damper_ctl  # noqa: E402


def _domain(offset):
    return (int(os.environ.get('ROS_DOMAIN_ID', '30')) + offset) % 100 + 1


class Rig:
    """A controller_node process and a sender/receiver of its topics on one domain."""

    def __init__(self, domain, params):
        from sensor_msgs.msg import JointState
        from damper_control.ros import msgs as ros_msgs
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain),
                   ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
        env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
        argv = [sys.executable, '-m', 'damper_control.ros.controller_node', '--ros-args']
        for k, v in params.items():
            argv += ['-p', f'{k}:={v}']
        self.proc = subprocess.Popen(argv, env=env, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True)
        self.ctx = rclpy.Context()
        rclpy.init(context=self.ctx, domain_id=domain)
        self.node = rclpy.create_node('ctl_rig', context=self.ctx)
        self.ex = rclpy.executors.SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        qos = ros_msgs.qos_profile('reliable', 100)
        self.pub = self.node.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, qos)
        self.cmds = []
        self.node.create_subscription(JointState, ros_msgs.TOPIC_DAMPING_CMD,
                                      lambda m: self.cmds.append(list(m.effort)), qos)
        self.k = 0
        self.JointState = JointState

    def spin_until(self, cond, timeout=30.0):
        end = time.monotonic() + timeout
        while not cond():
            assert time.monotonic() < end, 'timed out'
            assert self.proc.poll() is None, self.proc.stdout.read()
            self.ex.spin_once(timeout_sec=0.05)

    def sample(self, v):
        """Send one sample of the damper qc at v_d ``v``; wait for its command, return it."""
        self.spin_until(lambda: self.pub.get_subscription_count() >= 1
                        and self.node.count_publishers('/suspension/damping_cmd') >= 1)
        self.k += 1
        msg = self.JointState()
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(self.k * 1_000_000,
                                                                1_000_000_000)
        msg.name, msg.position, msg.velocity = ['qc'], [0.0], [float(v)]
        n = len(self.cmds)
        self.pub.publish(msg)
        self.spin_until(lambda: len(self.cmds) > n)
        return self.cmds[-1][0]

    def close(self):
        self.node.destroy_node()
        self.ctx.try_shutdown()
        if self.proc.poll() is None:
            self.proc.send_signal(subprocess.signal.SIGINT)
            try:
                self.proc.wait(timeout=15)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


@pytest.fixture
def rig(monkeypatch):
    domain = _domain(61)
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain))  # damper_ctl's own node
    r = Rig(domain, {'qos': 'reliable', 'sensor_timeout': 10.0, 'substitute_time': 0.0,
                     'recovery_samples': 1, 'latch_count': 2, 'failsafe_c': 1250.0})
    yield r
    r.close()


def _ctl(capsys, *argv):
    code = damper_ctl.main(['--timeout', '20', *argv])
    out, err = capsys.readouterr()
    return code, out, err


def _lifecycle_state(rig):
    from lifecycle_msgs.srv import GetState
    client = rig.node.create_client(GetState, '/controller_node/get_state')
    rig.spin_until(client.service_is_ready)
    future = client.call_async(GetState.Request())
    rig.spin_until(future.done)
    return future.result().current_state.label


def test_status_reset_lifecycle_and_parameters_through_the_nodes_services(rig, capsys):
    code, out, _ = _ctl(capsys, 'status')
    assert code == 0 and '/controller_node: active' in out
    assert 'damper qc: stale' in out and 'faults: none' in out

    # latch the damper with real samples: invalid (1st entry), valid x2, invalid (2nd)
    served = rig.sample(0.1)
    assert 500.0 <= served <= 2000.0
    assert rig.sample(math.nan) == 1250.0
    rig.sample(0.1)
    rig.sample(0.1)
    assert rig.sample(math.nan) == 1250.0
    assert rig.sample(0.1) == 1250.0  # latched: valid samples change nothing
    code, out, _ = _ctl(capsys, 'status')
    assert code == 0 and 'damper qc: latched' in out and 'FAILSAFE' in out
    assert 'nonfinite 2' in out
    code, out, _ = _ctl(capsys, 'status', '--json')
    import json
    doc = json.loads(out)
    assert doc['lifecycle_state'] == 'active'
    own = next(s for s in doc['statuses'] if s['name'] == 'damper control')
    assert own['level'] == 'ERROR' and own['values']['latches'] == '1'

    code, out, _ = _ctl(capsys, 'reset')
    assert code == 0 and 'done' in out
    # after the reset: failsafe and its recovery (1 sample), then the law again
    assert rig.sample(0.1) == 1250.0
    assert rig.sample(0.1) == pytest.approx(served)
    code, out, _ = _ctl(capsys, 'status')
    assert 'damper qc: ok' in out

    # parameters: a double given as an integer, a refused value, a read-only one
    code, out, _ = _ctl(capsys, 'param', 'set', 'failsafe_c', '1300')
    assert code == 0
    code, out, _ = _ctl(capsys, 'param', 'get', 'failsafe_c', 'mode')
    assert code == 0 and 'failsafe_c: 1300.0' in out and 'mode: curve' in out
    assert rig.sample(math.nan) == 1300.0
    code, _, err = _ctl(capsys, 'param', 'set', 'failsafe_c', '99999')
    assert code == 1 and 'refused' in err
    code, _, err = _ctl(capsys, 'param', 'set', 'c_min', '100')
    assert code == 1 and 'read-only' in err
    code, _, err = _ctl(capsys, 'param', 'get', 'no_such')
    assert code == 1 and 'no_such' in err
    code, out, _ = _ctl(capsys, 'param', 'list')
    assert code == 0 and 'failsafe_c' in out.split()

    # lifecycle: what the node's own GetState says
    code, out, _ = _ctl(capsys, 'lifecycle', 'get')
    assert code == 0 and out.strip() == 'active'
    n = len(rig.cmds)
    code, out, _ = _ctl(capsys, 'lifecycle', 'set', 'deactivate')
    assert code == 0 and 'now inactive' in out
    assert _lifecycle_state(rig) == 'inactive'
    rig.spin_until(lambda: len(rig.cmds) > n)  # deactivate: failsafe_c once
    assert rig.cmds[-1][0] == 1300.0
    code, out, _ = _ctl(capsys, 'lifecycle', 'set', 'deactivate')
    assert code == 1 and 'refused' in out  # not a transition from inactive
    code, out, _ = _ctl(capsys, 'lifecycle', 'set', 'activate')
    assert code == 0 and _lifecycle_state(rig) == 'active'


def test_a_missing_node_is_one_line_and_exit_1(capsys, monkeypatch):
    monkeypatch.setenv('ROS_DOMAIN_ID', str(_domain(62)))
    code = damper_ctl.main(['--timeout', '0.5', '--node', '/nobody', 'lifecycle', 'get'])
    err = capsys.readouterr().err
    assert code == 1 and '/nobody/get_state' in err and len(err.splitlines()) == 1


def test_usage_errors_exit_2(capsys):
    assert damper_ctl.main(['lifecycle', 'set', 'fly']) == 2
    assert damper_ctl.main(['--timeout', '0', 'status']) == 2
    assert damper_ctl.parse_value('1500') == 1500
    assert damper_ctl.parse_value('[0.1, 0.2]') == [0.1, 0.2]
    assert damper_ctl.parse_value('skyhook') == 'skyhook'
    assert damper_ctl.parse_value('') == ''


def test_a_curve_set_node_says_what_it_runs(capsys, monkeypatch):
    from damper_control.core.curve_set import load_curve_set
    from damper_control.core.paths import config_path
    path = str(config_path('curves', 'quarter_car_set.yaml'))
    cset = load_curve_set(path)
    domain = _domain(63)
    monkeypatch.setenv('ROS_DOMAIN_ID', str(domain))
    r = Rig(domain, {'curve_set_file': path, 'speed_kmh': 50.0, 'qos': 'reliable',
                     'sensor_timeout': 10.0})
    try:
        code, out, _ = _ctl(capsys, 'status')
        # before the first sample: no 'speed_missing' though speed_kmh was given
        assert code == 0 and 'fallback no_sample' in out and 'speed_missing' not in out
        assert f'curve set {path}' in out
        assert f'cell {cset.default_grade} {cset.default_speed_kmh:g} km/h' in out
        r.sample(0.05)
        code, out, _ = _ctl(capsys, 'status')
        # a speed, no estimate yet: the default class at the given speed
        assert f'cell {cset.default_grade} 50 km/h' in out and 'fallback warmup' in out
    finally:
        r.close()
    log = r.proc.stdout.read()
    line = next(ln for ln in log.splitlines() if 'configured:' in ln)
    n = len(cset.grades) * len(cset.speeds_kmh)
    assert f'curve set {"".join(cset.grades)}' in line and f'({n} cells)' in line
    assert f'fallback class {cset.default_grade} at {cset.default_speed_kmh:g} km/h' in line
    assert 'speed_kmh 50' in line
