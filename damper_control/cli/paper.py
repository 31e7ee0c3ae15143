"""paper: the paper's strategies on both models, written up as runs/paper/report.md.

``python -m damper_control.cli.paper [--out runs/paper] [--seeds 101-110] [--duration 50]``
(``make paper``). Runs inproc (about 10 minutes for the 110 runs on one core), reuses the
bags already in ``OUT/bags`` that were made by the same inputs and code (each keyed by
them), then writes the tables, figures and report. Exit codes: 0 done, 1 failed, 2 usage.
"""

import argparse
import os
import sys

from damper_control.cli import errors
from damper_control.cli.places import check_apart
from damper_control.tools import report

PROG = 'paper'


def build_parser():
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    p.add_argument('--out', default='runs/paper', help='output directory (default runs/paper)')
    p.add_argument('--seeds', default='101-110', help='fresh road seeds A-B (default 101-110)')
    p.add_argument('--duration', type=float, default=50.0, help='s per run (default 50)')
    p.add_argument('--models', default='quarter_car,truck',
                   help=f'comma-separated, of {", ".join(report.MODELS)} (default both)')
    return errors.add_debug_option(p)


def prepare(args):
    """Check every option and the output place before any run: ``-> (seeds, models)``."""
    try:
        lo, hi = (int(x) for x in args.seeds.split('-'))
        seeds = tuple(range(lo, hi + 1))
    except ValueError:
        seeds = ()
    if not seeds or lo < 0 or len(seeds) > 1000:
        raise errors.UsageError(f'--seeds {args.seeds!r}: expected A-B with 0 <= A <= B, at '
                                'most 1000 seeds')
    if not 0 < args.duration <= 3600:
        raise errors.UsageError(f'--duration {args.duration:g}: expected a value in '
                                '(0, 3600] s')
    models = tuple(m for m in args.models.split(',') if m)
    bad = [m for m in models if m not in report.MODELS]
    if bad or not models or len(set(models)) != len(models):
        raise errors.UsageError(f'--models {args.models!r}: expected distinct names of '
                                f'{list(report.MODELS)}')
    if not args.out:
        raise errors.UsageError('--out: expected a directory name, got an empty string')
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        raise errors.UsageError(f'--out {args.out}: exists and is not a directory')
    check_apart([('--out', args.out)],
                [('input', p) for m in models for p in report.input_files(m)])
    return seeds, models


def main(argv=None):
    """Console entry point; returns the exit code (0 done, 1 failed, 2 bad arguments)."""
    return errors.run_tool(PROG, _main, argv, known=(RuntimeError,))


def _main(argv):
    args = build_parser().parse_args(argv)
    seeds, models = prepare(args)
    path = report.paper_report(args.out, seeds=seeds, duration=args.duration, models=models,
                               progress=lambda s: print(f'{PROG}: running {s}',
                                                        file=sys.stderr))
    print(f'{PROG}: wrote {path}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
