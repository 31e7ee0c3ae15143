"""optimize_curve: find a damping curve by PSO for a model, road and speed; write its file.

The output is a ROS 2 parameter file (``controller_node --ros-args --params-file FILE``,
``run_scenario --curve FILE``) carrying its provenance, with the convergence history as CSV
beside it (``FILE`` without ``.yaml`` plus ``.history.csv``). Both are written atomically.

Roads: ``--road-seeds K`` roads with the seeds ``seed, seed + 1, ..., seed + K - 1`` (the
road ``run_scenario --seed S`` drives); the swarm draws from
``numpy.random.default_rng([seed, 2])``. Same arguments, same file (but the date).

The passive references (c_min, c_max, the best constant in [c_min, c_max]) are evaluated on
the same roads, through the same kernel path as the curve (as flat curves), so that the
gains in the provenance are differences of shape only.

Working-space margin (``--travel-margin-z z`` with ``--max-travel-rms L``). A curve that
meets L on its training roads sits on L there, so on a fresh road of the same class and
speed its travel RMS exceeds L about half the time. With a margin, each curve (each cell) is
optimized under a design limit instead:

    L_design = max(L / (1 + z cv), travel RMS of c_max on the training roads)
    cv^2 = cv_w^2 (1 + W / (K (T - discard)))

cv_w is the seed-to-seed coefficient of variation of the travel RMS over a window of W =
``--margin-window`` s, measured for the best constant damper under L on ``--margin-roads``
roads (seeds ``MARGIN_SEED0 + seed + i``, none a training road); the second term is the
noise of the training estimate (K roads of T s: variance ~ 1 / length). A window then meets
L with probability about Phi(z) (normal approximation). Where even c_max cannot meet
L / (1 + z cv), the design limit is c_max's travel plus 1 % (``CAP_SLACK``: about the
hardest the damper can do; the provenance says so, with the probability that remains).
The provenance of every curve has the spread, the design limit and
``p_window_within_limit``. With a margin, the best constant under the design limit (a flat
multipoint curve) is one particle of the initial swarm.

A curve that misses its constraints is written as ``FILE.partial.yaml`` (``feasible:
false``), not as ``FILE``, unless ``--allow-infeasible``. An existing ``FILE`` is replaced
only with ``--overwrite``.

Curve sets: ``--speeds 30,50,70,90`` with ``--grades B,C,D,E`` optimizes every (class,
speed) cell, one after the other (each through the executor of ``--workers`` / ``--dask``,
progress ``cell i/n``), writes each cell's curve and history to ``FILE.cells/`` and then the
curve set ``FILE`` (:mod:`damper_control.core.curve_set`): the cells, the constraint they
meet (``--max-travel-rms``, ``--max-tyre-load-rms``) and each cell's provenance. A cell
file already complete for the same command (``--note``, ``--overwrite``, ``--quiet`` aside)
is reused: a stopped grid resumes. A cell that misses its constraints leaves the set
unwritten (exit 1) unless ``--allow-infeasible``.

Exit codes (damper_control.cli.errors): 0 done; 1 done but some curve misses its
constraints, or an error (one line; ``--debug`` for the traceback); 2 bad argument or
unwritable output (before any work); 130 interrupted (Ctrl-C) or 143 terminated (SIGTERM):
the finished grades are complete, the running one's best so far is in
``FILE.partial.yaml``, no half file anywhere.
"""

import argparse
import csv
import dataclasses
from datetime import datetime, timezone
import io
import math
import os
import shlex
import signal
import sys
import tempfile
import time

import numpy as np
from scipy import stats

from damper_control.cli import errors, run_scenario
from damper_control.core import curve_set as cs_mod, curves
from damper_control.core.fileio import atomic_write_text
from damper_control.core.metrics import describe_comfort
from damper_control.optim import objective as obj_mod, pso
from damper_control.tools.scenario import (load_scenario_plant, memory_budget, n_steps_of,
                                           run_bytes, Scenario, ScenarioError, size_error)
from sim_plant.models import load_plant, MODELS
from sim_plant.road import gq

SCHEDULES = ('paper', 'linear', 'constant', 'ours')
PSO_STREAM = 2
HISTORY_COLUMNS = ('iteration', 'phase', 'best_cost', 'feasible', 'inertia', 'nfev', 'spread',
                   'restarts')


PROG = 'optimize_curve'
# More local processes than this per CPU only add start-up time and memory.
WORKERS_PER_CPU = 4
# Far past any budget that ends (500 iterations of 10 particles over 50 s take minutes); a
# larger number is a typo, refused rather than run for weeks.
MAX_ITERATIONS = 10 ** 6
MAX_ROAD_SEEDS = 1000
# The roads the travel spread is measured on start here (+ --seed): far from the training
# roads (seed, seed + 1, ...) and from the benches' fresh roads (5000, 6000, 7000 on).
MARGIN_SEED0 = 1000
# A design limit capped at c_max's travel keeps this slack, so that the swarm need not hit
# the corner of its box exactly to be feasible.
CAP_SLACK = 0.01
UsageError = errors.UsageError


def build_parser():
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    p.add_argument('--model', choices=list(MODELS),
                   help="default: the --plant-config file's model, else quarter_car")
    p.add_argument('--plant-config', metavar='FILE',
                   help='plant parameter file in place of config/<model>.yaml, e.g. '
                   'config/quarter_car_vehicle.yaml: optimize with the damper map, valve '
                   'and sensors in the loop')
    p.add_argument('--set', action='append', default=[], metavar='SECTION.NAME=VALUE',
                   help='override a plant parameter (repeatable), e.g. '
                   'damper.valve_time_constant=0.02')
    p.add_argument('--form', default='multipoint', choices=list(curves.FORMS))
    p.add_argument('--road-grade', help='ISO 8608 class A..H (default D)')
    p.add_argument('--grades', help='comma-separated classes, one curve each, e.g. B,C,D,E '
                   '(replaces --road-grade; --out may contain {grade})')
    p.add_argument('--speed-kmh', type=float, default=50.0)
    p.add_argument('--speeds', help='comma-separated speeds (km/h): optimize a curve set, one '
                   'cell per (grade, speed), written to --out as one curve-set file')
    p.add_argument('--note', help='curve set: a remark kept in the provenance (e.g. why the '
                   'budget is reduced); it does not change the optimization')
    p.add_argument('--default-grade', default='D',
                   help='curve set: the fallback class (default D; must be one of --grades)')
    p.add_argument('--default-speed', type=float,
                   help='curve set: the fallback speed (km/h) when the speed is unknown '
                   '(default: the grid speed nearest 50; must be one of --speeds)')
    p.add_argument('--duration', type=float, default=50.0, help='s of road per evaluation')
    p.add_argument('--dt', type=float, help='s (default: the model config, 0.001)')
    p.add_argument('--discard', type=float, default=None,
                   help='s of start-up transient left out of every figure (default: 3 for '
                   'the quarter car, 6 for the truck)')
    p.add_argument('--road-seeds', type=int, default=1,
                   help='number of roads the figures are averaged over (default 1)')
    p.add_argument('--iterations', type=int, default=500, help='PSO iteration budget')
    p.add_argument('--particles', type=int, default=10)
    p.add_argument('--seed', type=int, default=1, help='road and swarm seed')
    p.add_argument('--schedule', default='ours', choices=SCHEDULES,
                   help='ours (default, pso.IMPROVED_OPTIONS: eq. 27 + restarts + a final '
                   'L-BFGS-B polish within the same evaluation budget); the plain swarm '
                   'with inertia paper (eq. 27: 0.9 -> 0.4, T = 25), linear (0.9 -> 0.4 '
                   'over the budget) or constant (0.7298)')
    p.add_argument('--polish', type=float,
                   help='share of the evaluation budget for the final L-BFGS-B polish, in '
                   '[0, 1) (default 0.2 with ours, 0 otherwise; 0 turns it off)')
    p.add_argument('--stall-iter', type=int,
                   help='stop when the best cost has not improved over this many iterations')
    p.add_argument('--spread-tol', type=float,
                   help='stop when the swarm spread (fraction of the box) is below this')
    p.add_argument('--max-travel-rms', type=float, help='m, suspension deflection RMS limit')
    p.add_argument('--max-tyre-load-rms', type=float, help='N, dynamic tyre load RMS limit')
    p.add_argument('--travel-margin-z', type=float,
                   help='with --max-travel-rms L: optimize under the design limit '
                   'L / (1 + z cv), cv the seed-to-seed spread of the travel RMS (module '
                   'docstring), so that a fresh road window meets L with probability ~Phi(z)')
    p.add_argument('--margin-window', type=float, default=20.0,
                   help='s of road per window of the spread (default 20, the shortest '
                   'segment of config/routes/mixed_drive.yaml)')
    p.add_argument('--margin-roads', type=int, default=20,
                   help='roads the spread is measured on (default 20)')
    p.add_argument('--workers', type=int, help='evaluate in N local processes')
    p.add_argument('--dask', metavar='SCHEDULER',
                   help='evaluate on a dask.distributed cluster, e.g. tcp://127.0.0.1:8786')
    p.add_argument('--out', required=True, help='curve parameter file (.yaml) to write')
    p.add_argument('--overwrite', action='store_true', help='replace an existing --out')
    p.add_argument('--allow-infeasible', action='store_true',
                   help='write a curve that misses its constraints as --out too (default: '
                   'as FILE.partial.yaml only)')
    p.add_argument('--quiet', action='store_true', help='no progress line')
    return errors.add_debug_option(p)


# --- validation (all of it before any work) -----------------------------------------------

def _grades(args):
    if args.grades is not None and args.road_grade is not None:
        raise UsageError('--road-grade and --grades: --grades replaces --road-grade; give one')
    raw = args.grades.split(',') if args.grades is not None else [args.road_grade or 'D']
    out = []
    for g in raw:
        g = g.strip().upper()
        try:
            gq(g)
        except ValueError:
            raise UsageError(f'--grades/--road-grade: {g!r} is not an ISO 8608 class A..H') \
                from None
        if g in out:
            raise UsageError(f'--grades: {g} given twice')
        out.append(g)
    return out


def _stem(path):
    return path[:-5] if path.endswith('.yaml') else path


def output_paths(out, grade, n_grades):
    """``-> (curve yaml, history csv, partial yaml)`` of one grade."""
    if '{grade}' in out:
        path = out.replace('{grade}', grade)
    elif n_grades > 1:
        root, ext = os.path.splitext(out)
        path = f'{root}_{grade}{ext}'
    else:
        path = out
    return path, _stem(path) + '.history.csv', _stem(path) + '.partial.yaml'


def _check_writable(path, overwrite=True):
    if os.path.exists(path) and not os.path.isdir(path) and not overwrite:
        raise UsageError(f'--out {path}: exists (use --overwrite to replace it)')
    if os.path.isdir(path):
        raise UsageError(f'--out {path}: is a directory')
    parent = os.path.dirname(os.path.abspath(path))
    # Missing directories above are created once every check has passed (make_parents),
    # as run_scenario does: here the nearest one that exists must take them.
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.path.isdir(parent):
        raise UsageError(f'--out {path}: {parent} is not a directory')
    try:
        fd, tmp = tempfile.mkstemp(prefix='.optimize_curve-', dir=parent)
    except OSError as exc:
        raise UsageError(f'--out {path}: cannot write in {parent} ({exc.strerror})') from None
    os.close(fd)
    os.unlink(tmp)
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise UsageError(f'--out {path}: exists and is not writable')


def make_parents(paths):
    """Create the missing directories above the output files (after every check)."""
    for path in paths:
        parent = os.path.dirname(os.path.abspath(path))
        try:
            os.makedirs(parent, exist_ok=True)
        except OSError as exc:
            raise UsageError(f'--out {path}: cannot create {parent} ({exc.strerror})') \
                from None


def validate(args):
    """Check every argument and output path; ``-> (grades, {grade: paths})``."""
    def need(ok, msg):
        if not ok:
            raise UsageError(msg)
    fin = math.isfinite
    need(fin(args.speed_kmh) and args.speed_kmh > 0, f'--speed-kmh {args.speed_kmh}: must be > 0')
    need(fin(args.duration) and args.duration > 0, f'--duration {args.duration}: must be > 0')
    need(args.discard is None or (fin(args.discard) and 0 <= args.discard < args.duration),
         f'--discard {args.discard}: must be >= 0 and shorter than --duration {args.duration}')
    need(args.dt is None or (fin(args.dt) and 0 < args.dt <= 0.01),
         f'--dt {args.dt}: expected 0 < dt <= 0.01 s')
    need(1 <= args.road_seeds <= MAX_ROAD_SEEDS,
         f'--road-seeds {args.road_seeds}: must be in [1, {MAX_ROAD_SEEDS}]')
    need(0 <= args.iterations <= MAX_ITERATIONS,
         f'--iterations {args.iterations}: must be in [0, {MAX_ITERATIONS}]')
    need(args.particles >= 1, f'--particles {args.particles}: must be >= 1')
    need(args.seed >= 0, f'--seed {args.seed}: must be >= 0')
    need(args.stall_iter is None or args.stall_iter >= 1,
         f'--stall-iter {args.stall_iter}: must be >= 1')
    need(args.polish is None or (fin(args.polish) and 0 <= args.polish < 1),
         f'--polish {args.polish}: must be in [0, 1)')
    need(args.spread_tol is None or (fin(args.spread_tol) and args.spread_tol > 0),
         f'--spread-tol {args.spread_tol}: must be > 0')
    need(args.travel_margin_z is None or args.max_travel_rms is not None,
         '--travel-margin-z: needs --max-travel-rms (the limit the margin is for)')
    need(args.travel_margin_z is None or (fin(args.travel_margin_z) and args.travel_margin_z
                                          >= 0), f'--travel-margin-z {args.travel_margin_z}: '
         f'must be >= 0')
    need(fin(args.margin_window) and args.margin_window > 0,
         f'--margin-window {args.margin_window}: must be > 0')
    need(2 <= args.margin_roads <= MAX_ROAD_SEEDS,
         f'--margin-roads {args.margin_roads}: must be in [2, {MAX_ROAD_SEEDS}]')
    for name in ('max_travel_rms', 'max_tyre_load_rms'):
        val = getattr(args, name)
        need(val is None or (fin(val) and val > 0),
             f'--{name.replace("_", "-")} {val}: must be > 0')
    need(args.workers is None or args.workers >= 1, f'--workers {args.workers}: must be >= 1')
    max_workers = WORKERS_PER_CPU * (os.cpu_count() or 1)
    need(args.workers is None or args.workers <= max_workers,
         f'--workers {args.workers}: at most {max_workers} ({WORKERS_PER_CPU} per CPU here)')
    need(args.workers is None or args.dask is None, '--workers and --dask: choose one')
    if args.dask is not None and not obj_mod.dask_available():
        raise UsageError('--dask needs the optional dependency dask.distributed: pip install '
                         "'dask[distributed]'")
    need(args.out.endswith('.yaml'), f'--out {args.out}: expected a .yaml file name')
    grades = _grades(args)
    paths = {g: output_paths(args.out, g, len(grades)) for g in grades}
    names = [p[0] for p in paths.values()]
    need(len(set(names)) == len(names), f'--out {args.out}: the grades would share one file')
    check_problem(args, grades)
    for g in grades:
        curve, history, partial = paths[g]
        for path in (curve, history):
            _check_writable(path, args.overwrite)
        _check_writable(partial)
    return grades, paths


def check_problem(args, grades):
    """Check the runs the arguments describe, with the scenario rules and the model's dt.

    The roads are run_scenario's (so its ranges and messages apply), the discarded start-up
    must be shorter than --duration, and one evaluation of the swarm must fit in memory.
    """
    discard = args.discard
    if discard is None:
        discard = obj_mod.DISCARD_S_BY_MODEL.get(args.model, obj_mod.DEFAULT_DISCARD_S)
        if not discard < args.duration:
            raise UsageError(f'--duration {args.duration}: must be longer than the start-up '
                             f'transient left out of every figure ({discard:g} s for '
                             f'{args.model}; set --discard)')
    last_seed = args.seed + args.road_seeds - 1
    try:
        for grade in grades:
            for seed in sorted({args.seed, last_seed}):
                plant, scn = load_scenario_plant(Scenario(
                    model=args.model, strategy='curve', road_grade=grade,
                    speed_kmh=args.speed_kmh, duration=args.duration, seed=seed, dt=args.dt,
                    plant_config=args.plant_config, plant_overrides=args.plant_overrides))
    except ScenarioError as exc:
        if exc.field == 'seed' and last_seed != args.seed:
            raise UsageError(f'--seed {args.seed} with --road-seeds {args.road_seeds}: the '
                             f'last road seed {last_seed}: {exc}') from None
        raise UsageError(str(exc)) from None
    need = run_bytes(plant, n_steps_of(scn), args.particles, args.road_seeds)
    budget = memory_budget()
    if need > budget:
        raise UsageError(f'--particles {args.particles} with --road-seeds {args.road_seeds} '
                         f'over {n_steps_of(scn)} samples: {size_error(need, budget)}')


def _speeds(args):
    out = []
    for item in args.speeds.split(','):
        try:
            v = float(item)
        except ValueError:
            raise UsageError(f'--speeds: {item!r} is not a number (km/h)') from None
        if not (math.isfinite(v) and v > 0):
            raise UsageError(f'--speeds: {item!r} must be > 0 km/h')
        out.append(v)
    if any(b <= a for a, b in zip(out, out[1:])):
        raise UsageError(f'--speeds {args.speeds}: must be increasing')
    return out


def cell_paths(out, grade, speed):
    """``-> (cell yaml, history csv, partial yaml)`` of one cell of a curve set ``out``."""
    path = os.path.join(_stem(out) + '.cells', cs_mod.cell_key(grade, speed) + '.yaml')
    return path, _stem(path) + '.history.csv', _stem(path) + '.partial.yaml'


def validate_set(args):
    """Check a curve-set run; ``-> [(grade, speed, paths)]`` (creates ``FILE.cells/``)."""
    grades = _grades(args)
    speeds = _speeds(args)
    if args.default_grade.strip().upper() not in grades:
        raise UsageError(f'--default-grade {args.default_grade}: not one of --grades')
    if args.default_speed is not None and args.default_speed not in speeds:
        raise UsageError(f'--default-speed {args.default_speed:g}: not one of --speeds')
    if '{grade}' in args.out:
        raise UsageError('--out: a curve set is one file; {grade} is not allowed with --speeds')
    _check_writable(args.out, args.overwrite)
    cells_dir = _stem(args.out) + '.cells'
    try:
        os.makedirs(cells_dir, exist_ok=True)
    except OSError as exc:
        raise UsageError(f'--out {args.out}: cannot create {cells_dir} ({exc.strerror})') \
            from None
    cells = [(g, s, cell_paths(args.out, g, s)) for g in grades for s in speeds]
    for _, _, paths in cells:
        for path in paths:
            # Cell files of an earlier run are reused or replaced: they belong to the set.
            _check_writable(path)
    return cells


def pso_options(args):
    """Return the PSO settings of the arguments: ``-> PsoOptions``."""
    if args.schedule == 'ours':
        base = pso.IMPROVED_OPTIONS
    else:
        inertia = {'paper': pso.ExponentialInertia(0.9, 0.4, 25.0),
                   'linear': pso.LinearInertia(0.9, 0.4, max(args.iterations, 1)),
                   'constant': pso.ConstantInertia()}[args.schedule]
        base = pso.PsoOptions(inertia=inertia)
    polish = base.polish if args.polish is None else args.polish
    return dataclasses.replace(base, n_particles=args.particles, max_iter=args.iterations,
                               stall_iter=args.stall_iter, spread_tol=args.spread_tol,
                               polish=polish)


# --- output --------------------------------------------------------------------------------

def history_csv(rows):
    """CSV text of history rows (dicts keyed by :data:`HISTORY_COLUMNS`)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator='\n')
    w.writerow(HISTORY_COLUMNS)
    for r in rows:
        w.writerow([_fmt(r.get(k, '')) for k in HISTORY_COLUMNS])
    return buf.getvalue()


def _fmt(v):
    if isinstance(v, float):
        return repr(v)
    return v


def _num(v):
    """Return a ROS-parameter-safe number: a finite float, else its string."""
    v = float(v)
    return v if math.isfinite(v) else str(v)


def _gain(a, b):
    return _num(100.0 * (a / b - 1.0))


class Progress:
    """Throttled one-line progress on a stream (carriage return on a terminal).

    ``budget``: the evaluation budget ``n_particles * (max_iter + 1)``; the rate and the
    time left are in evaluations, which the swarm, its restarts and the polish all spend.
    """

    def __init__(self, stream, label, budget, interval=None):
        self.stream = stream
        self.label = label
        self.budget = budget
        self.tty = bool(getattr(stream, 'isatty', lambda: False)())
        self.interval = interval if interval is not None else (0.5 if self.tty else 5.0)
        self._last = -math.inf

    def line(self, s):
        rate = s.nfev / s.elapsed if s.elapsed > 0 else float('nan')
        left = max(self.budget - s.nfev, 0) / rate if rate > 0 else float('nan')
        best = (f'{s.best_cost:.6g} m/s^2' if s.best_cost < obj_mod.INFEASIBLE_OFFSET
                else f'infeasible (violation {s.best_cost - obj_mod.INFEASIBLE_OFFSET:.3g})')
        step = 'polish' if s.phase == 'polish' else f'w {s.inertia:.3f}'
        return (f'{self.label} it {s.iteration}  evals {s.nfev}/{self.budget}  best {best}  '
                f'{step}  {rate:.0f} evals/s  left {left:.0f} s')

    def update(self, state, force=False):
        now = time.monotonic()
        if not force and now - self._last < self.interval:
            return
        self._last = now
        end = '\r' if self.tty else '\n'
        self.stream.write(self.line(state) + end)
        self.stream.flush()

    def close(self):
        if self.tty:
            self.stream.write('\n')
            self.stream.flush()


@dataclasses.dataclass
class _Run:
    """Mutable record of one grade's run (filled by the PSO callback)."""

    grade: str
    rows: list = dataclasses.field(default_factory=list)
    last: object = None
    scan: object = None
    started: float = 0.0
    dt: float = 0.0
    cost: str = obj_mod.COST_NAME


def provenance(args, problem, options, run, fig, result=None, command=None, cons=None):
    """Return the provenance mapping of a curve file (flat, ROS-parameter-safe values).

    ``cons``: the constraints optimized under (default the arguments' limits; with a
    working-space margin, the design limit): ``feasible`` says whether the curve meets them.
    """
    if cons is None:
        cons = obj_mod.Constraints(args.max_travel_rms, args.max_tyre_load_rms)
    prov = {
        'generator': 'optimize_curve',
        'date': datetime.now(timezone.utc).replace(microsecond=0).isoformat(),
        'command': command or '',
        'complete': result is not None,
        'model': problem.model,
        'form': problem.form,
        'road': f'ISO 8608 class {problem.road_grade} (eq. 4 filtered white noise)',
        'road_grade': problem.road_grade,
        'speed_kmh': float(problem.speed_kmh),
        'duration_s': float(problem.duration),
        'dt_s': float(run.dt),
        'road_seeds': list(problem.road_seeds),
        'discard_s': float(problem.discard_s),
        'cost': run.cost,
        **({'plant_config': problem.plant_config} if problem.plant_config else {}),
        **({'plant_overrides': [f'{k}={v!r}' for k, v in problem.plant_overrides]}
           if problem.plant_overrides else {}),
        'pso_schedule': args.schedule,
        'pso_particles': options.n_particles,
        'pso_iterations': options.max_iter,
        'pso_c1': float(options.c1),
        'pso_c2': float(options.c2),
        'pso_inertia': repr(options.inertia),
        'pso_boundary': options.boundary,
        'pso_v_max_fraction': float(options.v_max_fraction),
        'pso_restarts_allowed': options.restarts,
        'pso_polish_fraction': float(options.polish),
        'pso_seed': args.seed,
        'pso_rng': f'numpy.random.default_rng([{args.seed}, {PSO_STREAM}])',
    }
    if result is not None:
        prov.update({'pso_nit': result.nit, 'pso_nfev': result.nfev,
                     'pso_reason': result.reason, 'pso_restarts': result.n_restarts,
                     'pso_polish_steps': result.n_polish,
                     'pso_polish_nfev': result.polish_nfev})
    elif run.last is not None:
        prov.update({'pso_nit': run.last.iteration, 'pso_nfev': run.last.nfev})
    prov['wall_time_s'] = round(time.monotonic() - run.started, 3)
    best = fig.row(0)
    feasible = bool(cons.violation(fig)[0] == 0.0)
    prov.update({'best_cost': _num(best['comfort']), 'travel_rms': _num(best['travel_rms']),
                 'tyre_load_rms': _num(best['tyre_load_rms']), 'feasible': feasible})
    if args.max_travel_rms is not None:
        prov['max_travel_rms'] = float(args.max_travel_rms)
    if args.max_tyre_load_rms is not None:
        prov['max_tyre_load_rms'] = float(args.max_tyre_load_rms)
    if cons.active:
        prov['constraint_rule'] = obj_mod.CONSTRAINT_RULE
    scan = run.scan
    if scan is not None:
        lo, hi = scan.c.min(), scan.c.max()
        for name, c in (('c_min', lo), ('c_max', hi)):
            f = scan.at(c)
            prov.update({f'{name}': float(c), f'cost_{name}': _num(f['comfort']),
                         f'travel_rms_{name}': _num(f['travel_rms']),
                         f'tyre_load_rms_{name}': _num(f['tyre_load_rms'])})
        bc = scan.figures.row(scan.best)
        prov.update({'best_constant_c': scan.best_c,
                     'best_constant_cost': _num(bc['comfort']),
                     'best_constant_travel_rms': _num(bc['travel_rms']),
                     'best_constant_tyre_load_rms': _num(bc['tyre_load_rms']),
                     'best_constant_feasible': scan.feasible,
                     'gain_vs_c_min_pct': _gain(best['comfort'], scan.at(lo)['comfort']),
                     'gain_vs_c_max_pct': _gain(best['comfort'], scan.at(hi)['comfort']),
                     'gain_vs_best_constant_pct': _gain(best['comfort'], bc['comfort']),
                     'constants_note': 'passive references evaluated as flat curves on the '
                     'same roads through the same kernel path; gains = 100 (curve / ref - 1)'})
    return prov


def _header(prov, history_name):
    return (f'Damping curve found by optimize_curve ({prov["date"]}): {prov["model"]}, '
            f'{prov["form"]}, {prov["road"]}, {prov["speed_kmh"]:g} km/h.\n'
            f'Convergence history: {history_name}. Reproduce with:\n{prov["command"]}')


# --- the working-space margin --------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class TravelMargin:
    """The design travel limit of one curve (module docstring, working-space margin).

    limit, design (m): the nominal and the design travel RMS limits; cv_window: spread of a
    window's travel RMS; cv: with the training estimate's noise; c_spread (N s/m): the
    constant it was measured for; capped: True if the design limit is c_max's travel.
    """

    limit: float
    design: float
    z: float
    cv_window: float
    cv: float
    c_spread: float
    window_s: float
    seeds: tuple
    capped: bool

    def p_within(self, travel):
        """Probability (normal approx.) that a fresh window of a curve meets the limit."""
        return float(stats.norm.cdf((self.limit / travel - 1.0) / self.cv))

    def provenance(self, travel):
        """Flat provenance entries of the margin, for a curve whose training travel is given."""
        return {'travel_margin_z': float(self.z), 'design_max_travel_rms': float(self.design),
                'design_capped_at_c_max': bool(self.capped),
                'travel_spread_window_s': float(self.window_s),
                'travel_spread_roads': list(self.seeds),
                'travel_spread_c': float(self.c_spread),
                'travel_spread_cv_window': float(self.cv_window),
                'travel_spread_cv': float(self.cv),
                'p_window_within_limit': _num(self.p_within(travel)),
                'margin_rule': 'design = max(L / (1 + z cv), 1.01 x travel of c_max on the '
                'training roads); cv^2 = cv_window^2 (1 + window / (roads x (duration - '
                'discard)))'}


def travel_margin(args, problem, objective):
    """Measure the travel spread and return the design limit: ``-> TravelMargin``.

    The spread is that of the best constant under the nominal limit (on the training roads),
    on ``--margin-roads`` roads of ``--margin-window`` s after the discarded start-up.
    """
    limit = float(args.max_travel_rms)
    scan = obj_mod.scan_constants(objective)
    c_spread = scan.best_c
    seeds = tuple(range(MARGIN_SEED0 + args.seed, MARGIN_SEED0 + args.seed + args.margin_roads))
    spread = obj_mod.build_evaluator(dataclasses.replace(
        problem, duration=args.margin_window + problem.discard_s, road_seeds=seeds))
    travel = np.array([
        dataclasses.replace(spread, roads=spread.roads[i:i + 1]).evaluate_constants(
            [c_spread]).travel_rms[0] for i in range(len(seeds))])
    cv_w = float(travel.std(ddof=1) / travel.mean())
    k = len(problem.road_seeds)
    cv = cv_w * math.sqrt(1.0 + args.margin_window / (k * (problem.duration - problem.discard_s)))
    hardest = float(scan.at(scan.c.max())['travel_rms'])
    design = limit / (1.0 + args.travel_margin_z * cv)
    capped = hardest * (1.0 + CAP_SLACK) > design
    if capped:
        design = hardest * (1.0 + CAP_SLACK)
    return TravelMargin(limit, min(design, limit), float(args.travel_margin_z),
                        cv_w, cv, c_spread, float(args.margin_window), seeds, capped)


# --- the run -------------------------------------------------------------------------------

def optimize_grade(args, grade, paths, executor, command, err):
    """Optimise and write one grade's curve; ``-> (provenance, path written)``."""
    path, hist_path, partial_path = paths
    problem = obj_mod.CurveProblem(
        model=args.model, form=args.form, road_grade=grade, speed_kmh=args.speed_kmh,
        duration=args.duration, road_seeds=tuple(range(args.seed, args.seed + args.road_seeds)),
        discard_s=args.discard, dt=args.dt, plant_config=args.plant_config,
        plant_overrides=args.plant_overrides)
    options = pso_options(args)
    run = _Run(grade, started=time.monotonic())
    evaluator = obj_mod.build_evaluator(problem)
    run.dt = evaluator.dt
    run.cost = obj_mod.cost_name(evaluator.plant)
    objective = obj_mod.CurveObjective(
        evaluator, obj_mod.Constraints(args.max_travel_rms, args.max_tyre_load_rms), executor)
    margin = None
    if args.travel_margin_z is not None:
        margin = travel_margin(args, evaluator.problem, objective)
        objective = obj_mod.CurveObjective(
            evaluator, obj_mod.Constraints(margin.design, args.max_tyre_load_rms), executor)
    lower, upper = objective.bounds
    plant = evaluator.plant
    budget = options.n_particles * (options.max_iter + 1)
    progress = None if args.quiet else Progress(err, f'[{grade}]', budget)

    def save(x, result, target, hist_target):
        fig = objective.figures(np.asarray(x)[None, :])
        curve = curves.from_vector(problem.form, x, plant.c_min, plant.c_max,
                                   evaluator.velocities)
        prov = provenance(args, problem, options, run, fig, result, command,
                          objective.constraints)
        if margin is not None:
            prov.update(margin.provenance(float(fig.travel_rms[0])))
        prov['history_csv'] = os.path.basename(hist_target)
        atomic_write_text(hist_target, history_csv(run.rows), newline='',
                          prefix='.optimize_curve-')
        curves.save_curve(target, curve, prov, header=_header(prov, prov['history_csv']),
                          dampers=plant.damper_names)
        return prov

    def callback(state):
        run.last = state
        run.rows.append({'iteration': state.iteration, 'phase': state.phase,
                         'best_cost': state.best_cost,
                         'feasible': int(state.best_cost < obj_mod.INFEASIBLE_OFFSET),
                         'inertia': state.inertia, 'nfev': state.nfev,
                         'spread': state.spread, 'restarts': state.n_restarts})
        if progress is not None:
            progress.update(state)

    try:
        run.scan = obj_mod.scan_constants(objective)
        x0 = None
        if margin is not None and run.scan.feasible and problem.form == 'multipoint':
            # A tight design limit leaves a thin feasible set near c_max; the best constant
            # under it (a flat curve) is one particle, so the result is never worse.
            x0 = np.full(lower.size, run.scan.best_c)
        result = pso.minimize(objective, lower, upper,
                              np.random.default_rng([args.seed, PSO_STREAM]), options,
                              x0=x0, callback=callback)
    except KeyboardInterrupt as exc:
        if progress is not None:
            progress.close()
        if run.last is None:
            err.write(f'optimize_curve: interrupted (class {grade}) before the first '
                      f'iteration; nothing saved for it\n')
        else:
            s = run.last
            hist_partial = _stem(partial_path) + '.history.csv'
            try:
                save(np.array(s.best_x), None, partial_path, hist_partial)
                where = f'saved to {partial_path}'
            except BaseException as exc:  # a second Ctrl-C or a full disk: print the values
                where = f'not saved ({type(exc).__name__})'
            err.write(f'optimize_curve: interrupted (class {grade}) at iteration '
                      f'{s.iteration}; best so far: cost {s.best_cost:.6g}, x = '
                      f'{np.array(s.best_x).tolist()}, {where}\n')
        raise Reported(getattr(exc, 'signum', signal.SIGINT)) from None
    if progress is not None:
        if run.last is not None:
            progress.update(run.last, force=True)
        progress.close()
    rows = [{'iteration': 0, 'phase': 'swarm', 'best_cost': float(result.history[0]),
             'feasible': int(result.history[0] < obj_mod.INFEASIBLE_OFFSET),
             'nfev': options.n_particles, 'restarts': 0}] + run.rows
    run.rows = rows
    fig = objective.figures(np.asarray(result.x)[None, :])
    feasible = bool(objective.constraints.violation(fig)[0] == 0.0)
    if not feasible and not args.allow_infeasible:
        # Not under the name a controller loads: a curve that misses its constraints is
        # kept where the interrupted searches go (run_scenario --curve warns on it).
        prov = save(result.x, result, partial_path, _stem(partial_path) + '.history.csv')
        return prov, partial_path
    prov = save(result.x, result, path, hist_path)
    for stale in (partial_path, _stem(partial_path) + '.history.csv'):
        if os.path.exists(stale):
            os.unlink(stale)
    return prov, path


def _summary(grade, prov, path):
    s = (f'class {grade}: best cost {prov["best_cost"]:.6g} m/s^2 '
         f'(travel RMS {prov["travel_rms"]:.4g} m, tyre load RMS {prov["tyre_load_rms"]:.4g} N)')
    if 'cost_c_min' in prov:
        s += (f'; c_min {prov["cost_c_min"]:.6g}, c_max {prov["cost_c_max"]:.6g}, best '
              f'constant c = {prov["best_constant_c"]:.1f}: {prov["best_constant_cost"]:.6g}'
              f'{"" if prov["best_constant_feasible"] else " (infeasible)"}; gain vs best '
              f'constant {prov["gain_vs_best_constant_pct"]:+.2f}%')
    if 'design_max_travel_rms' in prov:
        s += (f'; design travel limit {prov["design_max_travel_rms"]:.4g} m'
              f'{" (c_max: capped)" if prov["design_capped_at_c_max"] else ""}, fresh window '
              f'within {prov["max_travel_rms"]:g} m: p = {prov["p_window_within_limit"]:.3f}')
    # the comfort convention every tool prints beside a comfort figure (core.metrics)
    s += '; ' + describe_comfort(prov['cost'], prov['discard_s'], len(prov['road_seeds']))
    if not prov['feasible']:
        s += '; CONSTRAINTS NOT MET'
        if path.endswith('.partial.yaml'):
            s += ' (so not written as the curve: --allow-infeasible does)'
    return s + f'; wrote {path}'


class Reported(errors.Interrupted):
    """An interruption whose outcome was already reported (what was saved, where)."""


# Options that change no result: a cell made without them is reused with them.
NO_RESULT_OPTIONS = {'--note': 1, '--overwrite': 0, '--quiet': 0}


def _result_command(command):
    """Return a command line without the options that change no result (``--note`` etc.)."""
    out = []
    skip = 0
    for part in shlex.split(command):
        if skip:
            skip -= 1
        elif part in NO_RESULT_OPTIONS:
            skip = NO_RESULT_OPTIONS[part]
        elif not part.startswith('--note='):
            out.append(part)
    return ' '.join(shlex.quote(p) for p in out)


def _reusable(path, command):
    """Return the provenance of a complete cell file written by the same command, else None.

    The same command but for :data:`NO_RESULT_OPTIONS` (a note, --overwrite, --quiet).
    """
    if not os.path.exists(path):
        return None
    try:
        _, prov = curves.load_curve(path)
    except curves.CurveError:
        return None
    same = _result_command(str(prov.get('command', ''))) == _result_command(command)
    return prov if prov.get('complete') and same else None


def optimize_set(args, cells, executor, command, err):
    """Optimise every cell, then write the set: ``-> CurveSet``, None if a cell is infeasible.

    An infeasible cell (kept as its ``.partial.yaml``) leaves the set unwritten unless
    ``--allow-infeasible``.
    """
    grades = _grades(args)
    speeds = _speeds(args)
    cell_prov = {}
    missing = []
    for i, (grade, speed, paths) in enumerate(cells):
        label = f'cell {i + 1}/{len(cells)} ({grade}, {speed:g} km/h)'
        prov = _reusable(paths[0], command)
        path = paths[0]
        if prov is None:
            err.write(f'optimize_curve: {label}\n')
            err.flush()
            cell_args = argparse.Namespace(**dict(vars(args), speed_kmh=speed, overwrite=True))
            prov, path = optimize_grade(cell_args, grade, paths, executor, command, err)
        else:
            err.write(f'optimize_curve: {label} reused from {path}\n')
        if path != paths[0]:
            missing.append(label)
        cell_prov[cs_mod.cell_key(grade, speed)] = prov
        print(f'{label}: ' + _summary(grade, prov, path))
        sys.stdout.flush()
    if missing:
        err.write(f'optimize_curve: {args.out} not written: {", ".join(missing)} miss their '
                  f'constraints (--allow-infeasible keeps them in the set)\n')
        return None
    rows = tuple(tuple(curves.load_curve(cell_paths(args.out, g, s)[0])[0] for s in speeds)
                 for g in grades)
    constraint = {k: float(getattr(args, k)) for k in ('max_travel_rms', 'max_tyre_load_rms')
                  if getattr(args, k) is not None}
    first = next(iter(cell_prov.values()))
    prov = {'generator': 'optimize_curve', 'command': command, 'model': args.model,
            'form': args.form, 'date': datetime.now(timezone.utc).replace(
                microsecond=0).isoformat(),
            'all_feasible': all(bool(p['feasible']) for p in cell_prov.values()),
            'cells_dir': os.path.basename(_stem(args.out) + '.cells'),
            'pso_iterations': first['pso_iterations'], 'pso_particles': first['pso_particles'],
            'duration_s': first['duration_s'], 'road_seeds': first['road_seeds'],
            'cost': first['cost']}
    if args.note:
        prov['note'] = args.note
    if args.travel_margin_z is not None:
        prov.update({'travel_margin_z': float(args.travel_margin_z),
                     'margin_window_s': float(args.margin_window),
                     'margin_roads': int(args.margin_roads),
                     'margin_rule': first['margin_rule'],
                     'min_p_window_within_limit': min(
                         float(p['p_window_within_limit']) for p in cell_prov.values())})
    if constraint:
        prov['constraint_rule'] = obj_mod.CONSTRAINT_RULE
    cset = cs_mod.CurveSet(tuple(grades), speeds, rows, args.default_grade.strip().upper(),
                           args.default_speed, constraint, prov, cell_prov)
    header = (f'Curve set found by optimize_curve ({prov["date"]}): {args.model}, {args.form}, '
              f'classes {",".join(grades)} x {",".join(f"{s:g}" for s in speeds)} km/h.\n'
              f'Cells and histories: {prov["cells_dir"]}/. Reproduce with:\n{command}')
    cs_mod.save_curve_set(args.out, cset, header=header,
                          dampers=load_plant(args.model)[0].damper_names)
    return cset


def main(argv=None):
    """Console entry point; returns the exit code."""
    return errors.run_tool(PROG, _main, argv, usage=(obj_mod.ObjectiveError,))


def _main(argv):
    args = build_parser().parse_args(argv)
    err = sys.stderr
    # A vehicle configuration: the model from the file, the overrides as run_scenario's.
    args.model = run_scenario.model_of(args)
    args.plant_overrides = run_scenario.parse_overrides(args.set)
    grades, paths = validate(args)
    cells = validate_set(args) if args.speeds is not None else None
    executor = obj_mod.make_executor(args.workers, args.dask)
    make_parents([args.out] if cells is not None else [paths[g][0] for g in grades])
    command = 'optimize_curve ' + ' '.join(
        shlex.quote(a) for a in argv if a != errors.DEBUG_OPTION)
    status = errors.EXIT_OK
    try:
        with executor:
            if cells is not None:
                cset = optimize_set(args, cells, executor, command, err)
                if cset is None:
                    return errors.EXIT_ERROR
                print(f'curve set {",".join(cset.grades)} x {cset.speeds_kmh.tolist()} km/h: '
                      f'wrote {args.out}')
                return status
            for grade in grades:
                prov, path = optimize_grade(args, grade, paths[grade], executor, command, err)
                print(_summary(grade, prov, path))
                sys.stdout.flush()
                if not prov['feasible']:
                    status = errors.EXIT_ERROR
    except Reported as exc:
        return exc.exit_code
    return status


if __name__ == '__main__':
    sys.exit(main())
