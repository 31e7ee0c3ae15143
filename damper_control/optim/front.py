"""The conflict diagram: comfort against travel and tyre load, each law against the bound.

Savaresi et al. ("Semi-Active Suspension Control Design for Vehicles") judge a law by where
it sits on the plane of comfort against road holding and working space. :func:`lines`
figures that plane on an eq. 4 road, for the quarter car (ideal or a vehicle
configuration) and the truck (comfort its cabin's overall VTV): the passive line (c from c_min to
c_max), each law's line over its own tuning (skyhook, groundhook and ADD with the "on"
damping c_on swept from c_min to c_max, SH-ADD over its frequency selector alpha), the
shipped curve and the clipped-optimal LQ law as points, every point simulated by the
ordinary kernel on ``n_seeds`` fresh roads (mean and 95 % t-interval), and the causal
bound of :mod:`damper_control.optim.limit` (the truck's:
:mod:`damper_control.optim.delay_bound`) as a line (a_w against the travel limit, the
tyre-load limit free) and at each law's own (T, L).

:func:`gap_table` gives each law's share of the gap from the best passive damper at the
law's travel RMS to the bound at its (T, L), with a paired 95 % interval over the same
roads (each road's passive line is interpolated at that road's travel of the law).
"""

from dataclasses import dataclass, replace
import functools
import math
from typing import Any

import numpy as np
from scipy import stats

from damper_control.core import laws, metrics
from damper_control.optim import delay_bound, limit, objective, pso
from sim_plant import hardware, road as roads, simulate
from sim_plant import scenario


class FrontError(ValueError):
    """A diagram that cannot be drawn as asked (a sweep of one point, a short road)."""


@dataclass(frozen=True)
class Point:
    """One law setting over the roads: per-road figures (n_seeds,) and their summary.

    ``a_w`` (m/s^2), ``travel`` (m), ``tyre`` (N) per road; ``line`` the law's name,
    ``setting`` its tuning (e.g. ``c_on=1250``).
    """

    line: str
    setting: str
    a_w: np.ndarray
    travel: np.ndarray
    tyre: np.ndarray

    def mean_ci(self, which):
        """Mean and 95 % t half-width over the roads of 'a_w', 'travel' or 'tyre'."""
        return mean_ci(getattr(self, which))


def mean_ci(x):
    """Mean and the 95 % Student-t half-width of a sample ``(n,) -> (mean, half)``."""
    x = np.asarray(x, dtype=np.float64)
    if x.size < 2:
        return float(x.mean()), math.nan
    return float(x.mean()), float(stats.t.ppf(0.975, x.size - 1) * x.std(ddof=1)
                                  / math.sqrt(x.size))


@dataclass(frozen=True)
class Setup:
    """The operating point: class, speed (km/h), road duration and discard (s), seeds."""

    grade: str = 'D'
    speed_kmh: float = 50.0
    duration: float = 60.0
    discard_s: float = 3.0
    n_seeds: int = 8
    seed0: int = 1000
    n_sweep: int = 6

    def __post_init__(self):
        roads.gq(self.grade)
        if not (self.speed_kmh > 0 and self.duration > 0 and self.discard_s >= 0):
            raise FrontError('speed, duration must be > 0 and discard_s >= 0')
        if self.duration <= self.discard_s + 1.0:
            raise FrontError(f'road of {self.duration:g} s too short for the discard of '
                             f'{self.discard_s:g} s (keep at least 1 s)')
        if int(self.n_sweep) != self.n_sweep or self.n_sweep < 2:
            raise FrontError(f'sweep of {self.n_sweep!r} points: a line needs at least 2')
        if int(self.n_seeds) != self.n_seeds or self.n_seeds < 2:
            raise FrontError(f'{self.n_seeds!r} roads: an interval needs at least 2')


def law_figures(res, dt, discard_s):
    """Figures of a :class:`sim_plant.simulate.SimResult`: ``-> (a_w, travel, tyre)``, (P,) each.

    The optimizer's figures (:func:`sim_plant.hardware.vehicle_figures`): comfort (Wk RMS of
    the heave, or the body's overall VTV when the model has roll and pitch), the worst
    damper's travel RMS and the worst tyre's dynamic load RMS, the first discard_s s out.
    """
    k = int(round(discard_s / dt))
    if np.any(res.plant.C_body[1:]):
        body = res.body_accel
        a_w = metrics.body_vtv(body[..., 0], body[..., 1], body[..., 2], 1 / dt, discard_s)[0]
    else:
        a_w = metrics.weighted_rms(res.sprung_accel, 1 / dt, discard_s=discard_s)
    travel = np.max(np.sqrt(np.mean(res.deflection[:, k:, :] ** 2, axis=1)), axis=1)
    tyre = np.max(np.sqrt(np.mean(res.tyre_load[:, k:, :] ** 2, axis=1)), axis=1)
    return a_w, travel, tyre


def road_of(plant, dt, setup, seed):
    """Return the diagram's road of a seed, the ordinary scenario road: ``-> (N + 1, r)``.

    :func:`sim_plant.road.build_road` of the scenario (one track for the quarter car, the
    truck's two tracks with their rear-axle delays), seed ``setup.seed0 + seed``.
    """
    scn = scenario.Scenario(model=plant.name, road_grade=setup.grade,
                            speed_kmh=setup.speed_kmh, duration=setup.duration,
                            seed=setup.seed0 + seed, dt=dt)
    return roads.build_road(scn, plant)


def run(plant, dt, road, law, params, seed):
    """Simulate P copies of a law on a road: ``-> SimResult``.

    The ideal plant by :func:`sim_plant.simulate.simulate_batch`; a vehicle configuration
    (hardware not ideal) by :func:`sim_plant.hardware.simulate_batch_hw`, its sensor draws
    from the road's seed as ``run_scenario`` draws them.
    """
    if plant.hardware.ideal:
        return simulate.simulate_batch(plant, dt, road, law, params)
    return hardware.simulate_batch_hw(plant, dt, road, law, params, seed=seed)[0]


def _law(plant, name):
    law, params, _ = scenario.strategy_law(scenario.Scenario(model=plant.name, strategy=name),
                                           plant)
    return law, params


def lines(plant, dt, setup, extra=None, lq_gains=(), curve_line=None, estimator=None,
          curve_lines=None, shipped_only=False):
    """Simulate every line of the diagram: ``-> {line: [Point]}``.

    ``extra`` maps a point's name to ``(law, params (n_p,))`` run as single points (e.g.
    another curve); ``curve_line`` ``(labels (k,), packed (k, n_p))`` a line of curves
    (the NSGA-II front, :func:`curve_front`); ``lq_gains`` ``[(setting, gain (n,))]`` the
    line of the clipped-optimal LQ law with full state
    (:func:`damper_control.optim.limit.simulate_clipped_lq`); with ``estimator`` (a
    :class:`damper_control.optim.limit.Estimator`) the same gains again on the node's
    sensors through the Kalman filter (sensor noise drawn from the road's seed + 10^5).
    ``curve_lines`` ``{line: (labels (k,), packed (k, n_p))}`` more lines of curves (e.g.
    the curve re-optimised under limits, :func:`curves_under_limits`). A vehicle
    configuration (``plant.hardware`` not ideal) runs every law through its map, valve,
    delay and sensors (:func:`run`). ``shipped_only``: the passive line and each law as
    shipped (:func:`default_settings`) only, the same points and figures as in the full
    diagram.
    """
    if (lq_gains or curve_line is not None) and (plant.name != 'quarter_car'
                                                 or not plant.hardware.ideal):
        raise FrontError('the clipped LQ line and the curve front are for the ideal quarter '
                         'car')
    n = setup.n_sweep
    c_grid = np.linspace(plant.c_min, plant.c_max, n)
    # SH-ADD's selector over 0.5-4 Hz, with the controller's default among the points.
    alpha_grid = np.unique(np.append(2 * math.pi * np.geomspace(0.5, 4.0, n), float(
        scenario.controller_defaults()['sh_add_alpha'])))
    on_grid = c_grid[1:]
    if shipped_only:
        alpha_grid = np.array([float(scenario.controller_defaults()['sh_add_alpha'])])
        on_grid = c_grid[-1:]
    specs: list[tuple[str, Any, Any, Any, list[str]]] = [
        ('passive', laws.PASSIVE, c_grid[:, None], None, [f'c={c:.0f}' for c in c_grid]),
        ('SH-ADD', laws.SH_ADD, alpha_grid[:, None], None,
         [f'alpha={a:.2f}' for a in alpha_grid])]
    for line, code in (('skyhook', laws.SKYHOOK), ('groundhook', laws.GROUNDHOOK),
                       ('ADD', laws.ADD)):
        for c_on in on_grid:
            specs.append((line, code, np.zeros((1, 1)), c_on, [f'c_on={c_on:.0f}']))
    law, params = _law(plant, 'curve')
    specs.append(('curve (shipped)', law, params[None, :], None, ['config']))
    for name, (code, p) in (extra or {}).items():
        specs.append((name, code, np.atleast_2d(p), None, ['point']))
    more = dict(curve_lines or {})
    if curve_line is not None:
        more['curve (NSGA-II front)'] = curve_line
    for name, (labels, packed) in more.items():
        specs.append((name, laws.CURVE, np.atleast_2d(packed), None, list(labels)))
    acc: dict[tuple[int, int], list] = {}
    for seed in range(setup.n_seeds):
        road = road_of(plant, dt, setup, seed)
        for i, (line, code, params, c_on, labels) in enumerate(specs):
            pl = plant if c_on is None else replace(plant, c_max=float(c_on))
            res = run(pl, dt, road, code, params, setup.seed0 + seed)
            for j, figs in enumerate(zip(*law_figures(res, dt, setup.discard_s))):
                acc.setdefault((i, j), []).append(figs)
        for j, (_, gain) in enumerate(lq_gains):
            res = limit.simulate_clipped_lq(plant, dt, road, gain)
            acc.setdefault((len(specs), j), []).append(
                tuple(f[0] for f in law_figures(res, dt, setup.discard_s)))
            if estimator is not None:
                res, _ = limit.simulate_clipped_lq_kf(
                    plant, dt, road, gain, estimator,
                    np.random.default_rng(setup.seed0 + seed + 10 ** 5))
                acc.setdefault((len(specs) + 1, j), []).append(
                    tuple(f[0] for f in law_figures(res, dt, setup.discard_s)))
    if lq_gains:
        labels = [s for s, _ in lq_gains]
        specs.append(('clipped LQ (full state)', None, None, None, labels))
        if estimator is not None:
            specs.append(('clipped LQ (Kalman, node sensors)', None, None, None, labels))
    out: dict = {}
    for (i, j), rows in sorted(acc.items()):
        line, labels = specs[i][0], specs[i][4]
        v = np.array(rows)
        out.setdefault(line, []).append(Point(line, labels[j], v[:, 0], v[:, 1], v[:, 2]))
    return out


def summary(diagram):
    """Means and 95 % half-widths of every point: ``-> {line: {key: (k,) arrays}}``.

    Keys ``a_w``, ``travel``, ``tyre`` (means) and ``a_w_ci``, ``travel_ci``, ``tyre_ci``
    (half-widths), one entry per point of the line (what
    :func:`damper_control.tools.plots.conflict_diagram` draws).
    """
    out = {}
    for line, pts in diagram.items():
        d = {}
        for key in ('a_w', 'travel', 'tyre'):
            mc = np.array([p.mean_ci(key) for p in pts])
            d[key], d[key + '_ci'] = mc[:, 0], mc[:, 1]
        out[line] = d
    return out


def bound_function(aug):
    """Return the bound ``(T, L) -> a_w`` of an Augmented, a DelaySystem or a callable."""
    if callable(aug):
        return aug
    if isinstance(aug, limit.Augmented):
        def fn(t, tl):
            return limit.constrained_bound(aug, t, tl).a_w
    else:
        def fn(t, tl):
            return delay_bound.constrained_bound(aug, t, tl).comfort
    # The same law's row comes twice (as shipped, best setting): one search per (T, L).
    cached = functools.lru_cache(maxsize=None)(fn)
    return lambda t, tl: cached(float(t), float(tl))


def bound_line(aug, travel, tyre_free=1e6):
    """Return the causal bound against the travel limit (tyre free): ``(k,) -> (k,)`` a_w.

    ``aug`` as :func:`gap_table` takes it.
    """
    fn = bound_function(aug)
    return np.array([fn(float(t), tyre_free) for t in travel])


def best_passive(passive, travel):
    """Return the a_w of the best passive damper meeting a travel RMS, from a passive line.

    ``passive``: (c-ordered) arrays a_w (k,), travel (k,) of one road; the best passive
    with travel <= T is the lowest a_w on the line (interpolated in travel) among the
    dampers that meet T: the damper that just meets it, or a stiffer point of the line
    where a_w does not rise with c (the truck's is lowest near c = 1000, not at c_min);
    c_min's or the line's lowest where T is above every travel, c_max (flagged by the
    caller) where T is below c_max's.
    """
    a_w, tr = np.asarray(passive[0]), np.asarray(passive[1])
    order = np.argsort(tr)
    at_t = float(np.interp(travel, tr[order], a_w[order]))
    meets = a_w[tr <= travel]
    return min(at_t, float(meets.min())) if meets.size else at_t


@dataclass(frozen=True)
class GapRow:
    """One law's row: its figures, the bound at its (T, L), the share of the gap closed.

    ``share`` (fraction; 1 = at the bound) with its paired 95 % half-width;
    ``below_passive_range``: its travel is below c_max's (no passive damper meets it).
    """

    name: str
    a_w: tuple
    travel: tuple
    tyre: tuple
    passive_a_w: float
    bound: float
    share: tuple
    below_passive_range: bool


def default_settings(plant):
    """Return the ``(line, setting)`` of each law as the package ships it."""
    alpha = float(scenario.controller_defaults()['sh_add_alpha'])
    c_on = f'c_on={plant.c_max:.0f}'
    return [('skyhook', c_on), ('ADD', c_on), ('SH-ADD', f'alpha={alpha:.2f}'),
            ('groundhook', c_on), ('curve (shipped)', 'config')]


def gap_table(diagram, aug, names=None):
    """Tabulate each law's share of the gap (passive at its travel -> bound at its (T, L)).

    ``diagram`` as from :func:`lines`; ``aug`` the bound: a
    :class:`damper_control.optim.limit.Augmented` (the quarter car), a
    :class:`damper_control.optim.delay_bound.DelaySystem` (the truck) or a callable
    ``(T, L) -> a_w``; ``names``: the points ``(line, setting)`` to list (default: every
    line's point with the lowest mean a_w, and the shipped curve).
    """
    bound = bound_function(aug)
    passive = diagram['passive']
    pa = np.array([p.a_w for p in passive])        # (k, n_seeds)
    pt = np.array([p.travel for p in passive])
    rows = []
    pick = names or [(line, min(pts, key=lambda p: p.a_w.mean()).setting)
                     for line, pts in diagram.items() if line != 'passive']
    for line, setting in pick:
        pt_ = next(p for p in diagram[line] if p.setting == setting)
        t_mean, l_mean = pt_.travel.mean(), pt_.tyre.mean()
        b = bound(float(t_mean), float(l_mean))
        shares = []
        for s in range(pt_.a_w.size):
            ref = best_passive((pa[:, s], pt[:, s]), pt_.travel[s])
            shares.append((ref - pt_.a_w[s]) / (ref - b))
        ref_mean = best_passive((pa.mean(axis=1), pt.mean(axis=1)), t_mean)
        rows.append(GapRow(f'{line} {setting}', pt_.mean_ci('a_w'), pt_.mean_ci('travel'),
                           pt_.mean_ci('tyre'), ref_mean, b, mean_ci(shares),
                           bool(t_mean < pt.mean(axis=1).min())))
    return rows


def stepped_sine(plant, dt, freqs, amplitude=0.004, names=None):
    """Transmissibility of every law by stepped sines: ``-> {law: (acc (k,), travel (k,))}``.

    At each frequency (Hz) a sine road of ``amplitude`` (m) runs 40 periods (at least 3 s);
    the last third gives the fundamental's ratio to the road, body acceleration as
    ``w`` times the body velocity state (exact at the samples) and travel (m/m).
    """
    names = names or ('passive_min', 'passive_max', 'skyhook', 'add', 'sh_add', 'groundhook',
                      'curve')
    out = {name: (np.empty(len(freqs)), np.empty(len(freqs))) for name in names}
    for i, f in enumerate(freqs):
        w = 2 * math.pi * f
        n_per = max(int(round(1 / (f * dt))), 8)
        dt_w = 1 / (f * n_per)
        cycles = max(40, int(math.ceil(3 * f)))
        n = n_per * cycles
        road = amplitude * np.sin(w * dt_w * np.arange(n + 1))
        tail = slice(n - n_per * (cycles // 3), n)
        ph = np.exp(-1j * w * dt_w * np.arange(n))[tail]
        r = abs(np.sum(road[:-1][tail] * ph))
        for name in names:
            law, params = _law(plant, name)
            res = simulate.simulate_batch(plant, dt_w, road, law, params[None, :])
            out[name][0][i] = abs(np.sum(res.x[0, tail, 1] * w * ph)) / r
            out[name][1][i] = abs(np.sum(res.deflection[0, tail, 0] * ph)) / r
    return out


def curve_front(evaluator, pop_size=24, n_gen=12, seed=1):
    """Search the curve family's own front by NSGA-II (pymoo): comfort against travel.

    ``evaluator`` a :class:`damper_control.optim.objective.CurveEvaluator` (its roads and
    form); the search box is the form's. Returns ``(X (k, d), F (k, 2))``: the
    non-dominated design vectors and their (a_w m/s^2, travel RMS m) on those roads.
    FrontError if pymoo is not installed.
    """
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem
        from pymoo.optimize import minimize
    except ImportError:
        raise FrontError('the curve front needs pymoo: pip install pymoo') from None
    lo, hi = evaluator.bounds

    class _Curves(Problem):
        def __init__(self):
            super().__init__(n_var=lo.size, n_obj=2, xl=lo, xu=hi)

        def _evaluate(self, x, out, *args, **kwargs):
            figs = evaluator.evaluate(x)
            out['F'] = np.column_stack([figs.comfort, figs.travel_rms])
    res = minimize(_Curves(), NSGA2(pop_size=pop_size), ('n_gen', n_gen), seed=seed,
                   verbose=False)
    order = np.argsort(res.F[:, 1])
    return np.atleast_2d(res.X)[order], np.atleast_2d(res.F)[order]


def curves_under_limits(problem, limits, n_particles=12, n_iter=15, seed=1):
    """Re-optimise the curve under each travel / tyre-load limit (the PSO, a short budget).

    ``problem`` a :class:`damper_control.optim.objective.CurveProblem` (its training roads);
    ``limits`` ``[(travel RMS m or None, tyre RMS N or None)]``. Returns
    ``(labels (k,), packed (k, n_p), feasible (k,))``: the best curve of each run (the
    feasibility-first cost of :class:`damper_control.optim.objective.Constraints`), packed
    for :data:`damper_control.core.laws.CURVE`, and whether it met its limit on the
    training roads. The swarm of each run is seeded from ``seed`` and the run's index.
    """
    ev = objective.build_evaluator(problem)
    labels, packed, feasible = [], [], []
    for i, (t, tl) in enumerate(limits):
        cons = objective.Constraints(t, tl)
        obj = objective.CurveObjective(ev, cons)
        lo, hi = obj.bounds
        res = pso.minimize(obj, lo, hi, np.random.default_rng([seed, i]),
                           pso.PsoOptions(n_particles=n_particles, max_iter=n_iter))
        fig = obj.figures(res.x[None, :])
        labels.append(', '.join(x for x in (
            f'travel<={t:g}' if t is not None else '',
            f'tyre<={tl:g}' if tl is not None else '') if x))
        packed.append(ev.pack(res.x[None, :])[0])
        feasible.append(bool(cons.violation(fig)[0] == 0.0))
    return labels, np.array(packed), feasible
