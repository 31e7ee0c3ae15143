"""The road estimate on roads between class centres, per window length: bias, scatter, class.

issue 24 found the class right in 99.4 % of 4 s windows at class centres but in 75 % at
0.8 x and 1.2 x a class boundary and about 85 % on roads spread evenly over a class. This
bench measures both kinds of road for each model, in closed loop with the curve set's
blend at the road's true class coordinate q (what the oracle runs; the shipped set of the
model), on fresh roads (seeds 13000 + ..., never used to choose a setting):

- ``uniform``: q drawn uniformly over [0.5, 4.5) (B-E, spread evenly over each class);
- ``boundary``: q at 0.8 x and 1.2 x each of the B/C, C/D and D/E boundaries in Gq.

A road of any q is a class road scaled in height (the plants are linear in the road). Each
road runs ``--duration`` s at 30, 50 or 90 km/h in turn; the window estimate of
config/controller.yaml's ``road_schedule``
(:func:`~damper_control.core.road_estimate.estimate_series`, the node's arithmetic) is
formed for each window length of ``--windows`` and read at the ends of non-overlapping
windows after a warm-up of two windows. Printed per
model and window length: the bias (mean of log4 Gq_hat / Gq over the windows, with the 95 %
t interval over the roads' means), the scatter per window (standard deviation, class), and
the share of windows whose band (no hysteresis) is the road's class.

Usage: ``python bench/bench_road_windows.py [--roads 24] [--duration 40] [--windows 1 2 4 8]
[--save FILE]``; ``--report FILE`` prints a saved measurement.
"""

import argparse
import dataclasses
import math
import os
import time

import numpy as np
from scipy import stats

from damper_control.core import laws
from damper_control.core import road_estimate as re
from damper_control.core.curve_set import load_curve_set
from damper_control.core.paths import config_path
from damper_control.core.road_schedule import schedule_params
from sim_plant.models import MODELS
from sim_plant.road import build_road
from sim_plant.scenario import load_scenario_plant, Scenario
from sim_plant.simulate import simulate_batch

from bench_road_goals import check_save, saved_run  # noqa: I100 (bench/, next to this script)

LETTERS = 'ABCDEFGH'
SPEEDS = (30.0, 50.0, 90.0)
SEED0 = 13000


def boundary_coordinates():
    """Return the class coordinates at 0.8 x and 1.2 x the B/C, C/D, D/E boundaries."""
    return [k + 0.5 + math.log(f, 4.0) for k in (1, 2, 3) for f in (0.8, 1.2)]


def model_context(model):
    """Return ``(curve set, response table)`` of a model: built once, used for every road."""
    plant, _ = load_scenario_plant(Scenario(model=model))
    return (load_curve_set(str(config_path('curves', f'{model}_set.yaml'))),
            re.response_table(plant))


def road_errors(model, q, speed, seed, duration, lengths, params, context):
    """Window errors log4(Gq_hat / Gq) per window length: ``-> {length: (n_windows,)}``.

    The closed loop runs the model's curve set blended at q and this speed, on a class road
    of the nearest class scaled to q; context is :func:`model_context` of the model.
    """
    cset, table = context
    k = min(max(int(math.floor(q + 0.5)), 0), 7)
    scn = Scenario(model=model, road_grade=LETTERS[k], speed_kmh=speed, duration=duration,
                   seed=seed)
    plant, filled = load_scenario_plant(scn)
    packed = cset.blended_packed(cset.class_weights(q, speed))
    z = build_road(filled, plant) * 2.0 ** (q - k)
    res = simulate_batch(plant, filled.dt, z, laws.CURVE, packed[None, :])
    n = res.t.size
    gq = re.GQ_A * 4.0 ** q
    out = {}
    for length in lengths:
        p = dataclasses.replace(params, window_s=length,
                                rise_window_s=min(params.rise_window_s, length))
        est = re.estimate_series(table, filled.dt, p, res.deflection[0], res.v_d[0],
                                 res.command[0], np.full(n, filled.speed))
        nb = int(round(length / params.block_s))
        picked = est[3 * nb - 1::nb]
        out[length] = np.log(picked[np.isfinite(picked)] / gq) / math.log(4.0)
    return out


def measure(model, kind, qs, args, params, context):
    """Print the table of one model and kind of road; qs the roads' class coordinates."""
    t0 = time.monotonic()
    errs = {length: [] for length in args.windows}
    classes = []
    for i, q in enumerate(qs):
        e = road_errors(model, q, SPEEDS[i % len(SPEEDS)], args.seed0 + 100 * (kind == 'boundary')
                        + i, args.duration, args.windows, params, context)
        for length in args.windows:
            errs[length].append(e[length])
        classes.append(int(math.floor(q + 0.5)))
    print(f'\n### {model}: {kind} roads ({len(qs)} roads of {args.duration:g} s at '
          f'{", ".join(f"{s:g}" for s in SPEEDS)} km/h in turn; the set blended at the true q)\n')
    print('| window | bias (class) | 95 % interval | scatter per window (class) | right class '
          '| windows |')
    print('|---|---|---|---|---|---|')
    for length in args.windows:
        per_road = np.array([x.mean() for x in errs[length]])
        half = stats.t.ppf(0.975, per_road.size - 1) * per_road.std(ddof=1) / math.sqrt(
            per_road.size)
        allv = np.concatenate(errs[length])
        right = np.concatenate([np.floor(q + e + 0.5) == c for q, e, c in
                                zip(qs, errs[length], classes)])
        print(f'| {length:g} s | {allv.mean():+.3f} | [{per_road.mean() - half:+.3f}, '
              f'{per_road.mean() + half:+.3f}] | {allv.std():.3f} | '
              f'{100 * right.mean():.1f} % | {allv.size} |')
    print(f'({model} {kind}: {time.monotonic() - t0:.0f} s)', flush=True)


def _run(args):
    params = schedule_params()
    print(f'road estimate between class centres, per window length; seeds from {args.seed0}; '
          f'road_schedule {dataclasses.asdict(params)}; load {os.getloadavg()[0]:.1f}')
    for model in args.models.split(','):
        rng = np.random.default_rng([args.seed0, len(model)])
        context = model_context(model)
        measure(model, 'uniform', list(rng.uniform(0.5, 4.5, size=args.roads)), args, params,
                context)
        qs = [q for q in boundary_coordinates() for _ in range(max(1, args.roads // 6))]
        measure(model, 'boundary', qs, args, params, context)


def main(argv=None):
    """Measure (``--save`` also writes the output) or print a saved measurement."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--models', default='quarter_car,truck')
    ap.add_argument('--roads', type=int, default=24)
    ap.add_argument('--duration', type=float, default=40.0, help='s per road')
    ap.add_argument('--windows', type=float, nargs='+', default=[1.0, 2.0, 4.0, 8.0],
                    help='window lengths (s)')
    ap.add_argument('--seed0', type=int, default=SEED0)
    ap.add_argument('--save', default=None, help='also write what it prints to FILE')
    ap.add_argument('--report', default=None, help='print a saved measurement (--save)')
    args = ap.parse_args(argv)
    if args.report:
        if not os.path.isfile(args.report):
            ap.error(f'--report {args.report}: no such file')
        saved_run(args.report, None, None)
        return
    if args.roads < 6:
        ap.error('--roads: at least 6 (one per boundary road)')
    for model in args.models.split(','):
        if model not in MODELS:
            ap.error(f'--models {model!r}: expected one or more of {", ".join(MODELS)}')
    check_save(ap, args.save)
    for length in args.windows:
        if not length >= 0.25 or length * 4 > args.duration:
            ap.error(f'--windows {length:g}: needs 0.25 s <= window <= duration / 4')
    saved_run(None, args.save, lambda: _run(args))


if __name__ == '__main__':
    main()
