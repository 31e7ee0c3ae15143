"""Executable docs: every command of README.md and docs/*.md runs, and prints what they show.

Run by ``make docs-check`` (``DOCS_CHECK=1``; skipped in ``make test``). The commands are
read from the code blocks as test/test_docs.py reads them; :file:`docs/checks.yaml` says
which are run in a short form, which are skipped and why, and which block shows a
command's output. Each page runs in order in a scratch directory of its own (``config``,
``bench``, ``docs`` linked; ``runs/`` its own), so no command writes into the checkout. A
command must exit 0; where the page shows its output, each number of that block is
compared with the printed ones within the entry's tolerance. Each generated table (between
the markers of docs/make_tables.py, ``make docs-tables``) is compared row by row with a
fresh run of its command, or of the short form of its ``table:`` entry.
"""

import importlib.util
import os
from pathlib import Path
import re
import shlex
import subprocess
import sys
import time

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
DOCS = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
PAGES = {p.name: p for p in DOCS}
CHECKS = yaml.safe_load((ROOT / 'docs' / 'checks.yaml').read_text())
RUNNABLE = ('run_scenario', 'analyze_bag', 'optimize_curve', 'damper_demo', 'identify_damper',
            'damper_limit', 'python')
COMMAND_WORDS = RUNNABLE + ('controller_node', 'plant_node', 'recorder_node', 'damper_ctl',
                            'make', 'ros2', 'mkdir', 'cd', 'colcon', 'rosdep', 'source',
                            'export')
LINKED = ('config', 'bench', 'docs', 'dampers')
# docs/make_tables.py (not a package module): the generated tables' markers and numbers
_SPEC = importlib.util.spec_from_file_location('make_tables', ROOT / 'docs' / 'make_tables.py')
make_tables = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(make_tables)
numbers = make_tables.numbers
shown_block = make_tables.shown_block
TIMEOUT_S = 850  # below pytest-timeout's 900 s per test (setup.cfg)

pytestmark = pytest.mark.skipif(not os.environ.get('DOCS_CHECK'),
                                reason='executable docs: make docs-check')


def code_lines(text):
    """Yield ``(line number, line)`` of the fenced and 4-space indented code blocks.

    Continuation lines (a trailing backslash) are joined; a comment after ``  #`` is cut.
    """
    fenced, pending, start = False, '', 0
    for n, line in enumerate(text.splitlines(), 1):
        if line.strip().startswith('```'):
            fenced = not fenced
            continue
        if not (fenced or (line.startswith('    ') and line.strip())):
            continue
        if not pending:
            start = n
        line = pending + line.strip()
        if line.endswith('\\'):
            pending = line[:-1] + ' '
            continue
        pending = ''
        yield start, re.sub(r'\s+#.*$', '', line).strip()


def commands(path):
    """Return the command lines of a page, in order: ``[(line number, command)]``."""
    out = []
    for n, line in code_lines(path.read_text()):
        words = line.split()
        if words and words[0] in COMMAND_WORDS:
            out.append((n, ' '.join(words)))
    return out


def entry_for(doc, command):
    """Return the checks.yaml entry of a command (exact command, else the longest prefix)."""
    best = None
    for e in CHECKS:
        if e['doc'] != doc:
            continue
        if e.get('command') and ' '.join(e['command'].split()) == command:
            return e
        for p in e.get('prefix') or ():
            if command.startswith(p) and (best is None or len(p) > best[0]):
                best = (len(p), e)
    return None if best is None else best[1]


def plan():
    """Return each page's commands and what docs-check does: ``[(doc, n, cmd, action, e)]``."""
    out = []
    for path in DOCS:
        for n, cmd in commands(path):
            e = entry_for(path.name, cmd)
            if e is not None and e.get('skip'):
                action = 'skip'
            elif e is not None and e.get('short'):
                action = 'short'
            elif cmd.split()[0] in RUNNABLE:
                action = 'run'
            else:
                action = 'unplanned'
            out.append((path.name, n, cmd, action, e))
    return out


PLAN = plan()


def test_every_doc_command_is_run_or_skipped_with_a_reason():
    unplanned = [f'{d}:{n}: {c}' for d, n, c, a, _ in PLAN if a == 'unplanned']
    assert not unplanned, ('commands docs-check can neither run nor finds in '
                           f'docs/checks.yaml: {unplanned}')


def test_no_entry_of_checks_yaml_is_stale():
    shown = {(d, c) for d, _, c, _, _ in PLAN}
    stale = [e['command'] for e in CHECKS if e.get('command')
             and (e['doc'], ' '.join(e['command'].split())) not in shown]
    assert not stale, f'docs/checks.yaml names commands no page shows: {stale}'


def compare_numbers(shown, printed, rel):
    """Return the mismatches of the numbers shown against those printed, pairwise: ``[text]``."""
    a, b = numbers('\n'.join(shown)), numbers(printed)
    if len(b) < len(a):
        return [f'the page shows {len(a)} numbers, the command printed {len(b)}']
    bad = []
    for (x, unit), (y, _) in zip(a, b):
        if abs(x - y) > max(rel * abs(y), unit):
            bad.append(f'shown {x:g}, printed {y:g}')
    return bad


@pytest.fixture(scope='module')
def scratch(tmp_path_factory):
    dirs = {}

    def get(doc):
        if doc not in dirs:
            d = tmp_path_factory.mktemp(doc.replace('.', '_'))
            for name in LINKED:
                if (ROOT / name).exists():
                    (d / name).symlink_to(ROOT / name)
            dirs[doc] = d
        return dirs[doc]
    return get


def _env():
    env = dict(os.environ)
    env['PATH'] = str(Path(sys.executable).parent) + os.pathsep + env.get('PATH', '')
    env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    return env


@pytest.mark.parametrize('doc, n, command, action, entry', PLAN,
                         ids=[f'{d}:{n}:{c[:50]}' for d, n, c, _, _ in PLAN])
def test_the_command_runs_and_prints_what_the_page_shows(scratch, doc, n, command, action,
                                                         entry):
    if action == 'skip':
        pytest.skip(entry['skip'])
    if action == 'unplanned':
        pytest.fail('not in docs/checks.yaml')
    run = entry['short'] if action == 'short' else command
    argv = shlex.split(run)
    cwd = scratch(doc)
    if argv[0] == 'python':
        argv[0] = sys.executable
    # a shell glob (runs/cmin/seed_*) as the page's shell would expand it
    expanded = []
    for a in argv:
        hits = sorted(str(p.relative_to(cwd)) for p in cwd.glob(a)) if '*' in a else []
        expanded += hits or [a]
    t0 = time.monotonic()
    res = subprocess.run(expanded, cwd=cwd, env=_env(), capture_output=True, text=True,
                         timeout=TIMEOUT_S, stdin=subprocess.DEVNULL)
    took = time.monotonic() - t0
    assert res.returncode == 0, (f'{doc}:{n}: `{run}` exited {res.returncode} after '
                                 f'{took:.0f} s:\n{res.stdout[-2000:]}\n{res.stderr[-3000:]}')
    if entry is not None and entry.get('output'):
        shown = shown_block(PAGES[doc].read_text(), entry['output'])
        out = res.stdout
        at = out.find(entry['output'])
        assert at >= 0, f'{doc}:{n}: the output has no {entry["output"]!r}:\n{out[-2000:]}'
        bad = compare_numbers(shown, out[at:], float(entry.get('rel', 0.0)))
        assert not bad, f'{doc}:{n}: `{run}`: {bad[:10]}\nprinted:\n{out[at:][:3000]}'


# ------------------------------------------------------------------ generated tables

TABLES = [(path.name, begin + 1, command, after,
           path.read_text().splitlines()[begin + 1:end])
          for path in DOCS
          for begin, end, command, after in make_tables.markers(path.read_text(), path.name)]


def table_entry(doc, command, after):
    """Return the ``table:`` entry of checks.yaml of a generated table (None: run as is)."""
    for e in CHECKS:
        if (e['doc'] == doc and e.get('table') and ' '.join(e['table'].split())
                == ' '.join(command.split()) and e.get('after', after) == after):
            return e
    return None


def test_no_table_entry_of_checks_yaml_is_stale():
    shown = {(d, ' '.join(c.split()), a) for d, _, c, a, _ in TABLES}
    stale = [(e['doc'], e['table'], e.get('after')) for e in CHECKS if e.get('table')
             and not any((e['doc'], ' '.join(e['table'].split())) == (d, c)
                         and e.get('after', a) == a for d, c, a in shown)]
    assert not stale, f'docs/checks.yaml names generated tables no page has: {stale}'


@pytest.fixture(scope='module')
def table_runs():
    return {}


@pytest.mark.parametrize('doc, n, command, after, shown', TABLES,
                         ids=[f'{d}:{n}:table' for d, n, _, _, _ in TABLES])
def test_each_generated_table_matches_a_fresh_run(scratch, table_runs, doc, n, command, after,
                                                  shown):
    entry = table_entry(doc, command, after) or {}
    if entry.get('skip'):
        pytest.skip(entry['skip'])
    run = entry.get('short') or command
    cwd = scratch(doc)
    if (doc, run) not in table_runs:  # one run for every table of the same command
        argv = shlex.split(run)
        if argv[0] == 'python':
            argv[0] = sys.executable
        res = subprocess.run(argv, cwd=cwd, env=_env(), capture_output=True, text=True,
                             timeout=TIMEOUT_S, stdin=subprocess.DEVNULL)
        assert res.returncode == 0, (f'{doc}:{n}: `{run}` exited {res.returncode}:\n'
                                     f'{res.stdout[-2000:]}\n{res.stderr[-3000:]}')
        table_runs[(doc, run)] = res.stdout
    printed = make_tables.table_after(table_runs[(doc, run)], after)
    bad = make_tables.compare(shown, printed, float(entry.get('rel', 0.0)),
                              complete=not entry.get('short'))
    assert not bad, f'{doc}:{n}: `{run}` after {after!r}: {bad[:10]}\nprinted:\n' + \
        '\n'.join(printed)
