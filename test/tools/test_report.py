"""make paper's report: the paper's numbers beside ours, paired intervals, the figures.

Truths: config/paper_results.yaml (the paper's Table 8, typed in once), the bags' own
metrics through analyze_bag, and the PNG files the report links.
"""

from pathlib import Path
import re

from matplotlib import image as mimage
import pytest

from damper_control.cli import analyze_bag, paper
from damper_control.tools import report


@pytest.fixture(scope='module')
def made(tmp_path_factory):
    out = tmp_path_factory.mktemp('paper')
    assert paper.main(['--out', str(out), '--seeds', '101-102', '--duration', '1',
                       '--models', 'truck']) == 0
    return out


@pytest.mark.slow
def test_the_report_sets_the_papers_table_8_beside_ours(made):
    text = (made / 'report.md').read_text()
    rows = report.paper_results()['table8']['rows']
    for name, vals in rows.items():
        line = next(ln for ln in text.splitlines() if ln.startswith(f'| {name} |'))
        assert f'| {vals["comfort"]} |' in line and f'| {vals["jerk_p2p"]} |' in line
    # Our c_min on the training road is what analyze_bag says of that bag.
    bag = made / 'bags' / 'truck' / 'passive_min' / 'seed_1'
    _, m = analyze_bag.bag_metrics(bag)
    line = next(ln for ln in text.splitlines() if ln.startswith('| c_min | '))
    assert f'| c_min | {m["weighted_rms"]:.4f} |' in line
    assert 'The same on 2 fresh road seeds (101-102)' in text
    assert re.search(r'\| curve \| 2 \| [0-9.]+ \| [+-][0-9.]+ % \[[+-][0-9.]+, [+-][0-9.]+\]',
                     text)
    assert '## Where ours differ, and why' in text


@pytest.mark.slow
def test_every_linked_figure_exists_and_is_a_png(made):
    text = (made / 'report.md').read_text()
    links = re.findall(r'\]\((figures/[^)]+\.png)\)', text)
    assert len(links) == 5
    for link in links:
        img = mimage.imread(Path(made) / link)
        assert img.ndim == 3 and img.shape[0] > 100 and img[..., :3].std() > 0.01


def test_a_rerun_reuses_the_bags(made, capsys):
    before = {p: p.stat().st_mtime_ns for p in (made / 'bags').rglob('*.mcap')}
    assert paper.main(['--out', str(made), '--seeds', '101-102', '--duration', '1',
                       '--models', 'truck']) == 0
    assert 'running' not in capsys.readouterr().err
    assert {p: p.stat().st_mtime_ns for p in (made / 'bags').rglob('*.mcap')} == before


@pytest.mark.slow
def test_a_rerun_with_another_input_runs_again_and_says_so(made, capsys, monkeypatch):
    # Issue 25: --duration 3 into a folder of --duration 2 bags reported 3 s over 2 s bags.
    out = made.parent / (made.name + '_dur')
    args = ['--out', str(out), '--seeds', '101-101', '--models', 'truck']
    assert paper.main(args + ['--duration', '0.5']) == 0
    assert '0 of 10 reused' in (out / 'report.md').read_text()
    capsys.readouterr()
    assert paper.main(args + ['--duration', '0.7']) == 0
    assert capsys.readouterr().err.count('running') == 10
    from damper_control.bag import BagReader
    from damper_control.tools.replay import recorded_scenario
    bags = [b for b in (out / 'bags').rglob('seed_*') if b.is_dir()]
    assert len(bags) == 10
    assert {recorded_scenario(BagReader(b).metadata).duration for b in bags} == {0.7}
    # The same inputs: reused; other code (a source hash): run again.
    assert paper.main(args + ['--duration', '0.7']) == 0
    assert 'running' not in capsys.readouterr().err
    assert '10 of 10 reused' in (out / 'report.md').read_text()
    monkeypatch.setattr(report, 'source_hash', lambda: 'other code')
    assert paper.main(args + ['--duration', '0.7']) == 0
    assert capsys.readouterr().err.count('running') == 10


@pytest.mark.parametrize('argv, words', [
    (['--duration', '0'], '--duration'), (['--seeds', '5-1'], '--seeds'),
    (['--models', 'bus'], '--models'), (['--models', 'truck,truck'], '--models'),
    (['--out', 'CONFIG'], 'contains the input'), (['--out', 'FILE'], 'not a directory')])
def test_paper_refuses_before_any_run(tmp_path, capsys, argv, words):
    from damper_control.core.paths import config_dir
    (tmp_path / 'f').write_text('mine')
    argv = [{'CONFIG': str(config_dir()), 'FILE': str(tmp_path / 'f')}.get(a, a)
            for a in argv]
    if '--out' not in argv:
        argv += ['--out', str(tmp_path / 'new')]
    assert paper.main(argv) == 2
    err = capsys.readouterr().err
    assert words in err and 'running' not in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / 'new').exists() and (tmp_path / 'f').read_text() == 'mine'
