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
