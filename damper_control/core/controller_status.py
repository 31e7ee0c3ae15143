"""The controller's diagnostics, built from its guard and road schedule (ROS-free).

controller_node publishes what these functions return on ``/diagnostics`` (one
``DiagnosticStatus`` per entry of :func:`statuses`); a replay or a test reads the same
values without rclpy. Levels are named as diagnostic_msgs names them (:data:`LEVELS`).

- :func:`status_values`: the key/values (str -> str) of the node's status: the law, the
  counters, the failsafe, the valve, the road schedule, faults per cause, stages per damper,
  the watchdog's delay and the callback latencies;
- :func:`statuses`: the node's status and one per damper, each
  ``(name suffix, level, message, values)``; the node's level is ERROR while a damper is in
  failsafe, WARN with substitutes or new faults since the last report, OK, STALE when not
  active; a damper's OK (ok), WARN (substitute), ERROR (failsafe, latched), STALE (no valid
  sample yet or not active);
- :func:`latency_percentiles`: p50/p90/p99/max (us) of a ring of callback latencies (ns).
"""

import numpy as np

LEVELS = ('OK', 'WARN', 'ERROR', 'STALE')  # diagnostic_msgs/DiagnosticStatus, by name
_STAGE_LEVEL = {'ok': 'OK', 'substitute': 'WARN', 'failsafe': 'ERROR', 'latched': 'ERROR',
                'stale': 'STALE'}


def latency_percentiles(ring, n_total, last):
    """Percentiles (us) of the latest latencies of a ring: ``(size,) int ns -> dict``.

    ``ring`` holds the latency of sample ``i`` at ``i % size`` (size a power of two),
    ``n_total`` samples were written; the last ``min(n_total, size, last)`` count. Returns
    ``{'p50', 'p90', 'p99', 'max'}`` (floats, us), or ``{}`` without samples.
    """
    size = ring.shape[0]
    n = min(n_total, size, last)
    if n == 0:
        return {}
    end = n_total & (size - 1)
    lat = ring[np.arange(end - n, end) & (size - 1)] * 1e-3
    p50, p90, p99 = np.percentile(lat, [50, 90, 99])
    return {'p50': float(p50), 'p90': float(p90), 'p99': float(p99), 'max': float(lat.max())}


def status_values(guard, road=None, placeholder_id=None, timeout_late_ns=None,
                  latency=None, latency_samples=0):
    """Return the status key/values (str -> str) of a configured controller.

    ``guard``: the :class:`~damper_control.core.guard.SampleGuard`; ``road``: the road
    schedule (:class:`~damper_control.core.road_schedule.GuardSchedule`) or None;
    ``placeholder_id``: the identity of a shipped placeholder curve (None: none);
    ``timeout_late_ns``: the last timeout's failsafe after the timeout (None: none yet);
    ``latency``: :func:`latency_percentiles` of ``latency_samples`` samples (None: not
    reported).
    """
    g = guard
    law = g.law
    reason = g.failsafe_reason()
    out = {
        'mode': law.mode, 'law': law.identity,
        'curve_id': f'{law.curve.form}:{law.curve.identity}',
        'dampers': ','.join(law.dampers), 'samples_handled': str(g.handled),
        'samples_rejected': str(g.rejected),
        'failsafe': 'true' if reason else 'false',
        'failsafe_reason': reason, 'failsafe_commands': str(g.failsafe_sent),
        'failsafe_entries': str(g.failsafe_entries), 'latches': str(g.latches),
        'failsafe_dampers': ','.join(g.in_failsafe()),
        'failsafe_c': str(g.config.failsafe_c), 'last_fault': g.last_fault,
        'body_stale': str(g.body_stale), 'velocity_estimated': str(g.estimated),
        'curve_placeholder': 'true' if law.curve.identity == placeholder_id else 'false'}
    if g.valve is not None:
        out.update({'damper_map': g.valve.map.name,
                    'failsafe_current': str(g.valve.failsafe_current)})
    if road is not None:
        out.update(road.status())
    for cause, n in g.faults.items():
        out[f'fault.{cause}'] = str(n)
    for i, (name, stage) in enumerate(g.damper_stages()):
        out[f'stage.{name}'] = stage
        if g.failsafe_samples[i]:
            out[f'failsafe_samples.{name}'] = str(int(g.failsafe_samples[i]))
        if g.substituted[i]:
            out[f'substituted.{name}'] = str(int(g.substituted[i]))
    if timeout_late_ns is not None:
        out['watchdog_late_us'] = f'{timeout_late_ns * 1e-3:.1f}'
    if latency is not None:
        out['latency_samples'] = str(latency_samples)
        for k, v in latency.items():
            out[f'callback_latency_{k}_us'] = f'{v:.1f}'
    return out


def statuses(guard, values, state_label, faults_reported):
    """Return the statuses of one report and the fault count it reported.

    ``-> ([(name suffix, level, message, values)], faults_reported)``: first the node's
    (suffix ``damper control``, values = ``values``, the node's :func:`status_values` and
    its own keys), then one per damper (suffix ``damper <name>``). ``guard`` may be None
    (not configured); ``faults_reported``: the fault count of the previous report (a WARN
    names the faults since then).
    """
    g = guard
    active = state_label == 'active'
    if g is None or not active:
        level, message = 'STALE', f'{state_label}: not commanding'
        if g is not None and values.get('failsafe') == 'true':
            message += f' ({values["failsafe_reason"]})'
    else:
        n_faults = sum(g.faults.values())
        stages = g.damper_stages()
        if values['failsafe'] == 'true':
            level, message = 'ERROR', f'failsafe: {values["failsafe_reason"]}'
        elif n_faults != faults_reported or any(s == 'substitute' for _, s in stages):
            level = 'WARN'
            message = (f'{n_faults - faults_reported} input faults since the last report; '
                       f'last: {g.last_fault}')
        else:
            level, message = 'OK', f'{g.law.mode}: {g.handled} samples'
        faults_reported = n_faults
    out = [('damper control', level, message, values)]
    if g is not None:
        for i, (name, stage) in enumerate(g.damper_stages()):
            if active:
                stage_level, text = _STAGE_LEVEL[stage], stage
            else:
                stage_level, text = 'STALE', f'{stage} (not active)'
            out.append((f'damper {name}', stage_level, text, {
                'stage': stage, 'failsafe_entries': str(int(g.entries[i])),
                'failsafe_samples': str(int(g.failsafe_samples[i])),
                'substituted': str(int(g.substituted[i]))}))
    return out, faults_reported


def reset_message(freed, config):
    """Return ``~/reset_failsafe``'s answer for the dampers ``freed`` (names) of a guard."""
    if not freed:
        return 'no damper was latched'
    return (f'unlatched {", ".join(freed)}: failsafe until {config.recovery_samples} valid '
            'samples')
