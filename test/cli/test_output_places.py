"""Every writer creates its output directory and replaces an output only with --overwrite.

The truth is the file system: what exists (and with which bytes) before and after a call.
"""

import pytest

from damper_control.cli import demo, errors, optimize_curve, run_scenario

FAST = ['--duration', '4', '--discard', '1', '--particles', '3', '--iterations', '1', '--quiet']


def _tree(root):
    return {p.relative_to(root): p.read_bytes() for p in sorted(root.rglob('*')) if p.is_file()}


def test_damper_demo_replaces_its_bags_only_with_overwrite(tmp_path, capsys):
    out = tmp_path / 'a' / 'demo'  # two levels that do not exist yet
    argv = ['--transport', 'inproc', '--duration', '0.5', '--out', str(out)]
    assert demo.main(argv) == 0
    before = _tree(tmp_path)
    assert {p.parts[0] for p in before} == {'a'} and len(before) >= 10
    capsys.readouterr()
    assert demo.main(argv) == errors.EXIT_USAGE
    err = capsys.readouterr().err
    assert '--overwrite' in err and len(err.strip().splitlines()) == 1
    assert _tree(tmp_path) == before
    assert demo.main(argv + ['--overwrite']) == 0


def test_run_scenario_creates_the_directories_above_its_bag(tmp_path):
    out = tmp_path / 'x' / 'y' / 'bag'
    argv = ['--transport', 'inproc', '--duration', '0.5', '--out', str(out)]
    assert run_scenario.main(argv) == 0
    assert (out / 'metadata.yaml').is_file()
    before = _tree(tmp_path)
    assert run_scenario.main(argv) == errors.EXIT_USAGE
    assert _tree(tmp_path) == before


def test_run_scenario_seeds_refuses_before_the_first_run(tmp_path):
    out = tmp_path / 'runs'
    argv = ['--transport', 'inproc', '--duration', '0.5', '--out', str(out)]
    assert run_scenario.main(argv + ['--seeds', '3']) == 0
    before = _tree(tmp_path)
    # seed 3 exists: 1-3 is refused whole, seed 1 and 2 are not run
    assert run_scenario.main(argv + ['--seeds', '1-3']) == errors.EXIT_USAGE
    assert _tree(tmp_path) == before


def test_optimize_curve_creates_its_output_directory(tmp_path):
    out = tmp_path / 'runs' / 'grades' / 'qc_{grade}.yaml'
    assert optimize_curve.main(FAST + ['--grades', 'C,D', '--out', str(out)]) == 0
    made = sorted(p.name for p in (tmp_path / 'runs' / 'grades').iterdir())
    assert 'qc_C.yaml' in made and 'qc_D.yaml' in made
    before = _tree(tmp_path)
    assert optimize_curve.main(FAST + ['--grades', 'C,D', '--out', str(out)]) == \
        errors.EXIT_USAGE
    assert _tree(tmp_path) == before


@pytest.mark.parametrize('blocker', ['file'])
def test_a_file_where_a_directory_should_be_is_one_line(tmp_path, capsys, blocker):
    (tmp_path / blocker).write_text('mine')
    out = tmp_path / blocker / 'qc.yaml'
    assert optimize_curve.main(FAST + ['--out', str(out)]) == errors.EXIT_USAGE
    assert (tmp_path / blocker).read_text() == 'mine'
    assert '--out' in capsys.readouterr().err
