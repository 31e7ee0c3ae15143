"""Metrics of a recorded run, from the arrays of :func:`damper_control.bag.read_series`.

No I/O here: the CLI reads the bag, this module turns its series into numbers.
"""

import numpy as np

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


def series_metrics(series, discard_s=0.0, c_limits=None):
    """Metrics dict of one run.

    ``weighted_rms`` is the ISO 2631-1 overall vibration total value of the body: Wk on
    heave, and where the model has roll/pitch, We on them with k = 0.63 and 0.4 (seat
    factors); for the quarter car this is Wk on linear.z. Also ``wk_rms`` (heave only),
    ``rms``, ``vdv``, ``jerk_p2p``, ``duration_s``, ``samples``, ``travel_rms`` (deflection
    per damper, m), and the command's ``cmd_total_variation_rate`` (N s/m per s) and
    ``cmd_switching_rate`` (1/s, needs ``c_limits = (c_min, c_max)``).
    """
    t = np.asarray(series['accel_t'], dtype=np.float64)
    fs = sample_rate(t)
    lin = np.asarray(series['accel_linear'], dtype=np.float64)
    ang = np.asarray(series['accel_angular'], dtype=np.float64)
    out = dict(metrics.summarize(lin[:, 2], fs, discard_s))
    out['wk_rms'] = out['weighted_rms']
    if np.any(ang[:, :2] != 0.0):
        vtv, _, roll, pitch = metrics.body_vtv(lin[:, 2], ang[:, 0], ang[:, 1], fs, discard_s)
        out['we_roll_rms'] = float(roll)
        out['we_pitch_rms'] = float(pitch)
        out['weighted_rms'] = float(vtv)
    out['duration_s'] = float(t[-1] - t[0] + 1.0 / fs)
    out['samples'] = int(t.size)
    # A bag with holes (a lossy recording) makes jerk and PSDs meaningless: say so.
    steps = np.rint(np.diff(t) * fs)
    out['samples_missing'] = int(np.sum(np.maximum(steps - 1, 0)))
    names = list(series.get('names', ()))
    pos = np.asarray(series.get('position', np.empty((0, 0))), dtype=np.float64)
    if pos.size:
        out['travel_rms'] = {n: float(v) for n, v in zip(names, metrics.rms(pos.T))}
    cmd = np.asarray(series.get('command', np.empty((0, 0))), dtype=np.float64)
    if cmd.size:
        out['command_samples'] = int(cmd.shape[0])
        out['cmd_total_variation_rate'] = float(np.mean(metrics.total_variation_rate(
            cmd.T, fs)))
        if c_limits is not None:
            out['cmd_switching_rate'] = float(np.mean(metrics.switching_rate(
                cmd.T, fs, *c_limits)))
    return out


def relative_change(value, reference):
    """Signed relative change in percent, as the paper's Table 8 prints it."""
    return 100.0 * (value - reference) / reference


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
