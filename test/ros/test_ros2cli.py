"""The real ``ros2 run`` and ``ros2 launch`` (Jazzy sources, installed by ``make venv``).

Skipped where the ``ros2`` command is absent (a venv made without the vendored sources).
"""

import os
from pathlib import Path
import shutil
import subprocess
import sys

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
    assert found == {'analyze_bag', 'controller_node', 'damper_demo', 'optimize_curve',
                     'plant_node', 'recorder_node', 'run_scenario'}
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
