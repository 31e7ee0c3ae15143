"""analyze_bag: metrics of recorded runs, and comparisons between them.

``analyze_bag DIR --json`` prints one bag's metrics as JSON; with several bags it prints a
table with each run's change against the first (the reference), as the paper's Table 8.
"""

import argparse
import json
import sys

from damper_control.tools import analysis
from damper_control.bag import BagReader, read_series, recover_bag


def bag_metrics(path, discard_s=0.0):
    """Metrics of one bag directory (uses the command limits stored in its metadata)."""
    limits = None
    meta = BagReader(path).metadata
    custom = meta.get('custom_data') or {}
    if 'damper_control.c_limits' in custom:
        limits = tuple(json.loads(custom['damper_control.c_limits']))
    series = read_series(path)
    out = analysis.series_metrics(series, discard_s, limits)
    route = json.loads(custom.get('damper_control.scenario', '{}')).get('route')
    if route:
        # A route bag: metrics per segment, from the route file the run named.
        from sim_plant.road import load_route
        out['segments'] = analysis.segment_metrics(series, load_route(route), discard_s)
    return out


def build_parser():
    p = argparse.ArgumentParser(prog='analyze_bag', description=__doc__.splitlines()[0])
    p.add_argument('bags', nargs='+', help='bag directories (the first is the reference)')
    p.add_argument('--json', action='store_true', help='print JSON')
    p.add_argument('--recover', metavar='OUT',
                   help='rewrite the (unfinalized) bag whole into OUT, then analyse OUT')
    p.add_argument('--discard', type=float, default=0.0,
                   help='seconds dropped at the start before weighting (default 0)')
    return p


def format_table(rows):
    """Text table of runs: ``[(label, metrics)] -> str`` with changes vs the first row."""
    ref = rows[0][1]
    lines = [f'{"run":<28} {"weighted RMS":>13} {"vs ref":>8} {"jerk p-p":>10} {"vs ref":>8}',
             f'{"":<28} {"(m/s^2)":>13} {"":>8} {"(m/s^3)":>10} {"":>8}']
    for label, m in rows:
        dw = analysis.relative_change(m['weighted_rms'], ref['weighted_rms'])
        dj = analysis.relative_change(m['jerk_p2p'], ref['jerk_p2p'])
        lines.append(f'{label[-28:]:<28} {m["weighted_rms"]:>13.4f} {dw:>+7.1f}% '
                     f'{m["jerk_p2p"]:>10.1f} {dj:>+7.1f}%')
    return '\n'.join(lines)


def main(argv=None):
    args = build_parser().parse_args(argv)
    if args.recover:
        if len(args.bags) != 1:
            print('analyze_bag: --recover takes one bag', file=sys.stderr)
            return 2
        try:
            n = recover_bag(args.bags[0], args.recover)
        except (OSError, ValueError) as exc:
            print(f'analyze_bag: {args.bags[0]}: {exc}', file=sys.stderr)
            return 1
        print(f'analyze_bag: recovered {n} messages into {args.recover}', file=sys.stderr)
        args.bags = [args.recover]
    rows = []
    for path in args.bags:
        try:
            rows.append((path, bag_metrics(path, args.discard)))
        except (OSError, ValueError, KeyError) as exc:
            print(f'analyze_bag: {path}: {exc}', file=sys.stderr)
            return 1
    if args.json:
        doc = rows[0][1] if len(rows) == 1 else {p: m for p, m in rows}
        print(json.dumps(doc, indent=2, sort_keys=True))
    else:
        print(format_table(rows))
        for path, m in rows:
            if 'segments' in m:
                print(f'\nsegments of {path}:')
                for s in m['segments']:
                    print(f'  {s["t_start"]:6.1f}-{s["t_end"]:6.1f} s  class {s["grade"]} '
                          f'{s["speed_kmh"]:5.1f} km/h  Wk RMS {s.get("wk_rms", float("nan")):.4f}'
                          f' m/s^2  travel RMS {1000 * s.get("travel_rms", float("nan")):.1f} mm')
    return 0


if __name__ == '__main__':
    sys.exit(main())
