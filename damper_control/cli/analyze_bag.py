"""analyze_bag: metrics of recorded runs, comparisons between them, and replays.

``analyze_bag BAG`` prints a table of every metric of one run (``--json`` for machines).
With several bags it prints each run's change against the first; ``--compare`` groups runs
of one strategy over road seeds and prints the paper's Table 7/8 layout, each change with a
paired 95 % interval over the seeds (references: c_min and c_max runs, or ``--ref`` bags).
``--replay`` feeds a bag's recorded samples through a controller (open loop) and reports
what it would have commanded (``--out DIR``: a bag with both command streams).
Exit codes: 0 done, 1 bad input or a failed analysis, 2 usage.
"""

import argparse
import json
import math
import sys
import warnings

from damper_control.bag import BagReader, BagRecoveryWarning, read_series, recover_bag
from damper_control.cli import errors
from damper_control.cli.places import check_apart, check_out
from damper_control.tools import analysis
from damper_control.tools.analysis import AnalysisError, bag_metrics  # noqa: F401 (API)
from damper_control.tools.plots import PlotsUnavailable  # matplotlib itself is imported late


def build_parser():
    p = argparse.ArgumentParser(prog='analyze_bag', description=__doc__.splitlines()[0])
    p.add_argument('bags', nargs='+', help='bag directories or .mcap files (the first is the '
                   'reference without --compare)')
    p.add_argument('--json', action='store_true', help='print JSON')
    p.add_argument('--recover', metavar='OUT',
                   help='rewrite the (unfinalized) bag whole into OUT, then analyse OUT')
    p.add_argument('--discard', type=float, default=None,
                   help='seconds of the start left out of the comfort figure (default: the '
                   "comfort convention, the model's start-up transient: 3 s quarter car, 6 s "
                   'truck, nothing for a run up to twice that; as optimize_curve scores; not '
                   'with --replay or --live, which compare commands)')
    p.add_argument('--compare', action='store_true',
                   help='Table 7/8 layout: runs grouped by strategy over seeds, changes vs '
                   'c_min / c_max (or --ref) with paired 95 %% intervals')
    p.add_argument('--ref', action='extend', nargs='+', default=[], metavar='BAG',
                   help='reference bag(s) for --compare (instead of the c_min/c_max runs); '
                   'repeatable, or several after one --ref (last: --ref runs/ref/seed_*)')
    g = p.add_argument_group('replay (open loop)')
    g.add_argument('--replay', action='store_true',
                   help="feed the recorded samples through the controller's code")
    g.add_argument('--curve', metavar='FILE', help='replay through this curve (mode curve)')
    g.add_argument('--params-file', metavar='FILE',
                   help='replay with these controller_node parameters')
    g.add_argument('--mode', help='replay with this mode (curve, passive, skyhook, ...)')
    g.add_argument('--live', action='store_true',
                   help='publish the recorded samples to a running controller_node over DDS '
                   'and compare its answers (start it with -p qos:=reliable)')
    g.add_argument('--pace', choices=['answered', 'recorded'],
                   help='--live only: as fast as answered (default) or at the recorded pace')
    g.add_argument('--resimulate', action='store_true',
                   help="run the bag's recorded scenario again in closed loop (simulator "
                   'bags only), through --curve or --mode if given')
    g.add_argument('--out', metavar='DIR', help='write a bag with the replayed commands '
                   '(with --resimulate: the new run)')
    g.add_argument('--overwrite', action='store_true',
                   help='replace a bag in --out or --recover (never an input), or the '
                   'figures in --plot DIR')
    p.add_argument('--plot', metavar='DIR', help='write PNG figures into DIR (matplotlib; '
                   'created; existing figures are replaced only with --overwrite)')
    p.add_argument('--history', action='append', default=[], metavar='CSV',
                   help='with --plot: an optimize_curve history CSV to draw the convergence of')
    return errors.add_debug_option(p)


def _fmt(x, spec):
    return '-' if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def format_metrics(label, ctx, m):
    """Text table of every metric of one run."""
    lines = [f'run: {label}']
    if ctx.get('model'):
        # a route sets its speed per segment; the scenario's own speed_kmh is not used
        speed = ("the route's speeds" if str(ctx.get('road')).startswith('route ')
                 else f'{ctx.get("speed_kmh")} km/h')
        lines.append(f'  {ctx["model"]}, {ctx.get("strategy")}, road {ctx.get("road")}, '
                     f'seed {ctx.get("seed")}, {speed}')
    if not m.get('complete', True):
        lines.append('  INCOMPLETE: ' + '; '.join(m['warnings']))
    lines.append(f'  {m["comfort"]}')
    rows = [('comfort: ' + m['metric'], m['weighted_rms'], '.4f'),
            ('Wk RMS heave (m/s^2)', m.get('wk_rms'), '.4f'),
            ('We RMS roll (rad/s^2)', m.get('we_roll_rms'), '.4f'),
            ('We RMS pitch (rad/s^2)', m.get('we_pitch_rms'), '.4f'),
            ('VDV heave (m/s^1.75)', m.get('vdv'), '.4f'),
            ('RMS heave, unweighted (m/s^2)', m.get('rms'), '.4f'),
            ('jerk peak to peak (m/s^3)', m.get('jerk_p2p'), '.1f'),
            ('command total variation (N s/m / s)', m.get('cmd_total_variation_rate'), '.1f'),
            ('command switching rate (1/s)', m.get('cmd_switching_rate'), '.2f'),
            ('duration (s)', m.get('duration_s'), '.3f'),
            ('samples', m.get('samples'), 'd'),
            ('samples missing (gaps)', m.get('samples_missing'), 'd')]
    for name, v in (m.get('travel_rms') or {}).items():
        rows.append((f'travel RMS {name} (m)', v, '.5f'))
    for name, v in (m.get('tyre_load_rms') or {}).items():
        rows.append((f'tyre load RMS {name} (N, dynamic)', v, '.1f'))
    fs = m.get('failsafe')
    for name, d in ((fs or {}).get('dampers') or {}).items():
        rows.append((f'failsafe time {name} (s, {d["entries"]} entries, now {d["stage"]})',
                     d['time_s'], '.3f'))
    stage_lines = []
    for name, d in ((fs or {}).get('dampers') or {}).items():
        steps = d.get('stages') or []
        if len(steps) > 1 or (steps and steps[0][1] != 'ok'):
            stage_lines.append(f'  stages of {name}: ' + ', '.join(
                f'{sg} from {t:.3f} s' for t, sg in steps))
    # The valve currents of a damper map (vehicle configurations) only.
    rows.append(('valve current total variation (A/s)', m.get('current_total_variation_rate'),
                 '.2f'))
    for name, v in (m.get('current_mean') or {}).items():
        rows.append((f'valve current mean {name} (A)', v, '.3f'))
    for name, v, spec in rows:
        if v is not None:
            lines.append(f'  {name:<58} {_fmt(v, spec):>12}')
    lines += stage_lines
    if any(isinstance(v, float) and not math.isfinite(v)
           for v in (m.get('travel_rms') or {}).values()):
        # A --fault run records what the controller was sent: its NaN samples too.
        lines.append('  travel RMS: not finite (-): the recorded ride height holds NaN or inf '
                     'samples (a --fault run records the corrupted samples it sent)')
    if 'tyre_load_rms' not in m:
        lines.append('  tyre load: not recorded (run_scenario --record-tyre-load records it)')
    if fs is None:
        lines.append('  failsafe time: not recorded (no controller_node /diagnostics in the '
                     'bag)')
    else:
        lines.append(f'  failsafe time: samples answered with failsafe_c x the sample period, '
                     f'per /diagnostics up to t = {fs["report_t_s"]:.3f} s')
    return '\n'.join(lines)


def format_table(rows):
    """Text table of runs: ``[(label, context, metrics)] -> str`` with changes vs the first.

    A run that cannot be compared with the first (another metric or scenario) gets its
    reason instead of a change; an incomplete run is marked.
    """
    ref = rows[0]
    lines = [f'{"run":<28} {"comfort":>10} {"vs ref":>8} {"jerk p-p":>10} {"vs ref":>8}',
             f'{"":<28} {"(m/s^2)":>10} {"":>8} {"(m/s^3)":>10} {"":>8}']
    notes = []
    for label, ctx, m in rows:
        why = analysis.comparable((ref[1], ref[2]), (ctx, m))
        mark = '' if m.get('complete', True) else ' INCOMPLETE'
        if why:
            lines.append(f'{label[-28:]:<28} {m["weighted_rms"]:>10.4f} {"n/a":>8} '
                         f'{m["jerk_p2p"]:>10.1f} {"n/a":>8}{mark}')
            notes.append(f'{label}: not compared with {ref[0]}: ' + '; '.join(why))
            continue
        dw = analysis.relative_change(m['weighted_rms'], ref[2]['weighted_rms'])
        dj = analysis.relative_change(m['jerk_p2p'], ref[2]['jerk_p2p'])
        lines.append(f'{label[-28:]:<28} {m["weighted_rms"]:>10.4f} {dw:>+7.1f}% '
                     f'{m["jerk_p2p"]:>10.1f} {dj:>+7.1f}%{mark}')
    lines.append(ref[2]['comfort'])
    return '\n'.join(lines + notes)


def format_compare(table, references, comfort):
    """Return the Table 7/8 layout: strategy, seeds, comfort, change vs each reference, jerk."""
    head = f'{"strategy":<24} {"seeds":>5} {"comfort":>9}'
    for r in references:
        head += f' {"vs " + r + " [95 % CI]":>28}'
    head += f' {"jerk p-p":>9}'
    lines = [head, f'{"":<24} {"":>5} {"(m/s^2)":>9}' + ' ' * (29 * len(references))
             + f' {"(m/s^3)":>9}']
    for e in table:
        line = f'{e["strategy"][:24]:<24} {e["n"]:>5} {e["comfort"]:>9.4f}'
        for r in references:
            ch = e['changes'].get(r)
            if ch is None:
                cell = '' if r == e['strategy'] else 'no common seed'
            else:
                c = ch['weighted_rms']
                cell = analysis.format_change(c['mean_pct'], *c['ci95_pct'])
            line += f' {cell:>28}'
        line += f' {e["jerk_p2p"]:>9.1f}' + ('' if e['complete'] else '  INCOMPLETE')
        lines.append(line)
    lines.append(f"{comfort}, the mean over each row's seeds; changes: mean over the seeds "
                 'of the paired relative change, 95 % Student-t interval over the seeds')
    return '\n'.join(lines)


def _replay(args):
    from damper_control.tools import replay
    if len(args.bags) != 1:
        raise AnalysisError('--replay takes one bag')
    opts = dict(curve_file=args.curve, params_file=args.params_file, mode=args.mode)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always', BagRecoveryWarning)
        if args.out:
            res = replay.write_replay_bag(args.bags[0], args.out, overwrite=args.overwrite,
                                          **opts)
        else:
            res = replay.replay_bag(args.bags[0], **opts)
    doc = res.to_json()
    doc['incomplete'] = _incomplete(caught)
    if args.out:
        doc['out'] = args.out
    if args.json:
        print(json.dumps(doc, indent=2, sort_keys=True))
    else:
        diff = _fmt(doc['max_command_diff'], '.3g')
        print(f'replay of {args.bags[0]} ({doc["mode"]}, dampers {", ".join(doc["dampers"])})\n'
              f'  {replay.OPEN_LOOP_NOTE}\n'
              f'  commands: {doc["commands"]} replayed, {doc["paired"]} paired with the '
              f'recorded ones ({doc["unpaired_recorded"]} recorded and '
              f'{doc["unpaired_replayed"]} replayed unpaired)\n'
              f'  largest difference from the recorded commands: {diff} N s/m\n'
              f'  failsafe entries: {doc["failsafe_entries"]}, samples answered with '
              f'failsafe_c: {doc["failsafe_samples"]}')
        if doc['incomplete']:
            print(f'  INCOMPLETE: {doc["incomplete"]} (replayed as far as it goes)')
        for note in doc['notes']:
            print(f'  note: {note}')
        if args.out:
            print(f'  bag with both command streams: {args.out}')
    return 0


def _recorded_curve(path):
    """Return the curve a bag's run was recorded with (None: not a curve run, unreadable)."""
    from damper_control.core import curves
    custom = BagReader(path).metadata.get('custom_data') or {}
    try:
        law = json.loads(custom.get('damper_control.law', '{}'))
        return curves.load_curve(law['curve_file'])[0] if law.get('mode') == 'curve' else None
    except (ValueError, KeyError, OSError):
        return None


def _sweep_road(label, series):
    """``(label, series, road (n,), band)`` of a simulated sweep run's bag, else None."""
    from damper_control.tools import replay
    from sim_plant.road import build_road
    from sim_plant.scenario import load_scenario_plant
    scn = replay.recorded_scenario(BagReader(label).metadata)
    if scn is None or scn.road != 'sweep':
        return None
    plant, scn = load_scenario_plant(scn)
    road = build_road(scn, plant)[:, 0]
    return label, series, road[:series['accel_t'].size], (scn.sweep_f_start, scn.sweep_f_end)


def _plot(args):
    from damper_control.tools import plots
    plots.require()  # before any work: without matplotlib, say how to install it
    runs = []
    models = {}
    with warnings.catch_warnings():
        warnings.simplefilter('ignore', BagRecoveryWarning)
        for path in args.bags:
            reader = BagReader(path)
            model = (reader.metadata.get('custom_data') or {}).get('damper_control.model')
            models.setdefault(model, path)
            runs.append((path, read_series(reader)))
            analysis.require_series(path, reader, runs[-1][1])  # before any figure
    if len(models) > 1:  # as the table refuses to compare them, no overlay either
        raise AnalysisError('--plot: the bags are of different models ('
                            + ', '.join(f'{m}: {p}' for m, p in models.items())
                            + '); plot each model apart')
    figs = {'accel_jerk': plots.accel_and_jerk(runs), 'weighted_psd': plots.weighted_psd(runs),
            'histograms': plots.histograms(runs)}
    for name, (label, series) in zip(plots.run_names([r[0] for r in runs]), runs):
        figs[f'command_vs_velocity_{name}'] = plots.command_vs_velocity(
            label, series, _recorded_curve(label))
    sweeps = [_sweep_road(label, series) for label, series in runs]
    sweeps = [x for x in sweeps if x is not None]
    if sweeps:
        figs['transmissibility'] = plots.transmissibility(
            [x[:3] for x in sweeps], band=sweeps[0][3])
    if args.history:
        figs['convergence'] = plots.convergence([(h, h) for h in args.history])
    try:
        paths = plots.write_figures(args.plot, figs, overwrite=args.overwrite)
    except FileExistsError as exc:
        raise AnalysisError(f'--plot {args.plot}: {exc}') from None
    print(f'analyze_bag: {len(paths)} figures in {args.plot}', file=sys.stderr)


def _live(args):
    import numpy as np
    from damper_control.bag.cdr import decode_joint_state
    from damper_control.ros.live_replay import live_replay
    from damper_control.tools import replay
    if len(args.bags) != 1:
        raise AnalysisError('--live takes one bag')
    src = args.bags[0]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always', BagRecoveryWarning)
        series = read_series(src)
        # a terminal sees the count move; a log gets nothing until the summary
        tty = sys.stderr.isatty()
        answers, sent, missed = live_replay(
            src, pace=args.pace, progress=None if not tty else lambda k: print(
                f'\ranalyze_bag: {k} samples sent', end='', file=sys.stderr))
    names = series['names']
    stamps = np.array([t for t, _ in answers], dtype=np.int64)
    rows = []
    for _, data in answers:
        msg = decode_joint_state(data)
        order = [msg.names.index(n) for n in names] if msg.names != names else None
        rows.append(msg.effort if order is None else msg.effort[order])
    cmds = np.array(rows).reshape(len(rows), len(names))
    diff, paired, un_rec, un_live = replay.compare_commands(
        series['cmd_stamp_ns'], series['command'], stamps, cmds)
    if args.out:
        replay.write_bag_with_commands(src, args.out, stamps, [d for _, d in answers],
                                       overwrite=args.overwrite,
                                       note=json.dumps({'source': src, 'live': args.pace}))
    doc = {'max_command_diff': None if math.isnan(diff) else diff, 'commands': len(answers),
           'failsafe_entries': None, 'samples_sent': sent, 'unanswered': missed,
           'paired': paired, 'unpaired_recorded': un_rec, 'unpaired_replayed': un_live,
           'pace': args.pace, 'out': args.out, 'incomplete': _incomplete(caught)}
    if tty:
        print('', file=sys.stderr)
    if args.json:
        print(json.dumps(doc, indent=2, sort_keys=True))
    else:
        print(f'live replay of {src} ({args.pace}): {sent} samples sent, {len(answers)} '
              f'commands received, {missed} unanswered; {paired} paired with the recorded '
              f'ones; largest difference {_fmt(doc["max_command_diff"], ".3g")} N s/m')
        if doc['incomplete']:
            print(f'  INCOMPLETE: {doc["incomplete"]} (sent as far as it goes)')
    return 0


def _incomplete(caught):
    """Return the text of the BagRecoveryWarnings caught ('' for a whole bag)."""
    texts = []
    for w in caught:
        if issubclass(w.category, BagRecoveryWarning) and str(w.message) not in texts:
            texts.append(str(w.message))
    return '; '.join(texts)


def _resimulate(args):
    from damper_control.tools.run_bag import write_run_bag
    from damper_control.tools import replay
    if len(args.bags) != 1:
        raise AnalysisError('--resimulate takes one bag')
    ctx, before = analysis.bag_metrics(args.bags[0], args.discard)
    scn, run = replay.resimulate(args.bags[0], curve_file=args.curve, mode=args.mode)
    if args.out:
        write_run_bag(args.out, run, overwrite=args.overwrite)
        after = analysis.bag_metrics(args.out, args.discard)[1]
    else:  # the same path as any bag: write it, analyse it, drop it
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            after = analysis.bag_metrics(write_run_bag(f'{tmp}/run', run), args.discard)[1]
    keys = ('model', 'strategy', 'curve', 'road', 'road_grade', 'seed', 'speed_kmh', 'duration')
    cut = not before.get('complete', True)
    # A cut recording against the whole run: no change to report (different lengths).
    doc = {'scenario': {k: getattr(scn, k) for k in keys},
           'recorded': before, 'resimulated': after, 'recorded_complete': not cut,
           'change_pct': {k: None if cut else analysis.relative_change(after[k], before[k])
                          for k in ('weighted_rms', 'jerk_p2p')}}
    if args.json:
        print(json.dumps(doc, indent=2, sort_keys=True, default=str))
    else:
        print(f'closed loop again: {scn.model}, {scn.strategy}, road {scn.road} '
              f'{scn.road_grade}, seed {scn.seed}, {scn.speed_kmh} km/h, {scn.duration} s')
        print(format_table([('recorded', ctx, before), ('resimulated', ctx, after)]))
        if cut:
            print(f'INCOMPLETE: the recording is cut ({"; ".join(before["warnings"])}); the '
                  'resimulation runs the whole scenario, so its changes compare a cut run '
                  'with a whole one and are not a result')
    return 0


def _analyse(args):
    if args.plot:
        _plot(args)
    rows = [(p, *analysis.bag_metrics(p, args.discard)) for p in args.bags]
    refs = [(p, *analysis.bag_metrics(p, args.discard)) for p in args.ref]
    for label, _, m in rows + refs:
        for w in m['warnings']:
            print(f'analyze_bag: {label}: warning: {w} (analysed as far as it goes)',
                  file=sys.stderr)
    if args.compare:
        table, references, problems = analysis.compare_groups(rows, refs)
        for p in problems:
            print(f'analyze_bag: not compared: {p}', file=sys.stderr)
        if args.json:
            print(json.dumps({'metric': rows[0][2]['metric'], 'comfort': rows[0][2]['comfort'],
                              'discard_s': rows[0][2]['discard_s'], 'references': references,
                              'groups': table, 'not_compared': problems}, indent=2,
                             sort_keys=True, default=str))
        else:
            print(format_compare(table, references, rows[0][2]['comfort']))
        return 0
    if args.json:
        docs = {p: dict(m, context=ctx) for p, ctx, m in rows}
        print(json.dumps(docs[rows[0][0]] if len(rows) == 1 else docs, indent=2,
                         sort_keys=True))
    else:
        print(format_metrics(*rows[0]) if len(rows) == 1 else format_table(rows))
        for path, _, m in rows:
            if 'segments' in m:
                print(f'\nsegments of {path}:')
                for s in m['segments']:
                    print(f'  {s["t_start"]:6.1f}-{s["t_end"]:6.1f} s  class {s["grade"]} '
                          f'{s["speed_kmh"]:5.1f} km/h  Wk RMS {s.get("wk_rms", float("nan")):.4f}'
                          f' m/s^2  travel RMS {1000 * s.get("travel_rms", float("nan")):.1f} mm')
    return 0


def main(argv=None):
    """Console entry point; returns the exit code (0 done, 1 failed, 2 bad arguments)."""
    return errors.run_tool('analyze_bag', _main, argv, known=(PlotsUnavailable,))


# Options that act only in some modes: (option, dest, what it needs, holds).
ONLY_WITH = (
    ('--pace', 'pace', '--live', lambda a: a.live),
    ('--history', 'history', '--plot', lambda a: a.plot),
    ('--ref', 'ref', '--compare', lambda a: a.compare),
    ('--overwrite', 'overwrite', '--out, --recover or --plot',
     lambda a: a.out or a.recover or a.plot),
    ('--discard', 'discard', 'an analysis or --resimulate (not --replay or --live)',
     lambda a: not (a.replay or a.live)),
    ('--compare', 'compare', 'an analysis (not --replay, --resimulate or --live)',
     lambda a: not (a.replay or a.resimulate or a.live)),
    ('--plot', 'plot', 'an analysis (not --replay, --resimulate or --live)',
     lambda a: not (a.replay or a.resimulate or a.live)),
)


def check_args(args):
    """Refuse, before any work, what would do nothing and outputs that meet an input."""
    for flag, dest, needs, acts in ONLY_WITH:
        if getattr(args, dest) not in (None, False, []) and not acts(args):
            raise errors.UsageError(f'{flag}: only used with {needs}; it would do nothing '
                                    'here')
    check_apart([('--recover', args.recover), ('--out', args.out), ('--plot', args.plot)],
                [('bag', b) for b in args.bags] + [('--ref', r) for r in args.ref]
                + [('--curve', args.curve), ('--params-file', args.params_file)]
                + [('--history', h) for h in args.history])
    for flag, place in (('--recover', args.recover), ('--out', args.out)):
        if place is not None:
            check_out(place, args.overwrite, option=flag)
    # args.discard stays None unless given: the comfort convention of each bag's model.
    if args.pace is None:
        args.pace = 'answered'


def _main(argv):
    parser = build_parser()
    args = parser.parse_args(argv)
    replay_opts = [o for o in ('curve', 'params_file', 'mode', 'out') if getattr(args, o)]
    if args.replay + args.resimulate + args.live > 1:
        parser.error('--replay, --resimulate, --live: choose one')
    if args.live and (args.curve or args.params_file or args.mode):
        parser.error('--live replays through the running controller: set its curve and '
                     'mode on the node, not here')
    if args.resimulate and args.params_file:
        parser.error('--params-file needs --replay (--resimulate takes --curve or --mode)')
    if replay_opts and not (args.replay or args.resimulate or args.live):
        parser.error(f'--{replay_opts[0].replace("_", "-")} needs --replay')
    check_args(args)
    if not args.recover:
        return _dispatch(args)
    if len(args.bags) != 1:
        parser.error('--recover takes one bag')
    n = recover_bag(args.bags[0], args.recover, overwrite=args.overwrite)  # failed: exit 1
    print(f'analyze_bag: recovery: recovered {n} messages into {args.recover}',
          file=sys.stderr)
    args.bags = [args.recover]
    try:
        return _dispatch(args)
    except Exception as exc:  # noqa: B902 - whatever the analysis finds, the recovery holds
        # The recovery succeeded: its outcome is the exit code; the analysis' is reported.
        what = '' if isinstance(exc, errors.KNOWN_ERRORS) else f'{type(exc).__name__}: '
        print(f'analyze_bag: analysis of {args.recover} failed: {what}{exc}', file=sys.stderr)
        print(f'analyze_bag: the recovery into {args.recover} succeeded', file=sys.stderr)
        return 0


def _dispatch(args):
    if args.resimulate:
        return _resimulate(args)
    if args.live:
        return _live(args)
    return _replay(args) if args.replay else _analyse(args)


if __name__ == '__main__':
    sys.exit(main())
