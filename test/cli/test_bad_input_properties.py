"""Issues 14 and 25, property tests: every tool, every option, values of every kind.

Hypothesis draws each option's value (numbers of every size and sign, nan and inf, empty and
wrong-type text; paths that are files, directories, missing or unwritable) and calls the
tool's main(argv) in this process. Every run must exit 0, 1 or 2 without a traceback, and
leave no half-written output: a failed run changes nothing, a finished one leaves only
complete files (bags that read, curve files that load) and no temporary files.

Valid values that would make a run long (durations, iterations, swarm sizes) are drawn from
small ranges; every other value is drawn from everywhere, so that a refusal is tested at
every size. The examples are derandomized and bounded (the machine has 2 cores).

Issue 25: the inputs a run reads (a curve file, a plant configuration, the bags) are copies
inside the run's folder, and the output places drawn include the inputs themselves, folders
that hold them and places inside them. Every run, whatever its exit code, must leave every
input byte for byte as it was (hashed before and after); a failed run (exit 1) may leave
only a documented partial result (a name with ``partial``, or a complete bag or curve
file of a run that finished and failed after, as run_scenario's recorder-loss check).
"""

import os
import shutil
import tempfile

from hypothesis import given, HealthCheck, settings, strategies as st
import pytest

from damper_control.bag import read_series
from damper_control.cli import analyze_bag, demo, optimize_curve, paper, run_scenario
from damper_control.core import curves

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CURVE = os.path.join(ROOT, 'config', 'curves', 'quarter_car_D.yaml')
PLANT = os.path.join(ROOT, 'config', 'quarter_car_vehicle.yaml')
INPUTS = ('inputs', 'bag', 'cut_bag')  # what the runs read: never changed
SETTINGS = settings(max_examples=20, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture,
                                           HealthCheck.too_slow])
TEMP_PREFIXES = ('.optimize_curve-', '.curve-', '.metadata.', '.bag-probe-')

JUNK = st.sampled_from(['', ' ', 'x', '1e999', '-1e999', '0x10', 'NaN', '-inf', '-0', '1,5',
                        '\u0663', '--', '[1]', 'None'])
FLOATS = st.floats(allow_nan=True, allow_infinity=True).map(repr)
INTS = st.integers(-2 ** 70, 2 ** 70).map(str)
ANY_NUMBER = st.one_of(FLOATS, INTS, JUNK)


def outside(lo, hi):
    """Numbers of every size and sign except the valid [lo, hi] (and junk)."""
    return st.one_of(st.floats(allow_nan=True, allow_infinity=True).filter(
        lambda x: not lo <= x <= hi).map(repr), INTS.filter(lambda s: not lo <= int(s) <= hi),
        JUNK)


def either(valid, invalid):
    return st.one_of(valid, invalid)


def small(lo, hi):
    return st.floats(lo, hi).map(repr)


def _snapshot(root):
    snap = {}
    for d, dirs, files in os.walk(root):
        for name in dirs:
            snap[os.path.relpath(os.path.join(d, name), root)] = None
        for name in files:
            p = os.path.join(d, name)
            with open(p, 'rb') as fh:
                snap[os.path.relpath(p, root)] = fh.read()
    return snap


def _make_places(root):
    """Files and directories the drawn paths name: ``{key: path}``."""
    os.mkdir(os.path.join(root, 'dir'))
    os.mkdir(os.path.join(root, 'other'))
    with open(os.path.join(root, 'other', 'notes.txt'), 'w') as fh:
        fh.write('mine')
    with open(os.path.join(root, 'file.txt'), 'w') as fh:
        fh.write('mine')
    with open(os.path.join(root, 'old.yaml'), 'w') as fh:
        fh.write('mine: 1\n')
    with open(os.path.join(root, 'junk.yaml'), 'w') as fh:
        fh.write('controller_node: [1, 2\n')
    os.mkdir(os.path.join(root, 'inputs'))
    for src, name in ((CURVE, 'curve.yaml'), (PLANT, 'plant.yaml')):
        shutil.copy(src, os.path.join(root, 'inputs', name))
    return {
        'in_curve': os.path.join(root, 'inputs', 'curve.yaml'),
        'in_plant': os.path.join(root, 'inputs', 'plant.yaml'),
        'inputs': os.path.join(root, 'inputs'),
        'inside_inputs': os.path.join(root, 'inputs', 'x'),
        'root': root,
        'new': os.path.join(root, 'new'), 'new_yaml': os.path.join(root, 'new.yaml'),
        'dir': os.path.join(root, 'dir'), 'other': os.path.join(root, 'other'),
        'file': os.path.join(root, 'file.txt'), 'old_yaml': os.path.join(root, 'old.yaml'),
        'missing_parent': os.path.join(root, 'no', 'such', 'x'),
        'under_file': os.path.join(root, 'file.txt', 'x'), 'proc': '/proc/damper_x',
        'empty': '', 'junk_yaml': os.path.join(root, 'junk.yaml'), 'curve': CURVE,
        'truck_curve': os.path.join(ROOT, 'config', 'curves', 'truck_D.yaml'),
    }


def _check_outcome(root, before, rc, err):
    assert rc in (0, 1, 2), (rc, err)
    assert 'Traceback' not in err, err
    after = _snapshot(root)
    changed = sorted(k for k in set(before) | set(after) if before.get(k, 0) != after.get(k, 0))
    touched = [k for k in changed if k.split(os.sep)[0] in INPUTS]
    assert touched == [], (touched, err)  # an input, changed: never, whatever the exit
    if rc == 2:
        assert changed == [], (changed, err)
    if rc == 1:  # a failure leaves nothing but a result that says it is partial
        files = [k for k in changed if after.get(k, 0) is not None and k in after]
        assert all('partial' in k for k in files), (files, err)
    for rel in changed:
        name = os.path.basename(rel)
        assert not name.startswith(TEMP_PREFIXES), (rel, err)
        path = os.path.join(root, rel)
        if rel in after and name.endswith('.yaml') and name != 'metadata.yaml':
            curves.load_curve(path)  # a complete curve file
        if rel in after and name == 'metadata.yaml':
            read_series(os.path.dirname(path))  # a complete bag
    return changed


def _draw_argv(data, valid, wild, places):
    """Draw a valid command line with one to three options replaced by wild values or dropped.

    ``valid``: ``{flag: strategy of a valid value, or None for a flag without value}``;
    ``wild``: ``{flag: strategy of any value}``. A drawn value ``('place', key)`` is a path.
    """
    argv = []
    flags = sorted(set(valid) | set(wild))
    perturbed = data.draw(st.lists(st.sampled_from(sorted(wild)), min_size=1, max_size=3,
                                   unique=True))
    for flag in flags:
        if flag in perturbed:
            value = data.draw(st.one_of(st.none(), wild.get(flag, st.none())), label=flag)
        elif flag in valid:
            value = data.draw(valid[flag], label=flag) if valid[flag] is not None else True
        else:
            continue
        if value is None:
            continue
        if value is True:
            argv.append(flag)
            continue
        if isinstance(value, tuple):
            value = places[value[1]]
        argv.append(f'{flag}={value}')
    return argv


def paths(*keys):
    return st.tuples(st.just('place'), st.sampled_from(keys))


FLAG = st.just(True)
OUT_PLACES = paths('new', 'new_yaml', 'dir', 'other', 'file', 'old_yaml', 'missing_parent',
                   'under_file', 'proc', 'empty', 'in_curve', 'inputs', 'inside_inputs', 'root')


# --------------------------------------------------------------------- run_scenario

# --transport is never dropped: its default, ros, would start nodes (test_bad_input has the
# ros cases, refused before any process starts).
RS_VALID = {
    '--transport': st.just('inproc'),
    '--duration': small(0.01, 0.15),
    '--out': paths('new', 'dir'),
}
RS_WILD = {
    '--model': st.sampled_from(['quarter_car', 'truck', 'car', '']),
    '--strategy': st.sampled_from(['passive', 'passive_min', 'passive_max', 'skyhook', 'add',
                                   'sh_add', 'groundhook', 'curve', 'pid']),
    '--passive-c': either(small(500.0, 2000.0), ANY_NUMBER),
    '--curve': paths('in_curve', 'curve', 'truck_curve', 'junk_yaml', 'dir', 'file',
                     'missing_parent', 'empty'),
    '--plant-config': paths('in_plant', 'junk_yaml', 'file', 'dir'),
    '--allow-implausible': FLAG,
    '--road': st.sampled_from(['iso', 'sweep', 'flat']),
    '--road-grade': st.sampled_from(['A', 'd', 'H', 'Z', '', 'DD']),
    '--speed-kmh': ANY_NUMBER,
    '--duration': outside(0.01, 1.0e6),
    '--seed': ANY_NUMBER,
    '--dt': either(small(1e-4, 0.01), ANY_NUMBER),
    '--sweep-amplitude': ANY_NUMBER,
    '--sweep-f-start': ANY_NUMBER,
    '--sweep-f-end': ANY_NUMBER,
    '--set': st.one_of(st.tuples(st.sampled_from(
        ['quarter_car.sprung_mass', 'quarter_car.c_min', 'quarter_car.velocity_noise_std',
         'road.n0', 'x', '', 'damper.command_delay', 'sensors.adc_bits']), ANY_NUMBER).map(
        '='.join), JUNK),
    '--pace': st.sampled_from(['lockstep', 'realtime', 'fast']),
    '--overwrite': FLAG,
    '--json': FLAG,
    '--out': OUT_PLACES,
}


def _try(capsys, data, main, valid, wild, default_out=False):
    """Run ``main`` on a drawn command line in a fresh directory; check the outcome."""
    with tempfile.TemporaryDirectory(prefix='bad_input_prop_') as root:
        places = _make_places(root)
        argv = _draw_argv(data, valid, wild, places)
        if default_out and not any(a.startswith('--out=') for a in argv):
            argv.append(f'--out={places["new"]}')  # not the default of the checkout
        before = _snapshot(root)
        capsys.readouterr()
        rc = main(argv)
        err = capsys.readouterr().err
        return rc, err, _check_outcome(root, before, rc, err)


@SETTINGS
@given(data=st.data())
@pytest.mark.slow
def test_run_scenario_any_arguments(capsys, data):
    _try(capsys, data, run_scenario.main, RS_VALID, RS_WILD)


# ------------------------------------------------------------------- optimize_curve

OC_VALID = {
    '--duration': small(0.2, 0.4),
    '--discard': small(0.0, 0.1),
    '--particles': st.sampled_from(['1', '2']),
    '--iterations': st.sampled_from(['0', '1']),
    '--quiet': None,
    '--out': paths('new_yaml'),
}
OC_WILD = {
    '--model': st.sampled_from(['quarter_car', 'truck', 'bus']),
    '--form': st.sampled_from(['multipoint', 'empirical', 'polynomial', 'spline']),
    '--road-grade': st.sampled_from(['B', 'e', 'Q', '']),
    '--grades': st.sampled_from(['B,C', 'C,C', 'D,X', '', ',', 'A']),
    '--speed-kmh': ANY_NUMBER,
    '--duration': outside(0.01, 1.0e6),
    '--discard': outside(0.0, 1.0e6),
    '--dt': either(small(5e-4, 0.01), ANY_NUMBER),
    '--road-seeds': either(st.sampled_from(['1', '2']), outside(1, 10 ** 6)),
    '--particles': outside(1, 10 ** 8),
    '--iterations': outside(0, 10 ** 12),
    '--seed': ANY_NUMBER,
    '--schedule': st.sampled_from(['paper', 'linear', 'constant', 'ours', 'best']),
    '--polish': ANY_NUMBER,
    '--stall-iter': ANY_NUMBER,
    '--spread-tol': ANY_NUMBER,
    '--max-travel-rms': ANY_NUMBER,
    '--max-tyre-load-rms': ANY_NUMBER,
    '--workers': either(st.just('1'), outside(1, 10 ** 4)),
    '--dask': st.sampled_from(['x', '', '::']),
    '--overwrite': FLAG,
    '--allow-infeasible': FLAG,
    '--out': OUT_PLACES,
}


@SETTINGS
@given(data=st.data())
@pytest.mark.slow
def test_optimize_curve_any_arguments(capsys, data):
    rc, err, changed = _try(capsys, data, optimize_curve.main, OC_VALID, OC_WILD)
    if rc == 0:
        assert changed, err  # the curve and its history


# --------------------------------------------------------------------- damper_demo

DEMO_VALID = {
    '--transport': st.just('inproc'),
    '--duration': small(0.01, 0.03),
    '--out': paths('new', 'dir'),
}
DEMO_WILD = {
    '--model': st.sampled_from(['quarter_car', 'truck', 'van']),
    '--duration': outside(0.01, 1.0e6),
    '--seed': ANY_NUMBER,
    '--road-grade': st.sampled_from(['A', 'h', 'Z', '']),
    '--speed-kmh': either(small(20.0, 100.0), ANY_NUMBER),
    '--out': paths('new', 'dir', 'other', 'file', 'missing_parent', 'under_file', 'proc',
                   'empty', 'inputs', 'inside_inputs', 'root', 'in_plant'),
    '--plant-config': paths('in_plant', 'junk_yaml', 'file'),
}


@settings(SETTINGS, max_examples=10)
@given(data=st.data())
@pytest.mark.slow
def test_demo_any_arguments(capsys, data):
    _try(capsys, data, demo.main, DEMO_VALID, DEMO_WILD, default_out=True)


# ---------------------------------------------------------------------- analyze_bag

# Output places of analyze_bag: the bags it reads, inside and around them, too.
AB_PLACES = paths('new', 'dir', 'other', 'file', 'missing_parent', 'under_file', 'proc',
                  'empty', 'bag', 'cut_bag', 'inside_bag', 'root', 'in_curve', 'inputs')

AB_WILD = {
    '--json': FLAG,
    '--discard': either(small(0.0, 0.1), ANY_NUMBER),
    '--compare': FLAG,
    '--ref': paths('bag', 'cut_bag', 'dir', 'file', 'missing_parent', 'empty'),
    '--replay': FLAG,
    '--curve': paths('in_curve', 'curve', 'truck_curve', 'junk_yaml', 'dir', 'file',
                     'empty'),
    '--mode': st.sampled_from(['curve', 'skyhook', 'passive', 'pid', '']),
    '--resimulate': FLAG,
    '--pace': st.sampled_from(['answered', 'recorded']),
    '--history': paths('file', 'in_curve', 'missing_parent'),
    '--out': AB_PLACES,
    '--overwrite': FLAG,
    '--recover': AB_PLACES,
    '--plot': AB_PLACES,
}


@pytest.fixture(scope='module')
def small_bag(tmp_path_factory):
    """Write a finished 0.2 s inproc bag and a copy of it cut in the middle of its .mcap."""
    root = tmp_path_factory.mktemp('ab_bags')
    assert run_scenario.main(['--strategy', 'skyhook', '--transport', 'inproc',
                              '--duration', '0.2', '--out', str(root / 'bag')]) == 0
    shutil.copytree(root / 'bag', root / 'cut_bag')
    (mcap,) = (root / 'cut_bag').glob('*.mcap')
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) // 2])  # keeps the file name of the bag it came from
    return root


@SETTINGS
@given(data=st.data())
def test_analyze_bag_any_arguments(capsys, data, small_bag):
    with tempfile.TemporaryDirectory(prefix='bad_input_prop_') as root:
        places = _make_places(root)
        for name in ('bag', 'cut_bag'):
            shutil.copytree(small_bag / name, os.path.join(root, name))
            places[name] = os.path.join(root, name)
        places['inside_bag'] = os.path.join(root, 'bag', 'x')
        bags = data.draw(st.lists(st.sampled_from(
            ['bag', 'bag', 'cut_bag', 'dir', 'file', 'missing_parent', 'junk_yaml', 'empty']),
            min_size=1, max_size=3), label='bags')
        argv = [places[b] for b in bags] + _draw_argv(data, {}, AB_WILD, places)
        before = _snapshot(root)
        capsys.readouterr()
        rc = analyze_bag.main(argv)
        err = capsys.readouterr().err
        _check_outcome(root, before, rc, err)


# ---------------------------------------------------------------------------- paper

PAPER_VALID = {
    '--duration': small(0.01, 0.02),
    '--seeds': st.just('101-101'),
    '--models': st.just('quarter_car'),
    '--out': paths('new', 'dir'),
}
PAPER_WILD = {
    '--duration': outside(1e-9, 3600.0),
    '--seeds': st.sampled_from(['5-1', 'x', '', '-3-2', '1-2000', '7', '1,2']),
    '--models': st.sampled_from(['bus', 'truck,truck', '', ',', 'quarter_car,bus']),
    '--out': OUT_PLACES,
}


@settings(SETTINGS, max_examples=6)
@given(data=st.data())
@pytest.mark.slow
def test_paper_any_arguments(capsys, data):
    pytest.importorskip('matplotlib')
    _try(capsys, data, paper.main, PAPER_VALID, PAPER_WILD, default_out=True)
