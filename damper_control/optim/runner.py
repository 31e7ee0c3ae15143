"""One curve's optimization run and a curve set's cells, as ``optimize_curve`` does them.

The pieces take explicit, typed parameters (the CLI maps its options onto them):

* :class:`CellJob`: everything one curve (one grade, or one (class, speed) cell of a set)
  is optimized from; :func:`run_cell` runs it and returns a :class:`CellOutcome` (the
  curve, its provenance, its history), writing nothing; :func:`write_cell` writes it
  (``FILE`` or ``FILE.partial.yaml`` and the history CSV beside it, atomically).
* :func:`run_cells`: the cells of a set, one after the other (each spreading its particles
  over the executor) or as independent tasks on the executor (each cell in one worker).
  Every cell's swarm draws from ``numpy.random.default_rng([seed, PSO_STREAM])``, the same
  for every cell and independent of the order, so both ways write the same files
  (test/optim/test_runner.py); :func:`reusable` finds the cells a stopped set can keep.
* :func:`write_curve_set`: the set file of the finished cells.

Curves are found by :func:`damper_control.optim.pso.minimize` on a
:class:`~damper_control.optim.objective.CurveObjective`, under the design limit of
:mod:`damper_control.optim.margin` if a margin is asked for.
"""

import csv
import dataclasses
from datetime import datetime, timezone
import io
import os
import shlex
import signal
import time
from typing import Any, Callable, Dict, Iterator, List, Optional, Sequence, Tuple

import numpy as np

from damper_control.core import curve_set as cs_mod, curves
from damper_control.core.fileio import atomic_write_text
from damper_control.core.paths import inputs_identity
from damper_control.optim import margin as margin_mod, objective as obj_mod, pso
from damper_control.optim.executors import Executor, SerialExecutor
from damper_control.optim.margin import MarginSpec, num
from sim_plant.models import load_plant
from sim_plant.scenario import format_overrides

SCHEDULES = ('paper', 'linear', 'constant', 'ours')
PSO_STREAM = 2
HISTORY_COLUMNS = ('iteration', 'phase', 'best_cost', 'feasible', 'inertia', 'nfev', 'spread',
                   'restarts')
GENERATOR = 'optimize_curve'
# Options that change no result: a cell made without them is reused with them (every
# executor gives the same bits, so --workers and --dask are among them).
NO_RESULT_OPTIONS = {'--note': 1, '--overwrite': 0, '--quiet': 0, '--workers': 1, '--dask': 1,
                     '--parallel': 1}


def pso_options(schedule: str, particles: int, iterations: int, polish: Optional[float] = None,
                stall_iter: Optional[int] = None,
                spread_tol: Optional[float] = None) -> pso.PsoOptions:
    """Return the PSO settings of a schedule name (:data:`SCHEDULES`): ``-> PsoOptions``.

    ``ours`` is :data:`pso.IMPROVED_OPTIONS`; the others the plain swarm with the paper's
    (eq. 27), a linear or a constant inertia. ``polish`` None keeps the schedule's share.
    """
    if schedule == 'ours':
        base = pso.IMPROVED_OPTIONS
    else:
        inertia: Dict[str, Callable[[int], float]] = {
            'paper': pso.ExponentialInertia(0.9, 0.4, 25.0),
            'linear': pso.LinearInertia(0.9, 0.4, max(iterations, 1)),
            'constant': pso.ConstantInertia()}
        base = pso.PsoOptions(inertia=inertia[schedule])
    return dataclasses.replace(base, n_particles=particles, max_iter=iterations,
                               stall_iter=stall_iter, spread_tol=spread_tol,
                               polish=base.polish if polish is None else polish)


@dataclasses.dataclass(frozen=True)
class CellJob:
    """One curve to optimize: the problem, the swarm, the limits, the margin.

    limits: the nominal constraints (with a margin, the travel limit is replaced by the
    design limit for the search, and the provenance keeps both). seed: the swarm's seed
    (``default_rng([seed, PSO_STREAM])``) and the margin roads' offset. command: the command
    line kept in the provenance. stamp: the provenance's ``date`` (None: the time the
    outcome is made).
    """

    problem: obj_mod.CurveProblem
    options: pso.PsoOptions
    schedule: str = 'ours'
    seed: int = 1
    limits: obj_mod.Constraints = obj_mod.Constraints()
    margin: Optional[MarginSpec] = None
    command: str = ''
    stamp: Optional[str] = None

    @property
    def label(self) -> str:
        """Class and speed, for messages."""
        return f'{self.problem.road_grade}, {self.problem.speed_kmh:g} km/h'


@dataclasses.dataclass(frozen=True, eq=False)
class CellOutcome:
    """What a run found (picklable: a worker returns it, the parent writes it).

    x (d,): the curve's design vector; prov: its provenance but ``history_csv`` (added by
    :func:`write_cell`); rows: the history rows; complete: False for the best so far of an
    interrupted run.
    """

    x: np.ndarray
    curve: Any
    prov: Dict[str, Any]
    rows: Tuple[Dict[str, Any], ...]
    dampers: Tuple[str, ...]
    complete: bool

    @property
    def feasible(self) -> bool:
        """True if the curve meets the constraints it was optimized under."""
        return bool(self.prov['feasible'])


class CellInterrupted(KeyboardInterrupt):
    """A run stopped by Ctrl-C or SIGTERM: the best so far, if there was one, with it.

    state: the last :class:`pso.PsoState` (None before the first iteration); partial: its
    :class:`CellOutcome` (None if there was no state, or evaluating it failed: then
    ``failure`` names why); signum: the signal.
    """

    def __init__(self, job, state, partial, signum, failure=None):
        super().__init__(job.label)
        self.job, self.state, self.partial = job, state, partial
        self.signum, self.failure = signum, failure


@dataclasses.dataclass
class _Record:
    """Mutable record of one run (filled by the PSO callback)."""

    started: float
    rows: List[Dict[str, Any]] = dataclasses.field(default_factory=list)
    last: Optional[pso.PsoState] = None
    scan: Optional[obj_mod.ConstantScan] = None


def run_cell(job: CellJob, executor: Optional[Executor] = None,
             on_state: Optional[Callable[[pso.PsoState], None]] = None) -> CellOutcome:
    """Optimize one curve: ``-> CellOutcome`` (nothing written).

    ``executor``: where the particles are evaluated (default this process); ``on_state``:
    called with every :class:`pso.PsoState` (progress). Ctrl-C raises
    :class:`CellInterrupted` with the best so far.
    """
    executor = SerialExecutor() if executor is None else executor
    problem, options = job.problem, job.options
    rec = _Record(started=time.monotonic())
    evaluator = obj_mod.build_evaluator(problem)
    objective = obj_mod.CurveObjective(evaluator, job.limits, executor)
    margin = None
    if job.margin is not None:
        margin = margin_mod.travel_margin(job.margin, job.limits.max_travel_rms, job.seed,
                                          evaluator.problem, objective)
        objective = obj_mod.CurveObjective(
            evaluator, obj_mod.Constraints(margin.design, job.limits.max_tyre_load_rms),
            executor)
    lower, upper = objective.bounds

    def callback(state):
        rec.last = state
        rec.rows.append({'iteration': state.iteration, 'phase': state.phase,
                         'best_cost': state.best_cost,
                         'feasible': int(state.best_cost < obj_mod.INFEASIBLE_OFFSET),
                         'inertia': state.inertia, 'nfev': state.nfev,
                         'spread': state.spread, 'restarts': state.n_restarts})
        if on_state is not None:
            on_state(state)

    try:
        rec.scan = obj_mod.scan_constants(objective)
        x0 = None
        if margin is not None and rec.scan.feasible and problem.form == 'multipoint':
            # A tight design limit leaves a thin feasible set near c_max; the best constant
            # under it (a flat curve) is one particle, so the result is never worse.
            x0 = np.full(lower.size, rec.scan.best_c)
        result = pso.minimize(objective, lower, upper,
                              np.random.default_rng([job.seed, PSO_STREAM]), options,
                              x0=x0, callback=callback)
    except KeyboardInterrupt as exc:
        signum = getattr(exc, 'signum', signal.SIGINT)
        partial, failure = None, None
        if rec.last is not None:
            try:
                partial = _outcome(job, evaluator, objective, margin, rec,
                                   np.array(rec.last.best_x), None)
            except BaseException as again:  # a second Ctrl-C: the caller prints the values
                failure = type(again).__name__
        raise CellInterrupted(job, rec.last, partial, signum, failure) from None
    rec.rows = [{'iteration': 0, 'phase': 'swarm', 'best_cost': float(result.history[0]),
                 'feasible': int(result.history[0] < obj_mod.INFEASIBLE_OFFSET),
                 'nfev': options.n_particles, 'restarts': 0}] + rec.rows
    return _outcome(job, evaluator, objective, margin, rec, result.x, result)


def _outcome(job, evaluator, objective, margin, rec, x, result):
    fig = objective.figures(np.asarray(x)[None, :])
    plant = evaluator.plant
    curve = curves.from_vector(job.problem.form, x, plant.c_min, plant.c_max,
                               evaluator.velocities)
    prov = provenance(job, evaluator, rec, fig, result, objective.constraints)
    if margin is not None:
        prov.update(margin.provenance(float(fig.travel_rms[0])))
    return CellOutcome(np.array(x), curve, prov, tuple(rec.rows), tuple(plant.damper_names),
                       result is not None)


def _gain(a, b):
    return num(100.0 * (a / b - 1.0))


def _now():
    return datetime.now(timezone.utc).replace(microsecond=0).isoformat()


def provenance(job, evaluator, rec, fig, result, cons):
    """Return the provenance mapping of a curve file (flat, ROS-parameter-safe values).

    ``cons``: the constraints optimized under (with a working-space margin, the design
    limit): ``feasible`` says whether the curve meets them.
    """
    problem, options = job.problem, job.options
    prov = {
        'generator': GENERATOR,
        'date': job.stamp or _now(),
        'command': job.command or '',
        'identity': job_identity(problem),
        'complete': result is not None,
        'model': problem.model,
        'form': problem.form,
        'road': f'ISO 8608 class {problem.road_grade} (eq. 4 filtered white noise)',
        'road_grade': problem.road_grade,
        'speed_kmh': float(problem.speed_kmh),
        'duration_s': float(problem.duration),
        'dt_s': float(evaluator.dt),
        'road_seeds': list(problem.road_seeds),
        'discard_s': float(problem.discard_s),
        'cost': obj_mod.cost_name(evaluator.plant),
        **({'plant_config': problem.plant_config} if problem.plant_config else {}),
        **({'plant_overrides': list(format_overrides(problem.plant_overrides))}
           if problem.plant_overrides else {}),
        'pso_schedule': job.schedule,
        'pso_particles': options.n_particles,
        'pso_iterations': options.max_iter,
        'pso_c1': float(options.c1),
        'pso_c2': float(options.c2),
        'pso_inertia': repr(options.inertia),
        'pso_boundary': options.boundary,
        'pso_v_max_fraction': float(options.v_max_fraction),
        'pso_restarts_allowed': options.restarts,
        'pso_polish_fraction': float(options.polish),
        'pso_seed': job.seed,
        'pso_rng': f'numpy.random.default_rng([{job.seed}, {PSO_STREAM}])',
    }
    if result is not None:
        prov.update({'pso_nit': result.nit, 'pso_nfev': result.nfev,
                     'pso_reason': result.reason, 'pso_restarts': result.n_restarts,
                     'pso_polish_steps': result.n_polish,
                     'pso_polish_nfev': result.polish_nfev})
    elif rec.last is not None:
        prov.update({'pso_nit': rec.last.iteration, 'pso_nfev': rec.last.nfev})
    prov['wall_time_s'] = round(time.monotonic() - rec.started, 3)
    best = fig.row(0)
    feasible = bool(cons.violation(fig)[0] == 0.0)
    prov.update({'best_cost': num(best['comfort']), 'travel_rms': num(best['travel_rms']),
                 'tyre_load_rms': num(best['tyre_load_rms']), 'feasible': feasible})
    if job.limits.max_travel_rms is not None:
        prov['max_travel_rms'] = float(job.limits.max_travel_rms)
    if job.limits.max_tyre_load_rms is not None:
        prov['max_tyre_load_rms'] = float(job.limits.max_tyre_load_rms)
    if cons.active:
        prov['constraint_rule'] = obj_mod.CONSTRAINT_RULE
    scan = rec.scan
    if scan is not None:
        lo, hi = scan.c.min(), scan.c.max()
        for name, c in (('c_min', lo), ('c_max', hi)):
            f = scan.at(c)
            prov.update({f'{name}': float(c), f'cost_{name}': num(f['comfort']),
                         f'travel_rms_{name}': num(f['travel_rms']),
                         f'tyre_load_rms_{name}': num(f['tyre_load_rms'])})
        bc = scan.figures.row(scan.best)
        prov.update({'best_constant_c': scan.best_c,
                     'best_constant_cost': num(bc['comfort']),
                     'best_constant_travel_rms': num(bc['travel_rms']),
                     'best_constant_tyre_load_rms': num(bc['tyre_load_rms']),
                     'best_constant_feasible': scan.feasible,
                     'gain_vs_c_min_pct': _gain(best['comfort'], scan.at(lo)['comfort']),
                     'gain_vs_c_max_pct': _gain(best['comfort'], scan.at(hi)['comfort']),
                     'gain_vs_best_constant_pct': _gain(best['comfort'], bc['comfort']),
                     'constants_note': 'passive references evaluated as flat curves on the '
                     'same roads through the same kernel path; gains = 100 (curve / ref - 1)'})
    return prov


# --- files ---------------------------------------------------------------------------------

def stem(path: str) -> str:
    """``path`` without its ``.yaml``."""
    return path[:-5] if path.endswith('.yaml') else path


def output_paths(out: str, grade: str, n_grades: int) -> Tuple[str, str, str]:
    """``-> (curve yaml, history csv, partial yaml)`` of one grade."""
    if '{grade}' in out:
        path = out.replace('{grade}', grade)
    elif n_grades > 1:
        root, ext = os.path.splitext(out)
        path = f'{root}_{grade}{ext}'
    else:
        path = out
    return path, stem(path) + '.history.csv', stem(path) + '.partial.yaml'


def cell_paths(out: str, grade: str, speed: float) -> Tuple[str, str, str]:
    """``-> (cell yaml, history csv, partial yaml)`` of one cell of a curve set ``out``."""
    path = os.path.join(stem(out) + '.cells', cs_mod.cell_key(grade, speed) + '.yaml')
    return path, stem(path) + '.history.csv', stem(path) + '.partial.yaml'


def history_csv(rows: Sequence[Dict[str, Any]]) -> str:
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


def _header(prov, history_name):
    return (f'Damping curve found by optimize_curve ({prov["date"]}): {prov["model"]}, '
            f'{prov["form"]}, {prov["road"]}, {prov["speed_kmh"]:g} km/h.\n'
            f'Convergence history: {history_name}. Reproduce with:\n{prov["command"]}')


def write_outcome(outcome: CellOutcome, target: str) -> Dict[str, Any]:
    """Write a curve file and its history CSV beside it (atomically): ``-> provenance``."""
    hist_target = stem(target) + '.history.csv'
    prov = dict(outcome.prov, history_csv=os.path.basename(hist_target))
    atomic_write_text(hist_target, history_csv(outcome.rows), newline='',
                      prefix='.optimize_curve-')
    curves.save_curve(target, outcome.curve, prov, header=_header(prov, prov['history_csv']),
                      dampers=outcome.dampers)
    return prov


def write_cell(outcome: CellOutcome, paths: Tuple[str, str, str],
               allow_infeasible: bool = False) -> Tuple[Dict[str, Any], str]:
    """Write a finished run where it belongs: ``-> (provenance, path written)``.

    A curve that misses its constraints goes to the partial name (not where a controller
    loads it) unless ``allow_infeasible``; a curve written under its own name removes a
    stale partial file.
    """
    path, _, partial_path = paths
    if not outcome.feasible and not allow_infeasible:
        return write_outcome(outcome, partial_path), partial_path
    prov = write_outcome(outcome, path)
    for old in (partial_path, stem(partial_path) + '.history.csv'):
        if os.path.exists(old):
            os.unlink(old)
    return prov, path


# --- curve sets ----------------------------------------------------------------------------

def result_command(command: str) -> str:
    """Return a command line without the options that change no result (``--note`` etc.)."""
    out = []
    skip = 0
    for part in shlex.split(command):
        if skip:
            skip -= 1
        elif part in NO_RESULT_OPTIONS:
            skip = NO_RESULT_OPTIONS[part]
        elif not any(part.startswith(opt + '=') for opt in NO_RESULT_OPTIONS):
            out.append(part)
    return ' '.join(shlex.quote(p) for p in out)


def job_identity(problem) -> str:
    """Return the identity of what a cell's result depends on beyond its command line.

    :func:`~damper_control.core.paths.inputs_identity` of the code, config/ and the
    problem's plant configuration (with the files it names).
    """
    return inputs_identity([problem.plant_config] if problem.plant_config else [])


def reusable(path: str, command: str, identity: str) -> Optional[Dict[str, Any]]:
    """Return the provenance of a complete cell file made by the same run, else None.

    The same command but for :data:`NO_RESULT_OPTIONS` (a note, --overwrite, --quiet, the
    executor), and the same ``identity`` (:func:`job_identity`: code and input files); a
    file without one (written before identities) is not reused.
    """
    if not os.path.exists(path):
        return None
    try:
        _, prov = curves.load_curve(path)
    except curves.CurveError:
        return None
    same = result_command(str(prov.get('command', ''))) == result_command(command)
    return prov if prov.get('complete') and same and prov.get('identity') == identity else None


def _cell_task(_, job):
    """Worker task: one whole cell, its particles evaluated in the worker."""
    return run_cell(job)


def run_cells(jobs: Sequence[CellJob], executor: Executor, as_tasks: bool,
              on_start: Optional[Callable[[int], None]] = None,
              on_state: Optional[Callable[[int], Callable[[pso.PsoState], None]]] = None
              ) -> Iterator[Tuple[int, CellOutcome]]:
    """Run the cells of a set: yield ``(index, CellOutcome)`` as each one ends.

    ``as_tasks`` False: one after the other, each spreading its particles over
    ``executor``; ``on_start(i)`` before cell i, ``on_state(i)`` its progress callback.
    ``as_tasks`` True: every cell one task of ``executor`` (all at once, results as they
    come; on a Dask cluster a lost worker re-runs only its cell); ``on_start`` for each
    cell when it is sent. Either way the outcomes are the same bits.
    """
    if as_tasks:
        for i in range(len(jobs)):
            if on_start is not None:
                on_start(i)
        yield from executor.map_unordered(_cell_task, None, list(jobs))
        return
    for i, job in enumerate(jobs):
        if on_start is not None:
            on_start(i)
        yield i, run_cell(job, executor, None if on_state is None else on_state(i))


def write_curve_set(out: str, grades: Sequence[str], speeds: Sequence[float],
                    cell_prov: Dict[str, Dict[str, Any]], *, command: str, model: str,
                    form: str, limits: obj_mod.Constraints, default_grade: str,
                    default_speed: Optional[float], margin: Optional[MarginSpec] = None,
                    note: Optional[str] = None,
                    stamp: Optional[str] = None) -> cs_mod.CurveSet:
    """Write the curve set of finished cells (their files under ``FILE.cells/``).

    ``cell_prov``: each cell's provenance by :func:`cs_mod.cell_key`. ``-> CurveSet``.
    """
    rows = tuple(tuple(curves.load_curve(cell_paths(out, g, s)[0])[0] for s in speeds)
                 for g in grades)
    constraint = {k: float(v) for k, v in (('max_travel_rms', limits.max_travel_rms),
                                           ('max_tyre_load_rms', limits.max_tyre_load_rms))
                  if v is not None}
    first = next(iter(cell_prov.values()))
    prov = {'generator': GENERATOR, 'command': command, 'model': model, 'form': form,
            'date': stamp or _now(),
            'all_feasible': all(bool(p['feasible']) for p in cell_prov.values()),
            'cells_dir': os.path.basename(stem(out) + '.cells'),
            'pso_iterations': first['pso_iterations'], 'pso_particles': first['pso_particles'],
            'duration_s': first['duration_s'], 'road_seeds': first['road_seeds'],
            'cost': first['cost']}
    if note:
        prov['note'] = note
    if margin is not None:
        prov.update({'travel_margin_z': float(margin.z),
                     'margin_window_s': float(margin.window_s),
                     'margin_roads': int(margin.n_roads),
                     'margin_rule': first['margin_rule'],
                     'min_p_window_within_limit': min(
                         float(p['p_window_within_limit']) for p in cell_prov.values())})
    if constraint:
        prov['constraint_rule'] = obj_mod.CONSTRAINT_RULE
    cset = cs_mod.CurveSet(tuple(grades), np.asarray(speeds, dtype=np.float64), rows,
                           default_grade, default_speed, constraint, prov, cell_prov)
    header = (f'Curve set found by optimize_curve ({prov["date"]}): {model}, {form}, '
              f'classes {",".join(grades)} x {",".join(f"{s:g}" for s in speeds)} km/h.\n'
              f'Cells and histories: {prov["cells_dir"]}/. Reproduce with:\n{command}')
    cs_mod.save_curve_set(out, cset, header=header, dampers=load_plant(model)[0].damper_names)
    return cset
