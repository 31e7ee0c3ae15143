"""The mixed drive on fresh roads: scheduled curve set vs oracle vs class D curve vs constant.

Four controllers on ``config/routes/mixed_drive.yaml`` (or ``--route``), each on the same
``--seeds`` fresh road seeds (7000 + i, never used for optimizing or tuning):

- ``scheduled``: the model's curve set with the online road estimate
  (:func:`damper_control.tools.drive.run_scheduled`);
- ``oracle``: the same set, the true class of each segment given (same blending);
- ``class D``: the single shipped class D curve (config/curves/<model>_D.yaml);
- ``constant``: the best single constant damper that meets the limit: of a grid over
  [c_min, c_max], the most comfortable constant that meets the working-space limit in at
  least as many (seed, segment) pairs as the scheduled controller (chosen on these same
  seeds: in its favour).

Per segment and overall (the first ``discard`` seconds left out): the comfort (quarter car:
ISO 2631-1 Wk-weighted RMS of the sprung acceleration; a body that rolls and pitches, the
truck's cabin: the overall vibration total value, Wk heave and We roll/pitch with the seat
factors 0.63 and 0.4, as the optimizer scores it), filtered over the whole drive, then cut;
the damper travel RMS (the largest over the dampers); the share of the seeds whose segment
meets the working-space limit, the set's ``constraint.max_travel_rms``. Differences are
paired per seed, mean with a 95 % t interval
(:func:`damper_control.tools.analysis.paired_change`). ``--workers N`` runs the seeds in N
processes (the figures do not depend on it).
"""

import argparse
from concurrent.futures import ProcessPoolExecutor
import json
import math
import multiprocessing
import os
import sys
import time

import numpy as np

from damper_control.core import curves, laws, metrics
from damper_control.core import road_estimate as re
from damper_control.core.curve_set import load_curve_set
from damper_control.core.fileio import atomic_write_text
from damper_control.core.paths import config_dir, config_path
from damper_control.core.road_schedule import schedule_params
from damper_control.optim.objective import has_rotation
from damper_control.tools import drive
from damper_control.tools.analysis import format_change, paired_change
from sim_plant.road import build_road
from sim_plant.scenario import default_curve_path, load_scenario_plant, Scenario
from sim_plant.simulate import simulate_batch

SEED0 = 7000
NAMES = ('scheduled', 'oracle', 'class D', 'constant')


def segment_figures(res, route, discard_s):
    """Comfort and travel per segment and overall: ``-> (comfort (P, S + 1), travel (P, S + 1))``.

    Column S is the whole drive after ``discard_s``. Comfort: Wk RMS of the heave, or the
    body's overall VTV when it rolls and pitches (module docstring).
    """
    fs = 1.0 / res.dt
    if has_rotation(res.plant):
        body = np.moveaxis(res.body_accel, -1, 1)       # (P, 3, N)
        axes = (('z', 'Wk'), ('roll', 'We'), ('pitch', 'We'))
        acc = {ax: metrics.weight(body[:, j], fs, kind) for j, (ax, kind) in enumerate(axes)}
    else:
        acc = {'z': metrics.weight(res.sprung_accel, fs, 'Wk')}
    defl = res.deflection
    starts = route.starts()
    n = res.t.size
    edges = [int(round(s * fs)) for s in starts] + [n]
    lo = int(round(discard_s * fs))
    comfort, travel = [], []
    for a, b in list(zip(edges[:-1], edges[1:])) + [(0, n)]:
        a = max(a, lo)
        comfort.append(metrics.overall_vtv({ax: metrics.rms(x[:, a:b], axis=1)
                                            for ax, x in acc.items()}))
        travel.append(np.max(metrics.rms(defl[:, a:b, :], axis=1), axis=1))
    return np.stack(comfort, axis=1), np.stack(travel, axis=1)


def seed_figures(task):
    """One seed's drives (a worker task): ``-> dict`` of per-controller figures (S + 1,).

    ``task``: (model, set path, route path, seed, table, constants (k,), discard_s).
    """
    model, set_path, route_path, seed, table, consts, discard = task
    params = schedule_params()
    scn = Scenario(model=model, strategy='curve', curve=set_path, route=route_path, seed=seed)
    plant, filled = load_scenario_plant(scn)
    route = filled.route_spec
    out = {}
    for name, oracle in (('scheduled', False), ('oracle', True)):
        run, tr = drive.run_scheduled(scn, oracle=oracle, params=params, table=table)
        c, t = segment_figures(run.result, route, discard)
        out[name] = (c[0], t[0])
        if not oracle:
            out['switches'] = tr.switches
    d_curve = curves.load_curve(default_curve_path(model, 'D'))[0]
    z = build_road(filled, plant)
    c_ref = np.full((1, plant.n_dampers), 0.5 * (plant.c_min + plant.c_max))
    res = simulate_batch(plant, filled.dt, z, laws.CURVE, d_curve.packed[None, :], c_ref=c_ref)
    c, t = segment_figures(res, route, discard)
    out['class D'] = (c[0], t[0])
    flat = curves.pack_batch('multipoint', np.repeat(consts[:, None], 8, axis=1))
    res = simulate_batch(plant, filled.dt, z, laws.CURVE, flat,
                         c_ref=np.repeat(c_ref, consts.size, axis=0))
    out['constants'] = segment_figures(res, route, discard)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--model', default='quarter_car')
    ap.add_argument('--route', default=None)
    ap.add_argument('--set', default=None, help='curve set (default config/curves/'
                    '<model>_set.yaml)')
    ap.add_argument('--seeds', type=int, default=10)
    ap.add_argument('--constants', type=int, default=16)
    ap.add_argument('--discard', type=float, default=3.0, help='s')
    ap.add_argument('--workers', type=int, default=1, help='seeds run in N processes')
    ap.add_argument('--seed0', type=int, default=SEED0, help='first road seed')
    ap.add_argument('--save', default=None, help='write the per-seed figures (JSON)')
    ap.add_argument('--report', default=None, help='print the tables of a saved '
                    'measurement (--save), simulating nothing')
    args = ap.parse_args(argv)
    if args.report:
        with open(args.report, encoding='utf-8') as f:
            doc = json.load(f)
        meta = doc['meta']
        _, filled = load_scenario_plant(Scenario(
            model=meta['model'], strategy='curve', curve=str(config_dir() / meta['set']),
            route=str(config_dir() / meta['route'])))
        report(meta, doc['per_seed'], filled.route_spec)
        return 0
    route_path = args.route or str(config_path('routes', 'mixed_drive.yaml'))
    set_path = args.set or str(config_path('curves', f'{args.model}_set.yaml'))
    cset = load_curve_set(set_path)
    limit = cset.constraint.get('max_travel_rms')
    plant, filled = load_scenario_plant(Scenario(model=args.model, strategy='curve',
                                                 curve=set_path, route=route_path))
    route = filled.route_spec
    t0 = time.monotonic()
    table = re.response_table(plant)
    consts = np.linspace(plant.c_min, plant.c_max, args.constants)
    tasks = [(args.model, set_path, route_path, args.seed0 + i, table, consts, args.discard)
             for i in range(args.seeds)]
    if args.workers > 1:
        with ProcessPoolExecutor(args.workers,
                                 mp_context=multiprocessing.get_context('spawn')) as pool:
            futures = [pool.submit(seed_figures, t) for t in tasks]
            for t, f in zip(tasks, futures):
                f.add_done_callback(lambda _, s=t[3]: print(
                    f'seed {s} done ({time.monotonic() - t0:.0f} s)', file=sys.stderr))
            per_seed = [f.result() for f in futures]
    else:
        per_seed = []
        for t in tasks:
            per_seed.append(seed_figures(t))
            print(f'seed {t[3]} done ({time.monotonic() - t0:.0f} s)', file=sys.stderr)
    meta = {'model': args.model, 'route': _config_name(route_path),
            'set': _config_name(set_path), 'seed0': args.seed0,
            'seeds': args.seeds, 'limit': limit, 'constants': consts.tolist(),
            'elapsed_s': round(time.monotonic() - t0), 'workers': args.workers,
            'load': round(os.getloadavg()[0], 1)}
    if args.save:
        atomic_write_text(args.save, json.dumps({'meta': meta, 'per_seed': [
            _jsonable(r) for r in per_seed]}, indent=1) + '\n')
    report(meta, per_seed, route)
    return 0


def _config_name(path):
    """Return a path under config/ relative to it (a saved file reads on any machine)."""
    rel = os.path.relpath(os.path.abspath(path), config_dir())
    return path if rel.startswith('..') else rel


def _jsonable(r):
    """One seed's figures with arrays as lists (JSON)."""
    return {k: (v if k == 'switches' else [np.asarray(x).tolist() for x in v])
            for k, v in r.items()}


def report(meta, per_seed, route):
    """Print the tables of one measurement (per-seed figures of :func:`seed_figures`)."""
    n_seg = len(route.segments)
    limit, consts = meta['limit'], np.asarray(meta['constants'])
    seed0, set_path, model = meta['seed0'], meta['set'], meta['model']
    comfort = {k: np.array([r[k][0] for r in per_seed]) for k in NAMES[:3]}
    travel = {k: np.array([r[k][1] for r in per_seed]) for k in NAMES[:3]}
    switches = [r['switches'] for r in per_seed]
    const_c = np.array([r['constants'][0] for r in per_seed])   # (seeds, k, S + 1)
    const_t = np.array([r['constants'][1] for r in per_seed])

    def met(tr):
        """(seeds, S) travel -> bool, the pairs within the limit."""
        return tr[..., :n_seg] <= limit

    # The best constant that meets the limit: within the limit in at least as many (seed,
    # segment) pairs as the schedule, then the most comfortable overall (mean over seeds).
    need = met(travel['scheduled']).sum()
    ok = met(const_t).sum(axis=(0, 2)) >= need
    cc = const_c[:, :, n_seg].mean(axis=0)
    best = int(np.argmin(np.where(ok, cc, np.inf))) if ok.any() else int(np.argmax(
        met(const_t).sum(axis=(0, 2))))
    comfort['constant'] = const_c[:, best]
    travel['constant'] = const_t[:, best]

    print(f'## Mixed drive, {model}: {route.name} ({route.duration:g} s), {len(per_seed)} '
          f'fresh seeds ({seed0}..{seed0 + len(per_seed) - 1}), working-space limit travel RMS '
          f'<= {limit} m, set {set_path}\n')
    print(f'best constant that meets the limit: c = {consts[best]:.0f} N s/m (grid of '
          f'{consts.size}; within the limit in {met(const_t[:, best]).sum()} pairs, the '
          f'schedule in {need}); scheduled class switches per drive: median '
          f'{np.median(switches):g} (min {min(switches)}, max {max(switches)})\n')
    head = ' | '.join(f'{s.grade} {s.speed_kmh:g}' for s in route.segments)
    print(f'| controller | {head} | overall |')
    print('|---|' + '---|' * (n_seg + 1))
    for k in NAMES:
        cm = comfort[k].mean(axis=0)
        tm = travel[k].mean(axis=0)
        share = met(travel[k]).mean(axis=0)
        cells = ' | '.join(f'{cm[j]:.3f} / {1000 * tm[j]:.1f} / {100 * share[j]:.0f} %'
                           for j in range(n_seg))
        print(f'| {k} | {cells} | {cm[n_seg]:.3f} / {1000 * tm[n_seg]:.1f} / '
              f'{100 * met(travel[k]).mean():.0f} % |')
    print('\n(cells: comfort m/s^2 / travel RMS mm, means over the seeds / share of the seeds '
          'within the limit; overall: the whole drive / share of all (seed, segment) pairs)\n')
    sched_ok, oracle_ok = met(travel['scheduled']), met(travel['oracle'])
    print(f'pairs within the limit: scheduled {sched_ok.sum()}, oracle {oracle_ok.sum()} of '
          f'{sched_ok.size}; the oracle within and the schedule not: '
          f'{int(np.sum(oracle_ok & ~sched_ok))}; the schedule within and the oracle not: '
          f'{int(np.sum(sched_ok & ~oracle_ok))}\n')
    print('| comparison (overall) | comfort: mean change | 95 % interval | travel: mean '
          'change | 95 % interval |')
    print('|---|---|---|---|---|')
    for a, b in (('scheduled', 'oracle'), ('scheduled', 'class D'),
                 ('scheduled', 'constant'), ('oracle', 'constant')):
        row = []
        for fig in (comfort, travel):
            m, lo, hi, _ = paired_change(fig[a][:, n_seg], fig[b][:, n_seg])
            text = format_change(m, lo, hi, 2)  # '+m % [lo, hi]': two table cells
            row.append(text.replace(' [', ' | [') + ('' if math.isnan(lo) else ' %'))
        print(f'| {a} vs {b} | {row[0]} | {row[1]} |')
    print('\n| segment | scheduled vs oracle, comfort | scheduled vs constant, comfort |')
    print('|---|---|---|')
    for j, seg in enumerate(route.segments):
        row = []
        for b in ('oracle', 'constant'):
            m, lo, hi, _ = paired_change(comfort['scheduled'][:, j], comfort[b][:, j])
            row.append(format_change(m, lo, hi, 2))
        print(f'| {seg.grade} {seg.speed_kmh:g} | {row[0]} | {row[1]} |')
    print(f'\n({meta["elapsed_s"]} s, {meta["workers"]} worker(s), load {meta["load"]})')


if __name__ == '__main__':
    sys.exit(main())
