"""The paper, reproduced: its strategies on both models, tables beside its numbers, figures.

:func:`paper_report` runs c_min, c_max, the shipped class D curve, skyhook and ADD on the
quarter car and the truck (class D, 50 km/h, 50 s) on the training road (seed 1) and on
fresh road seeds, writes every run as a bag, analyses the bags with the same code as
``analyze_bag`` and writes ``report.md`` with the Table 7 and Table 8 analogues (the
paper's numbers from config/paper_results.yaml beside ours), the figures, and a paragraph
on where ours differ. A bag already present is reused only when its cache key matches:
the key (:func:`run_key`) covers every input that made it (model, strategy, seed, duration,
the bytes of the curve, plant and controller files it read) and the code's identity (a
hash of the sources, :func:`damper_control.core.paths.source_hash`); any other bag is run
again. The report says how many bags it reused.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import yaml

from damper_control.core import curves
from damper_control.core.fileio import atomic_write_text
from damper_control.core.paths import config_path, file_hash, source_hash
from damper_control.tools import analysis
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.models import invariant_frequencies, load_plant
from sim_plant.scenario import default_curve_path, Scenario

# (paper's name, run_scenario strategy, the analysis' group label prefix)
STRATEGIES = (('c_min', 'passive_min', 'c_min'), ('c_max', 'passive_max', 'c_max'),
              ('curve', 'curve', 'curve'), ('SH', 'skyhook', 'skyhook'),
              ('ADD', 'add', 'add'))
MODELS = ('quarter_car', 'truck')
TRAINING_SEED = 1
FRESH_SEEDS = tuple(range(101, 111))


def paper_results():
    """Return the paper's published numbers (config/paper_results.yaml)."""
    return yaml.safe_load(config_path('paper_results.yaml').read_text('utf-8'))


def _bag_path(out, model, strategy, seed):
    return Path(out) / 'bags' / model / strategy / f'seed_{seed}'


KEY_SUFFIX = '.key.json'


def input_files(model):
    """Return the files a run of ``model`` reads: ``[path]`` (its curve, plant, controller)."""
    from sim_plant.models import model_config_path
    return [default_curve_path(model), model_config_path(model),
            config_path('controller.yaml')]


def run_key(model, strategy, seed, duration, code=None):
    """Return the cache key of one run (a dict): every input and the code's identity."""
    return {'model': model, 'strategy': strategy, 'seed': int(seed),
            'duration': float(duration), 'code': code or source_hash(),
            'files': {str(p): file_hash(p) for p in input_files(model)}}


def _cached(path, key):
    """Return whether the bag at ``path`` is complete and was made by exactly ``key``."""
    side = path.with_name(path.name + KEY_SUFFIX)
    if not (path / 'metadata.yaml').is_file() or not side.is_file():
        return False
    try:
        return json.loads(side.read_text('utf-8')) == key
    except (OSError, ValueError):
        return False


def run_all(out, *, seeds=FRESH_SEEDS, duration=50.0, models=MODELS, progress=None):
    """Run (or reuse, when keyed alike) every bag: ``-> ({model: [bag paths]}, reused)``."""
    out_paths = {}
    code = source_hash()
    reused = 0
    for model in models:
        paths = []
        for _, strategy, _ in STRATEGIES:
            for seed in (TRAINING_SEED, *seeds):
                path = _bag_path(out, model, strategy, seed)
                key = run_key(model, strategy, seed, duration, code)
                if _cached(path, key):
                    reused += 1
                else:
                    if progress:
                        progress(f'{model} {strategy} seed {seed}')
                    side = path.with_name(path.name + KEY_SUFFIX)
                    side.unlink(missing_ok=True)  # the key goes only with its own bag
                    run = run_inproc(Scenario(model=model, strategy=strategy,
                                              duration=duration, seed=seed))
                    write_run_bag(path, run, overwrite=path.exists())
                    atomic_write_text(side, json.dumps(key, indent=1, sort_keys=True))
                paths.append(path)
        out_paths[model] = paths
    return out_paths, reused


def _paper_name(group):
    for name, _, prefix in STRATEGIES:
        if group == prefix or group.startswith(prefix + ' '):
            return name
    return group


def _pct(x):
    return '' if x is None or (isinstance(x, float) and math.isnan(x)) else f'{x:+.1f} %'


def _ci(ch):
    if ch is None:
        return ''
    c = ch['weighted_rms']
    return analysis.format_change(c['mean_pct'], *c['ci95_pct'])


def tables(rows_training, rows_fresh, paper=None, seeds=FRESH_SEEDS):
    """Return the Markdown tables of one model, and its groups on both road sets.

    The training road (with the paper's numbers, if any) and the fresh seeds (paired 95 %
    intervals). ``rows_*``: ``[(label, ctx, metrics)]``.
    """
    train, refs, _ = analysis.compare_groups(rows_training)
    fresh, _, _ = analysis.compare_groups(rows_fresh)
    by_name = {_paper_name(e['strategy']): e for e in train}
    fresh_by = {_paper_name(e['strategy']): e for e in fresh}
    lines = []
    head = '| strategy | comfort (m/s^2) | vs c_min | vs c_max | jerk p-p (m/s^3) |'
    if paper:
        head += ' paper: comfort | vs c_min | vs c_max | jerk p-p |'
    lines += [head, '|' + '---|' * (head.count('|') - 1)]
    for name, _, _ in STRATEGIES:
        e = by_name.get(name)
        if e is None:
            continue
        ch = e['changes']
        cmin = ch.get('c_min') and ch['c_min']['weighted_rms']['mean_pct']
        cmax = ch.get('c_max') and ch['c_max']['weighted_rms']['mean_pct']
        line = (f'| {name} | {e["comfort"]:.4f} | {_pct(cmin)} | {_pct(cmax)} | '
                f'{e["jerk_p2p"]:.1f} |')
        if paper:
            p = paper['rows'].get(name, {})
            line += (f' {p.get("comfort", "")} | {_pct(p.get("vs_c_min"))} | '
                     f'{_pct(p.get("vs_c_max"))} | {p.get("jerk_p2p", "")} |')
        lines.append(line)
    lines += ['', f'The same on {len(seeds)} fresh road seeds '
              f'({seeds[0]}-{seeds[-1]}): mean, and the change with its paired '
              '95 % interval over the seeds:', '',
              '| strategy | seeds | comfort (m/s^2) | vs c_min [95 % CI] | vs c_max [95 % CI] '
              '| jerk p-p (m/s^3) |', '|---|---|---|---|---|---|']
    for name, _, _ in STRATEGIES:
        e = fresh_by.get(name)
        if e is None:
            continue
        lines.append(f'| {name} | {e["n"]} | {e["comfort"]:.4f} | '
                     f'{_ci(e["changes"].get("c_min"))} | {_ci(e["changes"].get("c_max"))} | '
                     f'{e["jerk_p2p"]:.1f} |')
    return '\n'.join(lines), by_name, fresh_by


def _differences(model, train, fresh, paper):
    """Return a short paragraph of facts on one model: ranks, where ours and the paper's part."""
    out = []
    curve = fresh.get('curve')
    if curve:
        for ref in ('c_min', 'c_max'):
            ch = curve['changes'].get(ref)
            if ch:
                c = ch['weighted_rms']
                lo, hi = c['ci95_pct']
                sure = ('the interval excludes 0' if hi < 0 or lo > 0 else
                        'the interval includes 0: no result')
                out.append(f'on fresh roads the curve changes the comfort value by '
                           f'{c["mean_pct"]:+.1f} % against {ref} ({sure})')
    best = min(train.values(), key=lambda e: e['comfort']) if train else None
    if best:
        out.append(f'the most comfortable strategy on the training road is '
                   f'{_paper_name(best["strategy"])}')
    if paper:
        pbest = min(paper['rows'].items(), key=lambda kv: kv[1]['comfort'])[0]
        out.append(f'in the paper it is {pbest}')
        if 'c_min' in train and 'c_max' in train:
            ours = train['c_max']['comfort'] < train['c_min']['comfort']
            theirs = paper['rows']['c_max']['comfort'] < paper['rows']['c_min']['comfort']
            if ours != theirs:
                out.append('our c_max is ' + ('better' if ours else 'worse') + ' than c_min, '
                           "the paper's is " + ('better' if theirs else 'worse'))
        ratio = train['c_min']['comfort'] / paper['rows']['c_min']['comfort'] \
            if 'c_min' in train else None
        if ratio:
            out.append(f"our levels are {ratio:.2f} times the paper's (c_min)")
    return f'**{model}**: ' + '; '.join(out) + '.'


WHY = ('Why they differ: the paper omits its truck geometry (Table 6) and does not say how '
       "it combines the cabin's axes into one comfort value, so our truck (config/truck.yaml) "
       'and our comfort value (the ISO 2631-1 overall VTV, Wk heave and We roll/pitch with '
       'k = 0.63 and 0.4) are our choices, and both move the levels; our road is eq. 4 with '
       'white noise of unit one-sided PSD (the common randn/sqrt(dt) doubles it). The shipped '
       'curves were trained on seed 1 only: their edge on the training road is partly fitted '
       'to that road, which the fresh seeds show. Table 7 (the quarter car) is missing from '
       "the paper's text, so there is nothing to set beside ours.")


def paper_report(out, *, seeds=FRESH_SEEDS, duration=50.0, models=MODELS, progress=None):
    """Run and analyse everything and write ``out/report.md`` (and ``out/figures``)."""
    from damper_control.bag import read_series
    from damper_control.tools import plots
    out = Path(out)
    bags, reused = run_all(out, seeds=seeds, duration=duration, models=models,
                           progress=progress)
    total = sum(len(v) for v in bags.values())
    paper = paper_results()
    parts = ['# The paper, reproduced', '',
             f'Class D road, 50 km/h, {duration:g} s, transport inproc; training road seed '
             f'{TRAINING_SEED}, fresh seeds {seeds[0]}-{seeds[-1]}; the comfort convention '
             "of every tool (the model's start-up transient left out, as optimize_curve "
             'scores). Produced by `make paper` (the bags: '
             f'`{out}/bags/`; {reused} of {total} reused, each keyed by its inputs and the '
             f'code, source hash {source_hash()[:12]}).', '']
    figs = {}
    for model in models:
        rows = [(str(p), *analysis.bag_metrics(p)) for p in bags[model]]
        training = [r for r in rows if r[1].get('seed') == TRAINING_SEED]
        fresh = [r for r in rows if r[1].get('seed') != TRAINING_SEED]
        is_truck = model == 'truck'
        table_name = 'Table 8 (truck cabin)' if is_truck else 'Table 7 (quarter car)'
        text, train_by, fresh_by = tables(training, fresh, paper['table8'] if is_truck else None,
                                          seeds)
        parts += [f'## {table_name} analogue: {model}', '',
                  f'Comfort: {rows[0][2]["comfort"][len("comfort = "):]}. Training road '
                  f'(seed {TRAINING_SEED})'
                  + (", the paper's Table 8 beside it:" if is_truck else
                     " (the paper's Table 7 is missing from its text):"), '', text, '',
                  _differences(model, train_by, fresh_by, paper['table8'] if is_truck else None),
                  '']
        named = [(_paper_name(r[1]['strategy']), r[0]) for r in training]
        with_label = [(lbl, p) for lbl, p in named if lbl in ('c_min', 'c_max', 'curve')]
        runs = [(lbl, read_series(p)) for lbl, p in with_label]
        figs[f'{model}_accel_jerk'] = plots.accel_and_jerk(runs)
        figs[f'{model}_weighted_psd'] = plots.weighted_psd(
            runs, marks=invariant_frequencies(load_plant(model)[0]))
        figs[f'{model}_histograms'] = plots.histograms(runs)
        figs[f'{model}_command_vs_velocity'] = plots.command_vs_velocity(
            'curve', dict(runs)['curve'], curves.load_curve(default_curve_path(model))[0])
        parts += [f'![{model}: acceleration and jerk](figures/{model}_accel_jerk.png)',
                  f'![{model}: weighted PSD](figures/{model}_weighted_psd.png)',
                  f'![{model}: commands over the curve](figures/{model}_command_vs_velocity.png)',
                  f'![{model}: histograms](figures/{model}_histograms.png)', '']
    hist = []
    for model in models:
        try:
            hist.append((model, config_path('curves', f'{model}_D.history.csv')))
        except FileNotFoundError:
            pass
    if hist:
        figs['convergence'] = plots.convergence(hist)
        parts += ['![PSO convergence of the shipped class D curves](figures/convergence.png)', '']
    parts += ['## Where ours differ, and why', '', WHY, '']
    plots.write_figures(out / 'figures', figs)
    atomic_write_text(out / 'report.md', '\n'.join(parts))
    return out / 'report.md'
