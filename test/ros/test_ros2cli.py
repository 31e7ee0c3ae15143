"""The real ``ros2 run`` and ``ros2 launch`` (Jazzy sources, installed by ``make venv``).

Skipped where the ``ros2`` command is absent (a venv made without the vendored sources).
"""

import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from damper_control.bag import BagReader, read_series

ROS2 = shutil.which('ros2') or str(Path(sys.executable).with_name('ros2'))
pytestmark = pytest.mark.skipif(not os.path.exists(ROS2), reason='ros2 CLI not installed')


def _env(offset):
    env = dict(os.environ)
    env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    base = int(os.environ.get('ROS_DOMAIN_ID', '30'))
    env['ROS_DOMAIN_ID'] = str((base + offset) % 100 + 1)
    return env


def test_ros2_run_finds_every_executable():
    res = subprocess.run([ROS2, 'pkg', 'executables', 'damper_control'], env=_env(50),
                         capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    found = {line.split()[1] for line in res.stdout.splitlines()}
    assert found == {'analyze_bag', 'can_bridge_node', 'canlog', 'controller_node',
                     'damper_ctl', 'damper_demo', 'damper_limit', 'identify_damper',
                     'optimize_curve', 'plant_node',
                     'recorder_node', 'run_scenario'}
    res = subprocess.run([ROS2, 'run', 'damper_control', 'run_scenario', '--help'],
                         env=_env(50), capture_output=True, text=True, timeout=60)
    assert res.returncode == 0 and 'usage: run_scenario' in res.stdout, res.stderr


def test_ros2_launch_runs_the_closed_loop_to_a_finalized_bag(tmp_path):
    bag = tmp_path / 'bag'
    res = subprocess.run(
        [ROS2, 'launch', 'damper_control', 'closed_loop.launch.py', 'duration:=2.0',
         f'bag:={bag}', 'mode:=skyhook'],
        env=_env(51), capture_output=True, text=True, timeout=180)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-3000:]
    reader = BagReader(bag)
    assert reader.metadata_source == 'metadata.yaml'  # finalized, not recovered
    custom = reader.metadata['custom_data']
    assert custom['damper_control.transport'] == 'ros'
    assert custom['damper_control.mode'] == 'skyhook'
    s = read_series(bag)
    assert s['complete'] and s['t_ns'].size == 2000
    assert s['command'].shape == (2000, 1)


def _lifecycle_state(probe, client, timeout=10.0):
    from lifecycle_msgs.srv import GetState
    # asked again if the answer is lost (a node just started can drop it: ParamProbe.ask)
    return probe.ask(lambda: client.call_async(GetState.Request()), timeout).current_state.label


def _stop(proc, probe, ctx):
    """SIGINT to a process (SIGKILL to its group after 60 s); close the probe and context."""
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    probe.close()
    import rclpy
    rclpy.shutdown(context=ctx)


def test_ros2_launch_lifecycle_true_activates_and_deactivate_commands_failsafe(tmp_path):
    """Drive ``lifecycle:=true`` to active, then deactivate with ``ros2 lifecycle set``.

    The launch configures and activates; commands flow; the deactivation sends exactly one
    failsafe_c command and the controller stays inactive (the launch does not re-activate).
    """
    import rclpy
    from lifecycle_msgs.srv import GetState
    from sensor_msgs.msg import JointState

    from conftest import ParamProbe
    from damper_control.bag.cdr import decode_joint_state
    from damper_control.ros import msgs as ros_msgs
    env = _env(52)
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env['ROS_DOMAIN_ID']))
    probe = ParamProbe(context=ctx)
    cmds = []
    probe.node.create_subscription(JointState, ros_msgs.TOPIC_DAMPING_CMD, cmds.append,
                                   ros_msgs.qos_profile('reliable', ros_msgs.RUN_DEPTH),
                                   raw=True)
    state = probe.node.create_client(GetState, '/controller_node/get_state')
    # A long lockstep run: the controller is deactivated in the middle of it.
    launch = subprocess.Popen(
        [ROS2, 'launch', 'damper_control', 'closed_loop.launch.py', 'lifecycle:=true',
         'duration:=600.0', f'bag:={tmp_path / "bag"}'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True)
    try:
        end = time.monotonic() + 120
        while not state.service_is_ready() or _lifecycle_state(probe, state) != 'active':
            assert launch.poll() is None, launch.stdout.read()[-3000:]
            assert time.monotonic() < end, 'the launch did not activate the controller'
            probe.ex.spin_once(timeout_sec=0.1)
        while len(cmds) < 200:  # commands flow: the plant steps on the controller's answers
            assert time.monotonic() < end, f'{len(cmds)} commands only'
            probe.ex.spin_once(timeout_sec=0.1)
        failsafe_c = probe.get('/controller_node', ['failsafe_c'])['failsafe_c']
        # --spin-time: how long the new process discovers; 2 s missed the node under CI load.
        res = subprocess.run([ROS2, 'lifecycle', 'set', '--no-daemon', '--spin-time', '10',
                              '/controller_node', 'deactivate'],
                             env=env, capture_output=True, text=True, timeout=60)
        assert res.returncode == 0 and 'Transitioning successful' in res.stdout, (
            res.stdout + res.stderr)
        assert _lifecycle_state(probe, state) == 'inactive'
        # Drain what is still queued (this process takes one message per spin_once) until
        # nothing came for a second, then nothing more may come while inactive.
        end, n, still = time.monotonic() + 120, -1, time.monotonic()
        while time.monotonic() - still < 1.0:
            assert time.monotonic() < end, 'commands keep coming after the deactivation'
            if len(cmds) != n:
                n, still = len(cmds), time.monotonic()
            probe.ex.spin_once(timeout_sec=0.1)
        quiet = time.monotonic() + 2.0  # and nothing more leaves while inactive
        while time.monotonic() < quiet:
            probe.ex.spin_once(timeout_sec=0.1)
        assert len(cmds) == n
    finally:
        _stop(launch, probe, ctx)
        launch.stdout.close()
    decoded = [decode_joint_state(d) for d in cmds]
    stamps = [c.stamp_ns for c in decoded]
    # Answers while active: one per sample, in order; the last command is the deactivation's.
    tail = [(c.stamp_ns, c.effort.tolist()) for c in decoded[-6:]]
    assert stamps[:-1] == sorted(set(stamps[:-1])), tail
    assert decoded[-1].names == ('qc',) and np.all(decoded[-1].effort == failsafe_c)
    # Exactly one failsafe_c command: the answers of the curve are not that value.
    assert sum(bool(np.all(c.effort == failsafe_c)) for c in decoded) == 1


def test_ros2_lifecycle_set_of_an_invalid_transition_leaves_the_process_running():
    """Issue 25: ``ros2 lifecycle set`` of a transition invalid from the state killed the node.

    The real process (``ros2 run``, its default events executor), requests as ``ros2
    service call .../change_state`` sends them (``ros2 lifecycle set`` checks the available
    transitions itself): a second configure, a cleanup and an activate of the active node,
    and an unknown id, are answered success=false; the process runs on, active, and
    ``ros2 lifecycle set ... deactivate`` still works.
    """
    import rclpy
    from lifecycle_msgs.msg import Transition
    from lifecycle_msgs.srv import ChangeState, GetState

    from conftest import ParamProbe
    # The lifecycle test's domain: tests of one session run one after the other, while a
    # new offset could meet another session's domain (base + offset of theirs).
    env = _env(52)
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env['ROS_DOMAIN_ID']))
    probe = ParamProbe(context=ctx)
    state = probe.node.create_client(GetState, '/controller_node/get_state')
    change = probe.node.create_client(ChangeState, '/controller_node/change_state')
    node = subprocess.Popen([ROS2, 'run', 'damper_control', 'controller_node'], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            start_new_session=True)

    def lifecycle(*words):
        return subprocess.run([ROS2, 'lifecycle', 'set', '--no-daemon', '--spin-time', '10',
                               '/controller_node', *words], env=env, capture_output=True,
                              text=True, timeout=60)
    try:
        end = time.monotonic() + 60
        while not state.service_is_ready() or _lifecycle_state(probe, state) != 'active':
            assert node.poll() is None, node.stdout.read()[-3000:]
            assert time.monotonic() < end, 'the node did not start'
            probe.ex.spin_once(timeout_sec=0.1)
        for tid, label in ((Transition.TRANSITION_CONFIGURE, ''), (99, ''),
                           (Transition.TRANSITION_CLEANUP, ''), (0, 'activate')):
            req = ChangeState.Request()
            req.transition = Transition(id=tid, label=label)
            assert probe._wait(change.call_async(req), 10.0).success is False
            assert node.poll() is None and _lifecycle_state(probe, state) == 'active'
        res = lifecycle('deactivate')
        assert 'Transitioning successful' in res.stdout, res.stdout + res.stderr
        assert _lifecycle_state(probe, state) == 'inactive'
    finally:
        _stop(node, probe, ctx)
        out = node.stdout.read()
        node.stdout.close()
    assert 'RCLError' not in out and 'Traceback' not in out, out[-3000:]
    assert out.count('lifecycle request refused') == 4, out[-3000:]
