"""Typed figures in prose: each number a page's result prose gives says where it comes from.

The code blocks and the generated tables of the docs are compared with fresh runs
(test_docs_run.py); a number typed into a sentence is not. In the sections ``CHECKED``
lists (README.md's results, the pages a newcomer walks), every number of a paragraph, list
item or typed table must be covered by one of the markers docs/checks.yaml describes (its
head, "Typed figures"):

* ``<!-- figures from SOURCE, ... -->``: each number is found among the numbers of a
  source, within one unit of its last digit shown, sign ignored ("11 % better" is the
  table's ``-11.2 %``). A page as source gives only its checked content: its generated
  tables and the code blocks an ``output:`` entry of docs/checks.yaml compares; any other
  file (a saved result: ``docs/figures/*.txt``, ``docs/paper/report.md``) gives its text.
  ``SOURCE#TEXT`` narrows a source to its (checked) lines holding TEXT.
* ``<!-- computed: 14 = 9431.6 / 668.7 -->``: a figure derived from source figures: the
  operands with a decimal point must be in the block's sources (integers are constants:
  ``* 100``), the result must round to the figure.
* the words "measured once on" (the machine and its load) in the block, or in the
  paragraph right above a table: one-off measurements (wall times, loads, soaks) that no
  run repeats; their numbers are not compared.
* ``<!-- inputs -->``: the block's numbers are what a run was given (configuration
  values, seeds, lengths) or a bound a test asserts, not what a command printed;
  ``<!-- inputs: 3, 6 -->`` exempts those numbers only, the others need a source
  (``<!-- inputs: WORDS -->`` without a digit: the whole block, as ``<!-- inputs -->``).

A marker inside a block, or on the line right after it, covers that block; one after a
blank line covers the next block.
A marker on any page is checked the same way, wherever it is. This module needs no run, so
it runs in ``make test`` as well as in ``make docs-check``.
"""

import importlib.util
import math
from pathlib import Path
import re

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
PAGES = [ROOT / 'README.md'] + sorted((ROOT / 'docs').glob('*.md'))
CHECKS = yaml.safe_load((ROOT / 'docs' / 'checks.yaml').read_text())
_SPEC = importlib.util.spec_from_file_location('make_tables', ROOT / 'docs' / 'make_tables.py')
make_tables = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(make_tables)

# The pages' sections whose every number must be covered (a marker elsewhere is checked
# too); TABLES: every typed table of the page; WHOLE: every section (a prefix of all).
TABLES = '|'
WHOLE = ''
CHECKED = {'README.md': ('Quick start', 'Results, honestly', 'The real damper',
                         'Road-adaptive control', 'The paper, reproduced'),
           'tuning.md': (TABLES,),
           'damper.md': (WHOLE,),
           'faults.md': (WHOLE,), 'analysis.md': (WHOLE,),
           'own_vehicle.md': (WHOLE,),
           'road_adaptive.md': ('The mixed drive', 'The truck')}
MARKER = re.compile(r'<!--\s*(figures from|computed:|inputs:?)\s*(.*?)\s*-->')
ONCE = 'measured once on'
# Numbers that are names, not figures: Table 1, Table 7/8, Fig. 6, 7, eq. 28, ISO 8608,
# 12-DOF, m/s^2, Python 3.10+, p99; inline code, link targets and comments are no prose
# either.
NOT_FIGURES = re.compile(r'`[^`]*`|\]\([^)]*\)|<!--.*?-->|\b(?:Tables?|Figs?\.|eq\.|ISO|Python)'
                         r' \d[\d.+]*(?:(?:/|, )\d+\b(?![.\d]))*|\bROS 2\b|\d+-DOF|\^\d'
                         r'|\bp\d+\b|\b[A-Z]\d\b')


def blocks(text):
    """Return a page's prose blocks: ``[(section, first line number, [lines])]``.

    A block is a paragraph, a list item or a table; code blocks (fenced or indented after a
    blank line) and generated tables are left out. A marker on a line of its own joins the
    next block.
    """
    out, section, cur, start = [], '', [], 0
    fenced = gen = code = False
    pending = []

    def flush():
        nonlocal cur
        if cur:
            out.append((section, start, pending + cur))
            pending.clear()
        cur = []

    prev_blank = True
    carry = ''  # a comment over several lines, joined into its last line
    for n, line in enumerate(text.splitlines(), 1):
        if carry:
            line = carry + ' ' + line.strip()
        if not fenced and line.count('<!--') > line.count('-->'):
            carry = line
            continue
        carry = ''
        s = line.strip()
        if s.startswith('```'):
            flush()
            fenced = not fenced
            continue
        if fenced:
            continue
        if s.startswith('<!-- table from'):
            flush()
            gen = True
            continue
        if gen:
            gen = s != make_tables.END
            continue
        if line.startswith('    ') and s and (prev_blank or code):
            code = True
            continue
        code = False
        prev_blank = not s
        if not s:
            flush()
            continue
        if s.startswith('#'):
            flush()
            section = s.lstrip('#').strip()
            continue
        if MARKER.fullmatch(s) and not cur:
            pending.append(s)
            continue
        new_item = re.match(r'[-*] |\d+\. ', s) or (s.startswith('|') and cur
                                                    and not cur[-1].startswith('|'))
        if new_item or (cur and cur[-1].startswith('|') and not s.startswith('|')):
            flush()
        if not cur:
            start = n
        cur.append(s)
    flush()
    return out


def figures(lines):
    """Return the figures of a block's prose: ``[(number, unit of its last digit, text)]``."""
    text = NOT_FIGURES.sub(' ', re.sub(r'^\d+\. ', '', ' '.join(lines)))  # no item number
    return [(x, unit, f'{x:g}') for x, unit in make_tables.numbers(text)]


def _output_entries(doc):
    return [e['output'] for e in CHECKS if e.get('doc') == doc and e.get('output')]


def checked_text(path, narrow=None):
    """Return the text of a source whose numbers a marker may cite (see the module's doc)."""
    text = path.read_text()
    if path not in PAGES:
        parts = [text]
    else:
        lines = text.splitlines()
        parts = ['\n'.join(lines[b + 1:e])
                 for b, e, _, _ in make_tables.markers(text, path.name)]
        for first in _output_entries(path.name):
            parts.append('\n'.join(make_tables.shown_block(text, first)))
    if narrow is None:
        return '\n'.join(parts)
    hits = [line for part in parts for line in part.splitlines() if narrow in line]
    if not hits:
        raise AssertionError(f'{path.relative_to(ROOT)} has no checked line with {narrow!r}')
    return '\n'.join(hits)


def sources(spec):
    """Return the numbers of a marker's sources, ``[float]`` (``spec``: 'A, B#TEXT')."""
    out = []
    for item in re.split(r',\s*(?=[\w./-]+(?:#|,|$))', spec.strip()):
        name, _, narrow = item.partition('#')
        path = ROOT / name.strip()
        if not path.is_file():
            raise AssertionError(f'a marker names {name.strip()!r}, which is no file')
        out += [x for x, _ in make_tables.numbers(checked_text(path, narrow or None))]
    return out


def _found(x, unit, pool):
    return any(abs(abs(x) - abs(y)) <= unit / 2 * 1.0000001 for y in pool)


def problems(doc, section, n, lines, enforced, caption=''):
    """Return what is wrong with one block's figures: ``[text]``.

    ``caption``: the text of the block above a table (it may say "measured once on").
    """
    text = ' '.join(lines)
    if lines[0].startswith('|') and ONCE in caption:
        return []
    marks = MARKER.findall(text)
    figs = figures(lines)
    where = f'{doc}:{n}'
    if not marks and ONCE not in text:
        if enforced and figs:
            return [f'{where} ({section}): typed figures {[f for *_, f in figs][:8]}: put them '
                    'under a marker (docs/checks.yaml, "Typed figures") or a checked table']
        return []
    if ONCE in text or any(kind == 'inputs' for kind, _ in marks):
        return []
    given = [x for kind, arg in marks if kind == 'inputs:' for x, _ in make_tables.numbers(arg)]
    if any(kind == 'inputs:' and not make_tables.numbers(arg) for kind, arg in marks):
        return []  # inputs, said in words
    pool, derived, bad = [], [], []
    for kind, arg in marks:
        if kind == 'figures from':
            try:
                pool += sources(arg)
            except AssertionError as exc:
                bad.append(f'{where}: {exc}')
    for kind, arg in marks:
        if kind != 'computed:':
            continue
        shown, _, expr = arg.partition('=')
        (value, unit), = make_tables.numbers(shown)
        operands = make_tables.numbers(expr)
        missing = [f'{x:g}' for x, u in operands if u != 1 and not _found(x, u, pool)]
        if missing:
            bad.append(f'{where}: computed {arg}: {missing} not in its sources')
        if not re.fullmatch(r'[\d.\s()+*/-]+', expr):
            bad.append(f'{where}: computed {arg}: not arithmetic')
            continue
        got = eval(expr, {'__builtins__': {}})  # digits and operators only (checked above)
        if not math.isclose(abs(got), abs(value), abs_tol=unit / 2 * 1.0000001):
            bad.append(f'{where}: computed {arg}: it is {got:.6g}')
        derived.append((value, unit))
    for x, unit, f in figs:
        if x in given:
            continue
        if not (_found(x, unit, pool) or _found(x, unit, [v for v, _ in derived])):
            bad.append(f'{where}: {f} is in none of its sources')
    return bad


def page_problems(doc, text):
    """Return the problems of one page's prose figures: ``[text]``."""
    enforced = CHECKED.get(doc, ())
    bad, caption = [], ''
    for section, n, lines in blocks(text):
        table = lines[0].startswith('|')
        must = bool(enforced) and (section.startswith(enforced) or (table and TABLES in enforced))
        bad += problems(doc, section, n, lines, must, caption)
        caption = ' '.join(lines)
    return bad


@pytest.mark.parametrize('path', PAGES, ids=[p.name for p in PAGES])
def test_each_typed_figure_says_where_it_comes_from(path):
    bad = page_problems(path.name, path.read_text())
    assert not bad, '\n'.join(bad)


# README's results as they were before the markers (typed, unmarked): a shortened bullet
OLD = '''## Results, honestly

- **Quarter car** (Table 1): the class D curve beats c_max by 30 %, but c_min by only 0.5 %
  on 10 fresh roads. ADD's 6 % gain costs 14 times c_min's jerk.
'''


def test_an_unmarked_figure_fails_and_each_marker_is_checked():
    assert page_problems('README.md', OLD)  # the README of before: typed, unmarked
    assert page_problems('other.md', OLD) == []  # not a checked section
    demo = ('\n<!-- figures from README.md#nonlinear curve, README.md#ADD,\n'
            'README.md#passive c_min --> <!-- computed: 14 = 9431.6 / 668.7 -->\n')
    good = OLD.replace('\n- **Quarter', demo + '- **Quarter').replace(
        'c_max by 30 %, but c_min by only 0.5 %\n  on 10 fresh roads', 'c_max by 30 %')
    assert page_problems('README.md', good) == []
    assert page_problems('README.md', good.replace('30 %', '31 %')) == [
        'README.md:5: 31 is in none of its sources']
    assert 'it is 14.1' in page_problems('README.md', good.replace('14 =', '15 ='))[0]
    assert 'not in its sources' in page_problems('README.md', good.replace('668.7', '668.8'))[0]
    once = OLD.replace('10 fresh roads.', '10 fresh roads, measured once on 2 cores at load 3.')
    assert page_problems('README.md', once) == []
    table = ('Wall times (two runs):\n\n| | run A |\n|---|---|\n| serial | 8.8 s |\n')
    assert 'typed figures' in page_problems('tuning.md', table)[0]
    assert page_problems('tuning.md', table.replace('(two runs)', '(measured once on '
                                                    '2026-12-24, load 13-15)')) == []
    with pytest.raises(AssertionError, match='no checked line'):
        sources('README.md#no such line')


def test_names_of_figures_and_tables_are_no_figures():
    assert figures(['Fig. 9, 10 and Table 7/8 of eq. 28, ISO 8608']) == []
    assert [f for *_, f in figures(['Fig. 9, 7.5 m and Table 1/2.5'])] == ['7.5', '2.5']
    assert [f for *_, f in figures(['2. **Slow strokes** at 5 mm/s'])] == ['5']
