"""Open-loop replay of a recorded bag through a controller: what it would have commanded.

A replay feeds the recorded ride-height stream (and, for the body-measurement laws, the
recorded body motion) sample by sample through the controller's own code, in the bag's
order, and compares what comes out with the recorded ``/suspension/damping_cmd``. It is
open loop: it shows what the controller would command on the recorded motion, not how
the vehicle would then have moved.

The controller is built from a parameter set (name -> value) as ``controller_node`` takes
it: :func:`controller_values` assembles it from config/controller.yaml, the bag's
provenance (``damper_control.law``, ``damper_control.c_limits``) and the caller's overrides
(a curve file, a parameter file, a mode). :class:`GuardEngine` drives the node's own per-sample
code, :class:`damper_control.core.guard.SampleGuard` (``ride``, ``body``, ``tick``, as the
guard's replay recipe says); commands leave through ``emit(stamp, out)``, and the failsafe
decisions are the node's too. The watchdog runs on the bag's log times (the receive
clock of a recording).

With a damper map (a vehicle configuration: the bag's scenario names its ``plant_config``,
whose damper has a map) the guard also makes the valve currents, and they are compared
with the recorded ``/suspension/damper_current`` the same way (``max_current_diff``, A).

Matching: a replayed command is paired with the recorded one of the same header stamp (the
k-th of a stamp with the k-th); ``max_command_diff`` is the largest absolute difference
over the paired ones, and the counts of unpaired ones on either side are reported apart.
"""

from __future__ import annotations

import dataclasses
import json
import math
from typing import Optional

import numpy as np

from damper_control.bag import topics
from damper_control.bag.cdr import decode_joint_state, encode_joint_state
from damper_control.bag.reader import BagReader
from damper_control.core import curves, laws
from damper_control.core.fileio import check_apart
from damper_control.core.paths import config_path
from damper_control.core.road_schedule import GuardSchedule
from damper_control.tools.analysis import topic_missing
from sim_plant.scenario import default_curve_path

NODE_NAME = 'controller_node'
OPEN_LOOP_NOTE = ('open loop: the commands this controller would send on the recorded '
                  'motion, not how the vehicle would then have moved')


class ReplayError(ValueError):
    """A replay that cannot be set up: the message names the input and the problem."""


# ------------------------------------------------------------------ the controller's values

def _custom(meta):
    return meta.get('custom_data') or {}


def controller_values(meta, dampers, *, curve_file=None, params_file=None,  # noqa: C901
                      mode=None):
    """Return the controller's parameter set for a replay of a bag (name -> value).

    Order, later wins: config/controller.yaml; the bag's recorded law (its mode, passive_c,
    sh_add_alpha, lq_file, curve file) and hard limits; ``params_file`` (a ROS 2 parameter file
    of ``controller_node``, e.g. a curve file); ``curve_file`` (mode curve on that curve);
    ``mode``. ``dampers``: the names in the bag's ride_height messages. Returns the values
    and a list of notes (text) on what was taken from where.
    """
    values = dict(curves.read_node_params(config_path('controller.yaml'), NODE_NAME))
    notes = []
    custom = _custom(meta)
    # The node loads its model's shipped curve first, whatever the mode (the curve is
    # validated in every mode); the recorded limits then apply.
    try:
        default = default_curve_path(custom.get('damper_control.model') or 'quarter_car')
    except FileNotFoundError:
        default = default_curve_path('quarter_car')
    _merge_curve(values, default)
    law = {}
    if 'damper_control.law' in custom:
        try:
            law = json.loads(custom['damper_control.law'])
        except ValueError:
            raise ReplayError("the bag's damper_control.law is not JSON") from None
    if 'damper_control.c_limits' in custom:
        try:
            c_min, c_max = (float(x) for x in json.loads(custom['damper_control.c_limits']))
        except (ValueError, TypeError):
            raise ReplayError("the bag's damper_control.c_limits is not [c_min, c_max]") \
                from None
        values.update(c_min=c_min, c_max=c_max)
    for key in ('mode', 'passive_c', 'sh_add_alpha', 'lq_file'):
        if key in law:
            values[key] = law[key]
    if custom.get('damper_control.model'):
        values['model'] = custom['damper_control.model']
    recorded_file = law.get('curve_file')
    if recorded_file and curve_file is None and params_file is None:
        try:
            _merge_curve(values, recorded_file)
        except (OSError, curves.CurveError) as exc:
            raise ReplayError(f'the recorded curve file cannot be read ({exc}); give the '
                              'curve with --curve or --params-file') from None
        now = values.get('_curve_id')
        if law.get('curve_id') and now != law['curve_id']:
            notes.append(f'the curve file {recorded_file} changed since the recording '
                         f'(curve id {law["curve_id"]} then, {now} now): replaying the file '
                         'as it is now')
        else:
            notes.append(f'curve: {recorded_file} (as recorded)')
    valve_map = _recorded_map(custom)
    if valve_map:
        values['damper_map'] = valve_map
        notes.append(f"valve currents: damper map {valve_map} (the bag's plant_config)")
    if params_file is not None:
        try:
            params = curves.read_node_params(params_file, NODE_NAME)
        except curves.CurveError as exc:
            raise ReplayError(str(exc)) from None
        values.update({k: v for k, v in params.items() if k not in ('provenance', 'curve')})
        if 'curve' in params:
            _merge_curve(values, params_file)
        notes.append(f'parameters: {params_file}')
    if curve_file is not None:
        _merge_curve(values, curve_file)
        values['mode'] = 'curve'
        notes.append(f'curve: {curve_file}')
    if mode is not None:
        if mode not in laws.LAW_CODES:
            raise ReplayError(f'--mode {mode!r}: expected one of {sorted(laws.LAW_CODES)}')
        values['mode'] = mode
    if 'mode' not in law and mode is None and curve_file is None and params_file is None:
        notes.append("the bag names no law: replaying config/controller.yaml's "
                     f'{values["mode"]!r}')
    values['dampers'] = list(dampers)
    values.pop('_curve_id', None)
    return values, notes


def _recorded_map(custom):
    """Return the damper map file of the bag's plant_config ('' without one)."""
    try:
        scn = json.loads(custom.get('damper_control.scenario') or '{}')
    except ValueError:
        return ''
    if not isinstance(scn, dict) or not scn.get('plant_config'):
        return ''
    from sim_plant.models import load_plant
    try:
        plant, _ = load_plant(scn.get('model', 'quarter_car'), path=scn['plant_config'],
                              overrides=dict(scn.get('plant_overrides') or ()),
                              allow_implausible=bool(scn.get('allow_implausible')))
    except (OSError, ValueError, TypeError) as exc:
        raise ReplayError(f"the bag's plant_config cannot be read ({exc})") from None
    return plant.hardware.map_file


def _merge_curve(values, path):
    """Take the curve (and its hard limits) of a curve file into ``values``.

    A curve-set file is taken as controller_node takes it (``curve_set_file``): its default
    cell is the law's curve until the scheduler's blend replaces it (:class:`GuardEngine`).
    """
    from damper_control.core.curve_set import is_curve_set_file, load_curve_set
    values.pop('curve_set_file', None)
    try:
        if is_curve_set_file(path, NODE_NAME):
            cset = load_curve_set(path, NODE_NAME)
            curve = cset.cells[cset.grades.index(cset.default_grade)][0]
            values['curve_set_file'] = str(path)
        else:
            curve, _ = curves.load_curve(path, NODE_NAME)
    except curves.CurveError as exc:
        raise ReplayError(str(exc)) from None
    for key in [k for k in values if k.startswith('curve.')]:
        del values[key]
    for key, val in curve.to_params().items():
        values[f'curve.{key}'] = val
    values['c_min'], values['c_max'] = curve.c_min, curve.c_max
    values['_curve_id'] = curve.identity


# ------------------------------------------------------------------ the per-sample engine

def _reorder(names, wanted):
    """Return the indices of ``wanted`` in ``names`` (None when the same, in order)."""
    if tuple(names) == tuple(wanted):
        return None
    try:
        return [list(names).index(w) for w in wanted]
    except ValueError:
        raise ReplayError(f'a message names {list(names)}, the controller has '
                          f'{list(wanted)}') from None


class GuardEngine:
    """The node's own per-sample code: :class:`damper_control.core.guard.SampleGuard`.

    Built as the node's configure builds it, from the same parameter set; ``ride``,
    ``body`` and ``tick`` hand the recorded messages over as the node does (the guard's
    replay recipe). ``failsafe_entries``: the guard's episode count.
    """

    def __init__(self, values, emit):
        from damper_control.core import control_params, guard
        try:
            law = control_params.build_law(values)
            config = control_params.GuardConfig.from_values(values)
            valve = control_params.build_valve(values)
        except ValueError as exc:
            raise ReplayError(f'the controller parameters: {exc}') from None
        self.names = law.dampers
        self.road = None
        if values.get('curve_set_file'):
            try:  # the node's own builder: the same checks, the same shipped table
                self.road = GuardSchedule.from_file(values['curve_set_file'], law,
                                                    values.get('model') or 'quarter_car',
                                                    valve=valve).scheduler
            except ValueError as exc:
                raise ReplayError(str(exc)) from None
            law.params = self.road.packed  # the set's blend in charge, as in the node
            emit = self._scheduled(emit, self.road, values.get('speed_kmh') or 0.0)
        self._guard = guard.SampleGuard(law, config, emit, valve=valve)
        self._due = None
        self.speed = None  # (t (n,) s, m/s (n,)) of the recorded drive, else the parameter

    def _scheduled(self, emit, road, speed_kmh):
        """Wrap ``emit``: after each command ``road`` observes it, as the node does."""
        def fed(stamp, out):
            emit(stamp, out)
            t = stamp * 1e-9
            if self.speed is None:  # the node's speed_kmh parameter, set as the node does
                road.set_speed(t, speed_kmh / 3.6)
            g = self._guard
            road.observe(t, g.position, g.v, out)
        return fed

    @property
    def needs_body(self):
        """Whether the law needs the body motion (skyhook, ADD, SH-ADD, groundhook, clipped_lq)."""
        return self._guard.law.needs_body

    @property
    def current(self):
        """The valve currents of the command being emitted ``(m,)`` (None without a map)."""
        return self._guard.current if self._guard.valve is not None else None

    @property
    def failsafe_entries(self):
        """Failsafe episodes so far (from no damper in failsafe to some)."""
        return self._guard.failsafe_entries

    @property
    def failsafe_samples(self):
        """Samples answered with failsafe_c, per damper ``(m,)`` int."""
        return self._guard.failsafe_samples.copy()

    def ride(self, stamp, names, position, velocity, rx_ns=None, n_effort=0):
        """Hand over one decoded ride_height sample (``rx_ns``: its receive time)."""
        if self.speed is not None and self.road is not None:  # the drive's speed here, first
            t = stamp * 1e-9
            k = int(np.searchsorted(self.speed[0], t, side='right')) - 1
            self.road.set_speed(t, float(self.speed[1][min(max(k, 0), self.speed[1].size - 1)]))
        self._guard.ride(stamp, position, velocity, stamp if rx_ns is None else rx_ns,
                         names=names, n_effort=n_effort)

    def body(self, stamp, names, velocity, effort, n_position=0):
        """Hand over one decoded body_motion sample (the body modes only)."""
        if self._guard.law.needs_body:
            self._guard.body(stamp, names, velocity, effort, n_position)

    def reject(self, text, data):
        """Hand over an undecodable ride_height message (failsafe_c, with its stamp if any)."""
        try:
            stamp = topics.stamp_of(data)
        except Exception:  # noqa: B902 - too short even for a stamp
            stamp = None
        self._guard.reject('undecodable', text, stamp)

    def tick(self, now_ns):
        """Run the watchdog wherever it was due up to ``now_ns`` (the receive clock)."""
        while self._due is not None and self._due <= now_ns:
            self._due = self._guard.tick(self._due)
        if self._due is None:
            self._due = self._guard.tick(now_ns)


# ------------------------------------------------------------------------------ replay

@dataclasses.dataclass
class ReplayResult:
    """What a replay found.

    ``stamps`` ``(n,)`` int64 and ``commands`` ``(n, m)``: the replayed commands in order;
    ``names``: m dampers; ``max_command_diff`` (N s/m; NaN when nothing was paired);
    ``paired``, ``unpaired_recorded``, ``unpaired_replayed``: counts of the matching;
    ``failsafe_entries``; ``failsafe_samples``: per damper name, samples answered with
    failsafe_c; ``values``: the controller's parameters; ``notes``: text. With a damper
    map ``currents`` ``(n, m)`` (A, the replayed valve currents) and ``max_current_diff``
    against the recorded damper_current (A); None and NaN otherwise.
    """

    stamps: np.ndarray
    commands: np.ndarray
    names: tuple
    max_command_diff: float
    paired: int
    unpaired_recorded: int
    unpaired_replayed: int
    failsafe_entries: int
    failsafe_samples: dict
    values: dict
    notes: list
    currents: Optional[np.ndarray] = None
    max_current_diff: float = math.nan

    def to_json(self):
        """Return the JSON report (a dict of plain types)."""
        diff = self.max_command_diff
        extra = {} if self.currents is None else {
            'max_current_diff': (None if math.isnan(self.max_current_diff)
                                 else self.max_current_diff)}
        return {
            **extra,
            'max_command_diff': None if math.isnan(diff) else diff,
            'commands': int(self.stamps.size),
            'failsafe_entries': int(self.failsafe_entries),
            'failsafe_samples': dict(self.failsafe_samples),
            'paired': self.paired, 'unpaired_recorded': self.unpaired_recorded,
            'unpaired_replayed': self.unpaired_replayed,
            'mode': self.values.get('mode'), 'dampers': list(self.names),
            'notes': list(self.notes), 'open_loop': OPEN_LOOP_NOTE,
        }


def _bag_dampers(reader, path):
    for msg in reader.messages([topics.TOPIC_RIDE_HEIGHT]):
        return decode_joint_state(msg.data).names
    raise ReplayError(topic_missing(path, reader, topics.TOPIC_RIDE_HEIGHT))


class _Rows:
    """Stamped command rows ``(n, m)`` gathered in fixed blocks (no Python object per row)."""

    def __init__(self, m, expected=None, block=16384):
        self._m = m
        # One block of the expected size (metadata's count) makes arrays() a trim, not a join.
        self._block = max(int(expected or 0), block)
        self._t = []
        self._c = []
        self._n = self._block  # rows used in the last block (full: start a new one)

    def add(self, stamp, row):
        if self._n == self._block:
            self._t.append(np.empty(self._block, dtype=np.int64))
            self._c.append(np.empty((self._block, self._m)))
            self._n = 0
        self._t[-1][self._n] = stamp
        self._c[-1][self._n] = row
        self._n += 1

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Return ``(stamps (n,) int64, rows (n, m))``."""
        if not self._t:
            return np.empty(0, dtype=np.int64), np.empty((0, self._m))
        self._t[-1] = self._t[-1][:self._n]
        self._c[-1] = self._c[-1][:self._n]
        if len(self._t) == 1:
            return self._t[0], self._c[0]
        return np.concatenate(self._t), np.concatenate(self._c)


def _drive_speed(eng, meta, n, path):
    """Give a scheduling engine the recorded drive's speed; ``-> note`` (text)."""
    scn = recorded_scenario(meta)
    if scn is None or not n:
        return (f'curve set {path}: scheduled on the speed_kmh parameter (the '
                'bag records no simulated drive)')
    from sim_plant.scenario import load_scenario_plant, vehicle_speed
    _, scn = load_scenario_plant(scn)
    t = np.rint(np.arange(n) * scn.dt * 1e9) * 1e-9  # the samples' stamps, s
    eng.speed = (t, vehicle_speed(scn, n))
    return (f'curve set {path}: scheduled by the road estimate on the '
            "recorded drive's speed, as the controller did")


def replay_bag(path, *, curve_file=None, params_file=None, mode=None, engine=None,
               on_message=None):
    """Replay a bag open loop through a controller: ``-> ReplayResult``.

    ``on_message(msg)``, if given, sees every message of the bag in order, and
    ``on_message(None, stamp, out)`` every replayed command right after it is made (used
    to write the replay bag while streaming).
    """
    reader = BagReader(path)
    dampers = _bag_dampers(reader, path)
    values, notes = controller_values(reader.metadata, dampers, curve_file=curve_file,
                                      params_file=params_file, mode=mode)
    m = len(dampers)
    counts = reader.message_counts()
    replayed = _Rows(m, counts.get(topics.TOPIC_RIDE_HEIGHT))
    recorded = _Rows(m, counts.get(topics.TOPIC_DAMPING_CMD))
    with_map = bool(values.get('damper_map'))
    cur_replayed = _Rows(m, counts.get(topics.TOPIC_RIDE_HEIGHT)) if with_map else None
    cur_recorded = _Rows(m, counts.get(topics.TOPIC_DAMPER_CURRENT)) if with_map else None

    def emit(stamp, out):
        replayed.add(stamp, out)
        if cur_replayed is not None:
            cur_replayed.add(stamp, eng.current)
        if on_message is not None:
            on_message(None, stamp, out)

    eng = (engine or GuardEngine)(values, emit)
    if getattr(eng, 'road', None) is not None:
        n_ride = counts.get(topics.TOPIC_RIDE_HEIGHT)
        notes.append(_drive_speed(eng, reader.metadata, n_ride, values['curve_set_file']))
    needs_body = getattr(eng, 'needs_body', False)

    def no_body():
        # Without it the law would run on held (absent) body values: say so instead.
        return ReplayError(f'mode {values["mode"]} needs the body motion: ' + topic_missing(
            path, reader, topics.TOPIC_BODY_MOTION))
    if needs_body and (topics.TOPIC_BODY_MOTION not in reader.topics
                       or counts.get(topics.TOPIC_BODY_MOTION) == 0):
        raise no_body()
    body_seen = False
    wanted = None if on_message is not None else (
        topics.TOPIC_RIDE_HEIGHT, topics.TOPIC_BODY_MOTION, topics.TOPIC_DAMPING_CMD,
        topics.TOPIC_DAMPER_CURRENT)
    for msg in reader.messages(wanted):
        if on_message is not None:
            on_message(msg)
        if msg.topic == topics.TOPIC_RIDE_HEIGHT:
            eng.tick(msg.log_time_ns)
            try:
                s = decode_joint_state(msg.data)
            except ValueError as exc:  # the node counts it and answers failsafe_c
                eng.reject(str(exc), msg.data)
                continue
            eng.ride(s.stamp_ns, s.names, s.position, s.velocity, msg.log_time_ns,
                     len(s.effort))
        elif msg.topic == topics.TOPIC_BODY_MOTION:
            body_seen = True
            try:
                s = decode_joint_state(msg.data)
            except ValueError:
                continue  # the node counts it as body.undecodable and goes on
            eng.body(s.stamp_ns, s.names, s.velocity, s.effort, len(s.position))
        elif msg.topic == topics.TOPIC_DAMPING_CMD:
            s = decode_joint_state(msg.data)
            order = _reorder(s.names, eng.names) if s.names else None
            recorded.add(s.stamp_ns, s.effort if order is None else s.effort[order])
        elif msg.topic == topics.TOPIC_DAMPER_CURRENT and cur_recorded is not None:
            s = decode_joint_state(msg.data)
            order = _reorder(s.names, eng.names) if s.names else None
            cur_recorded.add(s.stamp_ns, s.effort if order is None else s.effort[order])
    if needs_body and not body_seen:  # a bag without metadata.yaml counts: found only now
        raise no_body()
    stamps, commands = replayed.arrays()
    rec_stamps, rec_cmd = recorded.arrays()
    diff, paired, un_rec, un_rep = compare_commands(rec_stamps, rec_cmd, stamps, commands)
    if not rec_stamps.size:
        notes.append(f'the bag has no {topics.TOPIC_DAMPING_CMD}: nothing to compare with')
    currents, cur_diff = None, math.nan
    if cur_replayed is not None and cur_recorded is not None:  # both, with a map
        cur_stamps, currents = cur_replayed.arrays()
        cur_diff = compare_commands(*cur_recorded.arrays(), cur_stamps, currents)[0]
    return ReplayResult(stamps, commands, tuple(dampers), diff, paired, un_rec, un_rep,
                        eng.failsafe_entries,
                        {n: int(k) for n, k in zip(dampers, eng.failsafe_samples)}, values,
                        notes, currents, cur_diff)


def compare_commands(stamps_a, cmd_a, stamps_b, cmd_b):
    """Pair two command streams by stamp: ``-> (max |a - b|, paired, unpaired_a, unpaired_b)``.

    ``stamps_*`` ``(n_*,)`` int64, ``cmd_*`` ``(n_*, m)``. The k-th command of a stamp in
    ``a`` pairs with the k-th of that stamp in ``b``. The maximum is NaN when nothing pairs.
    """
    ta = np.asarray(stamps_a, dtype=np.int64)
    tb = np.asarray(stamps_b, dtype=np.int64)
    ia, ib = _pair(ta, tb)
    n = ia.size
    diff = math.nan
    if n:
        a, b = np.asarray(cmd_a), np.asarray(cmd_b)
        diff = 0.0
        for k in range(0, n, 1 << 16):  # in blocks: no (n, m) temporaries
            ja, jb = ia[k:k + (1 << 16)], ib[k:k + (1 << 16)]
            if a.shape[1]:
                diff = max(diff, float(np.max(np.abs(a[ja] - b[jb]))))
    return diff, int(n), int(ta.size - n), int(tb.size - n)


def _pair(ta, tb):
    """Return ``(ia, ib)``: the k-th command of a stamp in ``ta`` pairs with the k-th in ``tb``."""
    def unique(t):
        return t.size < 2 or bool(np.all(np.diff(t) > 0))
    if unique(ta) and unique(tb):  # the usual case: one command per stamp, in order
        ib = np.searchsorted(tb, ta)
        np.minimum(ib, max(tb.size - 1, 0), out=ib)
        hit = tb[ib] == ta if tb.size else np.zeros(ta.size, dtype=bool)
        return np.flatnonzero(hit), ib[hit]

    def keyed(stamps):
        order = np.argsort(stamps, kind='stable')
        s = stamps[order]
        rank = np.arange(s.size) - np.searchsorted(s, s, side='left')
        return order, np.rec.fromarrays([s, rank])
    oa, ka = keyed(ta)
    ob, kb = keyed(tb)
    _, ia, ib = np.intersect1d(ka, kb, assume_unique=True, return_indices=True)
    return oa[ia], ob[ib]


def write_replay_bag(src, out, *, overwrite=False, **replay_args):
    """Replay ``src`` and write every message of it plus the replayed commands to ``out``.

    The replayed commands go to :data:`damper_control.bag.topics.TOPIC_REPLAY_CMD` (the
    damping_cmd layout), logged at the time of the message that caused them. The bag is
    written whole or not at all (a failure removes what was started). ``-> ReplayResult``.
    """
    note = json.dumps({'source': str(src), **{
        k: (str(v) if v is not None else None) for k, v in replay_args.items()
        if k in ('curve_file', 'params_file', 'mode')}}, sort_keys=True)
    reader, writer = _copy_writer(src, out, overwrite, note)
    state = {'t': 0, 'names': None}
    try:
        def on_message(msg, stamp=None, cmd=None):
            if msg is not None:
                state['t'] = msg.log_time_ns
                writer.write(msg.topic, msg.log_time_ns, msg.data)
                return
            writer.write(topics.TOPIC_REPLAY_CMD, state['t'], encode_joint_state(
                stamp, topics.FRAME_ID, state['names'], (), (), cmd))

        state['names'] = _bag_dampers(reader, src)
        result = replay_bag(src, on_message=on_message, **replay_args)
    except BaseException:
        writer.discard()
        raise
    writer.close()
    return result


# ------------------------------------------------------------------ closed loop again

def recorded_scenario(meta):
    """Return the simulated scenario a bag was recorded from (None: not from the simulator)."""
    from sim_plant.scenario import scenario_from_provenance
    try:
        return scenario_from_provenance(_custom(meta))
    except (ValueError, TypeError) as exc:
        raise ReplayError(f"the bag's damper_control.scenario is unusable: {exc}") from None


def resimulate(path, *, curve_file=None, mode=None, passive_c=None):
    """Run the bag's recorded scenario again in closed loop: ``-> (scenario, InprocRun)``.

    Same model, road (seed), speed, duration and step; the strategy is the recorded one,
    or mode ``mode`` (a run_scenario strategy), or the curve ``curve_file``. A bag that
    did not come from the simulator (no ``damper_control.scenario``) is a ReplayError
    that says so.
    """
    from dataclasses import replace
    from damper_control.tools.inproc import run_inproc
    from sim_plant.scenario import STRATEGIES
    scn = recorded_scenario(BagReader(path).metadata)
    if scn is None:
        raise ReplayError('the bag records no simulated scenario (damper_control.scenario): '
                          'it did not come from the simulator, so there is no road to drive '
                          'again; --replay shows what a controller would command on it')
    changes: dict[str, object] = {}
    if curve_file is not None:
        changes.update(strategy='curve', curve=str(curve_file))
    if mode is not None:
        if mode not in STRATEGIES:
            raise ReplayError(f'--mode {mode!r} for --resimulate: expected one of '
                              f'{list(STRATEGIES)}')
        changes['strategy'] = mode
    if passive_c is not None:
        changes['passive_c'] = float(passive_c)
    scn = replace(scn, **changes)
    from damper_control.tools import drive
    from sim_plant.scenario import is_scheduled
    if is_scheduled(scn):  # a curve set: the road scheduler, as run_scenario runs it
        return scn, drive.run_scheduled(scn)[0]
    return scn, run_inproc(scn)


def write_bag_with_commands(src, out, stamps, datas, *, overwrite=False, note=None):
    """Write every message of ``src`` and then ``datas`` on the replay command topic.

    ``datas``: serialized damping_cmd messages, logged at ``stamps``, on
    :data:`~damper_control.bag.topics.TOPIC_REPLAY_CMD`. Whole or not at all: a failure
    removes what was started.
    """
    reader, writer = _copy_writer(src, out, overwrite, note)
    try:
        for msg in reader.messages():
            writer.write(msg.topic, msg.log_time_ns, msg.data)
        for t, data in zip(stamps, datas):
            writer.write(topics.TOPIC_REPLAY_CMD, int(t), data)
    except BaseException:
        writer.discard()
        raise
    writer.close()


def _copy_writer(src, out, overwrite, note):
    """Open ``out`` for a copy of ``src`` plus the replay topic: ``-> (reader, writer)``."""
    from damper_control.bag.writer import BagWriter  # the replay alone needs no writer
    check_apart([('replay output', out)], [('bag', src)])
    reader = BagReader(src)
    meta = reader.metadata
    custom = dict(_custom(meta))
    if note is not None:
        custom['damper_control.replay'] = note
    writer = BagWriter(out, overwrite=overwrite, custom_data=custom)
    try:
        for entry in meta['topics_with_message_count']:
            tm = entry['topic_metadata']
            writer.add_topic(tm['name'], tm['type'], tm.get('offered_qos_profiles') or
                             'reliable')
        writer.add_topic(topics.TOPIC_REPLAY_CMD, topics.JOINT_STATE, 'reliable')
    except BaseException:
        writer.discard()
        raise
    return reader, writer
