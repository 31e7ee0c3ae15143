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
import tempfile
import time

import numpy as np
import yaml

from damper_control.cli import errors
from damper_control.core import lq as lq_law
from damper_control.core import metrics
from damper_control.core.fileio import atomic_write_text
from damper_control.core.paths import config_path
from damper_control.optim import delay_bound, front, limit, objective, sequence
from damper_control.optim import vehicle_sequence
from damper_control.tools import drive, inproc, plots
from sim_plant import hardware, road as roads, simulate
from sim_plant import scenario
from sim_plant.models import invariant_frequencies, load_plant

KNOWN = (limit.LimitError, sequence.SequenceError, front.FrontError,
         objective.ObjectiveError)


def build_parser():
    p = argparse.ArgumentParser(prog='damper_limit', description=__doc__.splitlines()[0])
    p.add_argument('--out', default='runs/limit', help='output directory (default runs/limit)')
    p.add_argument('--model', default='quarter_car', choices=('quarter_car', 'truck'),
                   help='quarter_car (default) or truck (the bound with its wheelbase delays '
                   'as Pade chains)')
    p.add_argument('--plant-config', metavar='FILE',
                   help='a vehicle configuration (e.g. config/quarter_car_vehicle.yaml): '
                   'every law through its damper map, valve, delay and sensors; the bound '
                   "stays the linear model's")
    p.add_argument('--curve-limits', nargs='*', metavar='LIMIT',
                   help='the curve re-optimised under each limit (travel=M, tyre=N or both, '
                   'comma-separated; default quarter car travel=0.022 travel=0.026 '
                   'tyre=2300, truck travel=0.025 travel=0.03; none given: skip; not on a '
                   'vehicle configuration)')
    p.add_argument('--curve-budget', nargs=2, type=int, default=(12, 15),
                   metavar=('PARTICLES', 'ITERATIONS'),
                   help='PSO budget of each re-optimised curve (default 12 15)')
    p.add_argument('--schedule', metavar='FILE',
                   help="the road-adaptive curve set drawn as a point (default the model's "
                   "config/curves/MODEL_set.yaml; '' skips)")
    p.add_argument('--grade', default='D', help='ISO 8608 class (default D)')
    p.add_argument('--speed', type=float, default=50.0, help='km/h (default 50)')
    p.add_argument('--seeds', type=int, default=8, help='fresh roads per point (default 8)')
    p.add_argument('--seed0', type=int, default=1000, help='first road seed (default 1000)')
    p.add_argument('--duration', type=float, default=60.0, help='s per road (default 60)')
    p.add_argument('--discard', type=float,
                   help="s dropped at the start (default the model's: 3 quarter car, 6 truck)")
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
    p.add_argument('--headline', action='store_true',
                   help='print only the share of the gap of each law as shipped, for the '
                   'ideal quarter car and the truck, each ideal and on its vehicle '
                   "configuration (the README's table); no files")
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


def _lq_document(aug, step, r_t, r_l, args):
    # The clipped-LQ law file (gain at these weights, the Kalman filter at step) as a dict.
    fig = limit.lq(aug, r_t, r_l, limit.RHO_SIM)
    _, values = lq_law.model_values('quarter_car')
    return limit.lq_law_document(aug, step, fig.gain, limit.kalman(aug, step), 'quarter_car',
                                 values, grade=args.grade, speed_kmh=args.speed, r_travel=r_t,
                                 r_tyre=r_l, rho=limit.RHO_SIM)


def _fmt(mc, digits=4):
    m, h = mc
    return f'{m:.{digits}g} ± {h:.2g}'


def _share_text(share):
    """Return a share ``(mean, half-width)`` as ``'14 ± 2 %'``; one that rounds to 0 is 0."""
    # '{:.0f}' prints -0.4 as '-0'; the int of round() has no sign at zero
    m, h = (round(100 * x) if math.isfinite(x) else x for x in share)
    return f'{m} ± {h} %'


def _sequence_part(plant, dt, args):
    # The ideal car's coefficient sequence, or on the vehicle configuration the valve
    # current through map, delay and lag (optim/vehicle_sequence.py); each law's own
    # sequence (coefficient, or current before the valve) is a start.
    seed = args.seed0 + 10 ** 6
    road = roads.white_noise_road(args.grade, args.speed / 3.6, args.sequence_duration, dt,
                                  np.random.default_rng(seed))
    tail = 1.0
    vehicle = not plant.hardware.ideal
    if vehicle:
        vp = vehicle_sequence.make_vehicle_problem(plant, dt, road, args.discard, tail)
        prob = vp.base
    else:
        prob = sequence.make_problem(plant, dt, road, args.discard, tail)
    starts, figs = {}, {}
    for name in ('passive_min', 'passive_max', 'skyhook', 'add', 'sh_add', 'groundhook',
                 'curve'):
        law, params, _ = scenario.strategy_law(scenario.Scenario(strategy=name), plant)
        c_ref = np.full((1, 1), prob.c_ref)
        if vehicle:
            starts[name] = hardware.simulate_batch_hw(plant, dt, road, law, params[None, :],
                                                      seed=seed, c_ref=c_ref)[1][0, :, 0]
            out = vehicle_sequence.evaluate(vp, starts[name])
        else:
            starts[name] = simulate.simulate_batch(plant, dt, road, law, params[None, :],
                                                   c_ref=c_ref).command[0, :, 0]
            out = sequence.evaluate(prob, starts[name])
        figs[name] = (out.a_w, out.travel_rms)
    t_lim = max(t for _, t in figs.values())
    t0 = time.monotonic()
    if vehicle:
        best = vehicle_sequence.optimize_currents(vp, starts, travel_limit=t_lim, n_best=3)
    else:
        best = sequence.optimize_sequence(prob, starts, travel_limit=t_lim, n_best=3)
    t1 = time.monotonic()
    act = sequence.active_optimum(prob, travel_limit=t_lim)
    t2 = time.monotonic()
    return {'road_s': args.sequence_duration, 'seed': seed,
            'variable': 'valve current' if vehicle else 'damping coefficient',
            'travel_limit': t_lim, 'laws': figs,
            'sequence': (best.outcome.a_w, best.outcome.travel_rms, best.start),
            'active': (act.outcome.a_w, act.outcome.travel_rms),
            'seconds': (t1 - t0, t2 - t1)}


def _known_road(seq):
    # The sequence part's figures as the conflict diagram draws them ((travel, a_w) pairs).
    if seq is None:
        return None
    return {'label': f'one known road ({seq["road_s"]:g} s, seed {seq["seed"]})',
            'limit': (seq['sequence'][1], seq['sequence'][0]),
            'active': (seq['active'][1], seq['active'][0]),
            'laws': [(t, a) for a, t in seq['laws'].values()]}


def _table(title, rows, comfort='a_w'):
    lines = ['', f'| {title} | {comfort} (m/s^2) | travel RMS (m) | tyre RMS (N) | best passive '
             'at its travel | causal bound at its (T, L) | share of the gap |',
             '|---|---|---|---|---|---|---|']
    for r in rows:
        flag = " (travel below c_max's)" if r.below_passive_range else ''
        lines.append(f'| {r.name} | {_fmt(r.a_w)} | {_fmt(r.travel, 3)} | {_fmt(r.tyre)} | '
                     f'{r.passive_a_w:.4f}{flag} | {r.bound:.4f} | {_share_text(r.share)} |')
    return lines


def _report(args, rows, defaults, seq, times, title, notes=(), more=None, comfort='a_w'):
    lines = [f'# damper_limit: {title}, class {args.grade}, {args.speed:g} km/h', '',
             f'{args.seeds} fresh roads of {args.duration:g} s per point (seeds {args.seed0}-'
             f'{args.seed0 + args.seeds - 1}), {args.discard:g} s discarded; 95 % intervals '
             '(the share: paired, each road against its own passive line).']
    lines += list(notes)
    lines += (_table('law (as shipped)', defaults, comfort)
              + _table('law (best setting)', rows, comfort))
    if more:
        lines += _table('law (more points)', more, comfort)
    if seq:
        lines += ['', f'## The semi-active limit on one known road ({seq["road_s"]:g} s, seed '
                  f'{seq["seed"]}, travel RMS <= {seq["travel_limit"]:.4f} m)', '',
                  '| | a_w (m/s^2) | travel RMS (m) |', '|---|---|---|',
                  f'| non-causal active optimum | {seq["active"][0]:.4f} | '
                  f'{seq["active"][1]:.4f} |',
                  f'| semi-active sequence of the {seq["variable"]} (from '
                  f'{seq["sequence"][2]}) | '
                  f'{seq["sequence"][0]:.4f} | {seq["sequence"][1]:.4f} |']
        for name, (a, t) in sorted(seq['laws'].items(), key=lambda kv: kv[1][0]):
            lines.append(f'| {name} | {a:.4f} | {t:.4f} |')
        lines += ['', f'Sequence {seq["seconds"][0]:.1f} s, active optimum '
                  f'{seq["seconds"][1]:.1f} s.']
    lines += ['', 'Times (s): ' + ', '.join(f'{k} {v:.1f}' for k, v in times.items()), '']
    return '\n'.join(lines)


# The default limits of the re-optimised curves: about the shipped laws' travel range (the
# truck's tyre loads are the chassis' and hardly move with the cabin dampers).
CURVE_LIMITS = {'quarter_car': ['travel=0.022', 'travel=0.026', 'tyre=2300'],
                'truck': ['travel=0.025', 'travel=0.03']}


def _parse_limits(specs):
    # 'travel=0.022', 'tyre=2300', 'travel=0.024,tyre=2400' -> [(T or None, L or None)]
    out = []
    for spec in specs:
        got = {}
        for part in spec.split(','):
            key, _, val = part.partition('=')
            try:
                v = float(val)
            except ValueError:
                v = math.nan
            if key not in ('travel', 'tyre') or not (math.isfinite(v) and v > 0) or key in got:
                raise errors.UsageError(f'--curve-limits {spec!r}: expected travel=M, tyre=N '
                                        'or both, comma-separated, each > 0')
            got[key] = v
        out.append((got.get('travel'), got.get('tyre')))
    return out


def _file(path, option):
    # A file as given, else under config/ (the defaults name config files).
    if os.path.isfile(path):
        return path
    try:
        return str(config_path(path))
    except FileNotFoundError:
        raise errors.UsageError(f'{option} {path}: no such file') from None


def _load(args):
    # The plant, its dt, the bound's system and a title.
    path = _file(args.plant_config, '--plant-config') if args.plant_config else None
    try:
        plant, dt = load_plant(args.model, path)
    except (OSError, ValueError) as exc:
        raise errors.UsageError(f'--plant-config {args.plant_config}: {exc}') from None
    if plant.name != args.model:
        raise errors.UsageError(f'--plant-config {args.plant_config}: a {plant.name} file, '
                                f'not {args.model}')
    speed = args.speed / 3.6
    if plant.name == 'quarter_car':
        bound = limit.augment(plant, speed, args.grade)
    else:
        bound = delay_bound.augment(plant, speed, args.grade)
    title = plant.name.replace('_', ' ') + (
        ' (ideal)' if plant.hardware.ideal else f' (vehicle configuration {args.plant_config})')
    return plant, dt, bound, title


def _schedule_point(plant, dt, setup, path):
    # The road-adaptive schedule on the diagram's roads: the controller's scheduler per
    # sample (tools.drive), the same roads (front.road_of) and figures.
    figs = []
    for seed in range(setup.n_seeds):
        scn = scenario.Scenario(model=plant.name, strategy='curve', curve=path,
                                road_grade=setup.grade, speed_kmh=setup.speed_kmh,
                                duration=setup.duration, seed=setup.seed0 + seed, dt=dt)
        run, _ = drive.run_scheduled(scn, z=front.road_of(plant, dt, setup, seed))
        figs.append(tuple(f[0] for f in front.law_figures(run.result, dt, setup.discard_s)))
    v = np.array(figs)
    return front.Point('road-adaptive schedule', os.path.basename(path), v[:, 0], v[:, 1],
                       v[:, 2])


# The clipped LQ law as the node runs it on a vehicle configuration: a line of its own,
# the ideal car's three travel weights (x16 is the shipped law file).
NODE_LQ = 'clipped LQ (node, map inverse at the estimated v_d)'
TRAVEL_SCALES = (1.0, 4.0, 16.0)


def _node_lq_line(plant, dt, setup, plant_config, aug, args):
    # The node's own path on the diagram's roads (tools.inproc.run_inproc -> run_faulted):
    # the Kalman filter on the 12-bit positions, the estimated v_d and the accelerometer,
    # c = clip(F_LQ / v_d), that coefficient turned into a valve current by the map's
    # inverse at the estimated v_d (as the passive law is); sensor draws from the road's
    # seed, the same roads and figures as every other point (front.road_of, law_figures).
    # The x1 and x4 laws are written as --write-lq-law writes them, to a scratch directory
    # the node's loader reads (removed at the end; nothing under --out).
    r_t, r_l = _corner_weights(aug, plant)
    points = []
    with tempfile.TemporaryDirectory(prefix='damper_limit_lq_') as scratch:
        for k in TRAVEL_SCALES:
            path = None
            if k != 16.0:
                path = os.path.join(scratch, f'lq_x{k:g}.yaml')
                atomic_write_text(path, yaml.safe_dump(_lq_document(aug, dt, r_t * k, r_l,
                                                                    args), sort_keys=False))
            figs = []
            for seed in range(setup.n_seeds):
                scn = scenario.Scenario(model=plant.name, strategy='clipped_lq',
                                        plant_config=plant_config, lq_file=path,
                                        road_grade=setup.grade, speed_kmh=setup.speed_kmh,
                                        duration=setup.duration, seed=setup.seed0 + seed,
                                        dt=dt)
                run = inproc.run_inproc(scn)
                figs.append(tuple(f[0] for f in front.law_figures(run.result, dt,
                                                                  setup.discard_s)))
            v = np.array(figs)
            points.append(front.Point(NODE_LQ, f'r_travel x{k:g}', v[:, 0], v[:, 1], v[:, 2]))
    return points


HEADLINE = (('quarter_car', None), ('quarter_car', 'quarter_car_vehicle.yaml'),
            ('truck', None), ('truck', 'truck_vehicle.yaml'))
HEADLINE_LAWS = (('skyhook', 'skyhook (SH)'), ('ADD', 'ADD'), ('SH-ADD', 'SH-ADD'),
                 ('groundhook', 'groundhook'), ('curve (shipped)', 'curve (shipped)'))


def _headline(args):
    # Each law as shipped on the four configurations: the rows of the full diagram's
    # "as shipped" table (the same roads, passive line and bounds), nothing else simulated.
    cols = []
    for model, cfg in HEADLINE:
        args.model, args.plant_config = model, cfg
        plant, dt, bound, _ = _load(args)
        discard = args.discard if args.discard is not None else float(
            metrics.comfort_discard_s(plant.name))
        setup = front.Setup(args.grade, args.speed, args.duration, discard, args.seeds,
                            args.seed0, args.sweep)
        diagram = front.lines(plant, dt, setup, shipped_only=True)
        rows = front.gap_table(diagram, bound, front.default_settings(plant))
        cols.append({r.name.split(' c_on=')[0].split(' alpha=')[0].replace(' config', ''): r
                     for r in rows})
    print(f'share of the gap closed, class {args.grade}, {args.speed:g} km/h, {args.seeds} '
          f'roads of {args.duration:g} s (seeds {args.seed0}-{args.seed0 + args.seeds - 1}), '
          'paired 95 %')
    print(f'{"law (as shipped)":<18}{"quarter car":>14}{"qc vehicle":>14}{"truck":>14}'
          f'{"truck vehicle":>15}')
    for key, label in HEADLINE_LAWS:
        cells = [_share_text(c[key].share) for c in cols]
        print(f'{label:<18}' + ''.join(f'{x:>{w}}' for x, w in zip(cells, (14, 14, 14, 15))))
    return 0


def _body(argv):  # noqa: C901 (one tool, its parts in order)
    args = build_parser().parse_args(argv)
    try:
        roads.gq(args.grade)
    except ValueError as exc:
        raise errors.UsageError(str(exc)) from None
    if not (args.speed > 0 and math.isfinite(args.speed)):
        raise errors.UsageError(f'--speed {args.speed}: expected km/h > 0')
    if args.headline:
        return _headline(args)
    plant, dt, bound, title = _load(args)
    if args.discard is None:
        args.discard = float(metrics.comfort_discard_s(plant.name))
    ideal_qc = plant.name == 'quarter_car' and plant.hardware.ideal
    if args.curve_limits is None:
        args.curve_limits = CURVE_LIMITS[plant.name]
    limits = _parse_limits(args.curve_limits) if plant.hardware.ideal else []
    if not ideal_qc and (args.write_lq_law or args.weights is not None):
        raise errors.UsageError('--write-lq-law and --weights are for the ideal quarter car')
    aug = bound
    if args.dt is not None and not (math.isfinite(args.dt) and 0 < args.dt <= 0.01):
        raise errors.UsageError(f'--dt {args.dt}: expected a sample period in (0, 0.01] s')
    if not (math.isfinite(args.travel_scale) and args.travel_scale > 0):
        raise errors.UsageError(f'--travel-scale {args.travel_scale}: expected a factor > 0')
    if args.write_lq_law:
        if args.weights is not None:
            r_t, r_l = _check_weights(args.weights)
        else:
            r_t, r_l = _corner_weights(aug, plant)
        doc = _lq_document(aug, dt if args.dt is None else args.dt, r_t * args.travel_scale,
                           r_l, args)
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
        b = front.bound_function(bound)(*args.bound)
        print(f'damper_limit: causal bound a_w {b:.4f} m/s^2 at travel RMS <= '
              f'{args.bound[0]:g} m, tyre RMS <= {args.bound[1]:g} N ({plant.name})')
        return 0
    setup = front.Setup(args.grade, args.speed, args.duration, args.discard, args.seeds,
                        args.seed0, args.sweep)
    vehicle_qc = plant.name == 'quarter_car' and plant.hardware.damper_map is not None
    seq_on = bool(args.sequence_duration) and (ideal_qc or vehicle_qc)
    if seq_on:
        sequence.pose(plant, dt, np.zeros(int(round(args.sequence_duration / dt)) + 1),
                      args.discard, 1.0)                  # refuse a short road before work
    times = {}
    gains, curve_line, curve_lines, extra, est = [], None, {}, {}, None
    if ideal_qc:
        r_t, r_l = _corner_weights(aug, plant)
        gains = [(f'r_travel x{k:g}', limit.lq(aug, r_t * k, r_l, limit.RHO_SIM).gain)
                 for k in (1.0, 4.0, 16.0)]
        est = limit.kalman(aug, dt)
    train = objective.CurveProblem(
        model=plant.name, form='multipoint', road_grade=args.grade, speed_kmh=args.speed,
        duration=args.duration, road_seeds=(args.seed0 + 500, args.seed0 + 501),
        discard_s=args.discard)
    if args.front and ideal_qc:
        # The curve family's front on two training roads (not the diagram's), then its
        # points re-simulated on the diagram's fresh roads like every other law.
        t0 = time.monotonic()
        ev = objective.build_evaluator(train)
        X, F = front.curve_front(ev, args.front, 12, seed=args.seed0)
        pick = np.unique(np.linspace(0, len(X) - 1, min(6, len(X))).round().astype(int))
        curve_line = ([f'T_train={F[i, 1]:.4f}' for i in pick], ev.pack(X[pick]))
        times['curve front'] = time.monotonic() - t0
    if limits:
        t0 = time.monotonic()
        labels, packed, ok = front.curves_under_limits(train, limits, *args.curve_budget,
                                                       seed=args.seed0)
        curve_lines['curve (re-optimised under limits)'] = (
            [lab + ('' if f else ' (infeasible on training)') for lab, f in zip(labels, ok)],
            packed)
        times['curves under limits'] = time.monotonic() - t0
    if not plant.hardware.ideal:
        # The curve optimize_curve found for this model's vehicle configuration, a point.
        vehicle_curve = str(config_path(f'curves/{plant.name}_vehicle_D.yaml'))
        law, params, _ = scenario.strategy_law(scenario.Scenario(
            model=plant.name, strategy='curve', curve=vehicle_curve), plant)
        extra['curve (re-optimised on the vehicle)'] = (law, params)
    t = time.monotonic()
    diagram = front.lines(plant, dt, setup, extra=extra, lq_gains=gains, curve_line=curve_line,
                          estimator=est, curve_lines=curve_lines)
    times['diagram'] = time.monotonic() - t
    if vehicle_qc:
        t = time.monotonic()
        diagram[NODE_LQ] = _node_lq_line(plant, dt, setup,
                                         _file(args.plant_config, '--plant-config'), aug, args)
        times['clipped LQ (node)'] = time.monotonic() - t
    if args.schedule != '' and plant.hardware.ideal:
        t = time.monotonic()
        path = _file(args.schedule or f'curves/{plant.name}_set.yaml', '--schedule')
        diagram['road-adaptive schedule'] = [_schedule_point(plant, dt, setup, path)]
        times['schedule'] = time.monotonic() - t
    t = time.monotonic()
    rows = front.gap_table(diagram, bound)
    defaults = front.gap_table(diagram, bound, front.default_settings(plant))
    more_names = [(line, p.setting) for line in diagram
                  if line.startswith(('curve (re-', 'road-')) for p in diagram[line]]
    more = front.gap_table(diagram, bound, more_names) if more_names else []
    times['bounds'] = time.monotonic() - t
    seq = None
    if seq_on:
        t = time.monotonic()
        seq = _sequence_part(plant, dt, args)
        times['sequence'] = time.monotonic() - t
    figs = {}
    if not args.no_figures:
        t = time.monotonic()
        passive = diagram['passive']
        tr = np.linspace(min(p.travel.mean() for p in passive) * 0.6,
                         max(p.travel.mean() for p in passive) * 1.2,
                         12 if plant.name == 'quarter_car' else 6)
        line = (tr, front.bound_line(bound, tr))
        c = np.linspace(plant.c_min, plant.c_max, 40)
        if plant.name == 'quarter_car':
            pf = [limit.passive_figures(aug, ci) for ci in c]
            passive_line = tuple(np.array([getattr(f, k) for f in pf])
                                 for k in ('travel', 'tyre', 'a_w'))
        else:
            pf = [delay_bound.passive_figures(bound, ci) for ci in c]
            passive_line = (np.array([f.worst_travel for f in pf]),
                            np.array([f.worst_tyre for f in pf]),
                            np.array([f.comfort for f in pf]))
        figs['conflict'] = plots.conflict_diagram(
            front.summary(diagram), passive_line, line,
            [(r.travel[0], r.tyre[0], r.bound) for r in rows], title,
            'cabin overall VTV' if plant.name == 'truck' else
            'Wk-weighted body acceleration a_w', _known_road(seq))
        if ideal_qc:
            freqs = np.geomspace(0.5, 30.0, 36)
            figs['transmissibility'] = plots.law_transmissibility(
                freqs, front.stepped_sine(plant, dt, freqs), invariant_frequencies(plant))
        times['figures'] = time.monotonic() - t
    text = _report(args, rows, defaults, seq, times, title, _notes(plant, bound), more,
                   'VTV' if plant.name == 'truck' else 'a_w')

    def plain_rows(rs):
        return [{'name': r.name, 'a_w': list(r.a_w), 'travel': list(r.travel),
                 'tyre': list(r.tyre), 'best_passive_a_w': r.passive_a_w, 'bound': r.bound,
                 'share': list(r.share)} for r in rs]
    data = {'model': plant.name, 'plant_config': args.plant_config,
            'best_settings': plain_rows(rows), 'shipped_settings': plain_rows(defaults),
            'more_points': plain_rows(more), 'sequence': seq}
    os.makedirs(args.out, exist_ok=True)
    if figs:
        plots.write_figures(args.out, figs)
    atomic_write_text(os.path.join(args.out, 'limit.yaml'),
                      yaml.safe_dump(_plain(data), sort_keys=False))
    atomic_write_text(os.path.join(args.out, 'limit.md'), text)
    print(text)
    print(f'damper_limit: wrote {args.out}/limit.md')
    return 0


def _notes(plant, bound):
    # What the bound column is, on this model and configuration.
    out = []
    if plant.name == 'truck':
        out += ['', "Comfort: the cabin's overall VTV (m/s^2); travel: the worst mount's, "
                "tyre: the worst tyre's RMS. Bound: the causal LQ bound with each "
                f'wheelbase delay as [{delay_bound.PADE_ORDER}/{delay_bound.PADE_ORDER}] Pade '
                f'sections ({bound.sections} per model, {bound.n} states; largest error '
                f'|H - e^(-j w tau)| = {bound.pade_error:.1e} up to {bound.f_top:g} Hz).']
    if not plant.hardware.ideal:
        out += ['', 'Every law through the damper map, valve, delay and sensors; passive = '
                "the passive law through the map. Bound: the linear model's causal LQ bound "
                '(any causal force: it holds here too, but no law on this damper can reach '
                'it).']
    return out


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
