"""run_scenario: run one closed-loop scenario, record it as a rosbag2 bag, print its metrics.

``--transport inproc`` simulates in this process; ``--transport ros`` runs plant, controller
and recorder as separate ROS 2 processes over DDS.
"""

import argparse
import json
import os
import sys
import time

from damper_control.tools import analysis, drive
from damper_control.bag import read_series, topics
from damper_control.tools.scenario import (load_scenario_plant, run_inproc, Scenario, STRATEGIES,
                                           strategy_law)
from sim_plant.models import MODELS


def build_parser():
    p = argparse.ArgumentParser(prog='run_scenario', description=__doc__.splitlines()[0])
    p.add_argument('--model', default='quarter_car', choices=list(MODELS))
    p.add_argument('--strategy', default='curve', choices=STRATEGIES)
    p.add_argument('--passive-c', type=float, help='N s/m, for --strategy passive')
    p.add_argument('--curve', help="curve parameter file (default: the model's class D curve)")
    p.add_argument('--road', default='iso', choices=['iso', 'sweep'])
    p.add_argument('--road-grade', default='D', help='ISO 8608 class A..H')
    p.add_argument('--speed-kmh', type=float, default=50.0)
    p.add_argument('--duration', type=float, default=50.0, help='s')
    p.add_argument('--route', help='route file (config/routes/*.yaml): segments of road class '
                   'and speed; sets the road, speed and duration')
    p.add_argument('--seed', type=int, default=1)
    p.add_argument('--dt', type=float, help='s (default: the model config, 0.001)')
    p.add_argument('--sweep-amplitude', type=float, default=0.01, help='m')
    p.add_argument('--sweep-f-start', type=float, default=0.5, help='Hz')
    p.add_argument('--sweep-f-end', type=float, default=20.0, help='Hz')
    p.add_argument('--set', action='append', default=[], metavar='SECTION.NAME=VALUE',
                   help='override a plant parameter of config/<model>.yaml, e.g. '
                   'quarter_car.actuator_time_constant=0.01 (repeatable)')
    p.add_argument('--transport', default='ros', choices=['inproc', 'ros'],
                   help='ros: plant, controller and recorder as ROS 2 processes over DDS '
                   '(default); inproc: one process, same step, same bag')
    p.add_argument('--pace', default='lockstep', choices=['lockstep', 'realtime'],
                   help='--transport ros only')
    p.add_argument('--out', required=True, help='bag directory to create')
    p.add_argument('--overwrite', action='store_true', help='replace an existing bag')
    p.add_argument('--json', action='store_true', help='print metrics as JSON')
    return p


def _overrides(items):
    out = []
    for item in items:
        key, sep, value = item.partition('=')
        if not sep:
            raise ValueError(f'--set {item!r}: expected SECTION.NAME=VALUE')
        try:
            out.append((key.strip(), float(value)))
        except ValueError:
            raise ValueError(f'--set {item!r}: {value!r} is not a number') from None
    return tuple(out)


def scenario_from_args(args):
    return Scenario(plant_overrides=_overrides(args.set), model=args.model,
                    strategy=args.strategy, passive_c=args.passive_c,
                    curve=args.curve, road=args.road, road_grade=args.road_grade,
                    speed_kmh=args.speed_kmh, duration=args.duration, seed=args.seed,
                    dt=args.dt, sweep_amplitude=args.sweep_amplitude,
                    sweep_f_start=args.sweep_f_start, sweep_f_end=args.sweep_f_end,
                    route=args.route)


def check_out(path, overwrite):
    """Refuse, before any work, an output that exists or cannot be created."""
    if os.path.exists(path) and not overwrite:
        raise ValueError(f'--out {path}: exists (use --overwrite to replace it)')
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent) or not os.access(parent, os.W_OK):
        raise ValueError(f'--out {path}: parent directory {parent} is missing or not writable')


def run(scn, out, *, transport='inproc', pace='lockstep', overwrite=False, progress=None):
    """Run a scenario and record it: ``-> (metrics dict, run info dict)``."""
    info = {'transport': transport, 'bag': os.path.abspath(out)}
    if transport == 'inproc':
        from damper_control.bag.run_bag import write_run_bag
        if drive.is_scheduled(scn):
            result, trace = drive.run_scheduled(scn)
            info['road_switches'] = trace.switches
        else:
            result = run_inproc(scn)
        write_run_bag(out, result, overwrite=overwrite)
        limits = (result.plant.c_min, result.plant.c_max)
        info['law'] = result.description
    else:
        from damper_control.ros.transport import run_ros, summary_line
        summary = run_ros(scn, out, pace=pace, progress=progress, overwrite=overwrite)
        if progress is not None and hasattr(progress, 'done'):
            progress.done()
        recorded = summary.get('recorded', {})
        lost = {t: summary['samples'] - recorded.get(t, 0) for t in (
            topics.TOPIC_RIDE_HEIGHT, topics.TOPIC_DAMPING_CMD, topics.TOPIC_BODY_ACCEL)}
        if pace == 'lockstep' and any(v > 0 for v in lost.values()):
            raise RuntimeError(f'the recorder lost messages of a lockstep run: {lost} '
                               f'(bag {out})')
        info.update({k: v for k, v in summary.items()
                     if k in ('samples', 'commands', 'timeouts', 'late', 'missed',
                              'overruns', 'wall_time', 'domain_id', 'pace')})
        info['summary'] = summary_line(summary)
        limits = summary.get('c_limits')
    series = read_series(out)
    return analysis.series_metrics(series, c_limits=limits), info


class ProgressLine:
    """A throttled one-line progress report on stderr for ROS runs: ``progress(k, n)``."""

    def __init__(self, label, stream=None):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.t0 = time.monotonic()

    def __call__(self, k, n):
        elapsed = time.monotonic() - self.t0
        rate = k / elapsed if elapsed > 0 else 0.0
        left = (n - k) / rate if rate > 0 else float('nan')
        self.stream.write(f'\r{self.label}: {k}/{n} samples ({100.0 * k / max(n, 1):.0f} %), '
                          f'{rate:.0f} samples/s, {left:.0f} s left ')
        self.stream.flush()

    def done(self):
        self.stream.write('\n')
        self.stream.flush()


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        scn = scenario_from_args(args)
        check_out(args.out, args.overwrite)
        # Build plant and law now: a bad override or curve file fails before any work.
        plant, filled = load_scenario_plant(scn)
        if drive.is_scheduled(filled):
            drive.load_schedule(filled, plant)
            if args.transport != 'inproc':
                raise ValueError(f'{scn.curve}: a curve set runs with --transport inproc '
                                 '(the controller node does not schedule curve sets yet)')
        else:
            strategy_law(filled, plant)
    except (ValueError, OSError) as exc:
        print(f'run_scenario: error: {exc}', file=sys.stderr)
        return 2
    try:
        result, info = run(scn, args.out, transport=args.transport, pace=args.pace,
                           overwrite=args.overwrite, progress=ProgressLine(scn.strategy))
    except (ValueError, FileNotFoundError, FloatingPointError, RuntimeError) as exc:
        print(f'run_scenario: error: {exc}', file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print('run_scenario: interrupted', file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps({'metrics': result, 'run': info}, indent=2, sort_keys=True))
    else:
        if 'summary' in info:
            print(info['summary'])  # the DDS run's counts: timeouts, late, missed, overruns
        print(f'{scn.strategy}: weighted RMS {result["weighted_rms"]:.4f} m/s^2, '
              f'jerk p-p {result["jerk_p2p"]:.1f} m/s^3, {result["samples"]} samples, '
              f'bag {info["bag"]}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
