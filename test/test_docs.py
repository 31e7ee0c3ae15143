"""Every command the README and docs/ show parses: the tool exists and takes those flags.

Commands are read from the indented and fenced code blocks of ``README.md`` and
``docs/*.md`` (continuation lines joined, comments dropped, ``ros2 run damper_control``
and ``.venv/lib/damper_control/`` prefixes removed). A CLI's line is parsed by that
tool's own ``build_parser()``; a node's line by the nodes' own option parser, with
``--ros-args`` items checked for form and ``-p NAME:=VALUE`` names checked against the
node's declared parameters; a ``make`` line must name a Makefile target.
"""

from pathlib import Path
import re
import shlex

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
CLIS = {
    'run_scenario': 'damper_control.cli.run_scenario',
    'analyze_bag': 'damper_control.cli.analyze_bag',
    'optimize_curve': 'damper_control.cli.optimize_curve',
    'damper_demo': 'damper_control.cli.demo',
    'canlog': 'damper_control.cli.canlog',
    'identify_damper': 'damper_control.cli.identify_damper',
    'damper_ctl': 'damper_control.cli.damper_ctl',
    'damper_limit': 'damper_control.cli.damper_limit',
}
NODES = {
    'controller_node': ROOT / 'damper_control' / 'ros' / 'controller_node.py',
    'plant_node': ROOT / 'damper_control' / 'ros' / 'plant_node.py',
    'recorder_node': ROOT / 'damper_control' / 'ros' / 'recorder_node.py',
    'can_bridge_node': ROOT / 'damper_control' / 'ros' / 'can_bridge_node.py',
}
PREFIXES = ('ros2 run damper_control ', '.venv/lib/damper_control/', '.venv/bin/')


def _blocks(text):
    """Yield the lines of fenced and 4-space indented code blocks."""
    fenced = False
    for line in text.splitlines():
        if line.strip().startswith('```'):
            fenced = not fenced
            continue
        if fenced:
            yield line.strip()
        elif line.startswith('    ') and line.strip():
            yield line.strip()


def _commands():
    out = []
    for path in DOCS:
        pending = ''
        for line in _blocks(path.read_text()):
            line = pending + line
            if line.endswith('\\'):
                pending = line[:-1] + ' '
                continue
            pending = ''
            line = re.sub(r'\s+#.*$', '', line).strip()
            for prefix in PREFIXES:
                if line.startswith(prefix):
                    line = line[len(prefix):]
            words = line.split()
            if words and (words[0] in CLIS or words[0] in NODES or words[0] == 'make'):
                out.append((path.name, line))
    return out


COMMANDS = _commands()


def test_the_docs_show_commands():
    tools = {line.split()[0] for _, line in COMMANDS}
    assert {'run_scenario', 'analyze_bag', 'optimize_curve', 'controller_node',
            'make'} <= tools, tools


def _declared(node):
    if node == 'controller_node':  # its declaration table lives in the core
        from damper_control.core.control_params import PARAMETERS
        return {name for name, *_ in PARAMETERS}
    src = NODES[node].read_text()
    names = set(re.findall(r'[\x27"]([a-z_][a-z0-9_.]*)[\x27"]\s*,', src))
    if node == 'plant_node':  # its scenario parameters are declared from the Scenario fields
        from sim_plant.scenario import plant_fields
        names |= {f.name for f in plant_fields()}
    return names


@pytest.mark.parametrize('doc, line', COMMANDS, ids=[f'{d}:{c[:60]}' for d, c in COMMANDS])
def test_command_parses(doc, line):
    _check(doc, line)


@pytest.mark.parametrize('line', [
    'run_scenario --strategy curve --no-such-flag 1 --out x',
    'optimize_curve --form spline --out x.yaml',
    'controller_node --ros-args -p no_such_parameter:=1',
    'make no-such-target'])
def test_a_wrong_command_is_caught(line):
    with pytest.raises((AssertionError, pytest.fail.Exception, SystemExit)):
        _check('test', line)


def _check(doc, line):
    argv = shlex.split(line)
    tool, args = argv[0], argv[1:]
    if tool == 'make':
        targets = set(re.findall(r'(?m)^([a-z][a-z-]*):', (ROOT / 'Makefile').read_text()))
        assert all(a in targets for a in args), (doc, line, targets)
        return
    if tool in CLIS:
        import importlib
        parser = importlib.import_module(CLIS[tool]).build_parser()
        try:
            parser.parse_args(args)
        except SystemExit as exc:
            pytest.fail(f'{doc}: `{line}` does not parse (exit {exc.code})')
        return
    # a node: our own options, then --ros-args items
    from damper_control.ros.msgs import split_cli
    ours = args[:args.index('--ros-args')] if '--ros-args' in args else args
    split_cli([tool] + ours, tool)  # our own options (rcl itself checks --ros-args at run)
    if '--ros-args' in args:
        rest = args[args.index('--ros-args') + 1:]
        declared = _declared(tool)
        i = 0
        while i < len(rest):
            item = rest[i]
            assert item in ('-p', '--param', '--params-file', '-r', '--remap', '--log-level',
                            '--enclave'), (doc, line, item)
            value = rest[i + 1]
            if item in ('-p', '--param'):
                name, sep, _ = value.partition(':=')
                assert sep and name in declared, (doc, line, f'{name} is not a parameter')
            if item == '--params-file' and value.startswith('config/'):
                assert (ROOT / value).is_file(), (doc, line)
            i += 2


def test_the_physical_ranges_table_is_the_codes():
    from damper_control.core import physical
    text = (ROOT / 'docs' / 'models.md').read_text()
    body = text.split('<!-- physical-ranges:begin -->\n', 1)[1].split(
        '<!-- physical-ranges:end -->', 1)[0]
    assert body.strip() == physical.markdown_table().strip(), (
        'docs/models.md: regenerate with python -m damper_control.core.physical')


WRITES = ('--out', '--figure', '--plot', '--recover')


@pytest.mark.parametrize('doc, line', COMMANDS, ids=[f'{d}:{c[:60]}' for d, c in COMMANDS])
def test_a_doc_command_writes_under_runs_never_into_config_or_docs(doc, line):
    argv = shlex.split(line)
    for i, word in enumerate(argv[:-1]):
        if word in WRITES:
            place = argv[i + 1]
            assert not place.startswith(('config/', 'docs/', './config/', './docs/')), (
                f'{doc}: `{line}` writes into {place}: doc commands write under runs/')


def test_every_command_line_is_in_a_code_block():
    """A command written at the start of a prose line renders as prose: indent it."""
    tools = tuple(CLIS) + tuple(NODES) + ('python bench/', 'mkdir ', 'make ')
    bad = []
    for path in DOCS:
        fenced = False
        for n, line in enumerate(path.read_text().splitlines(), 1):
            if line.strip().startswith('```'):
                fenced = not fenced
            elif not fenced and line.startswith(tools) and ' -' in line:
                bad.append(f'{path.name}:{n}: {line[:60]}')
    assert not bad, bad


def test_the_files_the_docs_name_exist():
    """Each `test/...`, `bench/...`, `config/...` or `damper_control/...` path in backticks."""
    missing = []
    for path in DOCS:
        for name in re.findall(r'`((?:test|bench|config|damper_control|sim_plant|docs)/'
                               r'[A-Za-z0-9_./-]+\.(?:py|yaml|md|csv|json|xml))`',
                               path.read_text()):
            if not (ROOT / name).exists():
                missing.append(f'{path.name}: {name}')
    assert not missing, missing


# Environment variables of ROS, numba and the BLAS: names, not placeholders.
ENV_PREFIXES = ('ROS_', 'RMW_', 'AMENT_', 'NUMBA_', 'OPENBLAS_', 'OMP_', 'MKL_', 'PYTHON')


def test_no_placeholder_is_left_in_the_docs():
    """A NAME_LIKE_THIS the code nowhere knows is a placeholder left for a figure."""
    code = ' '.join(f.read_text(errors='replace') for pattern in ('**/*.py', '**/*.yaml')
                    for f in ROOT.glob(pattern) if '.venv' not in f.parts)
    code += (ROOT / 'Makefile').read_text()
    left = sorted({f'{p.name}: {w}' for p in DOCS
                   for w in re.findall(r'\b[A-Z]{3,}_[A-Z_]{3,}\b', p.read_text())
                   if w not in code and not w.startswith(ENV_PREFIXES)})
    assert not left, left


def test_docs_check_finds_a_wrong_number_and_passes_the_last_digit():
    """Check that make docs-check (test/docs_check) catches a changed figure."""
    import importlib.util
    spec = importlib.util.spec_from_file_location(
        'docs_run', ROOT / 'test' / 'docs_check' / 'test_docs_run.py')
    run = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(run)
    shown = ['c_min  10  1.3792  626.1', 'curve  10  1.3724  -0.5 % [-0.8, -0.2]']
    printed = 'c_min  10  1.37925  626.14\ncurve  10  1.3724  -0.5 % [-0.8, -0.2]\n'
    assert run.compare_numbers(shown, printed, 0.0) == []
    assert run.compare_numbers(shown, printed.replace('1.3724', '1.3738'), 0.0) == [
        'shown 1.3724, printed 1.3738']
    assert run.compare_numbers(shown, printed.replace('1.3724', '1.3738'), 0.002) == []
    assert 'printed 3' in run.compare_numbers(shown, 'c_min 10 1.3792 626.1', 0.0)[0]
    # every command of the docs is run or skipped with a reason (docs/checks.yaml)
    assert not [p for p in run.PLAN if p[3] == 'unplanned']


def _make_tables():
    import importlib.util
    spec = importlib.util.spec_from_file_location('make_tables', ROOT / 'docs' / 'make_tables.py')
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_generated_tables_are_marked_in_form_and_name_a_command_that_exists():
    """docs/make_tables.py's markers: closed, each a table, its command's script there."""
    mt = _make_tables()
    found = 0
    for path in DOCS:
        text = path.read_text()
        lines = text.splitlines()
        for begin, end, command, after in mt.markers(text, path.name):
            found += 1
            body = lines[begin + 1:end]
            assert len(body) >= 3 and all(x.startswith('|') for x in body), (
                f'{path.name}:{begin + 1}: not a markdown table between the markers')
            assert body[1].replace('|', '').replace('-', '').replace(':', '').strip() == ''
            argv = shlex.split(command)
            if argv[0] == 'python':
                assert (ROOT / argv[1]).is_file(), f'{path.name}:{begin + 1}: {command}'
            else:
                assert argv[0] in CLIS, f'{path.name}:{begin + 1}: {command}'
            assert mt.rows(body), f'{path.name}:{begin + 1}: no data row'
    assert found >= 4  # docs/damper.md's four at least


def test_the_table_check_matches_rows_by_label_and_numbers_by_their_last_digit():
    mt = _make_tables()
    shown = ['| law | configuration | comfort | vs c_min |', '|---|---|---|---|',
             '| c_min | ideal | 1.3792 | 0 |', '| SH | ideal | 1.5551 | +12.85 +- 2.71 % |',
             '| training road (seed 1) | 1.3425 | 1.3591 (c = 547) | x |']
    out = 'title\n\nnoise\n' + '\n'.join(shown[:3]) + '\n| SH | ideal | 1.55514 | +12.85 +- ' \
        '2.71 % |\n\nafter\n'
    printed = mt.table_after(out, 'noise')
    assert mt.compare(shown, printed, 0.0) == []  # a subset of rows, each within a digit
    assert mt.compare(shown, printed, 0.0, complete=True) == [
        'row training road (seed 1): on the page, not printed']
    assert mt.compare(shown, printed[:3] + ['| SH | ideal | 1.5571 | +12.85 +- 2.71 % |'],
                      0.0) == ['row SH | ideal: shown 1.5551, printed 1.5571']
    assert 'not on the page' in mt.compare(shown, printed + ['| SH | vehicle | 1 | 0 |'],
                                           0.0)[0]
    assert list(mt.rows(shown))[2] == ('training road (seed 1)',)
    text = 'a\n<!-- table from `python x.py --y` after "t" -->\n' + '\n'.join(shown[:3]) + \
        '\n<!-- /table -->\nb\n'
    assert mt.markers(text) == [(1, 5, 'python x.py --y', 't')]
    new = mt.regenerate(text, {'python x.py --y': out.replace('noise', 't')})
    assert new.splitlines()[5:7] == ['| SH | ideal | 1.55514 | +12.85 +- 2.71 % |',
                                     '<!-- /table -->']
    with pytest.raises(mt.TableError):
        mt.markers(text.replace('<!-- /table -->\n', ''))
