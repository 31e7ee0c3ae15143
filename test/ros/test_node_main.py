"""ros.node_main: the exit-code table of the nodes, seen from outside on real processes.

Each node runs as ``python -m damper_control.ros.<node>`` on a DDS domain of its own
(conftest ``launcher``). The truth is the table in node_main's docstring (0 clean stop,
1 failure while running, 2 refused start-up, 3 diverged plant, 130 a second signal), the
process's return code, its stderr (one line, no traceback) and the bag on disk. The plant's
own refused parameters are in test_plant_node.py.
"""

import json
import signal
import subprocess
import sys
import time

import pytest

pytest.importorskip('rclpy')

from damper_control.bag import BagReader, read_series  # noqa: E402
from damper_control.ros import node_main  # noqa: E402


def _ends(proc, timeout=120):
    out, err = proc.communicate(timeout=timeout)
    events = [json.loads(ln) for ln in out.splitlines() if ln.startswith('{')]
    return proc.returncode, events, err


def _no_traceback(err):
    assert 'Traceback' not in err, err


def test_the_codes_are_the_ones_the_docstring_states():
    table = {int(line.split()[0]) for line in node_main.__doc__.splitlines()
             if line[:1].isdigit()}
    assert table == {node_main.EXIT_OK, node_main.EXIT_FAILURE, node_main.EXIT_BAD_PARAMETERS,
                     node_main.EXIT_DIVERGED, node_main.EXIT_INTERRUPTED} == {0, 1, 2, 3, 130}


# ---------------------------------------------------------------------- 2: refused

@pytest.mark.parametrize('params, words', [
    (['topics:=[/suspension/ride_height,/foo]'], "topics: ['/foo'] are not run topics"),
    (['flush_period:=-1.0'], 'flush_period: expected 0..3600 s'),
    (['custom_data:=[novalue]'], "custom_data: 'novalue' is not key=value"),
    (['qos_depth:=many'], 'qos_depth'),
])
def test_a_refused_recorder_exits_2_with_one_line_and_writes_nothing(
        launcher, tmp_path, params, words):
    bag = tmp_path / 'bag'
    code, _, err = _ends(launcher.node('recorder_node', f'bag:={bag}', *params))
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('recorder_node: '), err
    assert words in lines[0]
    assert not bag.exists()


def test_a_recorder_refuses_a_bag_that_exists_and_leaves_it_alone(launcher, tmp_path):
    bag = tmp_path / 'bag'
    bag.mkdir()
    (bag / 'notes.txt').write_text('keep me\n', encoding='utf-8')
    code, _, err = _ends(launcher.node('recorder_node', f'bag:={bag}'))
    assert code == 2 and err.strip().startswith('recorder_node: '), err
    assert len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in bag.iterdir()) == ['notes.txt']
    assert (bag / 'notes.txt').read_text(encoding='utf-8') == 'keep me\n'


def test_an_unknown_executor_is_a_usage_error(launcher):
    p = subprocess.run([sys.executable, '-m', 'damper_control.ros.recorder_node',
                        '--executor', 'turbo'], capture_output=True, text=True,
                       env=launcher.env, timeout=60)
    assert p.returncode == 2 and "invalid choice: 'turbo'" in p.stderr
    _no_traceback(p.stderr)


# ------------------------------------------------------------------- 0 and 130: signals

@pytest.mark.parametrize('signals, want', [(1, 0), (2, 130)])
def test_signals_stop_the_recorder_and_the_bag_is_finalized(
        launcher, tmp_path, signals, want):
    # One SIGTERM: drain, close, 0. A second one during the drain (kept busy by a feeder
    # that goes on publishing) cuts it short with 130, and the bag is still closed.
    bag = tmp_path / 'bag'
    rec = launcher.node('recorder_node', f'bag:={bag}', 'topics:=[/suspension/ride_height]')
    launcher.status(rec, 'ready')
    feed = launcher.feeder(rate=1000.0, seconds=1.0 if signals == 1 else 20.0)
    if signals == 1:
        published = int(feed.communicate(timeout=60)[0].split()[-1])
    else:
        time.sleep(1.0)
    rec.send_signal(signal.SIGTERM)
    if signals == 2:
        # Long enough for the first to be handled (two pending signals would merge into
        # one), shorter than the drain's 0.3 s idle limit, and the feeder keeps the drain
        # busy anyway (up to its 5 s bound).
        time.sleep(0.25)
        assert rec.poll() is None
        rec.send_signal(signal.SIGTERM)
    code, events, err = _ends(rec)
    assert code == want, err
    _no_traceback(err)
    assert events[-1]['event'] == 'done'
    s = read_series(bag)
    assert s['complete'] and (bag / 'metadata.yaml').is_file()
    n = s['t_ns'].size
    assert n == events[-1]['counts']['/suspension/ride_height']
    if signals == 1:
        assert n == published
    else:
        assert n > 0
    assert BagReader(bag).metadata['custom_data']['recorder.messages'] == str(n)


@pytest.mark.parametrize('where', ['waiting for its peers', 'running'])
def test_sigterm_stops_the_plant_cleanly_with_0(launcher, where):
    if where == 'running':
        plant = launcher.node('plant_node', 'pace:=realtime', 'duration:=120.0',
                              'wait_ride_height_subscribers:=0')
        launcher.status(plant, 'started')
        time.sleep(0.3)
    else:
        plant = launcher.node('plant_node', 'duration:=1.0', 'startup_timeout:=120.0')
        # Its start-up log line comes after the signal handlers are in place.
        for _ in range(20):
            if 'pace lockstep' in plant.stderr.readline():
                break
        else:
            raise AssertionError('no start-up line from plant_node')
    plant.send_signal(signal.SIGTERM)
    code, events, err = _ends(plant)
    _no_traceback(err)
    assert code == 0, err
    assert events[-1]['event'] == 'done' and events[-1]['state'] == 'stopped'
    if where == 'running':
        assert 0 < events[-1]['samples'] < events[-1]['n_samples']


# ----------------------------------------------------------------------- 1 and 3

def test_a_plant_whose_peers_never_come_exits_1_with_one_line(launcher):
    plant = launcher.node('plant_node', 'duration:=1.0', 'startup_timeout:=0.5')
    code, events, err = _ends(plant)
    assert code == 1, err
    _no_traceback(err)
    errors = [ln for ln in err.splitlines() if ln.startswith('plant_node: ')]
    assert len(errors) == 1 and 'peers not matched within 0.5 s' in errors[0], err
    assert events[-1]['event'] == 'error' and events[-1]['kind'] == 'TimeoutError'


def test_a_diverging_plant_exits_3(launcher):
    plant = launcher.node('plant_node', 'pace:=realtime', 'duration:=1.0',
                          'wait_ride_height_subscribers:=0', 'inject_divergence_at:=0.01')
    code, events, err = _ends(plant)
    assert code == 3, err
    _no_traceback(err)
    ev = events[-1]
    assert ev['event'] == 'error' and ev['kind'] == 'FloatingPointError'
    assert 'diverged at t = 0.011' in ev['message'] and ev['summary']['state'] == 'diverged'
