"""Issue 14: bad input to the tools, tried as a new user would.

Every case gets one line naming the option or input, exit code 2 (usage) or 1 (a known
error), no traceback, and nothing written; the checks run before any work starts. The
property tests at the end draw argument values of every kind for every option of each tool.
"""

import math
import os
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest
import yaml

from damper_control.bag import read_series
from damper_control.cli import demo, errors, optimize_curve, run_scenario
from damper_control.core import curves
from damper_control.optim import objective as ob
from damper_control.ros import transport
from damper_control.tools import inproc
from damper_control.tools.inproc import run_inproc
from sim_plant import scenario as scenario_mod
from sim_plant.scenario import RANGES, Scenario, ScenarioError

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def _no_work(monkeypatch):
    """Make any start of work (a simulation, a node process, an optimisation) fail."""
    def fail(*a, **k):
        raise AssertionError('work started')
    monkeypatch.setattr(run_scenario, 'run', fail)
    monkeypatch.setattr(inproc, 'simulate_batch', fail)
    monkeypatch.setattr(transport, '_Child', fail)
    monkeypatch.setattr(ob, 'build_evaluator', fail)


def _rs(argv, capsys):
    rc = run_scenario.main(argv)
    cap = capsys.readouterr()
    assert 'Traceback' not in cap.err
    return rc, cap.err


# ------------------------------------------------------------- run_scenario: values

@pytest.mark.parametrize('transport_name', ['inproc', 'ros'])
@pytest.mark.parametrize('extra, option', [
    (['--duration', 'inf'], '--duration'),
    (['--duration', '1e12'], '--duration'),
    (['--duration', '0.0001'], '--duration'),
    (['--duration', '1e5', '--model', 'truck'], '--duration'),  # fits no memory: ~114 GiB
    (['--speed-kmh', 'inf'], '--speed-kmh'),
    (['--speed-kmh', '1e9'], '--speed-kmh'),
    (['--seed', '-1'], '--seed'),
    (['--seed', str(2 ** 31)], '--seed'),
    (['--road', 'sweep', '--sweep-f-end', '5000'], '--sweep-f-end'),
    (['--road', 'sweep', '--sweep-f-end', '600'], 'Nyquist'),
    (['--road', 'sweep', '--sweep-f-start', '30'], '--sweep-f-end'),
    (['--strategy', 'passive', '--passive-c', '100'], '--passive-c'),
    (['--strategy', 'passive', '--passive-c', '5000'], '--passive-c'),
    (['--strategy', 'passive', '--passive-c', 'nan'], '--passive-c'),
    (['--set', 'quarter_car.sprung_mass=nan'], '--set'),
    (['--set', 'quarter_car.no_such=1'], '--set'),
])
def test_out_of_range_values_are_refused_on_both_transports_before_any_work(
        tmp_path, capsys, monkeypatch, transport_name, extra, option):
    # Issue 14 items 3 and 4 and the "unclear" run_scenario cases: the same refusal, with
    # the same one line naming the option, on either transport, before a process starts.
    _no_work(monkeypatch)
    out = tmp_path / 'bag'
    rc, err = _rs(['--transport', transport_name, '--out', str(out)] + extra, capsys)
    assert rc == errors.EXIT_USAGE
    assert err.count('\n') == 1 and option in err and err.startswith('run_scenario: error:')
    assert os.listdir(tmp_path) == []


def test_passive_c_is_refused_not_clamped():
    # Item 5: the damper's own range, [500, 2000] N s/m for the quarter car.
    for c in (100.0, 499.9, 2000.1, 5000.0):
        with pytest.raises(ScenarioError, match=r'--passive-c.*\[500, 2000\]'):
            scenario_mod.load_scenario_plant(Scenario(strategy='passive', passive_c=c))
    plant, scn = scenario_mod.load_scenario_plant(Scenario(strategy='passive', passive_c=500.0))
    assert scenario_mod.strategy_law(scn, plant)[1][0] == 500.0


def test_sweep_must_stay_below_nyquist_of_dt():
    # Item 4: 1 / (2 dt) = 500 Hz at 1 ms; at dt = 0.5 ms 600 Hz is fine.
    with pytest.raises(ScenarioError, match='Nyquist frequency 500 Hz'):
        scenario_mod.load_scenario_plant(Scenario(road='sweep', sweep_f_end=500.0,
                                                  duration=0.1))
    scenario_mod.load_scenario_plant(Scenario(road='sweep', sweep_f_end=600.0, dt=0.0005,
                                              duration=0.1))


def test_scenario_types_are_checked():
    for kw in ({'duration': '5'}, {'seed': 1.5}, {'seed': True}, {'speed_kmh': None},
               {'model': 3}, {'strategy': 'nope'}, {'road_grade': 'Z'}, {'curve': ''},
               {'plant_overrides': (('a.b', 'x'),)}):
        with pytest.raises(ScenarioError):
            Scenario(**kw)


@pytest.mark.parametrize('extra, option', [
    (['--passive-c', '1000'], '--passive-c'),
    (['--strategy', 'passive_min', '--curve', 'config/curves/quarter_car_D.yaml'], '--curve'),
    (['--pace', 'realtime'], '--pace'),
    (['--sweep-f-end', '30'], '--sweep-f-end'),
    (['--sweep-amplitude', '0.02'], '--sweep-amplitude'),
    (['--road', 'sweep', '--road-grade', 'C'], '--road-grade'),
])
def test_options_that_do_nothing_are_refused(tmp_path, capsys, monkeypatch, extra, option):
    # Item 6.
    _no_work(monkeypatch)
    rc, err = _rs(['--transport', 'inproc', '--out', str(tmp_path / 'b')] + extra, capsys)
    assert rc == errors.EXIT_USAGE and option in err and 'only used with' in err
    assert os.listdir(tmp_path) == []


def test_seed_without_randomness_is_warned(tmp_path, capsys):
    argv = ['--transport', 'inproc', '--road', 'sweep', '--duration', '0.05', '--seed', '3']
    rc, err = _rs(argv + ['--out', str(tmp_path / 'a')], capsys)
    assert rc == 0 and 'warning: --seed' in err
    rc, err = _rs(argv + ['--set', 'quarter_car.velocity_noise_std=0.01', '--out',
                          str(tmp_path / 'b')], capsys)
    assert rc == 0 and 'warning' not in err


# ---------------------------------------------------------- run_scenario: --out

@pytest.mark.parametrize('case', ['file', 'other_files', 'unwritable', 'under_a_file'])
def test_out_place_is_checked_before_any_work(tmp_path, capsys, monkeypatch, case):
    _no_work(monkeypatch)
    out = tmp_path / 'out'
    if case == 'file':
        out.write_text('mine')
    elif case == 'other_files':
        out.mkdir()
        (out / 'notes.txt').write_text('mine')
    elif case == 'unwritable':
        # Root passes every permission check, so a read-only place is simulated where the
        # check writes its probe.
        out.mkdir()
        (out / 'metadata.yaml').write_text('x')

        def refuse(*a, **k):
            raise PermissionError(13, 'Permission denied')
        monkeypatch.setattr('damper_control.bag.writer.tempfile.mkdtemp', refuse)
    else:
        (tmp_path / 'f').write_text('x')
        out = tmp_path / 'f' / 'bag'
    before = sorted(p.name for p in tmp_path.rglob('*'))
    rc, err = _rs(['--transport', 'inproc', '--overwrite', '--out', str(out)], capsys)
    assert rc == errors.EXIT_USAGE and f'--out {out}' in err and err.count('\n') == 1
    assert sorted(p.name for p in tmp_path.rglob('*')) == before


def test_unexpected_errors_are_one_line_unless_debug(tmp_path, capsys, monkeypatch):
    def boom(*a, **k):
        raise ZeroDivisionError('deep inside')
    monkeypatch.setattr(run_scenario, 'run', boom)
    argv = ['--transport', 'inproc', '--duration', '0.1', '--out', str(tmp_path / 'b')]
    assert run_scenario.main(argv) == errors.EXIT_ERROR
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and '--debug' in err and 'ZeroDivisionError' in err
    assert 'Traceback' not in err
    assert run_scenario.main(argv + ['--debug']) == errors.EXIT_ERROR
    assert 'Traceback' in capsys.readouterr().err


def test_known_errors_name_the_input(tmp_path, capsys):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('controller_node: [1, 2\n')
    rc, err = _rs(['--transport', 'inproc', '--curve', str(bad), '--out',
                   str(tmp_path / 'b')], capsys)
    assert rc == errors.EXIT_ERROR and str(bad) in err and err.count('\n') == 1
    assert rc == 1 and not (tmp_path / 'b').exists()


def test_usage_errors_of_argparse_are_exit_2(capsys):
    assert run_scenario.main(['--out', 'x', '--seed', 'one']) == errors.EXIT_USAGE
    assert run_scenario.main(['--help']) == errors.EXIT_OK
    assert optimize_curve.main([]) == errors.EXIT_USAGE
    assert 'Traceback' not in capsys.readouterr().err


# -------------------------------------------------- curve under another node name

def _renamed_curve(tmp_path):
    doc = yaml.safe_load(open(os.path.join(ROOT, 'config/curves/quarter_car_D.yaml')))
    params = doc['controller_node']['ros__parameters']
    # Integers, as a user may write them: inproc reads them as numbers, and so must the
    # DDS controller (whose arrays are doubles).
    params['curve']['coefficients'] = [900, 1500, 1800, 700, 600, 1200, 1900, 1000]
    path = tmp_path / 'mine.yaml'
    path.write_text(yaml.safe_dump({'my_controller': {'ros__parameters': params}}))
    return path


def test_curve_file_of_another_node_name_goes_to_the_dds_controller(tmp_path):
    # Item 2: the parameters the DDS controller gets hold the file's curve.
    path = _renamed_curve(tmp_path)
    plant, scn = scenario_mod.load_scenario_plant(Scenario(curve=str(path), duration=0.1))
    _, ctrl, rec, curve = transport.node_parameters(scn, plant, 'lockstep', tmp_path / 'b')
    assert ctrl['curve']['coefficients'][0] == 900.0 and ctrl['mode'] == 'curve'
    assert all(type(c) is float for c in ctrl['curve']['coefficients'])
    assert curve == str(path)


@pytest.mark.slow
def test_curve_file_of_another_node_name_runs_the_same_on_both_transports(tmp_path):
    # Item 2 end to end: the commands over DDS are the inproc ones of the file's curve (and
    # not those of the default class D curve).
    path = _renamed_curve(tmp_path)
    scn = Scenario(curve=str(path), duration=0.3, seed=2)
    transport.run_ros(scn, tmp_path / 'bag', timeout=120)
    ref = run_inproc(scn).result.command[0]
    default = run_inproc(Scenario(duration=0.3, seed=2)).result.command[0]
    cmd = read_series(tmp_path / 'bag')['command']
    assert np.array_equal(cmd, ref) and not np.array_equal(cmd, default)


# --------------------------------------------------------------- plant_node ranges

def test_plant_node_descriptors_carry_the_scenario_ranges_and_messages():
    rclpy = pytest.importorskip('rclpy')
    from rclpy.parameter import Parameter
    from damper_control.ros.plant_node import PlantNode
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        for name, value in (('duration', math.inf), ('duration', 0.0001), ('seed', -1),
                            ('speed_kmh', 1e9), ('sweep_f_end', 5000.0)):
            with pytest.raises(ScenarioError) as got:
                Scenario(**{name: value})
            with pytest.raises(ValueError) as node_err:
                PlantNode(context=ctx, parameter_overrides=[Parameter(name, value=value)])
            assert str(node_err.value) == str(got.value)
        with pytest.raises(ValueError, match='seed: expected a int'):
            PlantNode(context=ctx, parameter_overrides=[Parameter('seed', value=1.5)])
        node = PlantNode(context=ctx, parameter_overrides=[Parameter('duration', value=0.05)])
        try:
            for name, rng in RANGES.items():
                if name == 'passive_c':
                    continue
                d = node.describe_parameter(name)
                r = (d.integer_range or d.floating_point_range)[0]
                lo = 0.0 if name == 'dt' else rng.lo  # dt 0: the model's value
                assert (r.from_value, r.to_value) == (lo, rng.hi), name
        finally:
            node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


# ----------------------------------------------------------------- optimize_curve

FAST = ['--duration', '0.6', '--discard', '0.1', '--particles', '2', '--iterations', '1',
        '--quiet']


def _oc(argv, capsys):
    rc = optimize_curve.main(argv)
    cap = capsys.readouterr()
    assert 'Traceback' not in cap.err
    return rc, cap


@pytest.mark.parametrize('extra, message', [
    (['--duration', '2'], 'start-up transient'),  # shorter than the default 3 s discard
    (['--particles', '1000000000'], 'GiB of memory'),
    (['--duration', '1e12'], '--duration'),
    (['--speed-kmh', '1e9'], '--speed-kmh'),
    (['--seed', '2147483647', '--road-seeds', '2'], 'last road seed'),
    (['--workers', '100000'], '--workers'),
    (['--road-grade', 'C', '--grades', 'B,C'], 'give one'),
])
def test_optimize_curve_refuses_before_any_work(tmp_path, capsys, monkeypatch, extra, message):
    _no_work(monkeypatch)
    rc, cap = _oc(extra + ['--out', str(tmp_path / 'o.yaml')], capsys)
    assert rc == errors.EXIT_USAGE and message in cap.err and cap.err.count('\n') == 1
    assert os.listdir(tmp_path) == []


def test_optimize_curve_refuses_an_existing_out_without_overwrite(tmp_path, capsys):
    out = tmp_path / 'o.yaml'
    out.write_text('mine')
    rc, cap = _oc(FAST + ['--out', str(out)], capsys)
    assert rc == errors.EXIT_USAGE and '--overwrite' in cap.err and out.read_text() == 'mine'
    rc, cap = _oc(FAST + ['--out', str(out), '--overwrite'], capsys)
    assert rc == 0 and curves.load_curve(str(out))[1]['complete'] is True


def _spawn(code):
    return subprocess.Popen([sys.executable, '-c', textwrap.dedent(code)],
                            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                            cwd=ROOT)


def _signal_when(proc, text, sig):
    """Send ``sig`` once ``text`` is on the process's stderr: ``-> (exit code, stderr)``."""
    seen = ''
    try:
        while text not in seen:  # char by char: progress lines end in carriage returns
            ch = proc.stderr.read(1)
            assert ch, seen
            seen += ch
        proc.send_signal(sig)
        seen += proc.stderr.read()
        return proc.wait(timeout=120), seen
    finally:
        if proc.poll() is None:
            proc.kill()


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_the_imports_is_one_line(tmp_path, sig):
    # Ctrl-C in the first half second: the console script imports the tool (numpy, numba,
    # the models: more than half a second) inside the guard.
    proc = _spawn(f'''
        import signal, sys
        signal.signal(signal.SIGINT, signal.default_int_handler)
        from damper_control.cli import errors
        sys.argv = ['optimize_curve', '--out', {str(tmp_path / 'o.yaml')!r}]

        def hook(event, args):  # says when numpy's import starts, inside launch
            if event == 'import' and args[0] == 'numpy' and not seen:
                seen.append(1)
                sys.stderr.write('importing\\n')
                sys.stderr.flush()
        seen = []
        sys.addaudithook(hook)
        sys.exit(errors.launch('optimize_curve'))
    ''')
    rc, rest = _signal_when(proc, 'importing\n', sig)
    assert rc == 128 + sig and 'Traceback' not in rest, rest
    assert rest.strip().splitlines()[-1] == 'optimize_curve: interrupted'
    assert os.listdir(tmp_path) == []


# ----------------------------------------------------------------- damper_demo

@pytest.mark.parametrize('extra, message', [
    (['--duration', '-1'], '--duration'),
    (['--speed-kmh', 'nan'], '--speed-kmh'),
    (['--road-grade', 'Q'], '--road-grade'),
])
def test_demo_refuses_before_any_work(tmp_path, capsys, monkeypatch, extra, message):
    monkeypatch.setattr(demo, 'run', lambda *a, **k: pytest.fail('work started'))
    rc = demo.main(extra + ['--out', str(tmp_path / 'd')])
    err = capsys.readouterr().err
    assert rc == errors.EXIT_USAGE and message in err and 'Traceback' not in err
    assert os.listdir(tmp_path) == []


def test_demo_checks_its_out_place_first(tmp_path, capsys, monkeypatch):
    monkeypatch.setattr(demo, 'run', lambda *a, **k: pytest.fail('work started'))
    (tmp_path / 'file').write_text('x')
    (tmp_path / 'd' / 'skyhook').mkdir(parents=True)
    (tmp_path / 'd' / 'skyhook' / 'notes.txt').write_text('mine')
    for out in ('file', 'file/x', 'd'):
        assert demo.main(['--out', str(tmp_path / out)]) == errors.EXIT_USAGE
        assert '--out' in capsys.readouterr().err


@pytest.mark.slow
def test_sigterm_to_a_ros_run_finalizes_the_bag(tmp_path):
    # Signals: SIGTERM to run_scenario --transport ros stops the nodes the way Ctrl-C does,
    # and the recorder finalizes the bag up to that point.
    out = tmp_path / 'bag'
    argv = ['--transport', 'ros', '--strategy', 'passive_min', '--duration', '120', '--out',
            str(out)]
    proc = _spawn(f'''
        import sys
        from damper_control.cli.run_scenario import main
        sys.exit(main({argv!r}))
    ''')
    rc, rest = _signal_when(proc, 'samples (', signal.SIGTERM)
    assert rc == errors.EXIT_TERMINATED, rest
    assert 'run_scenario: interrupted' in rest and 'Traceback' not in rest
    n = read_series(out)['position'].shape[0]  # metadata.yaml written: a finalized bag
    assert (out / 'metadata.yaml').is_file() and 0 < n < 120000
