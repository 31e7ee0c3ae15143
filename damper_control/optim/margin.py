"""The working-space margin: a design travel limit that a fresh road window meets ~Phi(z).

A curve that meets the travel RMS limit L on its training roads sits on L there, so on a
fresh road of the same class and speed its travel RMS exceeds L about half the time. With a
margin z, each curve is optimized under a design limit instead::

    L_design = max(L / (1 + z cv), travel RMS of c_max on the training roads)
    cv^2 = cv_w^2 (1 + W / (K (T - discard)))

cv_w is the seed-to-seed coefficient of variation of the travel RMS over a window of W s,
measured for the best constant damper under L on ``n_roads`` roads (seeds
``MARGIN_SEED0 + seed + i``, none a training road); the second term is the noise of the
training estimate (K roads of T s: variance ~ 1 / length). A window then meets L with
probability about Phi(z) (normal approximation). Where even c_max cannot meet
L / (1 + z cv), the design limit is c_max's travel plus 1 % (:data:`CAP_SLACK`: about the
hardest the damper can do; the provenance says so, with the probability that remains).
test/cli/test_optimize_curve.py measures the spread again through the reference path.
"""

import dataclasses
import math
from typing import Tuple

import numpy as np
from scipy import stats

from damper_control.optim import objective as obj_mod
from damper_control.optim.errors import ObjectiveError

# The roads the travel spread is measured on start here (+ the run's seed): far from the
# training roads (seed, seed + 1, ...) and from the benches' fresh roads (5000, 6000, 7000 on).
MARGIN_SEED0 = 1000
# A design limit capped at c_max's travel keeps this slack, so that the swarm need not hit
# the corner of its box exactly to be feasible.
CAP_SLACK = 0.01
MARGIN_RULE = ('design = max(L / (1 + z cv), 1.01 x travel of c_max on the training roads); '
               'cv^2 = cv_window^2 (1 + window / (roads x (duration - discard)))')


def num(v):
    """Return a ROS-parameter-safe number: a finite float, else its string."""
    v = float(v)
    return v if math.isfinite(v) else str(v)


@dataclasses.dataclass(frozen=True)
class MarginSpec:
    """What a margin asks for: z (>= 0), the window (s) and the roads it is measured on."""

    z: float
    window_s: float = 20.0
    n_roads: int = 20

    def __post_init__(self):
        if not (math.isfinite(self.z) and self.z >= 0):
            raise ObjectiveError(f'travel margin z {self.z}: must be >= 0')
        if not (math.isfinite(self.window_s) and self.window_s > 0):
            raise ObjectiveError(f'margin window {self.window_s}: must be > 0 s')
        if self.n_roads < 2:
            raise ObjectiveError(f'margin roads {self.n_roads}: must be >= 2')


@dataclasses.dataclass(frozen=True)
class TravelMargin:
    """The design travel limit of one curve (module docstring).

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
    seeds: Tuple[int, ...]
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
                'p_window_within_limit': num(self.p_within(travel)),
                'margin_rule': MARGIN_RULE}


def travel_margin(spec, limit, seed, problem, objective):
    """Measure the travel spread and return the design limit: ``-> TravelMargin``.

    ``spec``: a :class:`MarginSpec`; ``limit``: the nominal travel RMS limit (m); ``seed``:
    the run's seed (the spread's roads start at ``MARGIN_SEED0 + seed``); ``problem``: the
    evaluator's :class:`~damper_control.optim.objective.CurveProblem`; ``objective``: the
    :class:`~damper_control.optim.objective.CurveObjective` under the nominal limit. The
    spread is that of its best constant, on ``spec.n_roads`` roads of ``spec.window_s`` s
    after the discarded start-up.
    """
    limit = float(limit)
    scan = obj_mod.scan_constants(objective)
    c_spread = scan.best_c
    seeds = tuple(range(MARGIN_SEED0 + seed, MARGIN_SEED0 + seed + spec.n_roads))
    spread = obj_mod.build_evaluator(dataclasses.replace(
        problem, duration=spec.window_s + problem.discard_s, road_seeds=seeds))
    travel = np.array([
        dataclasses.replace(spread, roads=spread.roads[i:i + 1]).evaluate_constants(
            [c_spread]).travel_rms[0] for i in range(len(seeds))])
    cv_w = float(travel.std(ddof=1) / travel.mean())
    k = len(problem.road_seeds)
    cv = cv_w * math.sqrt(1.0 + spec.window_s / (k * (problem.duration - problem.discard_s)))
    hardest = float(scan.at(scan.c.max())['travel_rms'])
    design = limit / (1.0 + spec.z * cv)
    capped = hardest * (1.0 + CAP_SLACK) > design
    if capped:
        design = hardest * (1.0 + CAP_SLACK)
    return TravelMargin(limit, min(design, limit), float(spec.z), cv_w, cv, c_spread,
                        float(spec.window_s), seeds, capped)
