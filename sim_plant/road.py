"""Road excitation: ISO 8608 filtered white noise (paper eq. 4) and sine sweeps.

Eq. 4: ``z_r' = -2 pi n00 u z_r + 2 pi n0 sqrt(Gq(n0) u) W(t)``. For the spatial PSD of z_r to
be ``Gq(n0) (n0/n)^2`` (above n00), W must have a one-sided PSD of 1, i.e. a two-sided
intensity of 1/2: its discrete samples, held over one step, are N(0, 1/(2 dt)). The filter is
then integrated exactly over each step (W held), so the stationary RMS is
``n0 sqrt(pi Gq / (2 n00))`` whatever the speed (class D: 38.2 mm).

Roads are returned as one track ``(n_steps,)``; :func:`sample_delayed` lets several wheels
sample the same track with delays (rear axles), from a track generated with a pre-roll.
A scenario's road over all its wheels is :func:`build_road` (whole) or :class:`RoadParts`
(part by part, the same bits), its sensor noise :class:`NoiseParts`; they read the
scenario's fields (:class:`sim_plant.scenario.Scenario`) and import nothing of it.
"""

import copy
from dataclasses import dataclass
import math
from typing import Any, Iterator, Optional

import numpy as np
from scipy.signal import lfilter

from damper_control.core.curves import read_yaml

# ISO 8608 geometric-mean displacement PSD Gq(n0) at n0 = 0.1 cycles/m, m^3, classes A..H.
ISO8608_GQ = {
    'A': 16e-6, 'B': 64e-6, 'C': 256e-6, 'D': 1024e-6,
    'E': 4096e-6, 'F': 16384e-6, 'G': 65536e-6, 'H': 262144e-6,
}


def gq(grade):
    """Gq(n0) in m^3 of an ISO 8608 class letter ('A'..'H')."""
    key = str(grade).strip().upper()
    if key not in ISO8608_GQ:
        raise ValueError(f'road grade {grade!r}: expected one of {"".join(ISO8608_GQ)}')
    return ISO8608_GQ[key]


@dataclass(frozen=True)
class RoadParams:
    """Spatial constants of eq. 4 (from config): n0 and n00 in cycles/m."""

    n0: float = 0.1
    n00: float = 0.011

    def __post_init__(self):
        if not (self.n0 > 0 and self.n00 > 0):
            raise ValueError(f'road: n0 and n00 must be > 0, got {self.n0}, {self.n00}')


def stationary_rms(grade, params=RoadParams()):
    """Closed-form stationary RMS (m) of the eq. 4 road: n0 sqrt(pi Gq / (2 n00))."""
    return params.n0 * math.sqrt(math.pi * gq(grade) / (2.0 * params.n00))


def white_noise_road(grade, speed, duration, dt, rng, params=RoadParams(), pre_roll=0.0,
                     stationary_start=True):
    """One road track sampled every dt: ``-> (n_steps + n_pre,)`` heights in m.

    speed in m/s, duration and pre_roll in s (the pre-roll precedes t = 0 so that delayed
    wheels have road to sample; it is the leading ``round(pre_roll / dt)`` samples).
    ``n_steps = round(duration / dt) + 1`` samples cover t = 0..duration inclusive.
    With ``stationary_start`` the first height is drawn from the stationary distribution
    (no start-up transient in the road); otherwise the road starts at 0.
    """
    n, pieces = white_noise_pieces(grade, speed, duration, dt, rng, params, pre_roll,
                                   stationary_start, piece=None)
    return next(pieces)


# Normals drawn at once where a stream is only moved on (bounded memory, same position).
SKIP_PIECE = 1 << 16


def skip_normals(rng, count):
    """Move ``rng`` on by ``count`` standard normals, drawn in pieces and dropped.

    A Generator fills ``standard_normal(k)`` one value after the other and keeps nothing
    between calls, so pieces leave it where one draw of ``count`` would.
    """
    for a in range(0, count, SKIP_PIECE):
        rng.standard_normal(min(SKIP_PIECE, count - a))


def white_noise_pieces(grade, speed, duration, dt, rng, params=RoadParams(), pre_roll=0.0,
                       stationary_start=True, piece=1 << 14):
    """:func:`white_noise_road` made piece by piece: ``-> (n, iterator of pieces)``.

    The pieces (of ``piece`` samples, the last shorter; None: one piece) joined are
    :func:`white_noise_road`'s n samples bit for bit, and ``rng`` is left where it leaves
    it (the next track draws on from there) before the first piece is asked for. The
    height z[0] is drawn after the n - 1 noise samples (as the whole draw does): the
    noise is drawn from a copy of ``rng``, which is moved past them once to reach it.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError('rng must be a numpy.random.Generator')
    if not (speed > 0 and duration > 0 and dt > 0 and pre_roll >= 0):
        raise ValueError(f'road: need speed, duration, dt > 0 and pre_roll >= 0, got '
                         f'{speed}, {duration}, {dt}, {pre_roll}')
    g = gq(grade)
    n = int(round(duration / dt)) + 1 + int(round(pre_roll / dt))
    a = 2.0 * math.pi * params.n00 * speed
    b = 2.0 * math.pi * params.n0 * math.sqrt(g * speed)
    phi = math.exp(-a * dt)
    gain = b * (1.0 - phi) / a
    noise = copy.deepcopy(rng)
    skip_normals(rng, n - 1)
    z0 = rng.standard_normal() * stationary_rms(grade, params) if stationary_start else 0.0
    return n, _ar1_pieces(noise, n, z0, gain, phi, math.sqrt(1.0 / (2.0 * dt)),
                          n if piece is None else int(piece))


def _ar1_pieces(noise, n, z0, gain, phi, scale, piece):
    # Pieces of z[k+1] = phi z[k] + gain w[k]; each filter run starts from the last height.
    last = None
    for k0 in range(0, n, piece):
        k1 = min(n, k0 + piece)
        lead = 1 if k0 == 0 else 0
        z = np.empty(k1 - k0)
        if lead:
            z[0] = z0
            last = z0
        w = noise.standard_normal(k1 - k0 - lead) * scale
        _ar1_from(z[lead:], w * gain, phi, last)
        last = z[-1]
        yield z


def _ar1(z, drive, phi):
    # z[k+1] = phi z[k] + drive[k], in place, as a one-pole IIR filter.
    _ar1_from(z[1:], drive, phi, z[0])


def _ar1_from(out, drive, phi, z_last):
    # out[k] = phi out[k-1] + drive[k] from out[-1] = z_last: the filter's state is phi z_last.
    if out.size:
        out[:], _ = lfilter([1.0], [1.0, -phi], drive, zi=[phi * z_last])


def sample_delayed(track, delays, dt, pre_roll):
    """Wheels that sample one track with delays: ``(n_total,) -> (n_steps, n_wheels)``.

    ``delays`` (s, >= 0, each <= pre_roll) are rounded to whole samples (error <= dt/2).
    The front wheel (delay 0) sees ``track[n_pre:]``.
    """
    n_pre = int(round(pre_roll / dt))
    shifts = [int(round(d / dt)) for d in delays]
    if any(s < 0 or s > n_pre for s in shifts):
        raise ValueError(f'delays {list(delays)} must lie in [0, pre_roll={pre_roll}]')
    n_steps = track.shape[0] - n_pre
    return np.stack([track[n_pre - s:n_pre - s + n_steps] for s in shifts], axis=1)


def sine_sweep(amplitude, f_start, f_end, duration, dt, log=True, k0=0, k1=None):
    """Sine-sweep road heights ``-> (n_steps + 1,)``, m; frequency f_start -> f_end (Hz).

    ``log`` gives an exponential sweep (equal time per octave); otherwise linear.
    ``k0``, ``k1``: only the samples k0..k1-1 (None: to the end), for a road made part by
    part; each sample is a function of its own time k dt alone.
    """
    if not (amplitude > 0 and f_start > 0 and f_end > f_start and duration > 0 and dt > 0):
        raise ValueError('sweep: need amplitude > 0, 0 < f_start < f_end, duration, dt > 0')
    n = int(round(duration / dt)) + 1
    k1 = n if k1 is None else k1
    if not 0 <= k0 <= k1 <= n:
        raise ValueError(f'sweep samples {k0}..{k1}: expected 0 <= k0 <= k1 <= {n}')
    t = np.arange(k0, k1) * dt
    if log:
        k = math.log(f_end / f_start) / duration
        phase = 2.0 * math.pi * f_start * (np.exp(k * t) - 1.0) / k
    else:
        phase = 2.0 * math.pi * (f_start * t + 0.5 * (f_end - f_start) / duration * t * t)
    return amplitude * np.sin(phase)


# --- routes: drives over changing roads -----------------------------------------------------

@dataclass(frozen=True)
class Segment:
    """One stretch of a route: ISO 8608 class, speed (km/h) and duration (s)."""

    grade: str
    speed_kmh: float
    duration_s: float

    def __post_init__(self):
        object.__setattr__(self, 'grade', str(self.grade).strip().upper())
        gq(self.grade)
        for name in ('speed_kmh', 'duration_s'):
            val = getattr(self, name)
            if isinstance(val, bool) or not isinstance(val, (int, float)) \
                    or not (math.isfinite(val) and val > 0):
                raise ValueError(f'{name}: expected a number > 0, got {val!r}')
            object.__setattr__(self, name, float(val))

    @property
    def speed(self):
        """Speed in m/s."""
        return self.speed_kmh / 3.6


@dataclass(frozen=True)
class Route:
    """A drive: segments one after the other. ``name`` for reports."""

    name: str
    segments: tuple

    def __post_init__(self):
        segs = tuple(self.segments)
        if not segs or not all(isinstance(s, Segment) for s in segs):
            raise ValueError('route: expected one or more segments')
        object.__setattr__(self, 'segments', segs)

    @property
    def duration(self):
        """Return the total duration of the route (s)."""
        return float(sum(s.duration_s for s in self.segments))

    def starts(self):
        """Start time of every segment (s): ``-> (n_segments,)``."""
        return np.concatenate(([0.0], np.cumsum([s.duration_s for s in self.segments])[:-1]))

    def segment_index(self, t):
        """Return the index of the segment in effect at times t (s): ``(N,) -> (N,)`` ints."""
        idx = np.searchsorted(self.starts(), np.asarray(t, dtype=np.float64), side='right') - 1
        return np.clip(idx, 0, len(self.segments) - 1)

    def to_dict(self):
        """Return the route as plain values (the file's ``route`` mapping)."""
        return {'name': self.name, 'segments': [
            {'grade': s.grade, 'speed_kmh': s.speed_kmh, 'duration_s': s.duration_s}
            for s in self.segments]}


def route_from_dict(doc, where='route'):
    """Build a :class:`Route` from a mapping; ValueError naming the segment and key.

    ``{'name': str, 'segments': [{grade, speed_kmh, duration_s | length_m}, ...]}``.
    """
    if not isinstance(doc, dict) or not isinstance(doc.get('segments'), list):
        raise ValueError(f'{where}: expected a mapping with a list "segments"')
    segs = []
    for i, item in enumerate(doc['segments']):
        key = f'{where}.segments[{i}]'
        if not isinstance(item, dict):
            raise ValueError(f'{key}: expected a mapping (grade, speed_kmh, duration_s or '
                             f'length_m)')
        unknown = sorted(set(item) - {'grade', 'speed_kmh', 'duration_s', 'length_m'})
        if unknown:
            raise ValueError(f'{key}: unknown keys {unknown}')
        if ('duration_s' in item) == ('length_m' in item):
            raise ValueError(f'{key}: give exactly one of duration_s and length_m')
        for k in ('grade', 'speed_kmh'):
            if k not in item:
                raise ValueError(f'{key}.{k}: missing')
        try:
            speed = item['speed_kmh']
            dur = item.get('duration_s')
            if dur is None:
                length = item['length_m']
                if isinstance(length, bool) or not isinstance(length, (int, float)) \
                        or not (math.isfinite(length) and length > 0):
                    raise ValueError(f'length_m: expected a number > 0, got {length!r}')
                if isinstance(speed, (int, float)) and not isinstance(speed, bool) \
                        and speed > 0:
                    dur = float(length) / (float(speed) / 3.6)
                else:
                    dur = float('nan')
            segs.append(Segment(item['grade'], speed, dur))
        except ValueError as exc:
            raise ValueError(f'{key}: {exc}') from None
    return Route(str(doc.get('name', 'route')), tuple(segs))


def load_route(path):
    """Load a route file (YAML with a top-level ``route`` mapping): ``-> Route``."""
    doc = read_yaml(path)
    if not isinstance(doc, dict) or 'route' not in doc:
        raise ValueError(f'{path}: expected a top-level "route" mapping')
    return route_from_dict(doc['route'], f'{path}: route')


def route_road(route, dt, rng, params=RoadParams(), pre_roll=0.0, n_tracks=1):
    """Return the front-axle road tracks, distance and speed of a route.

    ``-> (tracks (n_tracks, n_pre + N + 1), x (n_pre + N + 1,), speed (N + 1,))``.
    Sample k (after the ``n_pre = ceil(pre_roll / dt)`` pre-roll samples, driven at the
    first segment's class and speed) is at t = k dt, N = round(duration / dt); speed (m/s) is
    that of the segment in effect at t_k, x (m) the distance driven (0 at t = 0). Within a
    segment each track is the eq. 4 filter of that segment's class and speed, integrated
    exactly per step (as :func:`white_noise_road`); the filter state carries over segment
    boundaries, so the profile is continuous there. Tracks are drawn one after the other
    from ``rng``; each starts from the first segment's stationary distribution.
    (:func:`route_pieces` in one piece.)
    """
    parts = route_pieces(route, dt, rng, params, pre_roll, n_tracks, piece=None)
    x, tracks = next(parts.pieces)
    n_pre = parts.n_pre
    speeds = np.array([s.speed for s in route.segments])[route.segment_index(
        np.arange(x.size - n_pre) * dt)]
    return tracks, x, speeds


@dataclass(frozen=True)
class RoutePieces:
    """What :func:`route_pieces` returns: sizes, the pre-roll's length in m, the pieces."""

    n_pre: int
    n: int
    pre_distance: float
    pieces: Iterator[tuple[np.ndarray, np.ndarray]]  # (x (k,), tracks (n_tracks, k))


def route_pieces(route, dt, rng, params=RoadParams(), pre_roll=0.0, n_tracks=1,
                 piece=1 << 14):
    """:func:`route_road`'s x and tracks made piece by piece: ``-> RoutePieces``.

    ``pieces`` yields ``(x (k,), tracks (n_tracks, k))`` of consecutive samples (``piece``
    of them, the last shorter; None: one piece) over all ``n = n_pre + N + 1``; joined they
    are route_road's, bit for bit: every per-sample value is a function of the sample's own
    time, the distance a running sum carried on, each track's filter restarted from its
    last height (its exact state). ``rng`` is left where route_road leaves it before the
    first piece is asked for (the noise of each track is drawn from a copy, as
    :func:`white_noise_pieces` does). ``pre_distance``: the distance driven in the pre-roll
    (x starts at minus it).
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError('rng must be a numpy.random.Generator')
    n_pre = int(math.ceil(pre_roll / dt - 1e-9))
    n = int(round(route.duration / dt)) + 1 + n_pre
    speed0 = route.segments[0].speed
    # x[n_pre]: the running sum of the pre-roll's steps, as np.cumsum of them all forms it.
    offset = float(np.cumsum(np.full(n_pre, speed0) * dt)[-1]) if n_pre else 0.0
    first = route.segments[0].grade
    draws = []
    for _ in range(n_tracks):
        noise = copy.deepcopy(rng)
        skip_normals(rng, n - 1)
        draws.append((noise, rng.standard_normal() * stationary_rms(first, params)))
    piece = n if piece is None else int(piece)
    return RoutePieces(n_pre, n, offset, _route_pieces(route, dt, params, n_pre, n, offset,
                                                       draws, piece))


def _route_pieces(route, dt, params, n_pre, n, offset, draws, piece):
    speeds = np.array([s.speed for s in route.segments])
    gqs = np.array([gq(s.grade) for s in route.segments])
    scale = math.sqrt(1.0 / (2.0 * dt))
    x_last, z_last = 0.0, [z0 for _, z0 in draws]
    for i0 in range(0, n, piece):
        i1 = min(n, i0 + piece)
        lo = max(i0 - 1, 0)         # the step into sample i0 starts at sample i0 - 1
        seg = route.segment_index(np.arange(max(lo, n_pre) - n_pre, i1 - n_pre) * dt)
        seg = np.concatenate((np.zeros(max(0, min(n_pre, i1) - lo), dtype=seg.dtype), seg))
        u = speeds[seg] if lo >= n_pre else np.concatenate((
            np.full(min(n_pre, i1) - lo, speeds[0]), speeds[seg[min(n_pre, i1) - lo:]]))
        a = 2.0 * math.pi * params.n00 * u
        b = 2.0 * math.pi * params.n0 * np.sqrt(gqs[seg] * u)
        phi = np.exp(-a * dt)
        gain = b * (1.0 - phi) / a
        steps = u[:i1 - 1 - lo] * dt        # the steps into samples lo + 1 .. i1 - 1
        x_raw = np.cumsum(np.concatenate(([x_last], steps)))
        x_last = float(x_raw[-1])
        x = (x_raw if i0 == lo else x_raw[1:]) - offset
        tracks = np.empty((len(draws), i1 - i0))
        for j, (noise, _) in enumerate(draws):
            lead = 1 if i0 == 0 else 0
            z = tracks[j]
            if lead:
                z[0] = z_last[j]
            w = noise.standard_normal(i1 - i0 - lead) * scale
            drive, ph = w * gain[:i1 - 1 - lo], phi[:i1 - 1 - lo]
            # Piecewise-constant phi: one IIR filter run per stretch of equal phi.
            edges = (np.flatnonzero(np.diff(ph)) + 1).tolist()
            start, last = 0, z_last[j]
            for stop in list(edges) + [ph.size] if ph.size else ():
                _ar1_from(z[lead + start:lead + stop], drive[start:stop], ph[start], last)
                last = z[lead + stop - 1]
                start = stop
            z_last[j] = z[-1]
        yield x, tracks


def sample_route(track, x, n_pre, distances):
    """Wheels ``distances`` (m) behind the front axle on one track: ``-> (N + 1, n_wheels)``.

    The height under each wheel is the track at the distance the front axle passed there,
    linearly interpolated in distance (exact for a wheel without delay).
    """
    xs = x[n_pre:]
    out = np.empty((xs.size, len(distances)))
    for i, d in enumerate(distances):
        if d == 0.0:
            out[:, i] = track[n_pre:]
        else:
            if xs[0] - d < x[0] - 1e-9:
                raise ValueError(f'route: pre-roll too short for a wheel {d} m behind')
            out[:, i] = np.interp(xs - d, x, track)
    return out


# ----------------------------------------------- a scenario's road and sensor noise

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
        # a sweep: sine_sweep's (amplitude, f_start, f_end, duration, dt); a route: its pieces
        self._sweep: Optional[tuple[float, float, float, float, float]] = None
        self._route: Optional[RoutePieces] = None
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
        self._tracks: list[list[Any]] = []  # per track: [pieces, held samples, first]
        for _ in range(plant.n_tracks):
            # Tracks drawn one after the other from one generator, as build_road draws them.
            _, pieces = white_noise_pieces(scn.road_grade, scn.speed, scn.duration, scn.dt,
                                           rng, plant.road, pre, piece=piece)
            self._tracks.append([pieces, np.empty(0), 0])   # pieces, held samples, first

    def _init_route(self, scn, plant, piece):
        route = scn.route_spec
        pre = max(plant.road_delays) / route.segments[0].speed
        self._route = route_pieces(route, scn.dt, np.random.default_rng(scn.seed),
                                   plant.road, pre, plant.n_tracks, piece=piece)
        self._route_cols = [[i for i, t in enumerate(plant.road_tracks) if t == index]
                            for index in range(plant.n_tracks)]
        self._delays = plant.road_delays
        # Held: x and the tracks from sample `first` (pre-roll included) on.
        self._held = (np.empty(0), np.empty((plant.n_tracks, 0)), 0)

    def rows(self, k0, k1):
        """Road rows k0..k1 inclusive ``(k1 - k0 + 1, r)``; k0 never below the last call's."""
        if not 0 <= k0 <= k1 <= self.n_steps:
            raise ValueError(f'rows {k0}..{k1}: expected 0 <= k0 <= k1 <= {self.n_steps}')
        if k0 < self._k0:
            raise ValueError(f'rows from {k0}: the road is made in order, already past '
                             f'{self._k0}')
        self._k0 = k0
        if self._sweep is not None:
            return self._sweep_rows(self._sweep, k0, k1)
        if self._route is not None:
            return self._route_rows(self._route, k0, k1)
        out = np.empty((k1 - k0 + 1, len(self._cols)))
        lag: dict[int, int] = {}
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

    def _route_rows(self, route, k0, k1):
        x, tracks, first = self._held
        n_pre = route.n_pre
        while first + x.size <= n_pre + k1:
            xp, tp = next(route.pieces)
            x, tracks = np.concatenate((x, xp)), np.concatenate((tracks, tp), axis=1)
        # Keep from the last sample at or behind the rearmost wheel of row k0 (x increases).
        lo = max(0, int(np.searchsorted(x, x[n_pre + k0 - first] - max(self._delays),
                                        side='right')) - 1)
        x, tracks, first = x[lo:], tracks[:, lo:], first + lo
        self._held = (x, tracks, first)
        end = n_pre + k1 + 1 - first
        out = np.empty((k1 - k0 + 1, len(self._delays)))
        for index, cols in enumerate(self._route_cols):
            out[:, cols] = sample_route(tracks[index, :end], x[:end], n_pre + k0 - first,
                                              [self._delays[i] for i in cols])
        return out

    def _sweep_rows(self, sweep_args, k0, k1):
        # A wheel s samples behind the front axle sees sweep sample k - s at row k (none,
        # a flat road, before the sweep reaches it).
        lo = max(0, k0 - max(s for _, s in self._cols))
        amplitude, f_start, f_end, duration, dt = sweep_args
        sweep = sine_sweep(amplitude, f_start, f_end, duration, dt, k0=lo, k1=k1 + 1)
        out = np.zeros((k1 - k0 + 1, len(self._cols)))
        for i, (_, s) in enumerate(self._cols):
            first = max(k0 - s, 0)
            if first <= k1 - s:
                out[first - (k0 - s):, i] = sweep[first - lo:k1 - s + 1 - lo]
        return out


class NoiseParts:
    """A scenario's sensor noise made part by part: ``window(k0, k1) -> (v, p)``, (k1 - k0, m).

    :func:`sim_plant.scenario.sensor_noise` is its one window over the whole run.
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
        skip_normals(rng, self.n_steps * self._m)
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
