"""damper_limit: how good can any damper law be, and how close does each one get.

``damper_limit [--out runs/limit] [--grade D] [--speed 50] [--seeds 8] [--duration 60]``
(``make limit``): the quarter car's conflict diagram (every law over its tuning, with 95 %
intervals over fresh roads), the causal LQ bound, each law's share of the gap from the best
passive damper to the bound, the semi-active limit on one known road between the
non-causal active optimum and the laws, and the transmissibility of every law with the
invariant points. Writes OUT/limit.md, OUT/limit.yaml and the figures, all at the end:
an error writes nothing.

``damper_limit --bound T L``: only the causal bound at travel RMS T (m) and tyre-load RMS
L (N), one line, nothing written. ``--weights W_AW W_TRAVEL W_TYRE``: the LQ law of that
cost, one line.
"""

import argparse
import math
import os
import sys
import time

import numpy as np
import yaml

from damper_control.cli import errors
from damper_control.core import lq as lq_law
from damper_control.core.fileio import atomic_write_text
from damper_control.optim import front, limit, objective, sequence
from damper_control.tools import plots
from sim_plant import road as roads, simulate
from sim_plant import scenario
from sim_plant.models import invariant_frequencies, load_plant

KNOWN = (limit.LimitError, sequence.SequenceError, front.FrontError,
         objective.ObjectiveError)


def build_parser():
    p = argparse.ArgumentParser(prog='damper_limit', description=__doc__.splitlines()[0])
    p.add_argument('--out', default='runs/limit', help='output directory (default runs/limit)')
    p.add_argument('--grade', default='D', help='ISO 8608 class (default D)')
    p.add_argument('--speed', type=float, default=50.0, help='km/h (default 50)')
    p.add_argument('--seeds', type=int, default=8, help='fresh roads per point (default 8)')
    p.add_argument('--seed0', type=int, default=1000, help='first road seed (default 1000)')
    p.add_argument('--duration', type=float, default=60.0, help='s per road (default 60)')
    p.add_argument('--discard', type=float, default=3.0, help='s dropped at the start (3)')
    p.add_argument('--sweep', type=int, default=6, help='points per tuning line (default 6)')
    p.add_argument('--sequence-duration', type=float, default=20.0,
                   help='s of the known road of the sequence limit (default 20; 0: skip)')
    p.add_argument('--no-figures', action='store_true', help='tables only')
    p.add_argument('--front', type=int, default=24, metavar='POP',
                   help='NSGA-II population of the curve front (default 24; 0: skip)')
    p.add_argument('--write-lq-law', '--write-lq-gains', dest='write_lq_law', metavar='FILE',
                   help='write the clipped LQ law (its gains at --weights, default the '
                   "bound's multipliers at c_min's travel and tyre load, and the Kalman "
                   'filter of ride height, v_d and the body accelerometer at --dt) to '
                   'FILE, for controller_node lq_file, and stop')
    p.add_argument('--travel-scale', type=float, default=1.0, metavar='K',
                   help="with --write-lq-law: the travel weight times K (the diagram's "
                   "'r_travel xK' lines; the shipped file is x16)")
    p.add_argument('--dt', type=float, default=None, metavar='S',
                   help="the law file's sample period (default the model's, 0.001 s)")
    p.add_argument('--bound', nargs=2, type=float, metavar=('T', 'L'),
                   help='print the causal bound at travel RMS T (m), tyre RMS L (N); no files')
    p.add_argument('--weights', nargs=3, type=float, metavar=('W_AW', 'W_TRAVEL', 'W_TYRE'),
                   help='print the LQ law of E[w_aw a_w^2 + w_t travel^2 + w_l tyre^2]')
    return errors.add_debug_option(p)


def _check_weights(w):
    if any(not math.isfinite(x) or x < 0 for x in w):
        raise errors.UsageError(f'--weights {w}: every weight must be a finite number >= 0')
    if not any(x > 0 for x in w):
        raise errors.UsageError('--weights: all zero, nothing to minimise')
    if w[0] <= 0:
        raise errors.UsageError('--weights: the a_w weight must be > 0 (the bound is on '
                                'comfort)')
    return w[1] / w[0], w[2] / w[0]


def _corner_weights(aug, plant):
    # The bound's multipliers at the softest passive damper's travel and tyre load: the LQ
    # weights of the comfort end of the diagram.
    p = limit.passive_figures(aug, plant.c_min)
    return limit.constrained_bound(aug, p.travel, p.tyre).r


def _fmt(mc, digits=4):
    m, h = mc
    return f'{m:.{digits}g} ± {h:.2g}'


def _sequence_part(plant, dt, args):
    road = roads.white_noise_road(args.grade, args.speed / 3.6, args.sequence_duration, dt,
                                  np.random.default_rng(args.seed0 + 10 ** 6))
    tail = 1.0
    prob = sequence.make_problem(plant, dt, road, args.discard, tail)
    starts, figs = {}, {}
    for name in ('passive_min', 'passive_max', 'skyhook', 'add', 'sh_add', 'groundhook',
                 'curve'):
        law, params, _ = scenario.strategy_law(scenario.Scenario(strategy=name), plant)
        res = simulate.simulate_batch(plant, dt, road, law, params[None, :],
                                      c_ref=np.full((1, 1), prob.c_ref))
        starts[name] = res.command[0, :, 0]
        out = sequence.evaluate(prob, starts[name])
        figs[name] = (out.a_w, out.travel_rms)
    t_lim = max(t for _, t in figs.values())
    t0 = time.monotonic()
    best = sequence.optimize_sequence(prob, starts, travel_limit=t_lim, n_best=3)
    t1 = time.monotonic()
    act = sequence.active_optimum(prob, travel_limit=t_lim)
    t2 = time.monotonic()
    return {'road_s': args.sequence_duration, 'seed': args.seed0 + 10 ** 6,
            'travel_limit': t_lim, 'laws': figs,
            'sequence': (best.outcome.a_w, best.outcome.travel_rms, best.start),
            'active': (act.outcome.a_w, act.outcome.travel_rms),
            'seconds': (t1 - t0, t2 - t1)}


def _table(title, rows):
    lines = ['', f'| {title} | a_w (m/s^2) | travel RMS (m) | tyre RMS (N) | best passive '
             'at its travel | causal bound at its (T, L) | share of the gap |',
             '|---|---|---|---|---|---|---|']
    for r in rows:
        flag = " (travel below c_max's)" if r.below_passive_range else ''
        lines.append(f'| {r.name} | {_fmt(r.a_w)} | {_fmt(r.travel, 3)} | {_fmt(r.tyre)} | '
                     f'{r.passive_a_w:.4f}{flag} | {r.bound:.4f} | '
                     f'{100 * r.share[0]:.0f} ± {100 * r.share[1]:.0f} % |')
    return lines


def _report(args, rows, defaults, seq, times):
    lines = [f'# damper_limit: quarter car, class {args.grade}, {args.speed:g} km/h', '',
             f'{args.seeds} fresh roads of {args.duration:g} s per point (seeds {args.seed0}-'
             f'{args.seed0 + args.seeds - 1}), {args.discard:g} s discarded; 95 % intervals '
             '(the share: paired, each road against its own passive line).']
    lines += _table('law (as shipped)', defaults) + _table('law (best setting)', rows)
    if seq:
        lines += ['', f'## The semi-active limit on one known road ({seq["road_s"]:g} s, seed '
                  f'{seq["seed"]}, travel RMS <= {seq["travel_limit"]:.4f} m)', '',
                  '| | a_w (m/s^2) | travel RMS (m) |', '|---|---|---|',
                  f'| non-causal active optimum | {seq["active"][0]:.4f} | '
                  f'{seq["active"][1]:.4f} |',
                  f'| semi-active sequence (from {seq["sequence"][2]}) | '
                  f'{seq["sequence"][0]:.4f} | {seq["sequence"][1]:.4f} |']
        for name, (a, t) in sorted(seq['laws'].items(), key=lambda kv: kv[1][0]):
            lines.append(f'| {name} | {a:.4f} | {t:.4f} |')
        lines += ['', f'Sequence {seq["seconds"][0]:.1f} s, active optimum '
                  f'{seq["seconds"][1]:.1f} s.']
    lines += ['', 'Times (s): ' + ', '.join(f'{k} {v:.1f}' for k, v in times.items()), '']
    return '\n'.join(lines)


def _body(argv):
    args = build_parser().parse_args(argv)
    plant, dt = load_plant('quarter_car')
    try:
        roads.gq(args.grade)
    except ValueError as exc:
        raise errors.UsageError(str(exc)) from None
    if not (args.speed > 0 and math.isfinite(args.speed)):
        raise errors.UsageError(f'--speed {args.speed}: expected km/h > 0')
    aug = limit.augment(plant, args.speed / 3.6, args.grade)
    if args.dt is not None and not (math.isfinite(args.dt) and 0 < args.dt <= 0.01):
        raise errors.UsageError(f'--dt {args.dt}: expected a sample period in (0, 0.01] s')
    if not (math.isfinite(args.travel_scale) and args.travel_scale > 0):
        raise errors.UsageError(f'--travel-scale {args.travel_scale}: expected a factor > 0')
    if args.write_lq_law:
        if args.weights is not None:
            r_t, r_l = _check_weights(args.weights)
        else:
            r_t, r_l = _corner_weights(aug, plant)
        r_t *= args.travel_scale
        fig = limit.lq(aug, r_t, r_l, limit.RHO_SIM)
        step = dt if args.dt is None else args.dt
        _, values = lq_law.model_values('quarter_car')
        doc = limit.lq_law_document(aug, step, fig.gain, limit.kalman(aug, step),
                                    'quarter_car', values, grade=args.grade,
                                    speed_kmh=args.speed, r_travel=r_t, r_tyre=r_l,
                                    rho=limit.RHO_SIM)
        atomic_write_text(args.write_lq_law, yaml.safe_dump(doc, sort_keys=False))
        print(f'damper_limit: wrote {args.write_lq_law}')
        return 0
    if args.weights is not None:
        r_t, r_l = _check_weights(args.weights)
        fig = limit.lq(aug, r_t, r_l)
        print(f'damper_limit: LQ a_w {fig.a_w:.4f} m/s^2, travel RMS {fig.travel:.4f} m, tyre '
              f'RMS {fig.tyre:.1f} N, force RMS {fig.force:.0f} N')
        return 0
    if args.bound is not None:
        b = limit.constrained_bound(aug, *args.bound)
        print(f'damper_limit: causal bound a_w {b.a_w:.4f} m/s^2 at travel RMS <= '
              f'{b.travel_limit:g} m, tyre RMS <= {b.tyre_limit:g} N (multipliers '
              f'{b.r[0]:.3g}, {b.r[1]:.3g})')
        return 0
    setup = front.Setup(args.grade, args.speed, args.duration, args.discard, args.seeds,
                        args.seed0, args.sweep)
    if args.sequence_duration:
        sequence.make_problem(plant, dt, np.zeros(int(round(args.sequence_duration / dt)) + 1),
                              args.discard, 1.0)          # refuse a short road before work
    times = {}
    r_t, r_l = _corner_weights(aug, plant)
    gains = [(f'r_travel x{k:g}', limit.lq(aug, r_t * k, r_l, limit.RHO_SIM).gain)
             for k in (1.0, 4.0, 16.0)]
    curve_line = None
    if args.front:
        # The curve family's front on two training roads (not the diagram's), then its
        # points re-simulated on the diagram's fresh roads like every other law.
        t0 = time.monotonic()
        ev = objective.build_evaluator(objective.CurveProblem(
            form='multipoint', road_grade=args.grade, speed_kmh=args.speed,
            duration=args.duration, road_seeds=(args.seed0 + 500, args.seed0 + 501),
            discard_s=args.discard))
        X, F = front.curve_front(ev, args.front, 12, seed=args.seed0)
        pick = np.unique(np.linspace(0, len(X) - 1, min(6, len(X))).round().astype(int))
        curve_line = ([f'T_train={F[i, 1]:.4f}' for i in pick], ev.pack(X[pick]))
        times['curve front'] = time.monotonic() - t0
    t = time.monotonic()
    diagram = front.lines(plant, dt, setup, lq_gains=gains, curve_line=curve_line,
                          estimator=limit.kalman(aug, dt))
    times['diagram'] = time.monotonic() - t
    t = time.monotonic()
    rows = front.gap_table(diagram, aug)
    defaults = front.gap_table(diagram, aug, front.default_settings(plant))
    times['bounds'] = time.monotonic() - t
    seq = None
    if args.sequence_duration:
        t = time.monotonic()
        seq = _sequence_part(plant, dt, args)
        times['sequence'] = time.monotonic() - t
    figs = {}
    if not args.no_figures:
        t = time.monotonic()
        passive = diagram['passive']
        tr = np.linspace(min(p.travel.mean() for p in passive) * 0.6,
                         max(p.travel.mean() for p in passive) * 1.2, 12)
        bound = (tr, front.bound_line(aug, tr))
        c = np.linspace(plant.c_min, plant.c_max, 40)
        pf = [limit.passive_figures(aug, ci) for ci in c]
        passive_line = tuple(np.array([getattr(f, k) for f in pf])
                             for k in ('travel', 'tyre', 'a_w'))
        figs['conflict'] = plots.conflict_diagram(
            front.summary(diagram), passive_line, bound,
            [(r.travel[0], r.tyre[0], r.bound) for r in rows])
        freqs = np.geomspace(0.5, 30.0, 36)
        figs['transmissibility'] = plots.law_transmissibility(
            freqs, front.stepped_sine(plant, dt, freqs), invariant_frequencies(plant))
        times['figures'] = time.monotonic() - t
    text = _report(args, rows, defaults, seq, times)

    def plain_rows(rs):
        return [{'name': r.name, 'a_w': list(r.a_w), 'travel': list(r.travel),
                 'tyre': list(r.tyre), 'best_passive_a_w': r.passive_a_w, 'bound': r.bound,
                 'share': list(r.share)} for r in rs]
    data = {'best_settings': plain_rows(rows), 'shipped_settings': plain_rows(defaults),
            'sequence': seq}
    os.makedirs(args.out, exist_ok=True)
    if figs:
        plots.write_figures(args.out, figs)
    atomic_write_text(os.path.join(args.out, 'limit.yaml'),
                      yaml.safe_dump(_plain(data), sort_keys=False))
    atomic_write_text(os.path.join(args.out, 'limit.md'), text)
    print(text)
    print(f'damper_limit: wrote {args.out}/limit.md')
    return 0


def _plain(x):
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    return x


def main(argv=None):
    """Run damper_limit; ``-> exit code``."""
    return errors.run_tool('damper_limit', _body, argv, known=KNOWN)


if __name__ == '__main__':
    sys.exit(main())
