"""optimize_curve: find a damping curve by PSO for a model, road and speed; write its file.

The output is a ROS 2 parameter file (``controller_node --ros-args --params-file FILE``,
``run_scenario --curve FILE``) carrying its provenance, with the convergence history as CSV
beside it (``FILE`` without ``.yaml`` plus ``.history.csv``). Both are written atomically.
This module parses, checks and prints; the run itself is :mod:`damper_control.optim.runner`.

Roads: ``--road-seeds K`` roads with the seeds ``seed, seed + 1, ..., seed + K - 1`` (the
road ``run_scenario --seed S`` drives); the swarm draws from
``numpy.random.default_rng([seed, 2])``. Same arguments, same file (but the date).

The passive references (c_min, c_max, the best constant in [c_min, c_max]) are evaluated on
the same roads, through the same kernel path as the curve (as flat curves), so that the
gains in the provenance are differences of shape only.

Working-space margin (``--travel-margin-z z`` with ``--max-travel-rms L``): each curve
(each cell) is optimized under the design limit ``max(L / (1 + z cv), 1.01 x c_max's
travel)`` (:mod:`damper_control.optim.margin`), cv the seed-to-seed spread of the travel
RMS over ``--margin-window`` s on ``--margin-roads`` fresh roads, so that a fresh window
meets L with probability about Phi(z). The provenance of every curve has the spread, the
design limit and ``p_window_within_limit``; the best constant under the design limit (a
flat multipoint curve) is one particle of the initial swarm.

A curve that misses its constraints is written as ``FILE.partial.yaml`` (``feasible:
false``), not as ``FILE``, unless ``--allow-infeasible``. An existing ``FILE`` is replaced
only with ``--overwrite``.

Curve sets: ``--speeds 30,50,70,90`` with ``--grades B,C,D,E`` optimizes every (class,
speed) cell, writes each cell's curve and history to ``FILE.cells/`` and then the curve set
``FILE`` (:mod:`damper_control.core.curve_set`): the cells, the constraint they meet
(``--max-travel-rms``, ``--max-tyre-load-rms``) and each cell's provenance. With
``--workers`` or ``--dask`` the cells run as independent tasks on that backend
(``--parallel cells``); serially, or with ``--parallel particles``, one after the other
(progress ``cell i/n``), each through the backend. Both write the same files. A cell file
already complete for the same command (``--note``, ``--overwrite``, ``--quiet``,
``--workers``, ``--dask``, ``--parallel`` aside) is reused: a stopped grid resumes. A cell
that misses its constraints leaves the set unwritten (exit 1) unless ``--allow-infeasible``.

Exit codes (damper_control.cli.errors): 0 done; 1 done but some curve misses its
constraints, or an error (one line; ``--debug`` for the traceback); 2 bad argument or
unwritable output (before any work: :func:`validate` checks everything); 130 interrupted
(Ctrl-C) or 143 terminated (SIGTERM): the finished grades (cells) are complete, the running
one's best so far is in ``FILE.partial.yaml`` (cells run as tasks: the running ones are
dropped and a rerun resumes), no half file anywhere.
"""

import argparse
import dataclasses
import math
import os
import shlex
import sys
import tempfile
import time
from typing import Optional, Tuple

from damper_control.cli import errors, run_scenario
from damper_control.cli.places import check_apart
from damper_control.core import curve_set as cs_mod, curves
from damper_control.core.metrics import describe_comfort
from damper_control.optim import executors, objective as obj_mod, runner
from damper_control.optim.margin import MarginSpec
from sim_plant.models import MODELS
from sim_plant.road import gq
from sim_plant.scenario import (load_scenario_plant, memory_budget, n_steps_of, run_bytes,
                                Scenario, ScenarioError, size_error)

PROG = 'optimize_curve'
# More local processes than this per CPU only add start-up time and memory.
WORKERS_PER_CPU = 4
# Far past any budget that ends (500 iterations of 10 particles over 50 s take minutes); a
# larger number is a typo, refused rather than run for weeks.
MAX_ITERATIONS = 10 ** 6
MAX_ROAD_SEEDS = 1000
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
    p.add_argument('--speed-kmh', type=float,
                   help='km/h of every run (default 50; not with --speeds, which set them)')
    p.add_argument('--speeds', help='comma-separated speeds (km/h): optimize a curve set, one '
                   'cell per (grade, speed), written to --out as one curve-set file')
    p.add_argument('--note', help='curve set: a remark kept in the provenance (e.g. why the '
                   'budget is reduced); it does not change the optimization')
    p.add_argument('--default-grade',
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
    p.add_argument('--schedule', default='ours', choices=runner.SCHEDULES,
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
                   'L / (1 + z cv), cv the seed-to-seed spread of the travel RMS '
                   '(damper_control.optim.margin), so that a fresh road window meets L with '
                   'probability ~Phi(z)')
    p.add_argument('--margin-window', type=float, default=20.0,
                   help='s of road per window of the spread (default 20, the shortest '
                   'segment of config/routes/mixed_drive.yaml)')
    p.add_argument('--margin-roads', type=int, default=20,
                   help='roads the spread is measured on (default 20)')
    p.add_argument('--workers', type=int, help='evaluate in N local processes')
    p.add_argument('--dask', metavar='SCHEDULER',
                   help='evaluate on a dask.distributed cluster, e.g. tcp://127.0.0.1:8786')
    p.add_argument('--parallel', choices=('cells', 'particles'),
                   help='curve set: run the cells as independent tasks on the --workers / '
                   '--dask backend (cells, the default there), or one after the other, each '
                   'spreading its particles over it (particles); the files are the same')
    p.add_argument('--out', required=True, help='curve parameter file (.yaml) to write')
    p.add_argument('--overwrite', action='store_true', help='replace an existing --out')
    p.add_argument('--allow-infeasible', action='store_true',
                   help='write a curve that misses its constraints as --out too (default: '
                   'as FILE.partial.yaml only)')
    p.add_argument('--quiet', action='store_true', help='no progress line')
    return errors.add_debug_option(p)


# --- validation (all of it before any work) -----------------------------------------------

@dataclasses.dataclass(frozen=True)
class Plan:
    """What the arguments ask for, checked: the jobs and where each one's files go.

    set_out: the curve-set file (None for one file per grade); as_tasks: cells as tasks.
    """

    jobs: Tuple[runner.CellJob, ...]
    paths: Tuple[Tuple[str, str, str], ...]
    grades: Tuple[str, ...]
    speeds: Optional[Tuple[float, ...]]
    set_out: Optional[str]
    as_tasks: bool


def _need(ok, msg):
    if not ok:
        raise UsageError(msg)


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
        _need(g not in out, f'--grades: {g} given twice')
        out.append(g)
    return out


def _speeds(args):
    out = []
    for item in args.speeds.split(','):
        try:
            v = float(item)
        except ValueError:
            raise UsageError(f'--speeds: {item!r} is not a number (km/h)') from None
        _need(math.isfinite(v) and v > 0, f'--speeds: {item!r} must be > 0 km/h')
        out.append(v)
    _need(all(b > a for a, b in zip(out, out[1:])), f'--speeds {args.speeds}: must be increasing')
    return out


def _check_writable(path, overwrite=True):
    _need(not (os.path.exists(path) and not os.path.isdir(path) and not overwrite),
          f'--out {path}: exists (use --overwrite to replace it)')
    _need(not os.path.isdir(path), f'--out {path}: is a directory')
    parent = os.path.dirname(os.path.abspath(path))
    # Missing directories above are created once every check has passed (make_parents),
    # as run_scenario does: here the nearest one that exists must take them.
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    _need(os.path.isdir(parent), f'--out {path}: {parent} is not a directory')
    try:
        fd, tmp = tempfile.mkstemp(prefix='.optimize_curve-', dir=parent)
    except OSError as exc:
        raise UsageError(f'--out {path}: cannot write in {parent} ({exc.strerror})') from None
    os.close(fd)
    os.unlink(tmp)
    _need(not (os.path.exists(path) and not os.access(path, os.W_OK)),
          f'--out {path}: exists and is not writable')


def make_parents(paths):
    """Create the missing directories above the output files (after every check)."""
    for path in paths:
        parent = os.path.dirname(os.path.abspath(path))
        try:
            os.makedirs(parent, exist_ok=True)
        except OSError as exc:
            raise UsageError(f'--out {path}: cannot create {parent} ({exc.strerror})') \
                from None


def _check_numbers(args):
    need, fin = _need, math.isfinite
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
    need(args.dask is None or executors.dask_available(),
         '--dask needs the optional dependency dask.distributed: pip install '
         "'dask[distributed]'")
    need(args.parallel != 'cells' or args.speeds is not None,
         '--parallel cells: needs --speeds (the cells of a curve set)')
    need(args.out.endswith('.yaml'), f'--out {args.out}: expected a .yaml file name')


def check_problem(args, grades, speeds):
    """Check the runs the arguments describe, with the scenario rules and the model's dt.

    The roads are run_scenario's (so its ranges and messages apply), the discarded start-up
    must be shorter than --duration, and one evaluation of the swarm must fit in memory.
    """
    discard = args.discard
    if discard is None:
        discard = obj_mod.DISCARD_S_BY_MODEL.get(args.model, obj_mod.DEFAULT_DISCARD_S)
        _need(discard < args.duration, f'--duration {args.duration}: must be longer than the '
              f'start-up transient left out of every figure ({discard:g} s for {args.model}; '
              f'set --discard)')
    last_seed = args.seed + args.road_seeds - 1
    try:
        for grade in grades:
            for speed in speeds:
                for seed in sorted({args.seed, last_seed}):
                    plant, scn = load_scenario_plant(Scenario(
                        model=args.model, strategy='curve', road_grade=grade, speed_kmh=speed,
                        duration=args.duration, seed=seed, dt=args.dt,
                        plant_config=args.plant_config, plant_overrides=args.plant_overrides))
    except ScenarioError as exc:
        if exc.field == 'speed_kmh' and args.speeds is not None:
            why = str(exc).split(': ', 1)[1]
            raise UsageError(f'--speeds {args.speeds}: {why}') from None
        if exc.field == 'seed' and last_seed != args.seed:
            raise UsageError(f'--seed {args.seed} with --road-seeds {args.road_seeds}: the '
                             f'last road seed {last_seed}: {exc}') from None
        raise UsageError(str(exc)) from None
    need = run_bytes(plant, n_steps_of(scn), args.particles, args.road_seeds)
    budget = memory_budget()
    _need(need <= budget, f'--particles {args.particles} with --road-seeds {args.road_seeds} '
          f'over {n_steps_of(scn)} samples: {size_error(need, budget)}')


def _check_set(args, grades, speeds):
    """Check a curve-set run; ``-> [paths]`` of its cells (creates ``FILE.cells/``)."""
    _need(args.default_grade.strip().upper() in grades,
          f'--default-grade {args.default_grade}: not one of --grades')
    if args.default_speed is not None and args.default_speed not in speeds:
        raise UsageError(f'--default-speed {args.default_speed:g}: not one of --speeds')
    _need('{grade}' not in args.out,
          '--out: a curve set is one file; {grade} is not allowed with --speeds')
    _check_writable(args.out, args.overwrite)
    cells_dir = runner.stem(args.out) + '.cells'
    try:
        os.makedirs(cells_dir, exist_ok=True)
    except OSError as exc:
        raise UsageError(f'--out {args.out}: cannot create {cells_dir} ({exc.strerror})') \
            from None
    cells = [runner.cell_paths(args.out, g, s) for g in grades for s in speeds]
    for paths in cells:
        for path in paths:
            # Cell files of an earlier run are reused or replaced: they belong to the set.
            _check_writable(path)
    return cells


# Options that act only with another: (option, dest, what it needs, holds).
ONLY_WITH = (
    ('--speed-kmh', 'speed_kmh', 'no --speeds (the speeds of a set are --speeds)',
     lambda a: a.speeds is None),
    ('--default-speed', 'default_speed', '--speeds (a curve set)', lambda a: a.speeds),
    ('--default-grade', 'default_grade', '--speeds (a curve set)', lambda a: a.speeds),
    ('--note', 'note', '--speeds (a curve set)', lambda a: a.speeds),
)


def check_no_effect(args):
    """Refuse an option that would do nothing here; fill the defaults of the others."""
    for flag, dest, needs, acts in ONLY_WITH:
        if getattr(args, dest) is not None and not acts(args):
            raise UsageError(f'{flag}: only used with {needs}; it would do nothing here')
    args.speed_kmh = 50.0 if args.speed_kmh is None else args.speed_kmh
    args.default_grade = 'D' if args.default_grade is None else args.default_grade


def validate(args, command):
    """Check every argument and output place, before any work: ``-> Plan``.

    Also fills ``args.model`` (from ``--plant-config``) and ``args.plant_overrides``.
    """
    check_no_effect(args)
    stem = runner.stem(args.out)
    check_apart([('--out', p) for p in (args.out, stem + '.cells', stem + '.history.csv',
                                        stem + '.partial.yaml')],
                [('--plant-config', args.plant_config)])
    # A vehicle configuration: the model from the file, the overrides as run_scenario's.
    args.model = run_scenario.model_of(args)
    args.plant_overrides = run_scenario.parse_overrides(args.set)
    _check_numbers(args)
    grades = _grades(args)
    speeds = _speeds(args) if args.speeds is not None else None
    if speeds is None:
        paths = [runner.output_paths(args.out, g, len(grades)) for g in grades]
        names = [p[0] for p in paths]
        _need(len(set(names)) == len(names),
              f'--out {args.out}: the grades would share one file')
    check_problem(args, grades, speeds or [args.speed_kmh])
    if speeds is None:
        for curve, history, partial in paths:
            for path in (curve, history):
                _check_writable(path, args.overwrite)
            _check_writable(partial)
        cells = [(g, args.speed_kmh) for g in grades]
    else:
        paths = _check_set(args, grades, speeds)
        cells = [(g, s) for g in grades for s in speeds]
    options = runner.pso_options(args.schedule, args.particles, args.iterations, args.polish,
                                 args.stall_iter, args.spread_tol)
    margin = None if args.travel_margin_z is None else MarginSpec(
        float(args.travel_margin_z), float(args.margin_window), int(args.margin_roads))
    limits = obj_mod.Constraints(args.max_travel_rms, args.max_tyre_load_rms)
    seeds = tuple(range(args.seed, args.seed + args.road_seeds))
    jobs = tuple(runner.CellJob(
        obj_mod.CurveProblem(
            model=args.model, form=args.form, road_grade=g, speed_kmh=s, duration=args.duration,
            road_seeds=seeds, discard_s=args.discard, dt=args.dt,
            plant_config=args.plant_config, plant_overrides=args.plant_overrides),
        options, args.schedule, args.seed, limits, margin, command) for g, s in cells)
    parallel = args.parallel or ('cells' if args.workers not in (None, 1) or args.dask else
                                 'particles')
    return Plan(jobs, tuple(paths), tuple(grades), None if speeds is None else tuple(speeds),
                None if speeds is None else args.out, speeds is not None and parallel == 'cells')


# --- output --------------------------------------------------------------------------------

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
        self.state = None

    def line(self, s):
        rate = s.nfev / s.elapsed if s.elapsed > 0 else float('nan')
        left = max(self.budget - s.nfev, 0) / rate if rate > 0 else float('nan')
        best = (f'{s.best_cost:.6g} m/s^2' if s.best_cost < obj_mod.INFEASIBLE_OFFSET
                else f'infeasible (violation {s.best_cost - obj_mod.INFEASIBLE_OFFSET:.3g})')
        step = 'polish' if s.phase == 'polish' else f'w {s.inertia:.3f}'
        return (f'{self.label} it {s.iteration}  evals {s.nfev}/{self.budget}  best {best}  '
                f'{step}  {rate:.0f} evals/s  left {left:.0f} s')

    def update(self, state, force=False):
        self.state = state
        now = time.monotonic()
        if not force and now - self._last < self.interval:
            return
        self._last = now
        end = '\r' if self.tty else '\n'
        self.stream.write(self.line(state) + end)
        self.stream.flush()

    def close(self):
        if self.state is not None:
            self.update(self.state, force=True)
        if self.tty:
            self.stream.write('\n')
            self.stream.flush()


def _summary(grade, prov, path):
    s = (f'class {grade}: best cost {prov["best_cost"]:.6g} m/s^2 '
         f'(travel RMS {prov["travel_rms"]:.4g} m, tyre load RMS {prov["tyre_load_rms"]:.4g} N)')
    if 'cost_c_min' in prov:
        s += (f'; c_min {prov["cost_c_min"]:.6g}, c_max {prov["cost_c_max"]:.6g}, best '
              f'constant c = {prov["best_constant_c"]:.1f}: {prov["best_constant_cost"]:.6g}'
              f'{"" if prov["best_constant_feasible"] else " (infeasible)"}; curve vs best '
              f'constant {prov["gain_vs_best_constant_pct"]:+.2f}% (below 0: the curve is '
              f'better)')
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


def _report_interrupt(exc, partial_path, err):
    """Save the best so far of an interrupted run and say where: ``-> Reported``."""
    grade = exc.job.problem.road_grade
    s = exc.state
    if s is None:
        err.write(f'optimize_curve: interrupted (class {grade}) before the first iteration; '
                  f'nothing saved for it\n')
        return Reported(exc.signum)
    where = f'not saved ({exc.failure})'
    if exc.partial is not None:
        try:
            runner.write_outcome(exc.partial, partial_path)
            where = f'saved to {partial_path}'
        except BaseException as again:  # a second Ctrl-C or a full disk: print the values
            where = f'not saved ({type(again).__name__})'
    err.write(f'optimize_curve: interrupted (class {grade}) at iteration {s.iteration}; best '
              f'so far: cost {s.best_cost:.6g}, x = {s.best_x.tolist()}, {where}\n')
    return Reported(exc.signum)


# --- the run -------------------------------------------------------------------------------

def _run_one(args, job, paths, executor, err, label):
    """Optimise and write one curve (a grade, or a cell run in this process)."""
    progress = None if args.quiet else Progress(
        err, label, job.options.n_particles * (job.options.max_iter + 1))
    try:
        outcome = runner.run_cell(job, executor, None if progress is None else progress.update)
    except runner.CellInterrupted as exc:
        if progress is not None:
            progress.state = None
            progress.close()
        raise _report_interrupt(exc, paths[2], err) from None
    if progress is not None:
        progress.close()
    return runner.write_cell(outcome, paths, args.allow_infeasible)


def _run_set(args, plan, executor, err):
    """Optimise every cell, then write the set; ``-> exit code``."""
    n = len(plan.jobs)
    labels = [f'cell {i + 1}/{n} ({job.label})' for i, job in enumerate(plan.jobs)]
    cell_prov = {}
    missing = []
    todo = []

    def done(i, prov, path):
        job = plan.jobs[i]
        if path != plan.paths[i][0]:
            missing.append(labels[i])
        cell_prov[cs_mod.cell_key(job.problem.road_grade, job.problem.speed_kmh)] = prov
        print(f'{labels[i]}: ' + _summary(job.problem.road_grade, prov, path))
        sys.stdout.flush()

    for i, job in enumerate(plan.jobs):
        prov = runner.reusable(plan.paths[i][0], job.command, runner.job_identity(job.problem))
        if prov is None:
            todo.append(i)
        else:
            err.write(f'optimize_curve: {labels[i]} reused from {plan.paths[i][0]}\n')
            done(i, prov, plan.paths[i][0])
    if plan.as_tasks:
        def start(k):
            err.write(f'optimize_curve: {labels[todo[k]]} sent to {executor.description}\n')
        try:
            for k, outcome in runner.run_cells([plan.jobs[i] for i in todo], executor, True,
                                               on_start=start):
                done(todo[k], *runner.write_cell(outcome, plan.paths[todo[k]],
                                                 args.allow_infeasible))
        except KeyboardInterrupt as exc:
            err.write(f'optimize_curve: interrupted; {len(cell_prov)} of {n} cells complete '
                      f'in {runner.stem(args.out)}.cells/ (the same command resumes them)\n')
            raise Reported(errors.interrupt_exit_code(exc) - 128) from None
    else:
        for i in todo:
            err.write(f'optimize_curve: {labels[i]}\n')
            err.flush()
            done(i, *_run_one(args, plan.jobs[i], plan.paths[i], executor, err,
                              f'[{plan.jobs[i].problem.road_grade}]'))
    if missing:
        err.write(f'optimize_curve: {args.out} not written: {", ".join(missing)} miss their '
                  f'constraints (--allow-infeasible keeps them in the set)\n')
        return errors.EXIT_ERROR
    order = [cs_mod.cell_key(j.problem.road_grade, j.problem.speed_kmh) for j in plan.jobs]
    cset = runner.write_curve_set(
        args.out, plan.grades, list(plan.speeds), {k: cell_prov[k] for k in order},
        command=plan.jobs[0].command, model=args.model, form=args.form,
        limits=plan.jobs[0].limits, default_grade=args.default_grade.strip().upper(),
        default_speed=args.default_speed, margin=plan.jobs[0].margin, note=args.note)
    print(f'curve set {",".join(cset.grades)} x {cset.speeds_kmh.tolist()} km/h: wrote {args.out}')
    return errors.EXIT_OK


def main(argv=None):
    """Console entry point; returns the exit code."""
    return errors.run_tool(PROG, _main, argv, usage=(obj_mod.ObjectiveError,))


def _main(argv):
    args = build_parser().parse_args(argv)
    err = sys.stderr
    command = 'optimize_curve ' + ' '.join(
        shlex.quote(a) for a in argv if a != errors.DEBUG_OPTION)
    plan = validate(args, command)
    make_parents([plan.set_out] if plan.set_out is not None else [p[0] for p in plan.paths])
    status = errors.EXIT_OK
    try:
        with executors.make_executor(args.workers, args.dask) as executor:
            if plan.set_out is not None:
                return _run_set(args, plan, executor, err)
            for job, paths in zip(plan.jobs, plan.paths):
                grade = job.problem.road_grade
                prov, path = _run_one(args, job, paths, executor, err, f'[{grade}]')
                print(_summary(grade, prov, path))
                sys.stdout.flush()
                if not prov['feasible']:
                    status = errors.EXIT_ERROR
    except Reported as exc:
        return exc.exit_code
    return status


if __name__ == '__main__':
    sys.exit(main())
