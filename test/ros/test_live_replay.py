"""analyze_bag --live: a recorded run sent to a real controller_node process over DDS.

The truth is the recorded commands (the simulation kernel's); the controller is the node
itself, started as `ros2 run` would, on its own DDS domain.
"""

import json
import os
import signal
import subprocess
import sys

import pytest

rclpy = pytest.importorskip('rclpy')

from damper_control import bag  # noqa: E402
from damper_control.cli import analyze_bag  # noqa: E402
from damper_control.ros import transport  # noqa: E402
from damper_control.ros.live_replay import live_replay, LiveReplayError  # noqa: E402
from damper_control.tools.inproc import run_inproc  # noqa: E402
from damper_control.tools.run_bag import write_run_bag  # noqa: E402
from sim_plant.scenario import Scenario  # noqa: E402


@pytest.fixture
def domain(monkeypatch):
    d = transport.pick_domain_id()
    monkeypatch.setenv('ROS_DOMAIN_ID', str(d))
    monkeypatch.setenv('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    return d


def test_live_replay_through_a_running_controller_node(tmp_path, domain, capsys):
    rec = write_run_bag(tmp_path / 'run', run_inproc(Scenario(duration=1.0, seed=7)))
    node = subprocess.Popen(
        [sys.executable, '-m', 'damper_control.ros.controller_node', '--ros-args',
         '-p', 'qos:=reliable', '-p', 'sensor_timeout:=10.0', '-p', 'watchdog_period:=1.0'],
        env=dict(os.environ), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        out = tmp_path / 'live'
        assert analyze_bag.main([str(rec), '--live', '--json', '--out', str(out)]) == 0
    finally:
        node.send_signal(signal.SIGINT)
        node.wait(timeout=20)
    doc = json.loads(capsys.readouterr().out)
    assert doc['samples_sent'] == doc['commands'] == doc['paired'] == 1000
    assert doc['unanswered'] == 0 and doc['max_command_diff'] <= 1e-12
    got = list(bag.read_messages(out, [bag.topics.TOPIC_REPLAY_CMD]))
    assert len(got) == 1000


def test_no_controller_is_one_clear_error(tmp_path, domain):
    rec = write_run_bag(tmp_path / 'run', run_inproc(Scenario(duration=0.1, seed=7)))
    with pytest.raises(LiveReplayError, match='no controller_node subscribed'):
        live_replay(rec, connect_timeout=1.0)


def test_check_fresh_refuses_a_used_or_inactive_controller():
    from damper_control.ros.live_replay import check_fresh
    check_fresh({'lifecycle_state': 'active', 'samples_handled': '0'}, 0, 0)
    check_fresh({'lifecycle_state': 'active', 'samples_handled': '5'}, 4, 10)  # bag is later
    with pytest.raises(LiveReplayError, match='already handled 1000 samples.*reset it'):
        check_fresh({'lifecycle_state': 'active', 'samples_handled': '1000'}, 999_000_000, 0)
    with pytest.raises(LiveReplayError, match='inactive, not active'):
        check_fresh({'lifecycle_state': 'inactive', 'samples_handled': '0'}, 0, 0)


def test_a_second_live_replay_is_refused_and_a_cut_bag_says_so(tmp_path, domain, capsys):
    # Issue 25: a second --live against the same controller reported a 750 N s/m
    # difference with exit 0 (the stamps restart, the controller answers failsafe_c); the
    # BagRecoveryWarning of a cut bag leaked into the output with its source line.
    rec = write_run_bag(tmp_path / 'run', run_inproc(Scenario(duration=0.3, seed=7)))
    cut = tmp_path / 'cut'
    import shutil
    shutil.copytree(rec, cut)
    (mcap,) = cut.glob('*.mcap')
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) * 2 // 3])
    (cut / 'metadata.yaml').unlink()
    node = subprocess.Popen(
        [sys.executable, '-m', 'damper_control.ros.controller_node', '--ros-args',
         '-p', 'qos:=reliable', '-p', 'sensor_timeout:=10.0', '-p', 'watchdog_period:=1.0'],
        env=dict(os.environ), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        assert analyze_bag.main([str(cut), '--live']) == 0
        cap = capsys.readouterr()
        assert 'BagRecoveryWarning' not in cap.err and 'warnings.warn' not in cap.err, cap.err
        assert 'INCOMPLETE' in cap.out, cap.out
        assert analyze_bag.main([str(rec), '--live']) == 1
        err = capsys.readouterr().err
        assert 'already handled' in err and 'lifecycle' in err
        assert len(err.strip().splitlines()) == 1, err
    finally:
        node.send_signal(signal.SIGINT)
        node.wait(timeout=20)
