"""paper: the paper's strategies on both models, written up as runs/paper/report.md.

``python -m damper_control.cli.paper [--out runs/paper] [--seeds 101-110] [--duration 50]``
(``make paper``). Runs inproc (about 10 minutes for the 110 runs on one core), reuses the
bags already in ``OUT/bags``, then writes the tables, figures and report.
"""

import argparse
import sys

from damper_control.tools import report


def main(argv=None):
    p = argparse.ArgumentParser(prog='paper', description=__doc__.splitlines()[0])
    p.add_argument('--out', default='runs/paper', help='output directory (default runs/paper)')
    p.add_argument('--seeds', default='101-110', help='fresh road seeds A-B (default 101-110)')
    p.add_argument('--duration', type=float, default=50.0, help='s per run (default 50)')
    p.add_argument('--models', default='quarter_car,truck')
    args = p.parse_args(argv)
    try:
        lo, hi = (int(x) for x in args.seeds.split('-'))
        seeds = tuple(range(lo, hi + 1))
        if not seeds or not 0 < args.duration <= 3600:
            raise ValueError
    except ValueError:
        p.error('--seeds A-B with A <= B, --duration in (0, 3600] s')
    models = tuple(m for m in args.models.split(',') if m)
    bad = [m for m in models if m not in report.MODELS]
    if bad:
        p.error(f'--models: unknown {bad}; choose from {list(report.MODELS)}')
    try:
        path = report.paper_report(args.out, seeds=seeds, duration=args.duration,
                                   models=models,
                                   progress=lambda s: print(f'paper: running {s}',
                                                            file=sys.stderr))
    except (OSError, ValueError) as exc:
        print(f'paper: {exc}', file=sys.stderr)
        return 1
    print(f'paper: wrote {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
