"""A run of the closed loop, described once and executed by any transport (no ROS here).

A :class:`Scenario` names the model, road, strategy and timing. :func:`build_road` makes
its road realization, :func:`strategy_law` its control law, :func:`run_inproc` runs it in
this process with the batched kernel (the same step the DDS nodes use); a vehicle
configuration (``plant_config``: real damper and sensors) runs sample by sample
(:func:`run_stepwise`).
"""

import copy
from dataclasses import dataclass, replace
import math
import numbers
import os

import numpy as np

from damper_control.core import curves, damper_map as dmap, laws
from damper_control.core.curves import read_node_params
from damper_control.core.estimator import VelocityEstimator
from damper_control.core.faults import FaultError, parse_fault
from damper_control.core.paths import config_path
from sim_plant import road as roads
from sim_plant.hardware import make_stepper
from sim_plant.models import load_plant, MODELS, read_plant_params
from sim_plant.simulate import SimResult, simulate_batch

STRATEGIES = ('passive', 'passive_min', 'passive_max', 'skyhook', 'add', 'sh_add',
              'groundhook', 'curve')


class ScenarioError(ValueError):
    """A scenario value out of range, of a wrong type, or in a combination that does nothing.

    ``field`` is the :class:`Scenario` field (the plant_node parameter of the same name); the
    message names it as the option of the command-line tools as well.
    """

    def __init__(self, field, message):
        super().__init__(f'{option_name(field)}: {message}')
        self.field = field


def option_name(field):
    """Name a scenario field as the tools' option and the node's parameter: ``'--dt (dt)'``."""
    flag = '--set' if field == 'plant_overrides' else '--' + field.replace('_', '-')
    return f'{flag} ({field})'


@dataclass(frozen=True)
class Range:
    """The accepted closed interval of a numeric scenario field (and its unit)."""

    lo: float
    hi: float
    unit: str = ''
    integer: bool = False

    def check(self, field, value):
        """Return ``value`` as float (int for integer fields) or raise :class:`ScenarioError`."""
        unit = f' {self.unit}' if self.unit else ''
        fmt = 'd' if self.integer else 'g'
        want = (f'expected {"an integer" if self.integer else "a number"} in '
                f'[{self.lo:{fmt}}, {self.hi:{fmt}}]{unit}')
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or (
                self.integer and not isinstance(value, numbers.Integral)):
            raise ScenarioError(field, f'{value!r}: {want}')
        value = int(value) if self.integer else float(value)
        if not self.lo <= value <= self.hi:  # also refuses NaN
            raise ScenarioError(field, f'{value!r}{unit}: {want}')
        return value


# The one table of ranges: Scenario checks it, plant_node's parameter descriptors carry it.
# The upper limits keep a run finite and physical; combinations (duration against dt, the
# sweep against the Nyquist frequency of dt, the memory a run needs) are checked once the
# model's dt is known (check_scenario).
RANGES = {
    'speed_kmh': Range(0.1, 500.0, 'km/h'),
    'duration': Range(0.01, 1.0e6, 's'),
    'seed': Range(0, 2 ** 31 - 1, integer=True),
    'dt': Range(1.0e-5, 0.01, 's'),
    'sweep_amplitude': Range(1.0e-6, 1.0, 'm'),
    'sweep_f_start': Range(0.001, 1.0e3, 'Hz'),
    'sweep_f_end': Range(0.001, 1.0e3, 'Hz'),
    'passive_c': Range(0.0, 1.0e6, 'N s/m'),
}
ROADS = ('iso', 'sweep')
# The share of this machine's memory one run may plan to use (the rest: the OS, the bag).
MEMORY_SHARE = 0.5


@dataclass(frozen=True)
class Scenario:
    """One closed-loop run. SI units except speed_kmh; road 'sweep' uses the sweep_* fields.

    Every field is checked on construction (types and :data:`RANGES`, raising
    :class:`ScenarioError`); :func:`check_scenario` checks what needs the model as well.
    ``passive_c`` is for strategy passive only and ``curve`` for strategy curve only: given
    with another strategy they would do nothing, and are refused. ``plant_config``: a plant
    parameter file in place of config/<model>.yaml (e.g. config/quarter_car_vehicle.yaml,
    a vehicle configuration); None the model's own. ``faults``: sensor faults as text,
    ``KIND[:DAMPER]@START+DURATION`` (:mod:`damper_control.core.faults`), each parsed here.
    """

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
    plant_config: str = None
    faults: tuple = ()

    def __post_init__(self):
        def choice(field, options):
            value = getattr(self, field)
            if not isinstance(value, str) or value not in options:
                raise ScenarioError(field, f'{value!r}: expected one of {list(options)}')
        choice('model', tuple(MODELS))
        choice('strategy', STRATEGIES)
        choice('road', ROADS)
        try:
            roads.gq(self.road_grade)
        except ValueError as exc:
            raise ScenarioError('road_grade', str(exc)) from None
        for field, rng in RANGES.items():
            value = getattr(self, field)
            if value is not None or field not in ('dt', 'passive_c'):
                object.__setattr__(self, field, rng.check(field, value))
        if self.strategy == 'passive' and self.passive_c is None:
            raise ScenarioError('passive_c', 'strategy passive needs passive_c (N s/m)')
        if self.strategy != 'passive' and self.passive_c is not None:
            raise ScenarioError('passive_c', f'only used with strategy passive, not with '
                                f'{self.strategy!r}')
        if self.strategy != 'curve' and self.curve is not None:
            raise ScenarioError('curve', f'only used with strategy curve, not with '
                                f'{self.strategy!r}')
        if self.curve is not None and (not isinstance(self.curve, (str, os.PathLike))
                                       or not os.fspath(self.curve)):
            raise ScenarioError('curve', f'{self.curve!r}: expected a file name')
        if self.road == 'sweep' and not self.sweep_f_start < self.sweep_f_end:
            raise ScenarioError('sweep_f_end', f'{self.sweep_f_end!r} Hz: must be above '
                                f'sweep_f_start {self.sweep_f_start!r} Hz')
        try:
            pairs = tuple((str(k), float(v)) for k, v in self.plant_overrides)
        except (TypeError, ValueError):
            raise ScenarioError('plant_overrides', 'expected (dotted name, number) pairs, got '
                                f'{self.plant_overrides!r}') from None
        for key, value in pairs:
            if not math.isfinite(value):
                raise ScenarioError('plant_overrides', f'{key}={value!r}: expected a finite '
                                    'number')
        object.__setattr__(self, 'plant_overrides', pairs)
        if self.plant_config is not None:
            if not isinstance(self.plant_config, (str, os.PathLike)) or not os.fspath(
                    self.plant_config):
                raise ScenarioError('plant_config', f'{self.plant_config!r}: expected a file '
                                    'name')
            object.__setattr__(self, 'plant_config', os.fspath(self.plant_config))
        if isinstance(self.faults, str):
            raise ScenarioError('faults', f'{self.faults!r}: expected a list of faults')
        try:
            faults = tuple(parse_fault(f).text() for f in self.faults)
        except (FaultError, TypeError) as exc:
            raise ScenarioError('faults', str(exc)) from None
        object.__setattr__(self, 'faults', faults)
        if self.route is not None:
            if not isinstance(self.route, (str, os.PathLike)) or not os.fspath(self.route):
                raise ScenarioError('route', f'{self.route!r}: expected a file name')
            try:
                spec = roads.load_route(os.fspath(self.route))
            except ValueError as exc:
                raise ScenarioError('route', str(exc)) from None
            # A route sets the road: its duration, first class and speed (for the reports).
            first = spec.segments[0]
            object.__setattr__(self, 'route', os.fspath(self.route))
            object.__setattr__(self, 'road', 'iso')
            object.__setattr__(self, 'duration', spec.duration)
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


def memory_budget():
    """Return the bytes a run may plan to use: :data:`MEMORY_SHARE` of the physical memory."""
    try:
        total = os.sysconf('SC_PHYS_PAGES') * os.sysconf('SC_PAGE_SIZE')
    except (AttributeError, OSError, ValueError):
        total = 8 * 2 ** 30
    return MEMORY_SHARE * total


def run_bytes(plant, n_steps, n_particles=1, n_roads=1):
    """Estimate the peak memory of simulating ``n_particles`` over ``n_roads`` roads, bytes.

    The batch kernel keeps x and x' (n states) and command and applied damping (m) of every
    particle and sample; the figures and the bag derive as much again. The roads (r tracks)
    and the sensor noise (2 m) are kept whole.
    """
    n, m = plant.n_states, plant.n_dampers
    per_step = 2 * n_particles * (2 * n + 2 * m) + n_roads * plant.n_road + 8 * m + 3
    return 8.0 * (n_steps + 1) * per_step


def size_error(need, budget):
    """Describe a size past the memory budget: ``'needs ~X GiB, more than Y GiB (half ...)'``."""
    return (f'needs ~{need / 2 ** 30:.3g} GiB of memory, more than the '
            f'{budget / 2 ** 30:.3g} GiB a run may use here ({MEMORY_SHARE:.0%} of the RAM)')


def n_steps_of(scn):
    """Return the number of samples of a scenario with dt filled: ``round(duration / dt)``."""
    return int(round(scn.duration / scn.dt))


def check_scenario(scn, plant):
    """Check what needs the model (dt filled): raise :class:`ScenarioError` or return ``scn``.

    At least one sample; a sweep below the Nyquist frequency 1 / (2 dt); a passive damping
    coefficient within the damper's [c_min, c_max] (never clamped without a word); a run
    that fits in memory (:func:`run_bytes` against :func:`memory_budget`).
    """
    n_steps = n_steps_of(scn)
    if n_steps < 1:
        raise ScenarioError('duration', f'{scn.duration!r} s: shorter than one step (dt '
                            f'{scn.dt!r} s)')
    nyquist = 0.5 / scn.dt
    if scn.road == 'sweep' and not scn.sweep_f_end < nyquist:
        raise ScenarioError('sweep_f_end', f'{scn.sweep_f_end!r} Hz: must be below the '
                            f'Nyquist frequency {nyquist:g} Hz of dt {scn.dt!r} s')
    if scn.strategy == 'passive' and not plant.c_min <= scn.passive_c <= plant.c_max:
        raise ScenarioError('passive_c', f'{scn.passive_c!r} N s/m: outside the damper of '
                            f'{scn.model}, [{plant.c_min:g}, {plant.c_max:g}] N s/m (use '
                            'strategy passive_min or passive_max for its limits)')
    need, budget = run_bytes(plant, n_steps), memory_budget()
    if need > budget:
        raise ScenarioError('duration', f'{scn.duration!r} s at dt {scn.dt!r} s '
                            f'({n_steps} samples) {size_error(need, budget)}')
    return scn


def load_scenario_plant(scn):
    """Return ``(plant, scenario with dt filled)`` for a scenario, checked whole.

    Raises :class:`ScenarioError` (see :func:`check_scenario`; a bad plant override or
    plant config names its option); every transport calls this before it starts anything.
    """
    if not isinstance(scn, Scenario):
        raise TypeError(f'expected a Scenario, got {type(scn).__name__}')
    try:
        plant, dt = load_plant(scn.model, path=scn.plant_config,
                               overrides=dict(scn.plant_overrides))
    except (ValueError, OSError) as exc:
        if scn.plant_overrides:
            raise ScenarioError('plant_overrides', str(exc)) from None
        if scn.plant_config is not None:
            raise ScenarioError('plant_config', str(exc)) from None
        raise
    scn = scn.with_defaults(dt)
    return plant, check_scenario(scn, plant)


def plant_config_model(path):
    """Return the model a plant config file names (its ``model`` parameter)."""
    return str(read_plant_params(os.fspath(path)).get('model', 'quarter_car'))


def strategy_law(scn, plant):
    """Return the law of a scenario: ``-> (law_code, params (n_p,), description dict)``."""
    if scn.strategy in ('passive', 'passive_min', 'passive_max'):
        # check_scenario refused a passive_c outside [c_min, c_max]: no clamp here.
        c = float({'passive_min': plant.c_min, 'passive_max': plant.c_max}.get(
            scn.strategy, scn.passive_c))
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
        # optimize_curve's marks of a result not to use as a controller's curve unawares.
        for key in ('complete', 'feasible'):
            if prov.get(key) is False:
                desc[f'curve_{key}'] = 'false'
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
    return RoadParts(scn, plant, piece=None).rows(0, int(round(scn.duration / scn.dt)))


class RoadParts:
    """A scenario's road made part by part: ``rows(k0, k1) -> (k1 - k0 + 1, r)`` heights.

    The rows k0..k1 (inclusive) of :func:`build_road`, bit for bit, for calls with k0 never
    decreasing (the parts of a run in order; one part's last row is the next one's first).
    An ISO road's tracks are drawn in pieces of ``piece`` samples
    (:func:`sim_plant.road.white_noise_pieces`, None: whole) and only the samples still
    ahead of the last delayed wheel are kept, so the memory does not grow with the run. A
    sweep is computed for the rows asked (:func:`sim_plant.road.sine_sweep` of a sample
    range: each sample a function of its time alone), reaching a wheel after its delay (0 m
    before). A route road's distance and tracks are made in pieces too
    (:func:`sim_plant.road.route_pieces`), each wheel interpolated in distance on the
    samples held (:func:`sim_plant.road.sample_route`), those behind the last wheel let go.
    """

    def __init__(self, scn, plant, piece=None):
        self.n_steps = int(round(scn.duration / scn.dt))
        self._sweep = self._route = None
        self._k0 = 0
        if scn.route is not None:
            self._init_route(scn, plant, piece)
            return
        delays = [d / scn.speed for d in plant.road_delays]
        pre = max(delays)
        self._n_pre = int(round(pre / scn.dt))
        # Per road input: its track and the samples it lags the front axle (as
        # sim_plant.road.sample_delayed rounds them).
        self._cols = [(t, int(round(d / scn.dt))) for d, t in zip(delays, plant.road_tracks)]
        if scn.road == 'sweep':
            self._sweep = (scn.sweep_amplitude, scn.sweep_f_start, scn.sweep_f_end,
                           scn.duration, scn.dt)
            return
        rng = np.random.default_rng(scn.seed)
        self._tracks = []
        for _ in range(plant.n_tracks):
            # Tracks drawn one after the other from one generator, as build_road draws them.
            _, pieces = roads.white_noise_pieces(scn.road_grade, scn.speed, scn.duration,
                                                 scn.dt, rng, plant.road, pre, piece=piece)
            self._tracks.append([pieces, np.empty(0), 0])   # pieces, held samples, first

    def _init_route(self, scn, plant, piece):
        route = scn.route_spec
        pre = max(plant.road_delays) / route.segments[0].speed
        self._route = roads.route_pieces(route, scn.dt, np.random.default_rng(scn.seed),
                                         plant.road, pre, plant.n_tracks, piece=piece)
        self._tracks = [[i for i, t in enumerate(plant.road_tracks) if t == index]
                        for index in range(plant.n_tracks)]
        self._delays = plant.road_delays
        # Held: x and the tracks from sample `first` (pre-roll included) on.
        self._held = [np.empty(0), np.empty((plant.n_tracks, 0)), 0]

    def rows(self, k0, k1):
        """Road rows k0..k1 inclusive ``(k1 - k0 + 1, r)``; k0 never below the last call's."""
        if not 0 <= k0 <= k1 <= self.n_steps:
            raise ValueError(f'rows {k0}..{k1}: expected 0 <= k0 <= k1 <= {self.n_steps}')
        if k0 < self._k0:
            raise ValueError(f'rows from {k0}: the road is made in order, already past '
                             f'{self._k0}')
        self._k0 = k0
        if self._sweep is not None:
            return self._sweep_rows(k0, k1)
        if self._route is not None:
            return self._route_rows(k0, k1)
        out = np.empty((k1 - k0 + 1, len(self._cols)))
        lag = {}
        for t, s in self._cols:
            lag[t] = max(lag.get(t, 0), s)
        for t, track in enumerate(self._tracks):
            # Track samples n_pre - lag + k0 .. n_pre + k1 are needed now, none before later.
            lo, hi = self._n_pre - lag.get(t, 0) + k0, self._n_pre + k1
            pieces, held, first = track
            while first + held.size <= hi:
                held = np.concatenate((held, next(pieces)))
            held, first = held[lo - first:], lo
            track[1], track[2] = held, first
        for i, (t, s) in enumerate(self._cols):
            held, first = self._tracks[t][1], self._tracks[t][2]
            a = self._n_pre - s + k0 - first
            out[:, i] = held[a:a + k1 - k0 + 1]
        return out

    def _route_rows(self, k0, k1):
        x, tracks, first = self._held
        n_pre = self._route.n_pre
        while first + x.size <= n_pre + k1:
            xp, tp = next(self._route.pieces)
            x, tracks = np.concatenate((x, xp)), np.concatenate((tracks, tp), axis=1)
        # Keep from the last sample at or behind the rearmost wheel of row k0 (x increases).
        lo = max(0, int(np.searchsorted(x, x[n_pre + k0 - first] - max(self._delays),
                                        side='right')) - 1)
        x, tracks, first = x[lo:], tracks[:, lo:], first + lo
        self._held = [x, tracks, first]
        end = n_pre + k1 + 1 - first
        out = np.empty((k1 - k0 + 1, len(self._delays)))
        for index, cols in enumerate(self._tracks):
            out[:, cols] = roads.sample_route(tracks[index, :end], x[:end], n_pre + k0 - first,
                                              [self._delays[i] for i in cols])
        return out

    def _sweep_rows(self, k0, k1):
        # A wheel s samples behind the front axle sees sweep sample k - s at row k (none,
        # a flat road, before the sweep reaches it).
        lo = max(0, k0 - max(s for _, s in self._cols))
        sweep = roads.sine_sweep(*self._sweep, k0=lo, k1=k1 + 1)
        out = np.zeros((k1 - k0 + 1, len(self._cols)))
        for i, (_, s) in enumerate(self._cols):
            first = max(k0 - s, 0)
            if first <= k1 - s:
                out[first - (k0 - s):, i] = sweep[first - lo:k1 - s + 1 - lo]
        return out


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
    without noise: all the velocity noise first, then all the position noise.
    """
    return NoiseParts(scn, plant, n_steps).window(0, n_steps)


class NoiseParts:
    """:func:`sensor_noise` made part by part: ``window(k0, k1) -> (v, p)``, each (k1 - k0, m).

    Windows in order (k0 the last window's k1), bit for bit the rows k0..k1-1 of the whole
    draw: ``standard_normal((k, m))`` fills row after row, so the velocity noise is drawn
    on from a copy of the generator, and the position noise from the generator moved past
    the N m velocity values (:func:`sim_plant.road.skip_normals`).
    """

    def __init__(self, scn, plant, n_steps):
        self.n_steps = int(n_steps)
        self._std = (plant.velocity_noise_std, plant.position_noise_std)
        self._m = plant.n_dampers
        rng = np.random.default_rng([scn.seed, 1])
        self._v = copy.deepcopy(rng)
        roads.skip_normals(rng, self.n_steps * self._m)
        self._p = rng
        self._k = 0

    def window(self, k0, k1):
        """Velocity and position noise of samples k0..k1-1: ``-> ((k, m), (k, m))``."""
        if k0 != self._k or not k0 <= k1 <= self.n_steps:
            raise ValueError(f'noise window {k0}..{k1}: expected {self._k}..(<= '
                             f'{self.n_steps}), in order')
        self._k = k1
        shape = (k1 - k0, self._m)
        return (self._v.standard_normal(shape) * self._std[0],
                self._p.standard_normal(shape) * self._std[1])


@dataclass(frozen=True)
class InprocRun:
    """The outcome of :func:`run_inproc`.

    The filled scenario, its plant and law, the batch result (P = 1) and the sensor noise
    the law saw (v_noise, p_noise: (N, m)). With real hardware (:func:`run_stepwise`) also
    ``measured``: what the sensors reported, ``position`` (N, m), ``velocity`` (N, m) or
    None (position only), ``zs_ddot`` (N, m), and what the controller made of it,
    ``v_estimate`` (N, m); ``currents`` (N, m) the valve currents commanded (None without
    a map). ``result.command`` is the law's coefficient, ``result.applied`` the valve's
    effective command (A with a map).
    """

    scenario: Scenario
    plant: object
    law: int
    params: np.ndarray
    description: dict
    result: object
    v_noise: np.ndarray
    p_noise: np.ndarray
    measured: dict = None
    currents: np.ndarray = None

    @property
    def n_steps(self):
        """Number of samples N of the run."""
        return self.v_noise.shape[0]

    def parts(self):
        """Yield the run as its one part ``(result, v_noise, p_noise)`` (InprocStream.parts)."""
        yield self.result, self.v_noise, self.p_noise


def reference_for(plant, law, params):
    """c_ref (1, m) of the exact part: the passive value itself, else mid-range.

    Every transport must use the same value so that their series agree.
    """
    c = params[0] if law == laws.PASSIVE else 0.5 * (plant.c_min + plant.c_max)
    return np.full((1, plant.n_dampers), float(c))


# Steps per part of a streamed run (~16 s at 1 kHz): a few MB of series for the truck.
CHUNK_STEPS = 1 << 14


@dataclass(frozen=True)
class InprocStream:
    """A run prepared to be simulated in parts (:meth:`parts`): the scenario, plant and law.

    Nothing of the run's length is held: each part's road and sensor noise are made as
    it is simulated (:class:`RoadParts`, :class:`NoiseParts`).
    """

    scenario: Scenario
    plant: object
    law: int
    params: np.ndarray
    description: dict

    @property
    def n_steps(self):
        """Number of samples N of the run."""
        return n_steps_of(self.scenario)

    def simulate(self, road, v_noise, k0=0, x0=None, c0=None):
        """Simulate from sample k0 on the road rows ``(k + 1, r)``: ``-> SimResult``.

        v_noise ``(k, m)``; x0, c0: the state and damping at k0 (None: the run's start).
        """
        return simulate_batch(self.plant, self.scenario.dt, road, self.law,
                              self.params[None, :], v_noise=v_noise,
                              c_ref=reference_for(self.plant, self.law, self.params), x0=x0,
                              c0=c0, k0=k0)

    def parts(self, n_steps=CHUNK_STEPS):
        """Yield the run as consecutive parts ``(SimResult, v_noise, p_noise)`` of <= n_steps.

        Each part starts where the last ended (state and damping in effect) on the road and
        noise the single pass draws, so the parts are the single pass's series cut up, bit
        for bit; only one part (and the road's pre-roll) is held at a time.
        """
        if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 1:
            raise ValueError(f'n_steps: expected an integer >= 1, got {n_steps!r}')
        road = RoadParts(self.scenario, self.plant, piece=n_steps)
        noise = NoiseParts(self.scenario, self.plant, self.n_steps)
        x0 = c0 = None
        for k0 in range(0, self.n_steps, n_steps):
            k1 = min(self.n_steps, k0 + n_steps)
            v_noise, p_noise = noise.window(k0, k1)
            res = self.simulate(road.rows(k0, k1), v_noise, k0, x0, c0)
            x0, c0 = res.x_end[0], res.applied_end[0]
            yield res, v_noise, p_noise


def prepare_inproc(scn):
    """Load the plant and law of a scenario: ``-> InprocStream``."""
    plant, scn = load_scenario_plant(scn)
    law, params, desc = strategy_law(scn, plant)
    return InprocStream(scn, plant, law, params, desc)


def run_inproc(scn):
    """Run a scenario in this process with the batched kernel, in one pass: ``-> InprocRun``.

    Holds the whole series, road and noise; :func:`prepare_inproc` and
    :meth:`InprocStream.parts` run it in parts of bounded size with the same bits. A vehicle
    configuration (hardware not ideal) runs sample by sample instead (:func:`run_stepwise`).
    """
    st = prepare_inproc(scn)
    z = build_road(st.scenario, st.plant)
    if not st.plant.hardware.ideal:
        return run_stepwise(st, z)
    v_noise, p_noise = sensor_noise(st.scenario, st.plant, z.shape[0] - 1)
    return InprocRun(st.scenario, st.plant, st.law, st.params, st.description,
                     st.simulate(z, v_noise), v_noise, p_noise)


def run_stepwise(st, road):
    """Run an :class:`InprocStream` sample by sample with its real hardware: ``-> InprocRun``.

    ``road``: the run's road ``(N + 1, r)`` (:func:`build_road`).

    Per sample, what the controller node does with the same message: v_d from the sensor,
    or estimated from the positions (:class:`~damper_control.core.guard.VelocityEstimator`,
    ``velocity_cutoff_hz`` of config/controller.yaml) when the sensor reports position
    only; the law's coefficient; with a damper map its valve current
    (:func:`damper_control.core.damper_map.currents_for_coefficients`). The plant is
    :class:`sim_plant.hardware.HardwareStepper`; its compiled batch twin
    (:func:`sim_plant.hardware.simulate_batch_hw`) gives the same bits.
    """
    scn, plant = st.scenario, st.plant
    m, n = plant.n_dampers, plant.n_states
    stepper = make_stepper(plant, scn.dt, road, seed=scn.seed,
                           c_ref=reference_for(plant, st.law, st.params))
    N = stepper.n_steps
    mp = plant.hardware.damper_map
    est = VelocityEstimator(m, float(controller_defaults()['velocity_cutoff_hz']))
    X, XD = np.empty((1, N, n)), np.empty((1, N, n))
    CMD, APP = np.empty((1, N, m)), np.empty((1, N, m))
    pos, zsa, v_est = np.empty((N, m)), np.empty((N, m)), np.empty((N, m))
    vel = np.empty((N, m)) if plant.hardware.ride_height_velocity else None
    cur = np.empty((N, m)) if mp is not None else None
    v, c = np.empty(m), np.empty(m)
    code, p = int(st.law), np.ascontiguousarray(st.params, dtype=np.float64)
    for k in range(N):
        s = stepper.sample()
        X[0, k], XD[0, k] = stepper.x, stepper.xdot
        pos[k], zsa[k] = s.deflection, s.zs_ddot
        if s.v_d is None:
            est.update(s.deflection, int(round(k * scn.dt * 1e9)), v)
        else:
            v[:] = s.v_d
            vel[k] = s.v_d
        v_est[k] = v
        laws.commands(code, p, v, s.zs_dot, s.zs_ddot, s.zu_dot, float(plant.c_min),
                      float(plant.c_max), c)
        CMD[0, k] = c
        if mp is None:
            stepper.step(c)
        else:
            dmap.currents_for_coefficients(mp.velocities, mp.currents, mp.forces, mp.v_ref,
                                           v, c, cur[k])
            stepper.step(cur[k])
        APP[0, k] = stepper.applied
    res = SimResult(plant, float(scn.dt), np.arange(N) * scn.dt, X, XD, CMD, APP, road)
    zeros = np.zeros((N, m))
    return InprocRun(scn, plant, st.law, st.params, st.description, res, zeros, zeros,
                     {'position': pos, 'velocity': vel, 'zs_ddot': zsa, 'v_estimate': v_est},
                     cur)
