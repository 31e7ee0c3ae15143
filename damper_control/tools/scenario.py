"""A run of the closed loop, described once and executed by any transport (no ROS here).

A :class:`Scenario` names the model, road, strategy and timing. :func:`build_road` makes
its road realization, :func:`strategy_law` its control law, :func:`run_inproc` runs it in
this process with the batched kernel (the same step the DDS nodes use).
"""

from dataclasses import dataclass, replace
import math

import numpy as np

from damper_control.core import curves, laws
from damper_control.core.curves import read_node_params
from damper_control.core.paths import config_path
from sim_plant import road as roads
from sim_plant.models import load_plant
from sim_plant.simulate import simulate_batch

STRATEGIES = ('passive', 'passive_min', 'passive_max', 'skyhook', 'add', 'sh_add',
              'groundhook', 'curve')


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run. SI units except speed_kmh; road 'sweep' uses the sweep_* fields."""

    model: str = 'quarter_car'
    strategy: str = 'curve'
    passive_c: float = None
    curve: str = None
    road: str = 'iso'
    road_grade: str = 'D'
    speed_kmh: float = 50.0
    duration: float = 50.0
    seed: int = 1
    dt: float = None
    sweep_amplitude: float = 0.01
    sweep_f_start: float = 0.5
    sweep_f_end: float = 20.0
    plant_overrides: tuple = ()
    route: str = None

    def __post_init__(self):
        if self.strategy not in STRATEGIES:
            raise ValueError(f'strategy {self.strategy!r}: expected one of {list(STRATEGIES)}')
        if self.road not in ('iso', 'sweep'):
            raise ValueError(f"road {self.road!r}: expected 'iso' or 'sweep'")
        roads.gq(self.road_grade)
        if not (self.speed_kmh > 0 and self.duration > 0):
            raise ValueError('speed_kmh and duration must be > 0')
        if self.dt is not None and not 0 < self.dt <= 0.01:
            raise ValueError(f'dt {self.dt}: expected 0 < dt <= 0.01 s')
        if self.strategy == 'passive' and self.passive_c is None:
            raise ValueError('strategy passive needs passive_c (N s/m)')
        try:
            object.__setattr__(self, 'plant_overrides', tuple(
                (str(k), float(v)) for k, v in self.plant_overrides))
        except (TypeError, ValueError):
            raise ValueError('plant_overrides: expected (dotted name, number) pairs, got '
                             f'{self.plant_overrides!r}') from None
        if self.passive_c is not None and not (math.isfinite(self.passive_c)
                                               and self.passive_c >= 0):
            raise ValueError(f'passive_c {self.passive_c}: expected a finite value >= 0')
        if self.route is not None:
            # A route sets the road: its duration, first class and speed (for the reports).
            first = self.route_spec.segments[0]
            object.__setattr__(self, 'route', str(self.route))
            object.__setattr__(self, 'road', 'iso')
            object.__setattr__(self, 'duration', self.route_spec.duration)
            object.__setattr__(self, 'road_grade', first.grade)
            object.__setattr__(self, 'speed_kmh', first.speed_kmh)

    @property
    def route_spec(self):
        """The :class:`sim_plant.road.Route` of the route file (None without a route)."""
        return None if self.route is None else roads.load_route(self.route)

    @property
    def speed(self):
        """Vehicle speed in m/s."""
        return self.speed_kmh / 3.6

    def with_defaults(self, plant_dt):
        """Return a copy with dt filled from the model config where it was not given."""
        return self if self.dt is not None else replace(self, dt=plant_dt)


def default_curve_path(model, grade='D'):
    """Return the shipped curve of a model: ``config/curves/<model>_<grade>.yaml``."""
    return config_path('curves', f'{model}_{str(grade).upper()}.yaml')


def controller_defaults():
    """Return the controller_node parameters of config/controller.yaml."""
    return read_node_params(config_path('controller.yaml'), 'controller_node')


def load_scenario_plant(scn):
    """Return ``(plant, scenario with dt filled)`` for a scenario."""
    plant, dt = load_plant(scn.model, overrides=dict(scn.plant_overrides))
    return plant, scn.with_defaults(dt)


def strategy_law(scn, plant):
    """Return the law of a scenario: ``-> (law_code, params (n_p,), description dict)``."""
    if scn.strategy in ('passive', 'passive_min', 'passive_max'):
        c = {'passive_min': plant.c_min, 'passive_max': plant.c_max}.get(
            scn.strategy, scn.passive_c)
        c = float(min(max(c, plant.c_min), plant.c_max))
        return laws.PASSIVE, np.array([c]), {'mode': 'passive', 'passive_c': c}
    if scn.strategy == 'curve':
        path = scn.curve or default_curve_path(scn.model)
        curve, prov = curves.load_curve(path)
        if curve.c_min < plant.c_min or curve.c_max > plant.c_max:
            raise ValueError(f'{path}: curve limits [{curve.c_min}, {curve.c_max}] exceed the '
                             f'damper of {scn.model} [{plant.c_min}, {plant.c_max}]')
        desc = {'mode': 'curve', 'curve_file': str(path), 'curve_id': curve.identity,
                'curve_form': curve.form}
        if prov.get('placeholder'):
            desc['curve_placeholder'] = 'true'
        return laws.CURVE, np.array(curve.packed), desc
    if scn.strategy == 'sh_add':
        alpha = float(controller_defaults()['sh_add_alpha'])
        return laws.SH_ADD, np.array([alpha]), {'mode': 'sh_add', 'sh_add_alpha': alpha}
    return laws.law_code(scn.strategy), np.zeros(1), {'mode': scn.strategy}


def build_road(scn, plant):
    """Return the road of a scenario: ``-> (N + 1, r)`` heights, N = duration / dt.

    One track per distinct index of ``plant.road_tracks`` (the truck's left and right wheel
    paths); a tyre ``d`` m behind the front axle sees its track ``d / speed`` s later
    (:func:`sim_plant.road.sample_delayed`). White-noise tracks are independent, drawn in
    index order from one ``numpy.random.default_rng(seed)``: same seed, same road, and
    track 0 is drawn first exactly as a single-track model (the quarter car) draws its only
    track. The sweep is a road profile too: every track is the same sweep, which reaches the
    front axle at t = 0 and later axles after their delay (flat road, 0 m, before it).
    """
    n_steps = int(round(scn.duration / scn.dt))
    if scn.route is not None:
        return _route_road(scn, plant, n_steps)
    delays = [d / scn.speed for d in plant.road_delays]
    pre = max(delays)
    rng = np.random.default_rng(scn.seed)
    if scn.road == 'sweep':
        sweep = np.concatenate((np.zeros(int(round(pre / scn.dt))), roads.sine_sweep(
            scn.sweep_amplitude, scn.sweep_f_start, scn.sweep_f_end, scn.duration, scn.dt)))
    wheels = np.empty((n_steps + 1, plant.n_road))
    for index in range(plant.n_tracks):
        if scn.road == 'sweep':
            track = sweep
        else:
            track = roads.white_noise_road(scn.road_grade, scn.speed, scn.duration, scn.dt,
                                           rng, plant.road, pre)
        cols = [i for i, t in enumerate(plant.road_tracks) if t == index]
        wheels[:, cols] = roads.sample_delayed(track, [delays[i] for i in cols], scn.dt,
                                               pre)[:n_steps + 1]
    return wheels


def _route_road(scn, plant, n_steps):
    """Road of a route scenario (:func:`sim_plant.road.route_road`): ``-> (N + 1, r)``."""
    route = scn.route_spec
    pre = max(plant.road_delays) / route.segments[0].speed
    tracks, x, _ = roads.route_road(route, scn.dt, np.random.default_rng(scn.seed), plant.road,
                                    pre, plant.n_tracks)
    n_pre = tracks.shape[1] - (n_steps + 1)
    wheels = np.empty((n_steps + 1, plant.n_road))
    for index in range(plant.n_tracks):
        cols = [i for i, t in enumerate(plant.road_tracks) if t == index]
        wheels[:, cols] = roads.sample_route(tracks[index], x, n_pre,
                                             [plant.road_delays[i] for i in cols])[:n_steps + 1]
    return wheels


def vehicle_speed(scn, n_steps):
    """Vehicle speed at every sample (m/s): ``-> (n_steps,)`` (the route's, else constant)."""
    if scn.route is None:
        return np.full(n_steps, scn.speed)
    route = scn.route_spec
    seg = route.segment_index(np.arange(n_steps) * scn.dt)
    return np.array([s.speed for s in route.segments])[seg]


def sensor_noise(scn, plant, n_steps):
    """Return ride-height sensor noise ``(n_steps, m)`` for velocity and position (zeros if off).

    Drawn from a generator seeded by (seed, 1) so that the road stays the same with or
    without noise.
    """
    m = plant.n_dampers
    rng = np.random.default_rng([scn.seed, 1])
    v = rng.standard_normal((n_steps, m)) * plant.velocity_noise_std
    p = rng.standard_normal((n_steps, m)) * plant.position_noise_std
    return v, p


@dataclass(frozen=True)
class InprocRun:
    """The outcome of :func:`run_inproc`.

    The filled scenario, its plant and law, the batch result (P = 1) and the sensor noise
    the law saw (v_noise, p_noise: (N, m)).
    """

    scenario: Scenario
    plant: object
    law: int
    params: np.ndarray
    description: dict
    result: object
    v_noise: np.ndarray
    p_noise: np.ndarray


def reference_for(plant, law, params):
    """c_ref (1, m) of the exact part: the passive value itself, else mid-range.

    Every transport must use the same value so that their series agree.
    """
    c = params[0] if law == laws.PASSIVE else 0.5 * (plant.c_min + plant.c_max)
    return np.full((1, plant.n_dampers), float(c))


def run_inproc(scn):
    """Run a scenario in this process with the batched kernel: ``-> InprocRun``."""
    plant, scn = load_scenario_plant(scn)
    law, params, desc = strategy_law(scn, plant)
    z = build_road(scn, plant)
    v_noise, p_noise = sensor_noise(scn, plant, z.shape[0] - 1)
    res = simulate_batch(plant, scn.dt, z, law, params[None, :], v_noise=v_noise,
                         c_ref=reference_for(plant, law, params))
    return InprocRun(scn, plant, law, params, desc, res, v_noise, p_noise)
