"""The mixed drive on fresh roads: scheduled curve set vs oracle vs class D curve vs constant.

Four controllers on ``config/routes/mixed_drive.yaml`` (or ``--route``), each on the same
``--seeds`` fresh road seeds (7000 + i, never used for optimizing or tuning):

- ``scheduled``: the model's curve set with the online road estimate
  (:func:`damper_control.tools.drive.run_scheduled`);
- ``oracle``: the same set, the true class of each segment given (same blending);
- ``class D``: the single shipped class D curve (config/curves/<model>_D.yaml);
- ``constant``: the best single constant damper: the constant of a grid over [c_min, c_max]
  that meets the working-space limit in the most segments, then the most comfortable
  (chosen on these same seeds: in its favour).

Per segment and overall (the first ``discard`` seconds left out): ISO 2631-1 Wk-weighted
RMS of the sprung acceleration (filtered over the whole drive, then cut) and the damper
travel RMS (the largest over the dampers); the working-space limit is the set's
``constraint.max_travel_rms``. Differences are paired per seed and reported as the mean with
a 95 % t interval (n - 1 degrees of freedom).
"""

import argparse
import dataclasses
import sys
import time

import numpy as np
from scipy import stats

from damper_control.core import curves, laws, metrics
from damper_control.core import road_estimate as re
from damper_control.core.curve_set import load_curve_set
from damper_control.core.paths import config_path
from damper_control.tools import drive
from damper_control.tools.scenario import build_road, default_curve_path, Scenario
from damper_control.tools.scenario import load_scenario_plant
from sim_plant.simulate import simulate_batch

SEED0 = 7000


def segment_figures(res, route, discard_s):
    """Comfort and travel per segment and overall: ``-> (comfort (P, S + 1), travel (P, S + 1))``.

    Column S is the whole drive after ``discard_s``.
    """
    fs = 1.0 / res.dt
    acc = metrics.weight(res.sprung_accel, fs, 'Wk')
    defl = res.deflection
    starts = route.starts()
    n = res.t.size
    edges = [int(round(s * fs)) for s in starts] + [n]
    lo = int(round(discard_s * fs))
    comfort, travel = [], []
    for a, b in list(zip(edges[:-1], edges[1:])) + [(0, n)]:
        a = max(a, lo)
        comfort.append(metrics.rms(acc[:, a:b], axis=1))
        travel.append(np.max(metrics.rms(defl[:, a:b, :], axis=1), axis=1))
    return np.stack(comfort, axis=1), np.stack(travel, axis=1)


def interval(x):
    """Mean and 95 % t half-width of paired differences ``(n,)``."""
    x = np.asarray(x, dtype=float)
    half = stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1) / np.sqrt(x.size) if x.size > 1 \
        else float('nan')
    return x.mean(), half


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--model', default='quarter_car')
    ap.add_argument('--route', default=None)
    ap.add_argument('--seeds', type=int, default=10)
    ap.add_argument('--constants', type=int, default=16)
    ap.add_argument('--discard', type=float, default=3.0, help='s')
    args = ap.parse_args(argv)
    route_path = args.route or str(config_path('routes', 'mixed_drive.yaml'))
    set_path = str(config_path('curves', f'{args.model}_set.yaml'))
    cset = load_curve_set(set_path)
    limit = cset.constraint.get('max_travel_rms')
    params = drive.schedule_params()
    base = Scenario(model=args.model, strategy='curve', curve=set_path, route=route_path)
    plant, filled = load_scenario_plant(base)
    route = filled.route_spec
    table = re.response_table(plant)
    d_curve = curves.load_curve(default_curve_path(args.model, 'D'))[0]
    consts = np.linspace(plant.c_min, plant.c_max, args.constants)
    flat = curves.pack_batch('multipoint', np.repeat(consts[:, None], 8, axis=1))
    names = ('scheduled', 'oracle', 'class D', 'constant')
    comfort = {k: [] for k in names}
    travel = {k: [] for k in names}
    const_c, const_t = [], []
    switches = []
    t0 = time.monotonic()
    for i in range(args.seeds):
        seed = SEED0 + i
        scn = Scenario(model=args.model, strategy='curve', curve=set_path, route=route_path,
                       seed=seed)
        for name, oracle in (('scheduled', False), ('oracle', True)):
            run, tr = drive.run_scheduled(scn, oracle=oracle, params=params, table=table)
            c, t = segment_figures(run.result, route, args.discard)
            comfort[name].append(c[0])
            travel[name].append(t[0])
            if not oracle:
                switches.append(tr.switches)
        z = build_road(dataclasses.replace(filled, seed=seed), plant)
        c_ref = np.full((1, plant.n_dampers), 0.5 * (plant.c_min + plant.c_max))
        res = simulate_batch(plant, filled.dt, z, laws.CURVE, d_curve.packed[None, :],
                             c_ref=c_ref)
        c, t = segment_figures(res, route, args.discard)
        comfort['class D'].append(c[0])
        travel['class D'].append(t[0])
        res = simulate_batch(plant, filled.dt, z, laws.CURVE, flat,
                             c_ref=np.repeat(c_ref, consts.size, axis=0))
        c, t = segment_figures(res, route, args.discard)
        const_c.append(c)
        const_t.append(t)
        print(f'seed {seed} done ({time.monotonic() - t0:.0f} s)', file=sys.stderr)
    # The best constant: most segments within the limit (mean travel over seeds), then comfort.
    cc, ct = np.mean(const_c, axis=0), np.mean(const_t, axis=0)
    n_seg = len(route.segments)
    ok = (ct[:, :n_seg] <= limit).sum(axis=1) if limit else np.zeros(consts.size)
    best = int(np.lexsort((cc[:, n_seg], -ok))[0])
    comfort['constant'] = [c[best] for c in const_c]
    travel['constant'] = [t[best] for t in const_t]
    comfort = {k: np.array(v) for k, v in comfort.items()}
    travel = {k: np.array(v) for k, v in travel.items()}

    print(f'## Mixed drive, {args.model}: {route.name} ({route.duration:g} s), {args.seeds} '
          f'fresh seeds ({SEED0}..{SEED0 + args.seeds - 1}), working-space limit travel RMS '
          f'<= {limit} m\n')
    print(f'best constant: c = {consts[best]:.0f} N s/m (grid of {consts.size}); scheduled '
          f'class switches per drive: median {np.median(switches):g} (min {min(switches)}, '
          f'max {max(switches)})\n')
    head = ' | '.join(f'{s.grade} {s.speed_kmh:g}' for s in route.segments)
    print(f'| controller | {head} | overall | segments within limit |')
    print('|---|' + '---|' * (n_seg + 2))
    for k in names:
        cm = comfort[k].mean(axis=0)
        tm = travel[k].mean(axis=0)
        within = (travel[k][:, :n_seg] <= limit).mean() if limit else float('nan')
        cells = ' | '.join(f'{cm[j]:.3f} / {1000 * tm[j]:.1f}' for j in range(n_seg))
        print(f'| {k} | {cells} | {cm[n_seg]:.3f} / {1000 * tm[n_seg]:.1f} | '
              f'{100 * within:.0f} % |')
    print('\n(cells: Wk-weighted RMS m/s^2 / travel RMS mm, means over seeds; "within '
          'limit": share of (seed, segment) pairs)\n')
    print('| comparison (overall comfort) | mean difference | 95 % interval |')
    print('|---|---|---|')
    for a, b in (('scheduled', 'oracle'), ('scheduled', 'class D'),
                 ('scheduled', 'constant'), ('oracle', 'constant')):
        d = 100.0 * (comfort[a][:, n_seg] / comfort[b][:, n_seg] - 1.0)
        m, h = interval(d)
        print(f'| {a} vs {b} | {m:+.2f} % | [{m - h:+.2f}, {m + h:+.2f}] % |')
    print(f'\n({time.monotonic() - t0:.0f} s)')
    return 0


if __name__ == '__main__':
    sys.exit(main())
