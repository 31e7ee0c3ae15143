"""Issue 14: bad input to the tools, tried as a new user would.

Every case gets one line naming the option or input, exit code 2 (usage) or 1 (a known
error), no traceback, and nothing written; the checks run before any work starts. The
property tests at the end draw argument values of every kind for every option of each tool.
"""

import math
import os
import re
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


# ------------------------------------------- issue 25: an output never meets an input

def tree_hash(path):
    """Return the SHA-256 of a file or a directory tree (names and bytes); None: absent."""
    import hashlib
    path = os.fspath(path)
    if not os.path.lexists(path):
        return None
    h = hashlib.sha256()
    if os.path.isfile(path):
        with open(path, 'rb') as fh:
            h.update(fh.read())
        return h.hexdigest()
    for d, dirs, files in sorted(os.walk(path)):
        dirs.sort()
        for name in sorted(files):
            p = os.path.join(d, name)
            h.update(os.path.relpath(p, path).encode() + b'\0')
            with open(p, 'rb') as fh:
                h.update(fh.read())
    return h.hexdigest()


@pytest.fixture(scope='module')
def rec_bag(tmp_path_factory):
    """Write a finished 0.2 s inproc skyhook bag (the tests copy it, never change it)."""
    root = tmp_path_factory.mktemp('b25')
    assert run_scenario.main(['--strategy', 'skyhook', '--transport', 'inproc',
                              '--duration', '0.2', '--out', str(root / 'bag')]) == 0
    return root / 'bag'


@pytest.fixture
def bag(tmp_path, rec_bag):
    import shutil
    shutil.copytree(rec_bag, tmp_path / 'B')
    return tmp_path / 'B'


def _ab(argv, capsys, out=None):
    """Run analyze_bag: ``-> (exit code, stderr)``; ``out`` (a list) gets the stdout."""
    from damper_control.cli import analyze_bag
    rc = analyze_bag.main([str(a) for a in argv])
    cap = capsys.readouterr()
    assert 'Traceback' not in cap.err
    if out is not None:
        out.append(cap.out)
    return rc, cap.err


@pytest.mark.parametrize('args', [
    ['B', '--replay', '--out', 'B', '--overwrite'],  # the case: it deleted B
    ['B', '--replay', '--out', 'B'],
    ['B', '--replay', '--out', 'B/sub'],
    ['B', '--replay', '--out', 'T', '--overwrite'],  # T: the folder that holds B
    ['B', '--replay', '--out', 'LINK', '--overwrite'],  # a symbolic link to B
    ['B/MCAP', '--replay', '--out', 'B', '--overwrite'],
    ['B', '--resimulate', '--out', 'B', '--overwrite'],
    ['B', '--resimulate', '--out', 'B/x'],
    ['B', '--recover', 'B', '--overwrite'],
    ['B', '--recover', 'B/x'],
    ['B', '--recover', 'R', '--replay', '--out', 'R'],
    ['B', '--plot', 'B'],
    ['B', '--plot', 'B/figs'],
    ['B', '--recover', 'R', '--plot', 'R/figs'],
    ['B', '--replay', '--curve', 'CURVE', '--out', 'CDIR', '--overwrite'],
])
def test_no_output_is_contains_or_lies_inside_an_input(tmp_path, bag, capsys, args):
    import shutil
    os.symlink(bag, tmp_path / 'LINK')
    (tmp_path / 'cdir').mkdir()
    shutil.copy(os.path.join(ROOT, 'config', 'curves', 'quarter_car_D.yaml'),
                tmp_path / 'cdir' / 'c.yaml')
    (mcap,) = bag.glob('*.mcap')
    names = {'B': bag, 'T': tmp_path, 'LINK': tmp_path / 'LINK', 'R': tmp_path / 'R',
             'CURVE': tmp_path / 'cdir' / 'c.yaml', 'CDIR': tmp_path / 'cdir'}
    argv = []
    for a in args:
        head, _, tail = a.partition('/')
        base = names.get(head)
        if base is not None:
            a = mcap if tail == 'MCAP' else base / tail if tail else base
        argv.append(a)
    before = tree_hash(tmp_path)
    rc, err = _ab(argv, capsys)
    assert rc == errors.EXIT_USAGE, err
    assert 'must not be, contain or lie inside' in err and len(err.strip().splitlines()) == 1
    assert tree_hash(tmp_path) == before


def test_the_library_writers_refuse_an_output_that_meets_their_source(bag):
    from damper_control.bag import recover_bag
    from damper_control.core.fileio import OverlapError
    from damper_control.tools import replay
    before = tree_hash(bag)
    for out in (bag, bag / 'x', bag.parent):
        with pytest.raises(OverlapError):
            replay.write_replay_bag(bag, out, overwrite=True)
        with pytest.raises(OverlapError):
            replay.write_bag_with_commands(bag, out, [], [], overwrite=True)
        with pytest.raises(OverlapError):
            recover_bag(bag, out, overwrite=True)
    assert tree_hash(bag) == before


def _copy_curve(dest):
    import shutil
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copy(os.path.join(ROOT, 'config', 'curves', 'quarter_car_D.yaml'), dest / 'c.yaml')
    return dest / 'c.yaml'


@pytest.mark.parametrize('where', ['same', 'inside', 'contains'])
def test_run_scenario_refuses_an_out_that_meets_its_curve(tmp_path, capsys, monkeypatch,
                                                          where):
    _no_work(monkeypatch)
    curve = _copy_curve(tmp_path / 'c')
    out = {'same': curve, 'inside': curve / 'bag', 'contains': tmp_path / 'c'}[where]
    before = tree_hash(tmp_path)
    rc, err = _rs(['--transport', 'inproc', '--curve', curve, '--out', out, '--overwrite'],
                  capsys)
    assert rc == errors.EXIT_USAGE and '--out' in err, err
    assert tree_hash(tmp_path) == before


def test_run_scenario_seeds_refuse_an_out_holding_the_curve_and_a_seed(tmp_path, capsys,
                                                                       monkeypatch):
    _no_work(monkeypatch)
    curve = _copy_curve(tmp_path / 'c')
    before = tree_hash(tmp_path)
    for extra, words in (([], 'contains the input --curve'), (['--seed', '3'], '--seed: not')):
        rc, err = _rs(['--transport', 'inproc', '--curve', curve, '--out',
                       tmp_path / ('c' if not extra else 'n'), '--seeds', '1-2'] + extra,
                      capsys)
        assert rc == errors.EXIT_USAGE and words in err, err
    assert tree_hash(tmp_path) == before


def test_run_scenario_seeds_check_every_seed_before_the_first_run(tmp_path, capsys,
                                                                  monkeypatch):
    _no_work(monkeypatch)
    (tmp_path / 'o' / 'seed_2').mkdir(parents=True)
    (tmp_path / 'o' / 'seed_2' / 'notes.txt').write_text('mine')
    (tmp_path / 'file').write_text('mine')
    before = tree_hash(tmp_path)
    for out, words in (('o', 'seed_2'), ('file', 'not a directory'), ('n', '--passive-c')):
        extra = ['--strategy', 'skyhook', '--passive-c', '900'] if out == 'n' else []
        rc, err = _rs(['--transport', 'inproc', '--out', tmp_path / out, '--seeds', '1-3',
                       '--overwrite'] + extra, capsys)
        assert rc == errors.EXIT_USAGE and words in err, err
    assert tree_hash(tmp_path) == before


def test_demo_refuses_an_out_that_holds_its_plant_config(tmp_path, capsys, monkeypatch):
    import shutil
    monkeypatch.setattr(demo, 'run', lambda *a, **k: pytest.fail('work started'))
    (tmp_path / 'd').mkdir()
    shutil.copy(os.path.join(ROOT, 'config', 'quarter_car.yaml'), tmp_path / 'd' / 'p.yaml')
    before = tree_hash(tmp_path)
    assert demo.main(['--transport', 'inproc', '--plant-config', str(tmp_path / 'd' / 'p.yaml'),
                      '--out', str(tmp_path / 'd')]) == errors.EXIT_USAGE
    assert 'contains the input --plant-config' in capsys.readouterr().err
    assert tree_hash(tmp_path) == before


@pytest.mark.parametrize('args, words', [
    (['--pace', 'recorded'], '--pace: only used with --live'),
    (['--history', 'h.csv'], '--history: only used with --plot'),
    (['--overwrite'], '--overwrite: only used with --out'),
    (['--replay', '--discard', '1'], '--discard: only used with'),
    (['--replay', '--plot', 'P'], '--plot: only used with'),
    (['--resimulate', '--compare'], '--compare: only used with'),
    (['--ref', 'B'], '--ref: only used with --compare'),
])
def test_analyze_bag_refuses_options_that_do_nothing(tmp_path, bag, capsys, args, words):
    before = tree_hash(tmp_path)
    rc, err = _ab([bag] + [tmp_path / 'P' if a == 'P' else bag if a == 'B' else a
                           for a in args], capsys)
    assert rc == errors.EXIT_USAGE and words in err, err
    assert tree_hash(tmp_path) == before


def test_an_existing_out_names_the_option_not_a_python_keyword(tmp_path, bag, capsys):
    (tmp_path / 'o').mkdir()
    (tmp_path / 'o' / 'x.mcap').write_bytes(b'')
    for argv in ([bag, '--replay', '--out', tmp_path / 'o'], [bag, '--recover', tmp_path / 'o']):
        rc, err = _ab(argv, capsys)
        assert rc == errors.EXIT_USAGE and 'overwrite=True' not in err, err
        assert '(use --overwrite to replace a bag)' in err and argv[-2] in err


@pytest.mark.parametrize('args, words', [
    (['--model', 'truck', '--curve', 'config/curves/quarter_car_set.yaml'],
     'made for the model quarter_car'),
    (['--model', 'truck', '--curve', 'config/curves/quarter_car_D.yaml'],
     'made for the model quarter_car'),
    (['--curve', 'config/curves/truck_set.yaml'], 'made for the model truck'),
    (['--plant-config', 'TRUCK_MAP_ON_CAR'], 'a map of another damper'),
    (['--model', 'truck', '--plant-config', 'CAR_MAP_ON_TRUCK'], 'cannot make the range'),
])
def test_curves_sets_and_maps_of_another_model_are_refused(tmp_path, capsys, monkeypatch,
                                                           args, words):
    _no_work(monkeypatch)
    for name, base, mp in (('TRUCK_MAP_ON_CAR', 'quarter_car_vehicle.yaml', 'truck_cab_cdc'),
                           ('CAR_MAP_ON_TRUCK', 'truck_vehicle.yaml', 'quarter_car_cdc')):
        (tmp_path / f'{name}.yaml').write_text(
            f'plant_node:\n  ros__parameters:\n    base: {base}\n    damper:\n'
            f'      map: dampers/{mp}.yaml\n')
    argv = [str(tmp_path / f'{a}.yaml') if a.isupper() else
            os.path.join(ROOT, a) if a.startswith('config/') else a for a in args]
    rc, err = _rs(['--transport', 'inproc', '--out', tmp_path / 'o'] + argv, capsys)
    assert rc in (errors.EXIT_ERROR, errors.EXIT_USAGE) and words in err, err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / 'o').exists()


@pytest.fixture(scope='module')
def set_route_bag(tmp_path_factory):
    """Record a 2 s inproc drive of the quarter-car curve set on a two-segment route."""
    root = tmp_path_factory.mktemp('setroute')
    route = root / 'r.yaml'
    route.write_text('route:\n  name: short\n  segments:\n'
                     '    - {grade: C, speed_kmh: 50, duration_s: 1}\n'
                     '    - {grade: E, speed_kmh: 30, duration_s: 1}\n')
    assert run_scenario.main(['--transport', 'inproc', '--route', str(route), '--curve',
                              os.path.join(ROOT, 'config', 'curves', 'quarter_car_set.yaml'),
                              '--out', str(root / 'bag')]) == 0
    return root / 'bag'


def test_a_curve_set_route_bag_replays_and_resimulates_as_recorded(set_route_bag, capsys):
    # Issue 25: both failed with "curve: missing"; the replay now schedules the set as the
    # controller did (the same road estimate, the recorded drive's speed): the same bits.
    before = tree_hash(set_route_bag)
    for mode in ('--replay', '--resimulate'):
        rc, err = _ab([set_route_bag, mode], capsys)
        assert rc == 0, err
    from damper_control.tools import replay
    res = replay.replay_bag(set_route_bag)
    assert res.paired == 2000 and res.max_command_diff == 0.0
    assert any('scheduled by the road estimate' in n for n in res.notes)
    scn, run = replay.resimulate(set_route_bag)
    series = read_series(set_route_bag)
    np.testing.assert_array_equal(run.result.command[0], series['command'])
    assert tree_hash(set_route_bag) == before


def test_a_set_of_another_model_is_refused_by_the_replay(set_route_bag, capsys):
    rc, err = _ab([set_route_bag, '--replay', '--curve',
                   os.path.join(ROOT, 'config', 'curves', 'truck_set.yaml')], capsys)
    assert rc == errors.EXIT_ERROR and 'made for the model truck' in err, err


@pytest.mark.parametrize('mode', ['--replay', '--resimulate'])
def test_a_cut_bag_replayed_or_resimulated_says_incomplete(tmp_path, rec_bag, capsys, mode):
    import shutil
    shutil.copytree(rec_bag, tmp_path / 'cut')
    (mcap,) = (tmp_path / 'cut').glob('*.mcap')
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) // 2])
    before = tree_hash(tmp_path)
    out = []
    rc, err = _ab([tmp_path / 'cut', mode], capsys, out)
    assert rc == 0, err
    assert 'INCOMPLETE' in out[0], out[0]
    assert 'BagRecoveryWarning' not in err and 'warnings.warn' not in err
    assert tree_hash(tmp_path) == before


# ------------------------------------------- issue 25: two tiers of physical ranges

@pytest.mark.parametrize('setting, tier', [
    ('damper.command_delay=10000000', 'impossible'),  # 2.8 h of bus delay at 1 kHz
    ('damper.valve_time_constant=100', 'impossible'),  # a valve of 100 s
    ('sensors.position_bias=5', 'impossible'),  # 5 m off on a ride-height sensor
    ('damper.command_delay=500', 'implausible'),  # 0.5 s: no vehicle bus
    ('sensors.position_noise_std=0.05', 'implausible'),
])
def test_vehicle_values_two_tiers(tmp_path, capsys, monkeypatch, setting, tier):
    _no_work(monkeypatch)
    base = ['--transport', 'inproc', '--plant-config',
            os.path.join(ROOT, 'config', 'quarter_car_vehicle.yaml'), '--set', setting,
            '--out', tmp_path / 'o']
    rc, err = _rs(base, capsys)
    assert rc == errors.EXIT_USAGE and tier in err and setting.split('=')[0] in err, err
    assert len(err.strip().splitlines()) == 1
    rc, err = _rs(base + ['--allow-implausible'], capsys)
    if tier == 'impossible':  # no override makes it physics
        assert rc == errors.EXIT_USAGE and 'impossible' in err, err
    else:  # the override runs it, with one warning line, not Python's file:line
        assert rc != errors.EXIT_USAGE, err
        warns = [ln for ln in err.splitlines() if 'warning' in ln]
        assert warns == [ln for ln in warns if ln.startswith('run_scenario: warning: ')]
        assert any('implausible' in ln for ln in warns) and 'warnings.warn' not in err, err


@pytest.mark.parametrize('setting', ['quarter_car.sprung_mass=400000',
                                     'quarter_car.tyre_stiffness=2500',
                                     'quarter_car.c_max=1e7'])
def test_model_values_outside_every_vehicle_are_refused_with_the_range(tmp_path, capsys,
                                                                       monkeypatch, setting):
    _no_work(monkeypatch)
    rc, err = _rs(['--transport', 'inproc', '--set', setting, '--out', tmp_path / 'o'],
                  capsys)
    assert rc == errors.EXIT_USAGE and setting.split('=')[0] in err, err
    assert re.search(r'outside [\[(][-0-9.e+]+, [-0-9.e+]+\]', err) and (
        'implausible' in err or 'impossible' in err), err


def test_every_shipped_config_is_plausible():
    from damper_control.core import physical
    from sim_plant.models import load_plant
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter('error', physical.ImplausibleWarning)
        for model, path in (('quarter_car', None), ('truck', None),
                            ('quarter_car', 'quarter_car_vehicle.yaml'),
                            ('truck', 'truck_vehicle.yaml')):
            load_plant(model, path and os.path.join(ROOT, 'config', path))


# --------------------------------------------- issue 25: the unclear messages, made clear

def test_a_route_error_names_the_route_not_speed_kmh(tmp_path, capsys, monkeypatch):
    _no_work(monkeypatch)
    route = tmp_path / 'r.yaml'
    route.write_text('route:\n  name: s\n  segments:\n'
                     '    - {grade: C, speed_kmh: 50, duration_s: 1}\n'
                     '    - {grade: C, speed_kmh: 5000, duration_s: 1}\n')
    rc, err = _rs(['--transport', 'inproc', '--route', route, '--out', tmp_path / 'o'],
                  capsys)
    assert rc == errors.EXIT_USAGE and '--route' in err and 'segment 2' in err, err
    assert '--speed-kmh' not in err


@pytest.mark.parametrize('what', ['zero_file', 'empty_dir'])
def test_recover_of_an_empty_file_is_a_failure(tmp_path, capsys, what):
    src = tmp_path / 'src'
    if what == 'zero_file':
        src = tmp_path / 'x.mcap'
        src.write_bytes(b'')
    else:
        src.mkdir()
        (src / 'x.mcap').write_bytes(b'')
    before = tree_hash(tmp_path)
    rc, err = _ab([src, '--recover', tmp_path / 'rec'], capsys)
    assert rc == errors.EXIT_ERROR and 'no message to recover' in err, err
    assert 'succeeded' not in err and tree_hash(tmp_path) == before


def test_plot_refuses_to_overlay_two_models(tmp_path, rec_bag, capsys):
    pytest.importorskip('matplotlib')
    assert run_scenario.main(['--model', 'truck', '--strategy', 'skyhook', '--transport',
                              'inproc', '--duration', '0.2', '--out',
                              str(tmp_path / 'truck')]) == 0
    capsys.readouterr()
    rc, err = _ab([rec_bag, tmp_path / 'truck', '--plot', tmp_path / 'figs'], capsys)
    assert rc == errors.EXIT_ERROR and 'different models' in err, err
    assert not (tmp_path / 'figs').exists()


# ------------------------------------------- issue 25: optimize_curve, before any work

@pytest.mark.parametrize('extra, words', [
    (['--grades', 'C,D', '--speeds', '30,5000'], '--speeds 30,5000'),
    (['--speeds', '30,50', '--speed-kmh', '60'], '--speed-kmh: only used with no --speeds'),
    (['--default-speed', '50'], '--default-speed: only used with --speeds'),
    (['--default-grade', 'C'], '--default-grade: only used with --speeds'),
    (['--note', 'x'], '--note: only used with --speeds'),
    (['--plant-config', 'PLANT', '--out', 'PLANT'], 'is the input --plant-config'),
])
def test_optimize_curve_refuses_what_does_nothing_and_bad_speeds_first(
        tmp_path, capsys, monkeypatch, extra, words):
    import shutil
    _no_work(monkeypatch)
    plant = tmp_path / 'plant.yaml'
    shutil.copy(os.path.join(ROOT, 'config', 'quarter_car_vehicle.yaml'), plant)
    extra = [str(plant) if a == 'PLANT' else a for a in extra]
    out = [] if '--out' in extra else ['--out', str(tmp_path / 'c.yaml')]
    before = tree_hash(tmp_path)
    rc = optimize_curve.main(['--duration', '0.3', '--discard', '0.1', '--iterations', '0',
                              '--particles', '1',
                              '--quiet'] + out + extra)
    err = capsys.readouterr().err
    assert rc == errors.EXIT_USAGE and words in err and '--speed-kmh (' not in err, err
    assert tree_hash(tmp_path) == before  # no OUT.cells/ left behind
