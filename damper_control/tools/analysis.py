"""Metrics of recorded runs and comparisons between them (what analyze_bag prints).

:func:`bag_metrics` reads one bag (streaming, :func:`damper_control.bag.read_series`);
everything else is pure: series -> numbers, runs -> comparisons.
"""

import json
import math
import os
import warnings

import numpy as np
from scipy import stats

from damper_control.bag import (BagReader, BagRecoveryWarning, read_diagnostics,
                                read_joint_topic, read_series, TOPIC_BODY_ACCEL,
                                TOPIC_RIDE_HEIGHT)
from damper_control.bag.topics import TOPIC_DIAGNOSTICS, TOPIC_TYRE_LOAD
from damper_control.core import metrics


def sample_rate(t):
    """Sample rate (Hz) of a uniformly sampled time vector ``(n,)``."""
    t = np.asarray(t, dtype=np.float64)
    if t.size < 3:
        raise ValueError(f'need at least 3 samples to analyse, got {t.size}')
    dt = np.median(np.diff(t))
    if not dt > 0:
        raise ValueError('time stamps do not increase')
    return 1.0 / dt


class StampStats:
    """What the metrics take of a series' stamps (int ns), fed in parts: exact for any cut.

    The count, the first and last stamp and how often each step between successive stamps
    occurs (a handful of values for a recorded run; the memory grows with the distinct
    steps only). :meth:`rate` is 1e9 over their median step.
    """

    def __init__(self):
        self.n = 0
        self.first = self.last = None
        self.steps = {}

    def add(self, stamps_ns):
        """Take in the next stamps ``(k,)`` (int ns); returns self."""
        s = np.asarray(stamps_ns, dtype=np.int64)
        if not s.size:
            return self
        self.n += s.size
        if self.last is None:
            self.first = int(s[0])
        else:
            s = np.concatenate(([self.last], s))    # the step into this part's first stamp
        steps, counts = np.unique(np.diff(s), return_counts=True)
        for d, c in zip(steps.tolist(), counts.tolist()):
            self.steps[d] = self.steps.get(d, 0) + c
        self.last = int(s[-1])
        return self

    def rate(self):
        """Return the sample rate in Hz: 1e9 over the median step (ValueError below 3 samples)."""
        if self.n < 3:
            raise ValueError(f'need at least 3 samples to analyse, got {self.n}')
        order = sorted(self.steps)
        counts = np.cumsum([self.steps[d] for d in order])
        m = self.n - 1
        lo, hi = (order[int(np.searchsorted(counts, i, side='right'))]
                  for i in ((m - 1) // 2, m // 2))
        median = (float(lo) + float(hi)) / 2.0
        if not median > 0:
            raise ValueError('time stamps do not increase')
        return 1e9 / median

    def missing(self, fs):
        """Count the samples missing between the stamps (a step of s samples misses s - 1)."""
        return int(sum(c * max(round(d * fs / 1e9) - 1, 0) for d, c in self.steps.items()))


def series_stamps_ns(series):
    """Return the body_accel stamps of a series (int ns), else from ``accel_t`` (s)."""
    if 'accel_stamp_ns' in series:
        return np.asarray(series['accel_stamp_ns'], dtype=np.int64)
    return np.rint(np.asarray(series['accel_t'], dtype=np.float64) * 1e9).astype(np.int64)


class RunMetrics:
    """:func:`series_metrics` of a run fed in parts (:meth:`add`), the same bits for any cut.

    ``fs``: the sample rate of the body_accel stamps (Hz; :meth:`StampStats.rate`, checked
    against them at the end); ``names``: the dampers (m). Each part is a dict of the
    next rows of a :func:`damper_control.bag.read_series` series: ``accel_stamp_ns``
    ``(k,)``, ``accel_linear``, ``accel_angular`` ``(k, 3)``, optionally ``position``,
    ``command``, ``current`` ``(k, m)``. The memory does not grow with the run: a few
    :data:`damper_control.core.metrics.SUM_BLOCK` samples per summed series.
    """

    def __init__(self, fs, names, discard_s=0.0, c_limits=None):
        self.fs = float(fs)
        self.names = tuple(names)
        m = len(self.names)
        self.stamps = StampStats()
        self.heave = metrics.ComfortStream(self.fs, discard_s)
        self.roll_pitch = metrics.WeightedRmsStream('We', self.fs, discard_s, (2,))
        self.rotates = False
        self.travel = metrics.BlockSum((m,))
        self.command = metrics.CommandStream(self.fs, (m,), c_limits)
        self.current = metrics.BlockSum((m,))
        self.current_var = metrics.CommandStream(self.fs, (m,))
        self.c_limits = c_limits
        self.discard_s = float(discard_s)

    def add(self, part):
        """Take in the next rows of the series (a dict, see the class); returns self."""
        self.stamps.add(part['accel_stamp_ns'])
        lin = np.asarray(part['accel_linear'], dtype=np.float64)
        ang = np.asarray(part['accel_angular'], dtype=np.float64)
        self.heave.add(lin[:, 2])
        self.roll_pitch.add(ang[:, :2].T)
        self.rotates = self.rotates or bool(np.any(ang[:, :2] != 0.0))
        pos, cmd, cur = (np.asarray(part.get(key, np.empty((0, 0))), dtype=np.float64)
                         for key in ('position', 'command', 'current'))
        if pos.size:
            self.travel.add(np.square(pos.T))
        if cmd.size:
            self.command.add(cmd.T)
        if cur.size:
            self.current.add(cur.T)
            self.current_var.add(cur.T)
        return self

    def result(self):
        """Return the metrics dict of :func:`series_metrics` over the rows added."""
        fs = self.stamps.rate()
        if fs != self.fs:
            raise ValueError(f'the stamps give {fs!r} Hz, the metrics were set up for '
                             f'{self.fs!r} Hz')
        out = self.heave.result()
        out['wk_rms'] = out['weighted_rms']
        if self.rotates:
            roll, pitch = (float(v) for v in self.roll_pitch.value)
            out['we_roll_rms'], out['we_pitch_rms'] = roll, pitch
            out['weighted_rms'] = float(metrics.overall_vtv(
                {'z': out['wk_rms'], 'roll': roll, 'pitch': pitch}))
        st = self.stamps
        assert st.first is not None and st.last is not None  # rate() saw 3 samples or more
        out['discard_s'] = self.discard_s
        out['metric'] = metric_name(out)
        out['comfort'] = metrics.describe_comfort(out['metric'], self.discard_s)
        out['duration_s'] = float(st.last / 1e9 - st.first / 1e9 + 1.0 / fs)
        out['samples'] = int(st.n)
        # A bag with holes (a lossy recording) makes jerk and PSDs meaningless: say so.
        out['samples_missing'] = st.missing(fs)
        names = self.names
        if self.travel.count:
            out['travel_rms'] = {n: float(v) for n, v in zip(names, np.sqrt(
                self.travel.total / self.travel.count))}
        if self.command.n:
            out['command_samples'] = int(self.command.n)
            out['cmd_total_variation_rate'] = float(np.mean(
                self.command.total_variation_rate()))
            if self.c_limits is not None:
                out['cmd_switching_rate'] = float(np.mean(self.command.switching_rate()))
        if self.current.count:
            out['current_mean'] = {n: float(v) for n, v in zip(
                names, self.current.total / self.current.count)}
            out['current_total_variation_rate'] = float(np.mean(
                self.current_var.total_variation_rate()))
        return out


def series_metrics(series, discard_s=0.0, c_limits=None):
    """Metrics dict of one run.

    ``weighted_rms`` is the ISO 2631-1 overall vibration total value of the body: Wk on
    heave, and where the model has roll/pitch, We on them with k = 0.63 and 0.4 (seat
    factors); for the quarter car this is Wk on linear.z. Also ``wk_rms`` (heave only),
    ``rms``, ``vdv``, ``jerk_p2p``, ``duration_s``, ``samples``, ``travel_rms`` (deflection
    per damper, m), and the command's ``cmd_total_variation_rate`` (N s/m per s) and
    ``cmd_switching_rate`` (1/s, needs ``c_limits = (c_min, c_max)``). With valve currents
    (series ``current``, a damper map) also ``current_mean`` (A, per damper) and
    ``current_total_variation_rate`` (A/s). The sample rate is 1e9 over the median step of
    the body_accel stamps (ns). The series as one part of :class:`RunMetrics`: a run fed
    to it in parts gets the same bits.
    """
    part = dict(series, accel_stamp_ns=series_stamps_ns(series))
    fs = StampStats().add(part['accel_stamp_ns']).rate()
    return RunMetrics(fs, series.get('names', ()), discard_s, c_limits).add(part).result()


def tyre_load_rms(batch):
    """RMS of the dynamic tyre load per tyre: ``JointStateBatch (n, r) -> {name: N}``.

    ``batch``: the opt-in ``/suspension/tyre_load`` messages (effort = dynamic load, N), over
    the whole bag as the travel RMS.
    """
    load = np.asarray(batch.effort, dtype=np.float64)
    if load.shape[0] == 0 or load.shape[1] != len(batch.names):
        raise ValueError(f'{TOPIC_TYRE_LOAD}: expected one effort per name '
                         f'({len(batch.names)}), got {load.shape[1]} values')
    return {n: float(v) for n, v in zip(batch.names, metrics.rms(load.T))}


DAMPER_STATUS = ': damper '  # controller_node's per-damper status: '<node>: damper <name>'


def failsafe_time(reports, sample_period):
    """Failsafe time per damper from the controller's recorded /diagnostics.

    ``reports``: :func:`damper_control.bag.read_diagnostics` output; ``sample_period``: the
    ride-height sample period (s). Each per-damper status (``<node>: damper <name>``) carries
    its ``stage`` and the running counts ``failsafe_samples`` (samples answered with
    failsafe_c, in stage failsafe or latched) and ``failsafe_entries``; the latest report of
    each damper counts. Returns None when the bag holds no such status, else ``{'report_t_s':
    stamp of the latest report (s), 'dampers': {name: {'time_s': failsafe_samples *
    sample_period, 'samples', 'entries', 'stage' (latest), 'stages_seen' (sorted),
    'stages': [[t_s, stage], ...] each change of stage as the reports saw it}}}`` (the node
    reports at 1 Hz, so its changes are seen to the second; a faulted inproc run reports
    every change). A sensor dropout's time without samples (the watchdog's failsafe) is not
    in ``time_s``.
    """
    last: dict[str, tuple[str, int, int]] = {}
    seen: dict[str, set[str]] = {}
    timeline: dict[str, list[tuple[float, str]]] = {}
    t_last = None
    for _, stamp, statuses in reports:
        for st in statuses:
            stage = st.value('stage')
            if DAMPER_STATUS not in st.name or stage is None:
                continue
            name = st.name.split(DAMPER_STATUS, 1)[1]
            try:
                n, entries = int(st.value('failsafe_samples')), int(st.value('failsafe_entries'))
            except (TypeError, ValueError):
                continue
            last[name] = (stage, n, entries)
            seen.setdefault(name, set()).add(stage)
            steps = timeline.setdefault(name, [])
            if not steps or steps[-1][1] != stage:
                steps.append((stamp / 1e9, stage))
            t_last = stamp if t_last is None else max(t_last, stamp)
    if t_last is None:  # no damper status in any report
        return None
    return {'report_t_s': t_last / 1e9, 'dampers': {
        name: {'time_s': n * float(sample_period), 'samples': n, 'entries': entries,
               'stage': stage, 'stages_seen': sorted(seen[name]),
               'stages': [[t, sg] for t, sg in timeline[name]]}
        for name, (stage, n, entries) in last.items()}}


def relative_change(value, reference):
    """Signed relative change in percent, as the paper's Table 8 prints it."""
    return 100.0 * (value - reference) / reference


# ------------------------------------------------------------------ what a run is

# The comfort metric of a run: its name in the tables, by what the body has.
METRIC_WK = 'Wk RMS of the heave (m/s^2)'
METRIC_VTV = 'overall VTV of the body, Wk heave + We roll/pitch (m/s^2)'


def metric_name(m):
    """Return which comfort value ``weighted_rms`` holds in a metrics dict (a label)."""
    return METRIC_VTV if 'we_roll_rms' in m else METRIC_WK


def run_context(meta):
    """Return what a bag's provenance says of its run: a dict (missing entries None).

    ``model``, ``strategy`` (a label: ``c_min``/``c_max`` for a passive run at a hard
    limit, ``passive c=...``, the mode, or ``curve <id>``), ``seed``, ``road``
    (``'iso D'``, ``'sweep'``), ``speed_kmh``, ``duration_s``, ``c_limits``.
    """
    custom = meta.get('custom_data') or {}

    def js(key):
        try:
            return json.loads(custom[key])
        except (KeyError, ValueError, TypeError):
            return None
    scn = js('damper_control.scenario') or {}
    law = js('damper_control.law') or {}
    limits = js('damper_control.c_limits')
    strategy = None
    mode = law.get('mode')
    if mode == 'passive':
        c = law.get('passive_c')
        if limits and c == limits[0]:
            strategy = 'c_min'
        elif limits and c == limits[1]:
            strategy = 'c_max'
        else:
            strategy = f'passive c={c:g}' if isinstance(c, (int, float)) else 'passive'
    elif mode == 'curve' and law.get('curve_set_id'):
        # a curve set, scheduled: its name and cells, not a single curve's id
        strategy = (f'curve set {law["curve_set_id"]} ({law.get("curve_set_grades", "?")} x '
                    f'{law.get("curve_set_speeds_kmh", "?")} km/h, {law.get("schedule")})')
    elif mode == 'curve':
        strategy = f'curve {law.get("curve_id", "?")}'
    elif mode:
        strategy = mode
    road = scn.get('road')
    if scn.get('route'):  # a drive over changing roads: its route, not its first segment
        road = f'route {os.path.basename(str(scn["route"]))}'
    elif road == 'iso':
        road = f'iso {scn.get("road_grade")}'
    return {'model': custom.get('damper_control.model'), 'strategy': strategy,
            'seed': scn.get('seed'), 'road': road, 'speed_kmh': scn.get('speed_kmh'),
            'duration_s': scn.get('duration'), 'c_limits': limits}


# Context fields two runs must share to be compared (the seed is what a paired set varies).
SCENARIO_FIELDS = ('model', 'road', 'speed_kmh', 'duration_s')


def comparable(a, b):
    """Why two runs (``(context, metrics)``) cannot be compared: a list of reasons (text).

    A different comfort metric or model is a reason; so is another road, speed or
    duration (a different scenario). Unknown (None) fields are no reason.
    """
    (ca, ma), (cb, mb) = a, b
    out = []
    if metric_name(ma) != metric_name(mb):
        out.append(f'metric: {metric_name(ma)} vs {metric_name(mb)}')
    if ma.get('discard_s') != mb.get('discard_s'):
        out.append(f'start-up left out: {ma.get("discard_s")} s vs {mb.get("discard_s")} s')
    for key in SCENARIO_FIELDS:
        if ca.get(key) is not None and cb.get(key) is not None and ca[key] != cb[key]:
            out.append(f'{key}: {ca[key]} vs {cb[key]}')
    return out


def completeness(meta, read_stats, series):
    """Whether a bag holds all it says it does: ``-> (complete, warnings)``.

    ``meta``: its metadata (from metadata.yaml, or rebuilt by a scan); ``read_stats``: the
    reader's per-file :class:`~damper_control.bag.ReadStats`; ``series``: its decoded
    series. Incomplete: a file cut short, or fewer ride_height messages or a shorter span
    than metadata.yaml records.
    """
    warn = []
    for s in read_stats or ():
        if not s.complete:
            warn.append(f'{s.path} is cut short at byte {s.truncated_at} of {s.file_size}')
    expected = None
    for entry in meta.get('topics_with_message_count') or ():
        if entry.get('topic_metadata', {}).get('name') == '/suspension/ride_height':
            expected = entry.get('message_count')
    n = int(np.asarray(series.get('t', ())).size)
    if isinstance(expected, int) and n < expected:
        warn.append(f'{n} of the {expected} ride_height samples metadata.yaml records '
                    f'({100.0 * n / expected:.1f} %)')
    return not warn, warn


def paired_change(values, refs, level=0.95):
    """Mean relative change (%) of paired runs with its ``level`` t-interval.

    ``values``, ``refs``: ``(n,)`` the metric of each seed's run and of the reference on
    the same seed. The change of seed i is ``100 (v_i - r_i) / r_i``; the interval is
    Student's t over the n changes, ``mean +- t_{(1+level)/2, n-1} s / sqrt(n)``. Returns
    ``(mean, lo, hi, n)``; lo = hi = NaN for one pair (no spread to judge by).
    """
    v = np.asarray(values, dtype=np.float64)
    r = np.asarray(refs, dtype=np.float64)
    if v.shape != r.shape or v.ndim != 1 or v.size == 0:
        raise ValueError(f'paired_change: need two equal (n,) arrays, got {v.shape}, {r.shape}')
    d = 100.0 * (v - r) / r
    n = d.size
    mean = float(np.mean(d))
    if n < 2:
        return mean, math.nan, math.nan, n
    half = float(stats.t.ppf(0.5 + level / 2.0, n - 1) * np.std(d, ddof=1) / math.sqrt(n))
    return mean, mean - half, mean + half, n


def format_change(mean, lo, hi, digits=1, unit=' %'):
    """Text of a paired change: ``'-0.5 % [-0.8, -0.2]'``; one pair has no interval.

    The one form every tool prints (:func:`paired_change`'s ``(mean, lo, hi)``): with a
    single seed the interval is ``[1 seed: no interval]``, never ``[+nan, +nan]``.
    """
    if math.isnan(lo) or math.isnan(hi):
        return f'{mean:+.{digits}f}{unit} [1 seed: no interval]'
    return f'{mean:+.{digits}f}{unit} [{lo:+.{digits}f}, {hi:+.{digits}f}]'


class AnalysisError(ValueError):
    """A bag that cannot be analysed as asked: the message says why."""


def topic_missing(path, reader, topic):
    """Return the one line for a bag without ``topic`` messages, naming the topics it has.

    A topic the bag declares without a message is marked ``(no messages)``.
    """
    counts = reader.message_counts()
    have = [t if counts.get(t, 1) else f'{t} (no messages)' for t in sorted(reader.topics)]
    return f'{path}: the bag has no {topic} messages (it has: {", ".join(have) or "none"})'


def require_series(path, reader, series):
    """Raise :class:`AnalysisError` (:func:`topic_missing`) without ride height or body accel.

    Every metric and figure needs both (``series``: :func:`damper_control.bag.read_series`).
    """
    for topic, key in ((TOPIC_BODY_ACCEL, 'accel_t'), (TOPIC_RIDE_HEIGHT, 't')):
        if series[key].size == 0:
            raise AnalysisError(topic_missing(path, reader, topic))


def bag_metrics(path, discard_s=None) -> tuple[dict, dict]:
    """Metrics of one bag, with its run's context and completeness: ``-> (context, metrics)``.

    ``discard_s`` None: the comfort convention of the bag's model and duration
    (:func:`damper_control.core.metrics.comfort_discard_s`), as every tool scores a run.
    Uses the command limits stored in the bag's metadata. A missing topic the metrics need
    is an :class:`AnalysisError` naming it and listing the topics the bag has.
    """
    with warnings.catch_warnings(record=True) as opened:
        warnings.simplefilter('always', BagRecoveryWarning)
        reader = BagReader(path)
    meta = reader.metadata
    custom = meta.get('custom_data') or {}
    limits = None
    if 'damper_control.c_limits' in custom:
        limits = tuple(json.loads(custom['damper_control.c_limits']))
    with warnings.catch_warnings(record=True):
        warnings.simplefilter('always', BagRecoveryWarning)
        series = read_series(reader)
    require_series(path, reader, series)
    if discard_s is None:
        t = np.asarray(series['t'], dtype=np.float64)
        # the run's length as run_scenario states it: n samples of one step each
        span = t.size * float(np.median(np.diff(t))) if t.size > 1 else 0.0
        discard_s = metrics.comfort_discard_s(run_context(meta).get('model'), span)
    m = series_metrics(series, discard_s, limits)
    tyre = read_joint_topic(reader, TOPIC_TYRE_LOAD)
    if tyre is not None:
        m['tyre_load_rms'] = tyre_load_rms(tyre)
    reports, bad = read_diagnostics(reader)
    m['failsafe'] = failsafe_time(reports, 1.0 / sample_rate(series['t']))
    complete, notes = completeness(meta, reader.stats, series)
    if bad:
        notes.append(f'{bad} {TOPIC_DIAGNOSTICS} messages do not decode (left out)')
    m['complete'] = complete
    damaged = [str(w.message) for w in opened if issubclass(w.category, BagRecoveryWarning)]
    m['complete'] = complete and not damaged
    m['warnings'] = damaged + notes
    route = json.loads(custom.get('damper_control.scenario', '{}')).get('route')
    if route:
        # A route bag: metrics per segment, from the route file the run named.
        from sim_plant.road import load_route
        m['segments'] = segment_metrics(series, load_route(route), discard_s)
    if 'duration' in meta and isinstance(meta['duration'], dict):
        m['recorded_duration_s'] = meta['duration'].get('nanoseconds', 0) / 1e9
    return run_context(meta), m


def compare_groups(rows, refs=None):
    """Group runs and compute Table 7/8 changes: ``-> (groups, references, problems)``.

    ``rows``: ``[(label, context, metrics)]``. Runs with the same strategy form a group
    (one run per seed). References: the ``refs`` rows when given (grouped the same way),
    else the groups named c_min and c_max. Each group gets, per reference, the paired
    change of the comfort value and of the jerk over the seeds both have
    (:func:`paired_change`). Runs that cannot be compared with the first
    (another metric or scenario) are ``problems`` (text), never silently mixed.
    """
    problems = []
    base = rows[0]
    kept = []
    for row in list(rows) + list(refs or ()):
        why = comparable((base[1], base[2]), (row[1], row[2]))
        if why:
            problems.append(f'{row[0]}: ' + '; '.join(why))
        else:
            kept.append(row)
    ref_labels = {r[0] for r in refs or ()}

    def group(items):
        out: dict[str, dict[object, tuple[str, dict]]] = {}  # {key: {seed: (label, metrics)}}
        for label, ctx, m in items:
            key = ctx.get('strategy') or label
            out.setdefault(key, {})
            seed = ctx.get('seed')
            if seed in out[key]:
                problems.append(f'{label}: a second {key} run on seed {seed} (ignored)')
                continue
            out[key][seed] = (label, m)
        return out
    groups = group([r for r in kept if r[0] not in ref_labels])
    if refs:
        references = group([r for r in kept if r[0] in ref_labels])
    else:
        references = {k: groups[k] for k in ('c_min', 'c_max') if k in groups}
    table = []
    for name, runs in groups.items():
        seeds = sorted(runs, key=str)
        entry = {'strategy': name, 'seeds': seeds, 'n': len(seeds),
                 'comfort': float(sum(runs[s][1]['weighted_rms'] for s in seeds) / len(seeds)),
                 'jerk_p2p': float(sum(runs[s][1]['jerk_p2p'] for s in seeds) / len(seeds)),
                 'complete': all(runs[s][1].get('complete', True) for s in seeds),
                 'changes': {}}
        for ref_name, ref_runs in references.items():
            if ref_name == name:
                continue
            common = [s for s in seeds if s in ref_runs]
            if not common:
                entry['changes'][ref_name] = None
                continue
            ch = {}
            for key in ('weighted_rms', 'jerk_p2p'):
                mean, lo, hi, n = paired_change(
                    [runs[s][1][key] for s in common], [ref_runs[s][1][key] for s in common])
                ch[key] = {'mean_pct': mean, 'ci95_pct': [lo, hi], 'n': n}
            entry['changes'][ref_name] = ch
        table.append(entry)
    return table, list(references), problems


def segment_metrics(series, route, discard_s=0.0):
    """Metrics per segment of a route run: ``-> [dict]``, one per segment in order.

    Each: ``grade``, ``speed_kmh``, ``t_start``/``t_end`` (s), ``wk_rms`` (Wk-weighted RMS of
    the heave acceleration, filtered over the whole run and cut to the segment: no filter
    start-up inside a segment), ``travel_rms`` (the largest deflection RMS over the dampers,
    m) and ``samples``. The first ``discard_s`` of the run are left out of every segment.
    """
    t = np.asarray(series['accel_t'], dtype=np.float64)
    fs = sample_rate(t)
    t_rel = t - t[0]
    heave = metrics.weight(np.asarray(series['accel_linear'], dtype=np.float64)[:, 2], fs,
                           'Wk')
    pos = np.asarray(series.get('position', np.empty((0, 0))), dtype=np.float64)
    out = []
    for seg, t0 in zip(route.segments, route.starts()):
        t1 = t0 + seg.duration_s
        sel = (t_rel >= max(t0, discard_s) - 0.5 / fs) & (t_rel < t1 - 0.5 / fs)
        row = {'grade': seg.grade, 'speed_kmh': seg.speed_kmh, 't_start': float(t0),
               't_end': float(t1), 'samples': int(np.sum(sel))}
        if row['samples']:
            row['wk_rms'] = float(metrics.rms(heave[sel]))
            if pos.size:
                row['travel_rms'] = float(np.max(metrics.rms(pos[sel].T)))
        out.append(row)
    return out
