"""Accuracy of the online road estimate on fresh roads: confusion tables, detection, hysteresis.

For each model (quarter car, truck), class B-E and speed 30, 50, 90 km/h: the closed loop
runs the curve of the true class (the cell of the model's curve set at that speed when the
set exists, else the class's shipped 50 km/h curve) on fresh roads (seeds 5000 + ..., never
used to choose the estimator's settings), and every non-overlapping window
(``road_schedule.window_s`` of config/controller.yaml, after one window of warm-up) is
classified by its raw band (no hysteresis). Printed: the share of windows in the right class
and the confusion table per model, and the same share for passive c_min and c_max dampers
(the estimate allows for the damping; a table for one fixed damping would be a class off
at one end).

Detection: a drive of 20 s of class X then 20 s of class Y at 50 km/h through the scheduler
(:func:`damper_control.tools.drive.run_scheduled`, estimate in the loop, hysteresis, dwell),
time from the change until the class in use is Y (median and max over seeds).

Hysteresis: a road held exactly at the C/D boundary (a class C road scaled by sqrt 2, Gq =
512e-6 m^3) for ``--boundary-minutes`` at 50 km/h: class changes per minute of the tracker
(hysteresis + dwell) beside the raw window classes.

Usage: ``python bench/bench_road_estimate.py [--windows 100] [--models quarter_car,truck]``.
"""

import argparse
import dataclasses
import math
import os
import sys
import tempfile
import time

import numpy as np

from damper_control.core import curves, laws
from damper_control.core import road_estimate as re
from damper_control.core.curve_set import load_curve_set
from damper_control.core.paths import config_dir
from damper_control.core.road_schedule import schedule_params
from damper_control.tools import drive
from sim_plant.road import build_road
from sim_plant.scenario import default_curve_path, load_scenario_plant, Scenario
from sim_plant.simulate import simulate_batch

from bench_road_goals import saved_run  # noqa: I100 (bench/, next to this script)

GRADES = 'BCDE'
SPEEDS = (30.0, 50.0, 90.0)
SEED0 = 5000


def set_path(model):
    """Return the model's shipped curve set, or None if there is none."""
    path = config_dir() / 'curves' / f'{model}_set.yaml'
    return str(path) if path.is_file() else None


def cell_curve(model, grade, speed):
    """Return the packed curve the closed loop runs for a true class and speed."""
    path = set_path(model)
    if path is not None:
        cset = load_curve_set(path)
        w = cset.target_weights(cset.grades.index(grade), speed)
        return cset.blended_packed(w), 'set'
    return curves.load_curve(default_curve_path(model, grade))[0].packed, '50 km/h curve'


def windows(model, grade, speed, law, p, n_windows, seed, params, table):
    """Raw window estimates (m^3) of closed-loop runs: ``-> (n_windows,)``."""
    plant, scn = load_scenario_plant(Scenario(model=model, road_grade=grade, speed_kmh=speed,
                                              duration=1.0, seed=seed))
    per_run = 25
    out = []
    nb = int(round(params.window_s / params.block_s))
    k = 0
    while len(out) < n_windows:
        dur = (per_run + 1) * params.window_s + 1.0
        s = Scenario(model=model, road_grade=grade, speed_kmh=speed, duration=dur,
                     seed=seed + k, dt=scn.dt)
        z = build_road(s, plant)
        res = simulate_batch(plant, s.dt, z, law, p[None, :])
        n = res.t.size
        est = re.estimate_series(table, s.dt, params, res.deflection[0], res.v_d[0],
                                 res.command[0], np.full(n, s.speed))
        out.extend(est[2 * nb - 1::nb][:per_run])
        k += 1
    return np.array(out[:n_windows])


def confusion(model, n_windows, params):
    plant, _ = load_scenario_plant(Scenario(model=model))
    table = re.response_table(plant)
    letters = 'ABCDEFGH'
    rows = []
    passive = {}
    source = None
    for gi, grade in enumerate(GRADES):
        for si, speed in enumerate(SPEEDS):
            packed, source = cell_curve(model, grade, speed)
            seed = SEED0 + 1000 * gi + 100 * si
            est = windows(model, grade, speed, laws.CURVE, packed, n_windows, seed, params,
                          table)
            got = [re.class_letter(g) or '?' for g in est]
            counts = {c: got.count(c) for c in letters + '?'}
            rows.append((grade, speed, counts, len(got)))
            for name, c in (('c_min', plant.c_min), ('c_max', plant.c_max)):
                if speed == 50.0:
                    e = windows(model, grade, speed, laws.PASSIVE, np.array([c]),
                                max(20, n_windows // 4), seed + 50, params, table)
                    passive.setdefault(name, []).append(
                        np.mean([re.class_letter(g) == grade for g in e]))
    print(f'\n### {model}: window class vs true class ({n_windows} windows of '
          f"{params.window_s:g} s per row; closed loop with the true class's {source})\n")
    print('| true | km/h | ' + ' | '.join(f'est {c}' for c in 'ABCDEF') + ' | right |')
    print('|---|---|' + '---|' * 7)
    right_all = []
    for grade, speed, counts, n in rows:
        right = counts[grade] / n
        right_all.append(right)
        near = sum(counts[c] for c in letters if abs(ord(c) - ord(grade)) == 1) / n
        cells = ' | '.join(str(counts[c]) for c in 'ABCDEF')
        print(f'| {grade} | {speed:g} | {cells} | {100 * right:.1f} % '
              f'(+{100 * near:.1f} % neighbour) |')
    print(f'\nright class overall: {100 * np.mean(right_all):.1f} % (min '
          f'{100 * np.min(right_all):.1f} %)')
    for name, shares in passive.items():
        print(f'passive {name} at 50 km/h, classes B-E: right class '
              + ', '.join(f'{100 * s:.0f} %' for s in shares))
    return table


def detection(model, params, table, seeds):
    pairs = (('B', 'C'), ('C', 'D'), ('D', 'E'), ('E', 'D'), ('D', 'B'))
    cset_path = set_path(model)
    if not len(seeds):
        return
    if cset_path is None:
        print(f'\n(no {model}_set.yaml: detection times skipped)')
        return
    print(f'\n### {model}: time to detect a change of class at 50 km/h (s, through the '
          f'scheduler; {len(seeds)} seeds)\n')
    print('| change | median | max |')
    print('|---|---|---|')
    with tempfile.TemporaryDirectory() as tmp:
        for a, b in pairs:
            route = os.path.join(tmp, f'{a}{b}.yaml')
            with open(route, 'w') as fh:
                fh.write(f'route: {{segments: [{{grade: {a}, speed_kmh: 50, duration_s: 20}}, '
                         f'{{grade: {b}, speed_kmh: 50, duration_s: 20}}]}}\n')
            times = []
            for seed in seeds:
                scn = Scenario(model=model, strategy='curve', curve=cset_path, route=route,
                               seed=seed)
                _, tr = drive.run_scheduled(scn, params=params, table=table)
                after = (tr.t >= 20.0)
                hit = np.flatnonzero(after & (tr.grade == b))
                times.append(tr.t[hit[0]] - 20.0 if hit.size else math.inf)
            print(f'| {a} -> {b} | {np.median(times):.2f} | {np.max(times):.2f} |')


def boundary(model, params, table, minutes):
    plant, scn = load_scenario_plant(Scenario(model=model, road_grade='C', speed_kmh=50.0,
                                              duration=minutes * 60.0, seed=SEED0 + 9000))
    z = build_road(scn, plant) * math.sqrt(2.0)  # Gq 2 x 256e-6 = the C/D boundary
    packed, _ = cell_curve(model, 'D', 50.0)
    res = simulate_batch(plant, scn.dt, z, laws.CURVE, packed[None, :])
    est, est_rise = re.estimate_series(table, scn.dt, params, res.deflection[0], res.v_d[0],
                                       res.command[0], np.full(res.t.size, scn.speed),
                                       rise=True)
    raw = [re.class_letter(g) for g in est]
    raw_changes = sum(1 for a, b in zip(raw, raw[1:]) if a and b and a != b)
    changes = {}
    for name, rises in (('with the rise window', est_rise),
                        ('without it', np.full(est.size, math.nan))):
        tracker = re.ClassTracker(params.hysteresis, params.dwell_s, params.rise_margin)
        for i, (g, r) in enumerate(zip(est, rises)):
            tracker.update((i + 1) * params.block_s, g, r)
        changes[name] = tracker.changes / minutes
    # What runs (config/controller.yaml): the continuous schedule in the closed loop, the
    # class of its rate-limited q reported as road_class.
    cset_path = set_path(model)
    scheduled = math.nan
    q = np.full(1, math.nan)
    if cset_path is not None and params.q_rate > 0:
        run_scn = dataclasses.replace(scn, strategy='curve', curve=cset_path)
        tr = drive.run_scheduled(run_scn, params=params, table=table, z=z)[1]
        grades = [g for g, f in zip(tr.grade, tr.fallback) if f != 'warmup']
        scheduled = sum(1 for a, b in zip(grades, grades[1:]) if a != b) / minutes
        q = np.array([x for x, f in zip(tr.q, tr.fallback) if f != 'warmup'])
    print(f'\n### {model}: road held at the C/D boundary (Gq = 512e-6 m^3), 50 km/h, '
          f'{minutes:g} min\n')
    print('| schedule | class changes per minute |')
    print('|---|---|')
    print(f'| continuous (q_rate {params.q_rate:g} class/s), road_class | {scheduled:.1f} |')
    print(f'| continuous: its q, mean / standard deviation (class) | {np.mean(q):.2f} / '
          f'{np.std(q):.2f} |')
    print(f'| class rule: hysteresis, dwell, rise window | '
          f'{changes["with the rise window"]:.1f} |')
    print(f'| class rule without the rise window | {changes["without it"]:.1f} |')
    print(f'| raw window class at every block | {raw_changes / minutes:.1f} |\n')
    print(f'class changes per minute with hysteresis {params.hysteresis:g}, dwell '
          f'{params.dwell_s:g} s (bound {60 / params.dwell_s:g}) and the rise window '
          f'{params.rise_window_s:g} s (margin {params.rise_margin:g}): '
          f'{changes["with the rise window"]:.1f}; without the rise window '
          f'{changes["without it"]:.1f}; raw window class at every block: '
          f'{raw_changes / minutes:.1f}')


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--windows', type=int, default=100)
    ap.add_argument('--models', default='quarter_car,truck')
    ap.add_argument('--detect-seeds', type=int, default=5, help='0: no detection runs')
    ap.add_argument('--only-detection', action='store_true')
    ap.add_argument('--only-boundary', action='store_true')
    ap.add_argument('--boundary-minutes', type=float, default=10.0)
    ap.add_argument('--save', default=None, help='also write what it prints to FILE')
    ap.add_argument('--report', default=None, help='print a saved measurement (--save), '
                    'simulating nothing: what docs/road_adaptive.md shows')
    args = ap.parse_args(argv)
    saved_run(args.report, args.save, lambda: _run(args))
    return 0


def _run(args):
    """Measure what the arguments ask for (printing as it goes)."""
    params = schedule_params()
    print(f'road_schedule: {params}')
    for model in args.models.split(','):
        t0 = time.monotonic()
        if args.only_detection or args.only_boundary:
            table = re.response_table(load_scenario_plant(Scenario(model=model))[0])
            if args.only_boundary:
                boundary(model, params, table, args.boundary_minutes)
                continue
        else:
            table = confusion(model, args.windows, params)
            boundary(model, params, table, args.boundary_minutes)
        detection(model, params, table, range(SEED0 + 500, SEED0 + 500 + args.detect_seeds))
        print(f'\n({model}: {time.monotonic() - t0:.0f} s, load {os.getloadavg()[0]:.1f})')


if __name__ == '__main__':
    sys.exit(main())
