"""Regenerate the docs' generated tables (``make docs-tables``): never typed, always printed.

A generated table in README.md or docs/*.md sits between two markers that name the
command printing it::

    <!-- table from `python bench/bench_reality.py --models truck` after "truck: class D" -->
    | law | configuration | comfort | ... |
    |---|---|---|---|
    | c_min | ideal | 0.9354 | ... |
    <!-- /table -->

The command runs from the repository root (``python`` is this interpreter; like every
doc command it writes only under ``runs/``). The table is the first markdown table
(consecutive lines starting with ``|``) of its standard output after the first line that
starts with the ``after`` text; without ``after "..."`` the output's first table. Each
distinct command runs once per call, its output kept in ``runs/docs-tables/`` (the
command on the first line); ``--reuse`` takes a kept output of the same command instead of
running it again (e.g. the valve sweep's, which ``make docs-figures`` runs for its
figure). A command that fails, or prints no such table, leaves every page as it was.

``make docs-check`` (test/docs_check/test_docs_run.py) checks each generated table
against a fresh run of its command, or of the short form a ``table:`` entry of
docs/checks.yaml gives: every row the run prints must be in the page's table (rows matched
by their label cells: the first cell and the digit-free cells after it) with each number
within the entry's ``rel`` or one unit of the last digit shown; a run of the full command
must print every row. test/test_docs.py checks the markers' form.

    python docs/make_tables.py                 # every page
    python docs/make_tables.py docs/damper.md  # one page
    python docs/make_tables.py --reuse --list  # what would run, and what is kept
"""

import argparse
import hashlib
import os
from pathlib import Path
import re
import shlex
import subprocess
import sys

ROOT = Path(__file__).resolve().parents[1]
KEPT = Path('runs') / 'docs-tables'
BEGIN = re.compile(r'^<!-- table from `(?P<command>[^`]+)`(?: after "(?P<after>[^"]+)")? -->$')
END = '<!-- /table -->'
NUMBER = re.compile(r'(?<![\w.])[+-]?\d+(?:\.\d+)?(?:e[+-]?\d+)?(?![\w])')


class TableError(ValueError):
    """A marker out of form, a command that failed, or an output without the table."""


def pages(root=ROOT):
    """Return the pages that may hold generated tables: README.md and docs/*.md."""
    return [root / 'README.md'] + sorted((root / 'docs').glob('*.md'))


def markers(text, name='page'):
    """Return the generated tables of a page: ``[(begin, end, command, after)]``.

    ``begin`` and ``end`` are the 0-based line indices of the two markers; ``after`` is
    None without ``after "..."``. A marker out of form, unclosed or nested is a TableError.
    """
    out, open_ = [], None
    for i, line in enumerate(text.splitlines()):
        s = line.strip()
        if s.startswith('<!-- table'):
            m = BEGIN.match(s)
            if m is None:
                raise TableError(f'{name}:{i + 1}: a table marker out of form: {s}')
            if open_ is not None:
                raise TableError(f'{name}:{i + 1}: a table marker inside the table of '
                                 f'line {open_[0] + 1}')
            open_ = (i, m.group('command'), m.group('after'))
        elif s == END:
            if open_ is None:
                raise TableError(f'{name}:{i + 1}: {END} without its opening marker')
            out.append((open_[0], i, open_[1], open_[2]))
            open_ = None
    if open_ is not None:
        raise TableError(f'{name}:{open_[0] + 1}: a table marker without {END}')
    return out


def table_after(output, after=None):
    """Return the lines of the first markdown table of ``output`` after ``after``: ``[str]``."""
    lines = output.splitlines()
    start = 0
    if after is not None:
        hits = [i for i, line in enumerate(lines) if line.strip().startswith(after)]
        if not hits:
            raise TableError(f'the output has no line starting with {after!r}')
        start = hits[0] + 1
    table = []
    for line in lines[start:]:
        if line.strip().startswith('|'):
            table.append(line.strip())
        elif table:
            break
    if not table:
        raise TableError(f'the output has no table after {after!r}' if after else
                         'the output has no table')
    return table


def rows(table):
    """Return a table's data rows ``{label cells: [(number, unit of its last digit)]}``.

    The label cells are the first cell and the digit-free cells after it (``c_min |
    ideal``); the numbers are those of the other cells, in order. The header and the
    separator row are left out.
    """
    out = {}
    for line in table[2:]:
        cells = [c.strip() for c in line.strip().strip('|').split('|')]
        key = [cells[0]]
        for c in cells[1:]:
            if re.search(r'\d', c):
                break
            key.append(c)
        out[tuple(key)] = numbers(' | '.join(cells[len(key):]))
    return out


def numbers(text):
    """Return the numbers of a text, in order, each with its unit of the last digit shown."""
    out = []
    for m in NUMBER.finditer(text):
        s = m.group(0)
        mant = s.split('e')[0]
        digits = len(mant.split('.')[1]) if '.' in mant else 0
        exp = int(s.split('e')[1]) if 'e' in s else 0
        out.append((float(s), 10.0 ** (exp - digits)))
    return out


def shown_block(doc_text, first_line):
    """Return the code block's lines from the one starting with ``first_line`` to its end.

    What an ``output:`` entry of docs/checks.yaml compares (test_docs_run.py) and what a
    typed figure may cite (test_docs_prose.py): a fenced block to its closing fence, blank
    lines included; an indented block to its first line that is not indented.
    """
    raw = doc_text.splitlines()
    fenced = False
    for i, line in enumerate(raw):
        if line.strip().startswith('```'):
            fenced = not fenced
            continue
        if line.strip().startswith(first_line) and (fenced or line.startswith('    ')):
            block = []
            for rest in raw[i:]:
                if fenced and rest.strip().startswith('```'):
                    break
                if not fenced and not (rest.startswith('    ') and rest.strip()):
                    break
                block.append(rest.strip())
            return block
    raise TableError(f'no code block line starting with {first_line!r}')


def compare(shown, printed, rel, complete=False):
    """Return the mismatches of a page's table against a printed one: ``[text]``.

    Every printed row must be shown, with its numbers within ``max(rel * |printed|, one
    unit of the last digit shown)``; ``complete``: every shown row must be printed too.
    """
    a, b = rows(shown), rows(printed)
    bad = []
    if not b:
        return ['the run printed no row']
    for key, got in b.items():
        if key not in a:
            bad.append(f'row {" | ".join(key)}: printed, not on the page')
            continue
        want = a[key]
        if len(want) != len(got):
            bad.append(f'row {" | ".join(key)}: {len(want)} numbers shown, {len(got)} printed')
            continue
        for (x, unit), (y, _) in zip(want, got):
            if abs(x - y) > max(rel * abs(y), unit):
                bad.append(f'row {" | ".join(key)}: shown {x:g}, printed {y:g}')
    if complete:
        bad += [f'row {" | ".join(k)}: on the page, not printed' for k in a if k not in b]
    return bad


def kept_path(command, root=ROOT):
    """Return the file that keeps a command's output (runs/docs-tables/NAME-HASH.txt)."""
    words = shlex.split(command)
    name = os.path.splitext(os.path.basename(words[1] if words[0] == 'python' and len(words) > 1
                                             else words[0]))[0]
    digest = hashlib.sha1(' '.join(words).encode()).hexdigest()[:10]
    return root / KEPT / f'{name}-{digest}.txt'


def run(command, root=ROOT, reuse=False, log=sys.stderr):
    """Return a command's standard output, run from ``root`` (or kept, with ``reuse``)."""
    path = kept_path(command, root)
    head = f'$ {" ".join(shlex.split(command))}\n'
    if reuse and path.exists():
        text = path.read_text()
        if text.startswith(head):
            print(f'kept: {path.relative_to(root)} ({command})', file=log)
            return text[len(head):]
    argv = shlex.split(command)
    if argv[0] == 'python':
        argv[0] = sys.executable
    print(f'run: {command}', file=log, flush=True)
    # The package's console scripts (damper_limit, ...) beside this interpreter.
    env = dict(os.environ, PATH=str(Path(sys.executable).parent) + os.pathsep
               + os.environ.get('PATH', ''))
    res = subprocess.run(argv, cwd=root, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                         text=True, env=env)
    if res.returncode != 0:
        raise TableError(f'`{command}` exited {res.returncode}')
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix('.tmp')
    tmp.write_text(head + res.stdout)
    os.replace(tmp, path)
    return res.stdout


def regenerate(text, outputs, name='page'):
    """Return ``text`` with each generated table replaced by its command's output's.

    ``outputs``: ``{command: standard output}`` for every command the page's markers name.
    """
    lines = text.splitlines(keepends=True)
    for begin, end, command, after in reversed(markers(text, name)):
        try:
            table = table_after(outputs[command], after)
        except TableError as exc:
            raise TableError(f'{name}:{begin + 1}: `{command}`: {exc}') from None
        lines[begin + 1:end] = [line + '\n' for line in table]
    return ''.join(lines)


def main(argv=None):
    """Regenerate the tables of the pages given (default all); returns an exit code."""
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument('pages', nargs='*', help='pages (default README.md and docs/*.md)')
    p.add_argument('--reuse', action='store_true',
                   help='take a kept output of the same command (runs/docs-tables/)')
    p.add_argument('--list', action='store_true', help='list the tables; run nothing')
    args = p.parse_args(argv)
    todo = [Path(x).resolve() for x in args.pages] or pages()
    try:
        found = {path: markers(path.read_text(), path.name) for path in todo}
        commands = list(dict.fromkeys(c for ms in found.values() for _, _, c, _ in ms))
        if args.list:
            for path, ms in found.items():
                for begin, _, command, after in ms:
                    kept = kept_path(command)
                    print(f'{path.relative_to(ROOT)}:{begin + 1}: `{command}` after '
                          f'{after!r}{" (kept)" if kept.exists() else ""}')
            return 0
        outputs = {c: run(c, reuse=args.reuse) for c in commands}
        new = {path: regenerate(path.read_text(), outputs, path.name) for path in found}
    except TableError as exc:
        print(f'make_tables: {exc}', file=sys.stderr)
        return 1
    for path, text in new.items():  # only once every table was made: no half update
        if text != path.read_text():
            path.write_text(text)
            print(f'updated: {path.relative_to(ROOT)}', file=sys.stderr)
    return 0


if __name__ == '__main__':
    sys.exit(main())
