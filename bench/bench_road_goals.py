"""The goals of road adaptation on real roads (issue 24), on fresh road seeds.

Each figure comes from runs of :func:`damper_control.tools.drive.run_scheduled` (the
model's curve set, the schedule of config/controller.yaml ``road_schedule``) on seeds
8000 + i (never used for optimizing or tuning). Comparisons are paired per seed: the mean
relative change with its 95 % t interval
(:func:`damper_control.tools.analysis.paired_change`). A road of any Gq is a class road
scaled in height (the plants are linear in the road: x 2^d in height is d classes in Gq).

- ``uniform``: roads drawn uniformly in log Gq over B-E (q in [0.5, 4.5)), at a speed
  drawn from the set's range: comfort of the schedule against the oracle (the true q
  given, the same blend), and the share of runs meeting the working-space limit
  (``constraint.max_travel_rms``) for each;
- ``class A``: a class A road (q = 0), the schedule against the class B cell (oracle q=1);
- ``events``: one 50 mm pothole (0.5 m long) at 10 s on a class B road: the time the
  scheduling variable lies more than 0.25 class from the same seed's run without it
  (either way, and above it: the way an event can move it; below it is the estimate
  standing still while the event and its ringing are kept out);
- ``steps``: B -> D and D -> B at 14 s (a route, 50 km/h): the time until the scheduling
  variable is in the new class's band and stays there for 2 s;
- ``bias``: the window estimate against the true q in classes (log4 of the Gq ratio) on
  class B-E roads: bias and scatter per window, for the model and with +/-20 % payload
  (the quarter car's sprung mass, the truck's chassis ``truck.m_f``), not told (the
  node's nominal table) and told (the loaded plant's table, ``road_response_file``).
  ``--plant-config`` runs every goal on another plant file (a vehicle configuration:
  map, valve, delay, ADC, stepped as the file says); there the bias is also given with
  the commanded coefficient taken as applied (``know_damper=False``).

``--seed0`` moves every seed (fresh roads for a new round); ``--schedule KEY=VALUE``
changes a ``road_schedule`` setting for the run (e.g. ``q_rate_up=4``).

Comfort: the Wk-weighted RMS of the sprung acceleration (quarter car) or the body's VTV
(truck, as bench_mixed_drive), after ``--settle`` s (7: the schedule's warm-up, a window
and the blend on the hardest default cell, is left out; the oracle has none); estimates
after ``--discard`` s plus a window. Usage: ``python
bench/bench_road_goals.py [--model quarter_car] [--seeds 6] [--duration 20] [--only
uniform,events]``. Short runs where CPU is scarce: the figures carry their intervals.
"""

import argparse
import contextlib
import dataclasses
import io
import math
import os
import re
import sys
import tempfile
import time

import numpy as np
from scipy import stats

from damper_control.core import metrics, road_schedule
from damper_control.core.curve_set import load_curve_set
from damper_control.core.fileio import atomic_write_text, check_apart
from damper_control.core.paths import config_path
from damper_control.optim.objective import has_rotation
from damper_control.tools import drive
from damper_control.tools.analysis import paired_change
from sim_plant.models import model_config_path, read_plant_params
from sim_plant.road import build_road
from sim_plant.scenario import load_scenario_plant, Scenario

SEED0 = 8000
LETTERS = 'ABCDEFGH'


def comfort(res, discard):
    """Wk RMS of the heave (or the VTV of a body that rolls and pitches) after discard s."""
    fs = 1.0 / res.dt
    lo = int(round(discard * fs))
    if has_rotation(res.plant):
        body = np.moveaxis(res.body_accel, -1, 1)
        axes = (('z', 'Wk'), ('roll', 'We'), ('pitch', 'We'))
        acc = {ax: metrics.weight(body[:, j], fs, k) for j, (ax, k) in enumerate(axes)}
    else:
        acc = {'z': metrics.weight(res.sprung_accel, fs, 'Wk')}
    return float(metrics.overall_vtv({ax: metrics.rms(x[:, lo:], axis=1)
                                      for ax, x in acc.items()})[0])


def travel(res, discard):
    """Return the largest damper travel RMS over the dampers (m) after discard s."""
    lo = int(round(discard / res.dt))
    return float(np.max(metrics.rms(res.deflection[0, lo:, :], axis=0)))


def road_at(args, q, speed, seed, event=None, overrides=()):
    """Return ``(scenario, z)``: a road of class coordinate q (a class road scaled)."""
    k = min(max(int(math.floor(q + 0.5)), 0), 7)
    scn = Scenario(model=args.model, strategy='curve', curve=args.set, road_grade=LETTERS[k],
                   speed_kmh=float(speed), duration=args.duration, seed=seed,
                   plant_config=args.plant_config, plant_overrides=tuple(overrides))
    plant, filled = load_scenario_plant(scn)
    z = build_road(filled, plant) * 2.0 ** (q - k)
    if event is not None:  # a pothole (depth > 0) or a bump: a cosine, on every wheel
        t0, depth, length = event
        u = speed / 3.6
        t = np.arange(z.shape[0]) * filled.dt
        for i, d in enumerate(plant.road_delays):
            x = (t - t0 - d / u) * u
            inside = (x >= 0) & (x <= length)
            z[inside, i] -= depth * 0.5 * (1 - np.cos(2 * np.pi * x[inside] / length))
    return scn, z


def _line(name, values, refs):
    m, lo, hi, n = paired_change(np.array(values), np.array(refs))
    return f'  {name}: {m:+.2f} % [{lo:+.2f}, {hi:+.2f}] (n = {n})'


def uniform(args, cset, rng):
    """Schedule vs oracle on roads uniform in log Gq over B-E; the travel limit kept."""
    limit = cset.constraint.get('max_travel_rms', math.inf)
    s_lo, s_hi = float(cset.speeds_kmh[0]), float(cset.speeds_kmh[-1])
    sch, orc, keep_s, keep_o = [], [], 0, 0
    for i in range(args.seeds):
        q = rng.uniform(0.5, 4.5)
        speed = rng.uniform(s_lo, s_hi)
        scn, z = road_at(args, q, speed, args.seed0 + i)
        a = drive.run_scheduled(scn, z=z, params=args.params)[0].result
        b = drive.run_scheduled(scn, z=z, params=args.params, oracle=q)[0].result
        sch.append(comfort(a, args.settle))
        orc.append(comfort(b, args.settle))
        keep_s += travel(a, args.settle) <= limit
        keep_o += travel(b, args.settle) <= limit
    print('uniform log Gq over B-E, speed uniform over the set (comfort, schedule vs oracle):')
    print(_line('schedule vs oracle', sch, orc))
    print(f'  travel limit {limit} m kept: schedule {keep_s}/{args.seeds}, oracle '
          f'{keep_o}/{args.seeds}')


def class_a(args, cset, rng):
    """Compare the schedule on a class A road with the smoothest (class B) cell."""
    sch, ref = [], []
    for i in range(args.seeds):
        scn, z = road_at(args, 0.0, 50.0 + 20.0 * (i % 3), args.seed0 + 100 + i)
        sch.append(comfort(drive.run_scheduled(scn, z=z, params=args.params)[0].result,
                           args.settle))
        ref.append(comfort(drive.run_scheduled(scn, z=z, params=args.params,
                                               oracle=1.0)[0].result, args.settle))
    print('class A road (comfort, schedule vs the class B cell):')
    print(_line('schedule vs B cell', sch, ref))


def events(args, cset, rng):
    """Time a 50 mm pothole on class B moves the scheduling variable > 0.25 class."""
    times, ups, peaks = [], [], []
    for i in range(args.seeds):
        seed = args.seed0 + 200 + i
        scn, z0 = road_at(args, 1.0, 50.0, seed)
        _, z1 = road_at(args, 1.0, 50.0, seed, event=(10.0, 0.05, 0.5))
        q0 = drive.run_scheduled(scn, z=z0, params=args.params)[1].q
        tr = drive.run_scheduled(scn, z=z1, params=args.params)[1]
        d = tr.q - q0
        times.append(float(np.sum(np.abs(d) > 0.25)) * (tr.t[1] - tr.t[0]))
        ups.append(float(np.sum(d > 0.25)) * (tr.t[1] - tr.t[0]))
        peaks.append(float(np.nanmax(np.abs(d))))
    print('one 50 mm pothole on a class B road (paired with the run without it):')
    print(f'  time moved > 0.25 class either way: {_stats(times)} s; largest move: '
          f'{_stats(peaks)} class')
    # Up: a harder curve than the road without the event gets (what an event can cause);
    # down: the estimate held while the event is kept out, the road under it unseen.
    print(f'  time moved > 0.25 class up: {_stats(ups)} s')


def _stats(x):
    x = np.asarray(x)
    return f'median {np.median(x):.2f}, max {x.max():.2f}, per seed {np.round(x, 2).tolist()}'


def steps(args, cset, rng):
    """B -> D and D -> B at 14 s: the time until the schedule is in the new class's band."""
    for a, b in (('B', 'D'), ('D', 'B')):
        lags = []
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, 'step.yaml')
            with open(path, 'w', encoding='utf-8') as f:
                f.write(f'route:\n  name: step\n  segments:\n'
                        f'    - {{grade: {a}, speed_kmh: 50, duration_s: 14}}\n'
                        f'    - {{grade: {b}, speed_kmh: 50, duration_s: 10}}\n')
            for i in range(args.seeds):
                scn = Scenario(model=args.model, strategy='curve', curve=args.set, route=path,
                               seed=args.seed0 + 300 + i, plant_config=args.plant_config)
                tr = drive.run_scheduled(scn, params=args.params)[1]
                band = np.abs(tr.q - LETTERS.index(b)) <= 0.5
                hold = int(round(2.0 / (tr.t[1] - tr.t[0])))
                idx = [j for j in np.where(tr.t > 14.0)[0] if np.all(band[j:j + hold])]
                lags.append(tr.t[idx[0]] - 14.0 if idx else math.inf)
        print(f'{a} -> {b} at 14 s, 50 km/h: time to the new band: {_stats(lags)} s')


def _payload_cases(model):
    """Return the +/-20 % payload cases ``[(name, overrides, told)]`` (truck: the chassis)."""
    key = 'quarter_car.sprung_mass' if model == 'quarter_car' else 'truck.m_f'
    section, _, name = key.partition('.')
    m0 = float(read_plant_params(str(model_config_path(model)))[section][name])
    cases = []
    for f in (0.8, 1.2):
        over = ((key, f * m0),)
        cases += [(f'{key} {100 * (f - 1):+.0f} %, not told', over, False),
                  (f'{key} {100 * (f - 1):+.0f} %, told', over, True)]
    return cases


def bias(args, cset, rng):
    """Window estimate vs the true q in classes: ideal or vehicle, +/-20 % payload."""
    # The node's table (the nominal plant): a payload the estimator is not told of; told,
    # the estimator has the table of the plant as it is (road_response_file).
    nominal = road_schedule.load_response_table(args.model)
    cases = [('as configured', (), False, True)]
    if args.plant_config:  # the damper that acts, or the commanded coefficient
        cases.append(('commanded coefficient taken as applied', (), False, False))
    if not args.no_payload:
        cases += [(n, o, t, True) for n, o, t in _payload_cases(args.model)]
    print(f'estimate bias and scatter in classes (log4 Gq_hat / Gq), '
          f'{"ideal plant" if not args.plant_config else args.plant_config}, 4 s windows '
          "(bias: mean over windows, [95 % t interval over the seeds' means]):")
    for name, over, told, know in cases:
        errs = []
        for i in range(args.seeds):
            q = 1.0 + (i % 4)  # B..E centres
            scn, z = road_at(args, q, 50.0 + 20.0 * (i % 3), args.seed0 + 400 + i,
                             overrides=over)
            tr = drive.run_scheduled(scn, z=z, params=args.params,
                                     table=None if told else nominal, know_damper=know)[1]
            ok = np.isfinite(tr.gq) & (tr.t > args.discard + 4.0)
            errs.append(np.log(tr.gq[ok] / (16e-6 * 4.0 ** q)) / math.log(4.0))
        e = np.concatenate(errs)
        per_seed = np.array([x.mean() for x in errs])
        half = stats.t.ppf(0.975, per_seed.size - 1) * per_seed.std(ddof=1) / math.sqrt(
            per_seed.size)
        print(f'  {name}: bias {e.mean():+.3f} class [{per_seed.mean() - half:+.3f}, '
              f'{per_seed.mean() + half:+.3f}], scatter {e.std():.3f} class per window '
              f'({e.size} windows, {args.seeds} seeds)')


GOALS = {'uniform': uniform, 'class_a': class_a, 'events': events, 'steps': steps,
         'bias': bias}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--model', default='quarter_car')
    ap.add_argument('--set', default=None)
    ap.add_argument('--plant-config', default=None, help='plant file for every run')
    ap.add_argument('--seeds', type=int, default=6)
    ap.add_argument('--seed0', type=int, default=SEED0, help='first road seed (fresh '
                    'seeds: one never used before)')
    ap.add_argument('--no-payload', action='store_true', help='bias: no payload rows')
    ap.add_argument('--schedule', action='append', default=[], metavar='KEY=VALUE',
                    help='a road_schedule setting for this run (e.g. q_rate_up=4)')
    ap.add_argument('--duration', type=float, default=20.0, help='s per run')
    ap.add_argument('--discard', type=float, default=3.0, help='s')
    ap.add_argument('--settle', type=float, default=7.0, help='s left out of the comfort '
                    'comparisons with the oracle: the warm-up (a full window, then the '
                    'blend) runs the default curve, the oracle none')
    ap.add_argument('--only', default=','.join(GOALS))
    ap.add_argument('--save', default=None, help='also write what it prints to FILE')
    ap.add_argument('--report', default=None, nargs='+', metavar='FILE',
                    help='print saved measurements (--save), simulating nothing: what '
                    'docs/road_adaptive.md shows')
    ap.add_argument('--table', action='store_true', help='with --report: print the goal '
                    "table of the files' figures instead (a column per model and plant)")
    args = ap.parse_args(argv)
    for f in args.report or ():
        if not os.path.isfile(f):
            ap.error(f'--report {f}: no such file (the files --save wrote: docs/figures/'
                     'road_goals_*.txt)')
    if args.table:
        if not args.report:
            ap.error('--table needs --report FILE...')
        try:
            table = goal_table([_read(f) for f in args.report])
        except ValueError as exc:
            ap.error(f'--table: {exc}')
        print(table)
        return
    if args.report:
        for f in args.report:
            saved_run(f, None, None)
        return
    try:
        args.params = schedule_of(args.schedule)
    except ValueError as exc:
        ap.error(f'--schedule: {exc}')
    check_save(ap, args.save, [('--set', args.set),
                               ('--plant-config', args.plant_config)])
    saved_run(None, args.save, lambda: _run(args))


def schedule_of(settings):
    """Return config/controller.yaml's ScheduleParams with ``KEY=VALUE`` settings applied.

    ValueError (one line) for a setting out of form, an unknown key or a value the
    parameters refuse.
    """
    params = road_schedule.schedule_params()
    changes = {}
    for a in settings:
        key, sep, value = a.partition('=')
        if not sep or key not in params.__dataclass_fields__:
            raise ValueError(f'{a!r}: expected KEY=VALUE with KEY one of '
                             f'{", ".join(params.__dataclass_fields__)}')
        try:
            changes[key] = float(value)
        except ValueError:
            raise ValueError(f'{a!r}: {value!r} is not a number') from None
    return dataclasses.replace(params, **changes)


def _read(path):
    with open(path, encoding='utf-8') as f:
        return f.read()


# --- the goal table of saved measurements (docs/road_adaptive.md) ----------------------------

_NUM = r'[+-]?\d+(?:\.\d+)?'
_HEAD = re.compile(r'^(?P<model>\w+), (?P<set>\S+), (?P<plant>ideal plant|\S+), seeds from '
                   r'(?P<seed0>\d+), (?P<n>\d+) seeds x (?P<dur>\d+(?:\.\d+)?) s')
_CHANGE = rf'(?P<m>{_NUM}) % \[(?P<lo>{_NUM}), (?P<hi>{_NUM})\] \(n = (?P<n>\d+)\)'
_TIMES = rf'median (?P<med>{_NUM}), max (?P<max>{_NUM}), per seed \[(?P<seeds>[^\]]*)\]'
_STEP = ' at 14 s, 50 km/h: time to the new band: '
_PATTERNS = {key: re.compile('^' + pat) for key, pat in (
    ('uniform', '  schedule vs oracle: ' + _CHANGE),
    ('limit', r'  travel limit \S+ m kept: schedule (?P<s>\d+)/(?P<n>\d+), oracle (?P<o>\d+)'),
    ('class_a', '  schedule vs B cell: ' + _CHANGE),
    ('pothole_up', '  time moved > 0.25 class up: ' + _TIMES),
    ('pothole_either', '  time moved > 0.25 class either way: ' + _TIMES),
    ('B->D', 'B -> D' + _STEP + _TIMES),
    ('D->B', 'D -> B' + _STEP + _TIMES),
    ('bias', rf'  (?P<case>[^:]+): bias (?P<m>{_NUM}) class \[(?P<lo>{_NUM}), (?P<hi>{_NUM})\], '
     rf'scatter (?P<sc>{_NUM}) class per window'))}
# (row label, target, key); key 'bias:<case>' a bias line of that case.
ROWS = (
    ('uniform log Gq over B-E, random speed: comfort vs the oracle', 'within 0.5 %', 'uniform'),
    ('... travel limit kept', 'as the oracle', 'limit'),
    ('class A road: comfort vs the class B cell', 'within 0.5 %', 'class_a'),
    ('50 mm pothole on B: time q lies > 0.25 class above the run without it', '<= 1 s',
     'pothole_up'),
    ('... either way (below: the estimate held while the event is kept out)', '',
     'pothole_either'),
    ("B -> D at 50 km/h: q in D's band and stays 2 s", '<= 3 s', 'B->D'),
    ('D -> B', '<= 6 s', 'D->B'),
    ('estimate bias, B-E centres, 4 s windows (scatter per window)', 'within 0.1 class',
     'bias:as configured'),
    ('... the commanded coefficient taken as applied', '',
     'bias:commanded coefficient taken as applied'),
    ('... payload -20 %, not told / told', 'within 0.1 class', 'payload:-20'),
    ('... payload +20 %, not told / told', 'within 0.1 class', 'payload:+20'),
)
COLUMNS = (('quarter_car', False, 'quarter car'),
           ('quarter_car', True, 'quarter car, vehicle file'),
           ('truck', False, 'truck'), ('truck', True, 'truck, vehicle file'))


def parse_saved(text):
    """Return one saved measurement's figures: ``(model, vehicle, tag, {key: [match]})``.

    ``vehicle``: run on a plant file (not the ideal plant); ``tag``: its first seed and run
    length, as the goal table names it. ValueError if the first line is not a
    bench_road_goals header.
    """
    lines = text.splitlines()
    head = _HEAD.match(lines[0]) if lines else None
    if head is None:
        raise ValueError('not a saved bench_road_goals measurement (no header line)')
    found = {}
    for line in lines[1:]:
        for key, pat in _PATTERNS.items():
            m = pat.match(line)
            if m:
                found.setdefault(key, []).append(m)
    tag = f"seeds from {head['seed0']}, {float(head['dur']):g} s runs"
    return head['model'], head['plant'] != 'ideal plant', tag, found


def _seeds(m):
    return np.array([float(x) for x in m['seeds'].split(',')])


def _cell(key, matches):
    """One cell's text from the matches of its key in one file (None if none)."""
    if key in ('uniform', 'class_a'):
        m = matches.get(key)
        return m and f'{m[0]["m"]} % [{m[0]["lo"]}, {m[0]["hi"]}] (n {m[0]["n"]})'
    if key == 'limit':
        m = matches.get(key)
        return m and f'{m[0]["s"]}/{m[0]["n"]} (oracle {m[0]["o"]}/{m[0]["n"]})'
    if key in ('pothole_up', 'pothole_either', 'B->D', 'D->B'):
        m = matches.get(key)
        if not m:
            return None
        x = _seeds(m[0])
        limit = 1.0 if key.startswith('pothole') else (3.0 if key == 'B->D' else 6.0)
        return (f'median {m[0]["med"]}, max {m[0]["max"]} s, {int(np.sum(x > limit))} of '
                f'{x.size} over {limit:g} s')
    bias = {m['case']: m for m in matches.get('bias', ())}
    if key.startswith('bias:'):
        m = bias.get(key[5:])
        return m and f'{m["m"]} [{m["lo"]}, {m["hi"]}] ({m["sc"]})'
    sign = key.split(':')[1]
    pair = [m for case, m in bias.items() if f' {sign} %, ' in case]
    if len(pair) != 2:
        return None
    untold, told = sorted(pair, key=lambda m: m['case'].endswith(', told'))
    return f'{untold["m"]} / {told["m"]}'


def goal_table(texts):
    """Return the markdown goal table of saved measurements (docs/road_adaptive.md).

    A column per model and plant (ideal, vehicle file); a cell holds every file's figure of
    its goal, in the order given, tagged with the file's first seed and run length where
    there are several.
    """
    parsed = [parse_saved(t) for t in texts]
    lines = ['goal table of the saved measurements (bench_road_goals.py --table):', '',
             '| goal | target | ' + ' | '.join(c[2] for c in COLUMNS) + ' |',
             '|---|---|' + '---|' * len(COLUMNS)]
    for label, target, key in ROWS:
        cells = []
        for model, vehicle, _ in COLUMNS:
            got = [(tag, _cell(key, found)) for m, v, tag, found in parsed
                   if (m, v) == (model, vehicle)]
            got = [(tag, c) for tag, c in got if c]
            if len(got) > 1:
                cells.append('; '.join(f'{c} ({tag})' for tag, c in got))
            else:
                cells.append(got[0][1] if got else '')
        lines.append(f'| {label} | {target} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def check_save(ap, path, inputs=()):
    """Refuse (``ap.error``, before any work) a ``--save`` path that cannot be written.

    Its directory missing, the path a directory, or the path meeting an input
    (``(option, path)`` pairs, as :func:`~damper_control.core.fileio.check_apart` takes
    them).
    """
    if path and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
        ap.error(f'--save {path}: no such directory (checked before any work)')
    if path and os.path.isdir(path):
        ap.error(f'--save {path}: is a directory (checked before any work)')
    try:
        check_apart([('--save', path)], inputs, error=ValueError)
    except ValueError as exc:
        ap.error(str(exc))


def saved_run(report, save, run):
    """Print the saved file ``report``, or call ``run()`` (its output also into ``save``)."""
    if report:
        with open(report, encoding='utf-8') as f:
            print(f.read(), end='')
        return
    out = io.StringIO()
    with contextlib.redirect_stdout(_Tee(sys.stdout, out)):
        run()
    if save:
        atomic_write_text(save, out.getvalue())


class _Tee:
    """A stdout that writes to two streams."""

    def __init__(self, *streams):
        self.streams = streams

    def write(self, text):
        """Write text to every stream."""
        for s in self.streams:
            s.write(text)
        return len(text)

    def flush(self):
        """Flush every stream."""
        for s in self.streams:
            s.flush()


def _run(args):
    """Measure the goals of ``--only`` (printing as it goes)."""
    args.set = args.set or str(config_path('curves', f'{args.model}_set.yaml'))
    cset = load_curve_set(args.set)
    params = args.params
    print(f'{args.model}, {os.path.relpath(args.set)}, '
          f'{args.plant_config or "ideal plant"}, seeds from {args.seed0}, {args.seeds} '
          f'seeds x {args.duration} s, schedule {dataclasses.asdict(params)}; load '
          f'{os.getloadavg()[0]:.1f}', flush=True)
    rng = np.random.default_rng(args.seed0)
    for name in args.only.split(','):
        t0 = time.monotonic()
        GOALS[name](args, cset, rng)
        print(f'  ({time.monotonic() - t0:.0f} s)', flush=True)


if __name__ == '__main__':
    main()
