"""damper_demo: the paper's comparison on its operating point (class D, 50 km/h, 50 s).

Runs passive c_min, passive c_max, skyhook, ADD and the curve controller on the quarter car
(default) or the truck (``--model truck``, the paper's Table 8), keeps each bag under
runs/demo/ (runs/demo_truck/), and prints the comfort figure (weighted RMS; for the truck
the cabin's overall vibration total value) and jerk peak to peak with the changes against
c_min and c_max, as the paper's Table 8 does.
"""

import argparse
import os
import sys
import time

from damper_control.cli import errors
from damper_control.cli.places import check_apart
from damper_control.cli.run_scenario import (check_out, model_of, parse_overrides,
                                             ProgressLine, run, scenario_inputs)
from damper_control.tools import analysis
from sim_plant.models import MODELS
from sim_plant.scenario import load_scenario_plant, Scenario, ScenarioError, strategy_law

PROG = 'damper_demo'

STRATEGIES = ('passive_min', 'passive_max', 'skyhook', 'add', 'curve')
LABELS = {'passive_min': 'passive c_min', 'passive_max': 'passive c_max',
          'skyhook': 'skyhook (SH)', 'add': 'ADD', 'curve': 'nonlinear curve'}


def build_parser():
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    p.add_argument('--model', choices=list(MODELS),
                   help="default: the --plant-config file's model, else quarter_car")
    p.add_argument('--plant-config', metavar='FILE',
                   help='plant parameter file in place of config/<model>.yaml, e.g. '
                   'config/quarter_car_vehicle.yaml (a real damper and sensors)')
    p.add_argument('--set', action='append', default=[], metavar='SECTION.NAME=VALUE',
                   help='override a plant parameter (repeatable)')
    p.add_argument('--allow-implausible', action='store_true',
                   help='run plant values outside what vehicles have (warned)')
    p.add_argument('--out', help='directory for the bags (default runs/demo, or '
                   'runs/demo_<model> for another model)')
    p.add_argument('--overwrite', action='store_true',
                   help='replace the bags of an earlier demo in --out')
    p.add_argument('--transport', default='ros', choices=['inproc', 'ros'],
                   help='ros (default): plant, controller, recorder over DDS in lockstep')
    p.add_argument('--duration', type=float, default=50.0)
    p.add_argument('--seed', type=int, default=1)
    p.add_argument('--road-grade', default='D')
    p.add_argument('--speed-kmh', type=float, default=50.0)
    return errors.add_debug_option(p)


def main(argv=None):
    """Console entry point; returns the exit code (0 done, 1 failed, 2 bad arguments)."""
    return errors.run_tool(PROG, _main, argv, usage=(ScenarioError,), known=(RuntimeError,))


def prepare(args):
    """Check every argument, the bags' places and the laws before any work.

    Returns ``[(strategy, Scenario)]`` and the notes to print (a placeholder curve).
    """
    runs = [(strategy, Scenario(model=args.model, strategy=strategy, road_grade=args.road_grade,
                                speed_kmh=args.speed_kmh, duration=args.duration,
                                seed=args.seed, plant_config=args.plant_config,
                                plant_overrides=parse_overrides(args.set),
                                allow_implausible=args.allow_implausible or None))
            for strategy in STRATEGIES]
    if not args.out or not os.path.isdir(args.out):
        check_out(args.out, overwrite=False)
    for strategy, _ in runs:
        # Its own bags only, and only with --overwrite (make demo passes it).
        check_out(os.path.join(args.out, strategy), overwrite=args.overwrite)
    notes = []
    for strategy, scn in runs:
        plant, filled = load_scenario_plant(scn)
        check_apart([('--out', args.out)], scenario_inputs(filled))
        desc = strategy_law(filled, plant)[2]
        if desc.get('curve_placeholder'):
            notes.append(f'curve: {desc["curve_file"]} is a PLACEHOLDER, not optimized')
    return runs, notes


def _main(argv):
    args = build_parser().parse_args(argv)
    args.model = model_of(args)
    if args.out is None:
        args.out = 'runs/demo' if args.model == 'quarter_car' else f'runs/demo_{args.model}'
    runs, notes = prepare(args)
    os.makedirs(args.out, exist_ok=True)
    rows = []
    for strategy, scn in runs:
        out = os.path.join(args.out, strategy)
        t0 = time.perf_counter()
        label = f'[{len(rows) + 1}/{len(STRATEGIES)}] {LABELS[strategy]}'
        progress = ProgressLine(label) if args.transport == 'ros' else None
        if progress is None:
            print(f'{label} ...', end='', file=sys.stderr, flush=True)
        m, _ = run(scn, out, transport=args.transport, overwrite=args.overwrite,
                   progress=progress)
        print(f'{label} done in {time.perf_counter() - t0:.1f} s' if progress else
              f' done in {time.perf_counter() - t0:.1f} s',
              file=sys.stderr)
        rows.append((strategy, m))
    ref_min, ref_max = rows[0][1], rows[1][1]
    print(f'\n{args.model}, class {args.road_grade} road, {args.speed_kmh:g} km/h, '
          f'{args.duration:g} s, seed {args.seed}, transport {args.transport}; bags in '
          f'{args.out}/')
    if args.plant_config:
        print(f'plant configuration {args.plant_config}')
    print(f'{"strategy":<17}{"weighted RMS":>13}{"vs c_min":>10}{"vs c_max":>10}'
          f'{"jerk p-p":>10}{"vs c_min":>10}{"vs c_max":>10}')
    print(f'{"":<17}{"(m/s^2)":>13}{"":>10}{"":>10}{"(m/s^3)":>10}')
    for strategy, m in rows:
        cells = [f'{LABELS[strategy]:<17}', f'{m["weighted_rms"]:>13.4f}']
        for key in ('weighted_rms', 'jerk_p2p'):
            if key == 'jerk_p2p':
                cells.append(f'{m["jerk_p2p"]:>10.1f}')
            for ref in (ref_min, ref_max):
                cells.append(f'{analysis.relative_change(m[key], ref[key]):>+9.1f}%')
        print(''.join(cells))
    if any('we_roll_rms' in m for _, m in rows):
        print('weighted RMS here: the overall vibration total value of the body (ISO 2631-1: '
              'Wk heave, We roll and pitch, k = 0.63 and 0.4)')
    print(f'({rows[0][1]["comfort"]})')
    for note in notes:
        print(f'note: {note}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
