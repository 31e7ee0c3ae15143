"""The damping-curve objective the PSO minimises (paper section IV.B), and its executors.

Cost. For each particle (a design vector of one curve form, see
:func:`damper_control.core.curves.search_bounds`) the closed loop is simulated by the fused
kernel :func:`sim_plant.fused.figures_batch` (the step of
:func:`sim_plant.simulate.simulate_batch` with the figures summed on the fly) -- one call
per particle batch and road, every particle of the batch on the same road -- and the cost
is the ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration (m/s^2,
:func:`damper_control.core.metrics.weighted_rms`);
for a model whose body also rolls and pitches (the truck's cabin) it is the overall
vibration total value (:func:`damper_control.core.metrics.body_vtv`: Wk heave, We roll and pitch,
seat factors 0.63 and 0.4). With several road seeds the figures are the means over the roads.

Common random numbers. The roads are built once, from their seeds, when the evaluator is
built (:func:`sim_plant.road.build_road`, the same realization ``run_scenario
--seed S`` drives), and every particle of every iteration sees the same roads: cost
differences come from the curves, not from the road.

Start-up transient. The plant starts at rest in static equilibrium on a road that is
already stationary, so its response needs a moment to become stationary. The first
:data:`DEFAULT_DISCARD_S` = 3 s of every signal are dropped (after the Wk filter has run over
them): the body mode (1.1 Hz) at c_min has a damping ratio of 0.088, its variance settles
with a time constant 1 / (2 zeta omega) = 0.82 s, so after 3 s less than e^-3.7 = 2.5 % of
the body-mode share of the start-up deficit remains (the wheel hop settles far sooner).

Constraints, feasibility first. Optional limits on the suspension travel RMS (deflection
from static, m; the largest over the dampers) and on the dynamic tyre load RMS (N; the
largest over the tyres), computed over the same samples as the cost. The violation of a
particle is ``sum_j max(0, value_j / limit_j - 1)`` (dimensionless). Its scalar cost is its
comfort figure if the violation is 0, else ``INFEASIBLE_OFFSET + violation``. The PSO only
compares costs (personal and global bests), so this is Deb's (2000) feasibility-first rule:
a feasible curve beats any infeasible one, two infeasible curves compare by violation, two
feasible ones by comfort. There is no penalty weight to tune.

Executors. The particles of one objective call are split into chunks, one per worker, and
evaluated through an executor (:mod:`damper_control.optim.executors`: this process, local
processes, a Dask cluster, any map-like). Every particle is simulated independently of the
others in its batch, so all executors return the same figures bit for bit.
"""

from dataclasses import dataclass, field
import math
from typing import Any, Optional, Tuple

import numpy as np

from damper_control.core import curves, laws, metrics
from damper_control.optim.errors import ObjectiveError
from damper_control.optim.executors import Executor, SerialExecutor
from sim_plant.fused import figures_batch, fused_model, FusedModel, road_rows
from sim_plant.hardware import vehicle_figures
from sim_plant.models import LinearPlant, MODELS
from sim_plant.road import build_road, gq
from sim_plant.scenario import load_scenario_plant, Scenario
from sim_plant.simulate import simulate_batch

# Start-up transient dropped per model (see the module docstring): the truck's slowest mode,
# the cabin roll (0.68 Hz, damping ratio 0.088 at c_min), settles its variance with a time
# constant of 1.3 s, so 6 s leave e^-4.5 = 1 % of it. The values are the comfort convention
# of every tool (core.metrics.COMFORT_DISCARD_S), held there once.
DEFAULT_DISCARD_S = metrics.DEFAULT_COMFORT_DISCARD_S
DISCARD_S_BY_MODEL = metrics.COMFORT_DISCARD_S
INFEASIBLE_OFFSET = 1.0e6
# Road rows kept by an evaluator at most (the truck's 50 s road: 18 MB): longer roads form
# them per call (+35 % on a truck call of 10 particles, interleaved A/B).
ROAD_ROWS_MAX_BYTES = 256 * 2 ** 20
COST_NAME = 'ISO 2631-1 Wk-weighted RMS of the sprung-mass heave acceleration, m/s^2'
COST_NAME_VTV = ('ISO 2631-1 overall vibration total value of the body (Wk heave, We roll and '
                 'pitch, k = 0.63 and 0.4), m/s^2')


CONSTRAINT_RULE = ('feasibility first (Deb 2000): cost = comfort if feasible, else '
                   f'{INFEASIBLE_OFFSET:g} + sum of relative violations max(0, value/limit - 1)')


def has_rotation(plant):
    """Return True if the plant's comfort body rolls or pitches (``C_body`` rows 1-2 != 0)."""
    return bool(np.any(np.asarray(plant.C_body)[1:] != 0.0))


def cost_name(plant):
    """Return what the cost of a plant is: Wk heave RMS, or the overall VTV (roll, pitch)."""
    return COST_NAME_VTV if has_rotation(plant) else COST_NAME


def _positive(name, value, allow_none=False):
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ObjectiveError(f'{name}: expected a number, got {value!r}')
    if not (math.isfinite(value) and value > 0):
        raise ObjectiveError(f'{name}: expected a finite value > 0, got {value!r}')
    return float(value)


# --- the problem ---------------------------------------------------------------------------

@dataclass(frozen=True)
class CurveProblem:
    """What a curve is optimised for. SI units except ``speed_kmh``.

    road_seeds: one road realization per seed (``numpy.random.default_rng(seed)``, as in
    :func:`sim_plant.road.build_road`); the figures are means over them.
    dt: time step (s); None takes the model's config value.
    discard_s: start-up transient left out of every figure (s); None takes the model's
    :data:`DISCARD_S_BY_MODEL` value.
    plant_config: a plant parameter file in place of config/<model>.yaml (a vehicle
    configuration: the damper map, valve and sensors in the loop, the sensor draws seeded
    like the roads); plant_overrides: (dotted name, number) pairs, as ``--set``.
    """

    model: str = 'quarter_car'
    form: str = 'multipoint'
    road_grade: str = 'D'
    speed_kmh: float = 50.0
    duration: float = 50.0
    road_seeds: Tuple[int, ...] = (1,)
    discard_s: Optional[float] = None
    dt: Optional[float] = None
    plant_config: Optional[str] = None
    plant_overrides: Tuple[Tuple[str, float], ...] = ()

    def __post_init__(self):
        if self.model not in MODELS:
            raise ObjectiveError(f'model {self.model!r}: expected one of {list(MODELS)}')
        if self.form not in curves.FORMS:
            raise ObjectiveError(f'form {self.form!r}: expected one of {list(curves.FORMS)}')
        try:
            gq(self.road_grade)
        except ValueError as exc:
            raise ObjectiveError(str(exc)) from None
        _positive('speed_kmh', self.speed_kmh)
        _positive('duration', self.duration)
        seeds = tuple(self.road_seeds)
        if not seeds or not all(isinstance(s, (int, np.integer)) and not isinstance(s, bool)
                                and s >= 0 for s in seeds):
            raise ObjectiveError(f'road_seeds: expected one or more integers >= 0, got '
                                 f'{self.road_seeds!r}')
        object.__setattr__(self, 'road_seeds', tuple(int(s) for s in seeds))
        if self.discard_s is None:
            object.__setattr__(self, 'discard_s',
                               DISCARD_S_BY_MODEL.get(self.model, DEFAULT_DISCARD_S))
        if isinstance(self.discard_s, bool) or not isinstance(self.discard_s, (int, float)) \
                or not (math.isfinite(self.discard_s) and self.discard_s >= 0):
            raise ObjectiveError(f'discard_s: expected a finite value >= 0 s, got '
                                 f'{self.discard_s!r}')
        if self.discard_s >= self.duration:
            raise ObjectiveError(f'discard_s {self.discard_s} s: must be shorter than the '
                                 f'duration {self.duration} s')
        if self.dt is not None:
            _positive('dt', self.dt)


@dataclass(frozen=True)
class Constraints:
    """Optional limits: travel RMS (m) and dynamic tyre load RMS (N); None = no limit."""

    max_travel_rms: Optional[float] = None
    max_tyre_load_rms: Optional[float] = None

    def __post_init__(self):
        _positive('max_travel_rms', self.max_travel_rms, allow_none=True)
        _positive('max_tyre_load_rms', self.max_tyre_load_rms, allow_none=True)

    @property
    def active(self):
        """True if any limit is set."""
        return self.max_travel_rms is not None or self.max_tyre_load_rms is not None

    def violation(self, figures):
        """Total relative violation ``(P,)`` (0 where feasible) of a :class:`Figures`."""
        v = np.zeros_like(figures.comfort)
        for limit, value in ((self.max_travel_rms, figures.travel_rms),
                             (self.max_tyre_load_rms, figures.tyre_load_rms)):
            if limit is not None:
                v = v + np.maximum(0.0, value / limit - 1.0)
        return v

    def cost(self, figures):
        """Scalar feasibility-first cost ``(P,)`` of a :class:`Figures` (module docstring)."""
        v = self.violation(figures)
        return np.where(v > 0.0, INFEASIBLE_OFFSET + v, figures.comfort)


@dataclass(frozen=True, eq=False)
class Figures:
    """Per-particle figures, each ``(P,)``: comfort (m/s^2), travel RMS (m), tyre load RMS (N).

    Means over the road seeds.
    """

    comfort: np.ndarray
    travel_rms: np.ndarray
    tyre_load_rms: np.ndarray

    @staticmethod
    def concat(parts):
        """Join figures of consecutive particle chunks: ``[Figures (P_i,)] -> Figures``."""
        return Figures(*(np.concatenate([getattr(p, k) for p in parts])
                         for k in ('comfort', 'travel_rms', 'tyre_load_rms')))

    def row(self, i):
        """Figures of particle i as a dict of floats."""
        return {'comfort': float(self.comfort[i]), 'travel_rms': float(self.travel_rms[i]),
                'tyre_load_rms': float(self.tyre_load_rms[i])}


# --- the evaluator (what a worker runs) ----------------------------------------------------

@dataclass(frozen=True, eq=False)
class CurveEvaluator:
    """A problem made concrete: the plant, the time step and the roads ``(K, N + 1, r)``.

    Picklable (it is what the executors ship to their workers). ``velocities`` are the
    multipoint breakpoints (m/s); ``fused``: the plant's discretisation for the fused
    kernel (a few kB; built by :func:`build_evaluator`, else on every call). ``road_rows``
    is derived, not given: the road's share of the fused step per road
    (:func:`sim_plant.fused.road_rows`, ``(K, N, R)``), the same on every call, so formed
    once, here, from ``roads`` (so ``dataclasses.replace`` of the roads forms them anew);
    None (over :data:`ROAD_ROWS_MAX_BYTES`, a real damper, or no fused model) forms them
    on every call.
    """

    problem: CurveProblem
    plant: LinearPlant
    dt: float
    roads: np.ndarray
    velocities: Tuple[float, ...] = curves.STANDARD_VELOCITIES
    fused: Optional[FusedModel] = None
    road_rows: Optional[np.ndarray] = field(init=False, default=None, repr=False)

    def __post_init__(self):
        rows = None
        roads = self.roads
        if (self.fused is not None and self.plant.hardware.ideal and roads.shape[0]
                * (roads.shape[1] - 1) * self.fused.mt.shape[1] * 8 <= ROAD_ROWS_MAX_BYTES):
            rows = np.stack([road_rows(self.fused, road) for road in roads])
            rows.setflags(write=False)
        object.__setattr__(self, 'road_rows', rows)

    @property
    def discard_s(self) -> float:
        """The start-up transient left out of every figure (s; the problem's, resolved)."""
        discard = self.problem.discard_s
        assert discard is not None  # CurveProblem.__post_init__ fills the model's value
        return discard

    @property
    def n_dims(self):
        """Length of the design vector of the problem's form."""
        return self.bounds[0].size

    @property
    def bounds(self):
        """Search box ``(lower (d,), upper (d,))`` of the form (:func:`curves.search_bounds`)."""
        return curves.search_bounds(self.problem.form, self.plant.c_min, self.plant.c_max,
                                    len(self.velocities))

    def pack(self, x):
        """Packed curve law parameters: ``(P, d) -> (P, n_packed)``."""
        x = np.atleast_2d(np.asarray(x, dtype=np.float64))
        if x.ndim != 2 or x.shape[1] != self.n_dims:
            raise ObjectiveError(f'x: shape {x.shape}, expected (P, {self.n_dims}) for form '
                                 f'{self.problem.form}')
        return curves.pack_batch(self.problem.form, x, self.velocities)

    def evaluate(self, x):
        """Figures of design vectors ``(P, d) -> Figures (P,)``."""
        return self.evaluate_packed(self.pack(x))

    def evaluate_constants(self, c):
        """Figures of constant dampers ``(P,) -> Figures (P,)``, as flat multipoint curves.

        They go through the same law, reference damping and kernel as the curves, so a curve
        and a constant differ only by their shapes, not by discretisation error.
        """
        c = np.asarray(c, dtype=np.float64).reshape(-1)
        x = np.repeat(c[:, None], len(self.velocities), axis=1)
        return self.evaluate_packed(curves.pack_batch('multipoint', x, self.velocities))

    def evaluate_packed(self, packed):
        """Figures of packed curve parameters ``(P, n_packed) -> Figures (P,)``.

        One fused kernel call per road (:func:`sim_plant.fused.figures_batch`), all P
        particles in it: the closed loop and its figures in one pass, no time series. The
        reference damping of the exact part is mid-range, as for a curve run by
        ``run_scenario``. Agrees with :meth:`evaluate_packed_series` to about 1e-13
        relative (another order of summation; test_fused).
        """
        packed = np.ascontiguousarray(np.atleast_2d(packed), dtype=np.float64)
        if not self.plant.hardware.ideal:
            # A real damper and sensors: the compiled vehicle kernel (sim_plant.hardware).
            return Figures(*vehicle_figures(self.plant, self.dt, self.roads,
                                            self.problem.road_seeds, laws.CURVE, packed,
                                            self.discard_s))
        model = self.fused if self.fused is not None else _fused_model(self.plant, self.dt)
        n_drop = int(round(self.discard_s / self.dt))
        n_p = packed.shape[0]
        comfort, travel, tyre = np.zeros(n_p), np.zeros(n_p), np.zeros(n_p)
        for i, road in enumerate(self.roads):
            rows = None if self.road_rows is None else self.road_rows[i]
            f = figures_batch(model, road, laws.CURVE, packed, n_drop, rows=rows)
            a_w = np.sqrt(f.axes)
            if len(model.axes) > 1:
                comfort += metrics.overall_vtv(dict(zip(model.axes, a_w.T)))
            else:
                comfort += a_w[:, 0]
            travel += np.max(np.sqrt(f.deflection), axis=1)
            tyre += np.max(np.sqrt(f.tyre_load), axis=1)
        k = len(self.roads)
        return Figures(comfort / k, travel / k, tyre / k)

    def evaluate_packed_series(self, packed):
        """:meth:`evaluate_packed` through the time series: the reference path.

        One :func:`simulate_batch` call per road, then :mod:`damper_control.core.metrics`
        on the series (what a recorded run is scored with). Slower and O(P N) in memory.
        """
        packed = np.ascontiguousarray(np.atleast_2d(packed), dtype=np.float64)
        n_p = packed.shape[0]
        plant = self.plant
        c_ref = np.full((n_p, plant.n_dampers), 0.5 * (plant.c_min + plant.c_max))
        fs = 1.0 / self.dt
        n_drop = int(round(self.discard_s * fs))
        comfort = np.zeros(n_p)
        travel = np.zeros(n_p)
        tyre = np.zeros(n_p)
        rotation = has_rotation(plant)
        for road in self.roads:
            res = simulate_batch(plant, self.dt, road, laws.CURVE, packed, c_ref=c_ref)
            if rotation:
                body = res.body_accel
                comfort += metrics.body_vtv(body[..., 0], body[..., 1], body[..., 2], fs,
                                            self.discard_s)[0]
            else:
                comfort += metrics.weighted_rms(res.sprung_accel, fs, 'Wk',
                                                self.discard_s)
            travel += np.max(metrics.rms(res.deflection[:, n_drop:, :], axis=1), axis=1)
            tyre += np.max(metrics.rms(res.tyre_load[:, n_drop:, :], axis=1), axis=1)
        k = len(self.roads)
        return Figures(comfort / k, travel / k, tyre / k)


def _fused_model(plant, dt):
    """Return the fused kernel's model of a plant, mid-range reference damping as a curve's."""
    return fused_model(plant, dt, 0.5 * (plant.c_min + plant.c_max))


def build_evaluator(problem):
    """Load the model and build the roads of a :class:`CurveProblem`: ``-> CurveEvaluator``."""
    if not isinstance(problem, CurveProblem):
        raise ObjectiveError(f'expected a CurveProblem, got {type(problem).__name__}')
    road_list = []
    plant, dt = None, 0.0
    for seed in problem.road_seeds:
        scn = Scenario(model=problem.model, strategy='curve', road='iso',
                       road_grade=problem.road_grade, speed_kmh=float(problem.speed_kmh),
                       duration=float(problem.duration), seed=seed, dt=problem.dt,
                       plant_config=problem.plant_config,
                       plant_overrides=problem.plant_overrides)
        plant, scn = load_scenario_plant(scn)
        assert scn.dt is not None  # load_scenario_plant fills the model's time step
        dt = float(scn.dt)
        road_list.append(build_road(scn, plant))
    assert plant is not None  # CurveProblem holds one or more road seeds
    roads = np.ascontiguousarray(np.stack(road_list))
    roads.setflags(write=False)
    return CurveEvaluator(problem, plant, dt, roads, fused=_fused_model(plant, dt))


def _evaluate_chunk(evaluator, x):
    """Worker task: figures of one particle chunk ``(P_i, d)``."""
    return evaluator.evaluate(x)


def _evaluate_constants_chunk(evaluator, c):
    """Worker task: figures of one chunk of constant dampers ``(P_i,)``."""
    return evaluator.evaluate_constants(c)


# --- the objective the PSO calls ----------------------------------------------------------

@dataclass(frozen=True, eq=False)
class CurveObjective:
    """Vectorised objective ``(n_particles, n_dims) -> (n_particles,)`` for :func:`pso.minimize`.

    ``evaluator`` is evaluated through ``executor`` in ``executor.n_chunks`` particle chunks;
    ``constraints`` turns the figures into the feasibility-first cost.
    """

    evaluator: CurveEvaluator
    constraints: Constraints = Constraints()
    executor: Executor = field(default_factory=SerialExecutor)
    _bound: Any = field(init=False, repr=False)  # the evaluator as the executor ships it

    def __post_init__(self):
        object.__setattr__(self, '_bound', self.executor.bind(self.evaluator))

    @property
    def bounds(self):
        """Search box ``(lower (d,), upper (d,))``."""
        return self.evaluator.bounds

    def _map(self, task, items):
        chunks = [c for c in np.array_split(items, min(self.executor.n_chunks, len(items)))
                  if len(c)]
        return Figures.concat(self.executor.map(task, self._bound, chunks))

    def figures(self, x):
        """Figures of design vectors ``(P, d) -> Figures (P,)``."""
        x = np.atleast_2d(np.asarray(x, dtype=np.float64))
        self.evaluator.pack(x[:1])  # shape check here, not in a worker
        return self._map(_evaluate_chunk, x)

    def constant_figures(self, c):
        """Figures of constant dampers ``(P,) -> Figures (P,)``."""
        return self._map(_evaluate_constants_chunk, np.asarray(c, dtype=np.float64).ravel())

    def __call__(self, x):
        """Feasibility-first cost of design vectors ``(P, d) -> (P,)``."""
        return self.constraints.cost(self.figures(x))


@dataclass(frozen=True, eq=False)
class ConstantScan:
    """The best constant damper under the objective's constraints.

    c (k,): every constant evaluated; figures, cost (k,): theirs; best: index of the best
    (lowest feasibility-first cost); feasible: whether that constant meets the constraints.
    """

    c: np.ndarray
    figures: Figures
    cost: np.ndarray
    best: int

    @property
    def best_c(self):
        """The best constant (N s/m)."""
        return float(self.c[self.best])

    @property
    def feasible(self):
        """True if the best constant meets the constraints."""
        return bool(self.cost[self.best] < INFEASIBLE_OFFSET)

    def at(self, c):
        """Figures dict of an evaluated constant c (KeyError if it was not evaluated)."""
        hit = np.flatnonzero(self.c == c)
        if not hit.size:
            raise KeyError(c)
        return self.figures.row(int(hit[0]))


def scan_constants(objective, n_grid=16, n_refine=9, rounds=3):
    """Find the best constant c in [c_min, c_max] by a grid and refined grids around the best.

    A grid of ``n_grid`` values including c_min and c_max, then ``rounds`` grids of
    ``n_refine`` values between the neighbours of the best so far (each grid one objective
    call; the resolution ends at ``(c_max - c_min) / (n_grid - 1) * (2 / (n_refine - 1)) **
    rounds``). Returns a :class:`ConstantScan` over all evaluated constants.
    """
    plant = objective.evaluator.plant
    lo, hi = float(plant.c_min), float(plant.c_max)
    cs = [np.linspace(lo, hi, n_grid)]
    figs = [objective.constant_figures(cs[0])]
    for _ in range(rounds):
        c_all = np.concatenate(cs)
        cost = objective.constraints.cost(Figures.concat(figs))
        order = np.argsort(c_all, kind='stable')
        c_sorted = c_all[order]
        i = int(np.argmin(cost[order]))
        a, b = c_sorted[max(i - 1, 0)], c_sorted[min(i + 1, c_sorted.size - 1)]
        grid = np.linspace(a, b, n_refine)
        grid = grid[~np.isin(grid, c_all)]
        if grid.size == 0:
            break
        cs.append(grid)
        figs.append(objective.constant_figures(grid))
    c_all = np.concatenate(cs)
    figures = Figures.concat(figs)
    cost = objective.constraints.cost(figures)
    return ConstantScan(c_all, figures, cost, int(np.argmin(cost)))
