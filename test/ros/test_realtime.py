"""Real-time options (damper_control/ros/realtime.py): parsing, refusal, the plant's report.

The truth: the kernel's own view of the process after the call (os.sched_getaffinity,
os.sched_getscheduler) and what a refused option must look like (one line, the process
runs on).
"""

import os
from pathlib import Path
import subprocess
import sys

import pytest

from damper_control.ros import realtime


@pytest.mark.parametrize('text, cpus', [
    ('', ()), ('1', (1,)), ('0,2', (0, 2)), ('0-3', (0, 1, 2, 3)), (' 3, 0-1 ', (0, 1, 3)),
    (2, (2,)), ([1, 0], (0, 1)),
])
def test_cpu_lists_parse_like_taskset(text, cpus):
    assert realtime.parse_cpus(text) == cpus


def test_a_cpu_that_does_not_exist_is_a_bad_value_not_a_refusal():
    # Issue 25: rt_cpus:=99 was reported as a privilege refusal.
    with pytest.raises(ValueError, match=r'rt_cpus: CPU 4095 does not exist'):
        realtime.apply_at_start('n', cpus='0,4095')


@pytest.mark.parametrize('text', ['x', '3-1', '-1', '1,,2', True])
def test_a_bad_cpu_list_is_a_value_error_naming_rt_cpus(text):
    with pytest.raises(ValueError, match='rt_cpus'):
        realtime.parse_cpus(text)


def test_a_cpu_set_is_applied_to_every_thread_and_a_refusal_is_reported():
    before = os.sched_getaffinity(0)
    try:
        cpu = min(before)
        res = realtime.apply(cpus=(cpu,))
        assert res == [('cpus', True, f'CPU set {cpu}')]
        for tid in os.listdir('/proc/self/task'):
            assert os.sched_getaffinity(int(tid)) == {cpu}
        res = realtime.apply(cpus=(4095,))  # no such CPU: refused, nothing raised
        assert res[0][:2] == ('cpus', False) and 'refused' in res[0][2]
        assert os.sched_getaffinity(0) == {cpu}  # left as it was
    finally:
        for tid in os.listdir('/proc/self/task'):
            os.sched_setaffinity(int(tid), before)


def test_sched_fifo_is_applied_or_its_refusal_reported():
    try:
        res = realtime.apply(priority=1)
        assert res[0][0] == 'priority'
        if res[0][1]:
            assert os.sched_getscheduler(0) == os.SCHED_FIFO
        else:
            assert 'CAP_SYS_NICE' in res[0][2] and os.sched_getscheduler(0) != os.SCHED_FIFO
    finally:
        for tid in os.listdir('/proc/self/task'):
            try:
                os.sched_setscheduler(int(tid), os.SCHED_OTHER, os.sched_param(0))
            except OSError:
                pass
    with pytest.raises(ValueError, match='rt_priority'):
        realtime.apply(priority=99)


def test_plant_node_reports_a_refused_option_in_one_line_and_runs_on():
    pytest.importorskip('rclpy')
    env = dict(os.environ)
    root = Path(realtime.__file__).resolve().parents[2]  # damper_control/ros/realtime.py
    env['PYTHONPATH'] = os.pathsep.join([str(root), env.get('PYTHONPATH', '')])
    from test_controller_node import REFUSING_AFFINITY
    p = subprocess.run([sys.executable, '-c', REFUSING_AFFINITY.format(
        'damper_control.ros.plant_node'), '--ros-args',
                        '-p', 'rt_cpus:=0', '-p', 'duration:=0.01', '-p', 'pace:=realtime',
                        '-p', 'wait_ride_height_subscribers:=0'],
                       capture_output=True, text=True, env=env, timeout=120)
    assert p.returncode == 0, p.stderr
    lines = [ln for ln in p.stderr.splitlines() if 'real-time' in ln]
    assert len(lines) == 1 and 'CPU set' in lines[0] and 'refused' in lines[0]
    assert '"event": "done"' in p.stdout
