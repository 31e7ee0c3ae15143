"""Soak and load: controller_node for minutes at 1 kHz, four dampers, with a sensor dropout.

A controller_node process (curve mode, dampers fl/fr/rl/rr, default parameters: sensor QoS,
sensor_timeout 20 ms, watchdog_period 5 ms, recovery_samples 10, failsafe_c 1250 N s/m) and a
recorder_node process (ride_height, damping_cmd, diagnostics into a temporary bag) on a
fresh ROS_DOMAIN_ID; this process sends ride_height on the wall clock at ``--rate`` Hz for
``--minutes`` (default 10) and receives every command. Clean input throughout, except once
(at ``--fault-at`` s, default the middle): the stream stops for ``--gap`` s (100 ms), then
resumes.

Printed as a table, per minute: samples sent, dropped (no answer), failsafe answers outside
the dropout, round trip p50/p99 (publish here -> command here), callback p99 (the node's own
receive-to-publish, median of its 1 Hz reports), resident memory of both processes. Then
the checks: no crash, RSS growth < 10 MB (minute 1 -> end), p99 within 20 % of minute 1's,
zero failsafe entries on clean input (the node's failsafe_entries counts the dropout only),
and the dropout: the first failsafe command within sensor_timeout + one watchdog period of
the last sample, watchdog commands during the gap, and the hysteresis (recovery_samples
answers still failsafe, then control) when the stream resumes.

Under load (issue 13): ``--load N`` (default 2) CPU-bound processes of normal priority run
beside it, and this process (the sender, standing in for a sensor driver that a vehicle
runs at real-time priority) runs at SCHED_FIFO ``--sender-priority`` (default 60) where the
OS allows it, so that the figures are the node's. The soak runs twice in one call: the
controller without real-time options, then with ``rt_priority`` (``--rt-priority``,
default 50), ``rt_mlockall`` and ``rt_cpus`` (``--rt-cpus``, default none); ``--runs plain``
or ``--runs rt`` runs one. A closing table puts the two runs side by side: dropped samples,
failsafe entries on clean input, round trip p50/p99/max, the time to detect the dropout.

``--handler-cost N`` instead times the sample handler in this process (a node whose
publisher keeps the bytes; no DDS): N clean four-damper samples through ``_on_ride``, per-call
p50/p99/mean; ``--root DIR`` imports damper_control from another checkout (before/after).

Usage: ``python bench/bench_soak.py [--minutes 10] [--load 2] [--sender-priority 60]
[--runs both|plain|rt] [--fault-at S] [--no-recorder]`` (``make soak``: 10 minutes,
``make soak-short``: 2 minutes, both runs),
``python bench/bench_soak.py --handler-cost 50000 [--root DIR] [--modes curve,sh_add,...]``.

``--watchdog N [--before DIR]`` times N short dropouts (30 ms, every 0.4 s) instead, with
the real-time options under the same load: when the node sent its first failsafe and when
it arrived here, after this process sent the last sample, and the node's own lateness
after its timeout (``watchdog_late_us``); ``--before`` runs another checkout first in the
same call (``git archive main | tar -x -C DIR``): before/after side by side.
"""

import argparse
import json
import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

DAMPERS = ('fl', 'fr', 'rl', 'rr')


def _rss_mb(pid):
    try:
        for line in Path(f'/proc/{pid}/status').read_text().splitlines():
            if line.startswith('VmRSS:'):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float('nan')


def _cpu_seconds(pid):
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


# ------------------------------------------------------------------- handler cost

class _KeepPublisher:
    def __init__(self):
        self.n = 0

    def publish(self, data):
        self.n += 1


def handler_cost(n, kind='clean', mode='curve'):
    """Time n samples through ControllerNode._on_ride in-process -> dict of us.

    ``kind``: 'clean' (the fixed layout), 'nan' (fr's velocity NaN in every sample),
    'reordered' (names in another order: the general decoder). ``mode``: the law; a body
    mode gets its body_motion message through ``_on_body`` first (timed apart: the law
    runs in the ride-height handler, once both are there).
    """
    import rclpy
    from rclpy.parameter import Parameter

    from damper_control.ros import controller_node as cn
    from damper_control.ros import msgs as ros_msgs
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    from damper_control.core.laws import NEEDS_BODY
    node = cn.ControllerNode(context=ctx, parameter_overrides=[
        Parameter('dampers', value=list(DAMPERS)), Parameter('mode', value=mode)])
    node._cmd_pub = _KeepPublisher()
    lay = ros_msgs.JointLayout(DAMPERS)
    rng = np.random.default_rng(0)
    v = rng.uniform(-0.4, 0.4, (n, len(DAMPERS)))
    if kind == 'nan':
        v[:, 1] = np.nan
    if kind == 'reordered':
        lay = ros_msgs.JointLayout(DAMPERS[::-1])
    p = rng.uniform(-0.02, 0.02, (n, len(DAMPERS))) if NEEDS_BODY[mode] else np.zeros_like(v)
    msgs = [lay.encode((k + 1) * 1_000_000, p[k].tolist(), v[k].tolist()) for k in range(n)]
    bodies = [None] * n
    if NEEDS_BODY[mode]:
        motion = ros_msgs.JointLayout(ros_msgs.body_motion_names(DAMPERS), 0, -1, -1)
        bv = rng.uniform(-0.3, 0.3, (n, 2 * len(DAMPERS)))
        ba = rng.uniform(-5.0, 5.0, (n, 2 * len(DAMPERS)))
        bodies = [motion.encode((k + 1) * 1_000_000, (), bv[k].tolist(), ba[k].tolist())
                  for k in range(n)]
    lat = np.empty(n, dtype=np.int64)
    lat_body = np.zeros(n, dtype=np.int64)
    on_body = node._on_body
    clock = time.perf_counter_ns
    handle = node._on_ride
    import gc
    gc.collect()
    gc.freeze()
    for k, data in enumerate(msgs):
        if bodies[k] is not None:
            t0 = clock()
            on_body(bodies[k])
            lat_body[k] = clock() - t0
        t0 = clock()
        handle(data)
        lat[k] = clock() - t0
    assert node._cmd_pub.n == n, (node._cmd_pub.n, n)
    node.destroy_node()
    rclpy.shutdown(context=ctx)
    us = lat * 1e-3
    return {'samples': n, 'p50 us': float(np.percentile(us, 50)),
            'p99 us': float(np.percentile(us, 99)), 'mean us': float(us.mean()),
            'body p50 us': float(np.percentile(lat_body * 1e-3, 50)),
            'source': str(Path(cn.__file__).resolve().parents[1])}


def _sender(node, on_cmd, on_diag, readers):
    """Subscribe the sender to commands and diagnostics, publish ride_height; match.

    Returns ``(publisher, executor)`` once ``readers`` readers of ride_height and a writer
    of damping_cmd are matched (bounded).
    """
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState

    from damper_control.ros import msgs as ros_msgs
    node.create_subscription(JointState, ros_msgs.TOPIC_DAMPING_CMD, on_cmd,
                             ros_msgs.qos_profile('reliable', 1000), raw=True)
    node.create_subscription(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS, on_diag,
                             ros_msgs.qos_profile('reliable', 10))
    pub = node.create_publisher(JointState, ros_msgs.TOPIC_RIDE_HEIGHT,
                                ros_msgs.qos_profile('reliable'))
    ex = ros_msgs.make_executor('events')
    ex.add_node(node)
    end = time.monotonic() + 30
    while pub.get_subscription_count() < readers or node.count_publishers(
            ros_msgs.TOPIC_DAMPING_CMD) < 1:
        assert time.monotonic() < end, 'nodes did not match'
        ex.spin_once(timeout_sec=0.05)
    time.sleep(0.5)
    return pub, ex


# ------------------------------------------------------------------ watchdog timing

def watchdog_timing(n_gaps, roots, rt, rate=1000.0, gap=0.03, every=0.4):
    """Time n_gaps sensor dropouts per checkout: ``roots`` {label: dir} -> {label: dict}.

    One controller_node process per checkout (the real-time options ``rt``), this process
    sending at ``rate`` Hz with a ``gap`` s dropout every ``every`` s. Per dropout: when
    the node sent its first failsafe (the command's stamp: the node clock) after this
    process sent the last sample, as the node reports it late after the timeout
    (``watchdog_late_us``, where the checkout has it), and when it arrived here (ms).
    The checkouts run one after the other in the same call, under the same load.
    """
    from damper_control.ros import msgs as ros_msgs, transport as ros_transport
    import rclpy
    out = {}
    for label, root in roots.items():
        domain = ros_transport.pick_domain_id()
        env = ros_transport._env(domain)
        env['PYTHONPATH'] = str(root)
        os.environ['ROS_DOMAIN_ID'] = str(domain)
        cmd = [sys.executable, '-m', 'damper_control.ros.controller_node', '--ros-args',
               '--log-level', 'error', '-p', f'dampers:=[{",".join(DAMPERS)}]']
        for item in rt:
            cmd += ['-p', item]
        # cwd: ``python -m`` puts it first on sys.path, before PYTHONPATH.
        ctrl = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, env=env, cwd=root,
                                start_new_session=True, preexec_fn=_normal_priority)
        rclpy.init()
        node = rclpy.create_node('watchdog_sender', start_parameter_services=False)
        ex = None
        first = {}  # gap index -> (arrival time_ns, stamp)
        late = {}  # gap index -> watchdog_late_us of the diagnostics after its failsafe
        state = {'gap': -1}
        try:
            assert json.loads(ctrl.stdout.readline())['event'] == 'ready'
            cmd_layout = ros_msgs.JointLayout(DAMPERS, 0, 0, -1)

            def on_cmd(data):
                r = cmd_layout.unpack(data)
                if r is not None and r[0] % 1_000_000 and state['gap'] not in first:
                    first[state['gap']] = (time.time_ns(), r[0])

            def on_diag(msg):
                for st in msg.status:
                    for kv in st.values:
                        j = state['gap']
                        if kv.key == 'watchdog_late_us' and j in first and j not in late:
                            late[j] = float(kv.value)
            pub, ex = _sender(node, on_cmd, on_diag, 1)
            ride = ros_msgs.JointLayout(DAMPERS)
            pos, vel = [0.0] * len(DAMPERS), [0.1] * len(DAMPERS)
            per = int(round(every * rate))
            n_gap = int(round(gap * rate))
            wall_last = {}
            t0 = time.perf_counter()
            for k in range((n_gaps + 1) * per):
                j, i = divmod(k, per)
                if j >= 1 and i < n_gap:
                    continue  # dropout j - 1
                deadline = t0 + k / rate
                while (rem := deadline - time.perf_counter()) > 0:
                    ex.spin_once(timeout_sec=rem)
                if i == per - 1:
                    state['gap'] = j
                    wall_last[j] = time.time_ns()
                pub.publish(ride.encode((k + 1) * 1_000_000, pos, vel))
            end = time.monotonic() + 1.5
            while time.monotonic() < end:
                ex.spin_once(timeout_sec=0.05)
        finally:
            ros_msgs.shutdown_executor(ex)
            node.destroy_node()
            rclpy.shutdown()
            if ctrl.poll() is None:
                os.killpg(ctrl.pid, signal.SIGINT)
                try:
                    ctrl.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    os.killpg(ctrl.pid, signal.SIGKILL)
                    ctrl.wait()
        gaps = [j for j in range(n_gaps) if j in first and j in wall_last]
        sent = np.array([(first[j][1] - wall_last[j]) * 1e-6 for j in gaps])
        back = np.array([(first[j][0] - first[j][1]) * 1e-6 for j in gaps])
        out[label] = {'dropouts': len(gaps), 'node sent ms': sent, 'arrived ms': sent + back,
                      'late us': np.array([late[j] for j in gaps if j in late])}
    return out


def _print_watchdog(res, rt):
    print(f'watchdog timing: sensor_timeout 20 ms, controller options {list(rt) or "none"}, '
          f'load average {os.getloadavg()[0]:.2f} ({os.cpu_count()} cores)')
    print(f'{"":44s}' + ''.join(f'{label:>22s}' for label in res))
    for key, what in (('node sent ms', 'node sent its failsafe, ms after last send'),
                      ('arrived ms', 'failsafe arrived here, ms after last send'),
                      ('late us', 'node: after its timeout (watchdog_late_us)')):
        for q in (50, 99, 100):
            cells = ''
            for r in res.values():
                x = r[key]
                cells += f'{np.percentile(x, q):>22.2f}' if x.size else f'{"n/a":>22s}'
            name = 'max' if q == 100 else f'p{q}'
            print(f'{what + " " + name:44s}{cells}')
    print(f'{"dropouts":44s}' + ''.join(f'{r["dropouts"]:>22d}' for r in res.values()))


# ---------------------------------------------------------------------------- soak

def _normal_priority():
    """Children start at normal priority, whatever this (maybe SCHED_FIFO) process runs at."""
    try:
        os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
    except OSError:
        pass


def start_load(n):
    """Start n CPU-bound processes of normal priority; returns them."""
    return [subprocess.Popen([sys.executable, '-c', 'while True: pass'],
                             preexec_fn=_normal_priority, start_new_session=True)
            for _ in range(n)]


def soak(minutes, rate, fault_at, gap, record, executor, rt=()):  # noqa: C901 (one run, in order)
    from damper_control.ros import msgs as ros_msgs, transport as ros_transport
    from damper_control.core.curves import load_curve
    from sim_plant.scenario import default_curve_path
    curve = load_curve(default_curve_path('quarter_car'))[0]
    domain = ros_transport.pick_domain_id()
    env = ros_transport._env(domain)
    os.environ['ROS_DOMAIN_ID'] = str(domain)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    tmp = Path(tempfile.mkdtemp(prefix='bench_soak_'))
    procs = {}
    ctrl_cmd = [sys.executable, '-m', 'damper_control.ros.controller_node', '--executor', executor,
                '--ros-args', '--log-level', 'error', '-p', f'dampers:=[{",".join(DAMPERS)}]']
    for item in rt:
        ctrl_cmd += ['-p', item]
    procs['controller'] = subprocess.Popen(ctrl_cmd, stdout=subprocess.PIPE, text=True,
                                           env=env, start_new_session=True,
                                           preexec_fn=_normal_priority)
    if record:
        topics = ','.join((ros_msgs.TOPIC_RIDE_HEIGHT, ros_msgs.TOPIC_DAMPING_CMD,
                           ros_msgs.TOPIC_DIAGNOSTICS))
        procs['recorder'] = subprocess.Popen(
            [sys.executable, '-m', 'damper_control.ros.recorder_node', '--ros-args',
             '--log-level', 'error', '-p', f'bag:={tmp / "bag"}', '-p', f'topics:=[{topics}]',
             '-p', 'qos_depth:=10000'],
            stdout=subprocess.PIPE, text=True, env=env, start_new_session=True,
            preexec_fn=_normal_priority)
    import rclpy
    rclpy.init()
    node = rclpy.create_node('soak_sender', start_parameter_services=False)
    ex = None
    n_total = int(round(minutes * 60 * rate))
    period = 1.0 / rate
    fault_at = minutes * 30.0 if fault_at is None else fault_at
    k_gap0 = int(round(fault_at * rate))
    k_gap1 = k_gap0 + int(round(gap * rate))  # the first sample after the dropout
    sent = np.zeros(n_total, dtype=np.int64)
    got = np.zeros(n_total, dtype=np.int64)
    failsafe = np.zeros(n_total, dtype=bool)
    wall_last = 0  # time.time_ns() at the send of the last sample before the dropout
    watchdog_cmds = []  # arrival times (perf_counter_ns) of commands that answer no sample
    watchdog_stamps = []  # (arrival time.time_ns(), the command's stamp: the node's clock)
    diag = []  # (perf_counter_ns, values dict)
    rss = []  # (t, controller MB, recorder MB)
    fs_c = 1250.0
    try:
        for name, p in procs.items():
            line = p.stdout.readline()
            assert json.loads(line)['event'] == 'ready', (name, line)
        rng = np.random.default_rng(1)
        v = rng.uniform(-0.4, 0.4, (n_total, len(DAMPERS)))
        want = np.interp(v, curve.velocities, curve.coefficients)
        cmd_layout = ros_msgs.JointLayout(DAMPERS, 0, 0, -1)

        def on_cmd(data):
            t = time.perf_counter_ns()
            r = cmd_layout.unpack(data)
            if r is None:
                return
            stamp, eff = r
            k = stamp // 1_000_000 - 1
            if stamp % 1_000_000 == 0 and 0 <= k < n_total:
                if got[k] == 0:
                    got[k] = t
                    if np.any(np.abs(np.array(eff) - want[k]) > 1e-6):
                        failsafe[k] = all(e == fs_c for e in eff)
            else:
                watchdog_cmds.append(t)
                watchdog_stamps.append((time.time_ns(), stamp))

        def on_diag(msg):
            for st in msg.status:
                if st.name.endswith('damper control'):
                    diag.append((time.perf_counter_ns(), {kv.key: kv.value for kv in st.values}))
        pub, ex = _sender(node, on_cmd, on_diag, 2 if record else 1)
        ros_msgs.settle_heap()
        ride = ros_msgs.JointLayout(DAMPERS)
        pos = [0.0] * len(DAMPERS)
        cpu0 = _cpu_seconds(procs['controller'].pid)
        t0 = time.perf_counter()
        next_rss = t0
        print(f'soak: {minutes:g} min at {rate:g} Hz, dropout of {gap * 1e3:g} ms at '
              f'{fault_at:g} s, domain {domain}, recorder {"on" if record else "off"}, '
              f'controller options {list(rt) or "none"}', flush=True)
        for k in range(n_total):
            if k_gap0 <= k < k_gap1:
                continue  # the dropout
            deadline = t0 + k * period
            while True:
                now = time.perf_counter()
                if now >= next_rss:
                    rss.append((now - t0, _rss_mb(procs['controller'].pid),
                                _rss_mb(procs['recorder'].pid) if record else float('nan')))
                    next_rss += 10.0
                rem = deadline - now
                if rem <= 0:
                    break
                ex.spin_once(timeout_sec=rem)
            sent[k] = time.perf_counter_ns()
            if k == k_gap0 - 1:
                wall_last = time.time_ns()  # the node clock's time of the last sample
            pub.publish(ride.encode((k + 1) * 1_000_000, pos, v[k].tolist()))
            if k % int(60 * rate) == 0 and k:
                print(f'  minute {k // int(60 * rate)} done', flush=True)
        wall = time.perf_counter() - t0
        cpu = _cpu_seconds(procs['controller'].pid) - cpu0
        end = time.monotonic() + 1.5
        while time.monotonic() < end:
            ex.spin_once(timeout_sec=0.05)
        rss.append((time.perf_counter() - t0, _rss_mb(procs['controller'].pid),
                    _rss_mb(procs['recorder'].pid) if record else float('nan')))
        alive = {name: p.poll() is None for name, p in procs.items()}
        codes = {}
        for name, p in procs.items():
            p.send_signal(signal.SIGINT)
        for name, p in procs.items():
            try:
                codes[name] = p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                codes[name] = 'did not stop'
        done = {}
        for name, p in procs.items():
            for line in p.stdout:
                if line.startswith('{'):
                    ev = json.loads(line)
                    if ev.get('event') == 'done':
                        done[name] = ev
        return _report(locals())
    finally:
        ros_msgs.shutdown_executor(ex)
        node.destroy_node()
        rclpy.shutdown()
        for p in procs.values():
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()
        shutil.rmtree(tmp, ignore_errors=True)


def _report(c):
    rate, n_total, sent, got, failsafe = c['rate'], c['n_total'], c['sent'], c['got'], \
        c['failsafe']
    k_gap0, k_gap1 = c['k_gap0'], c['k_gap1']
    per_min = int(60 * rate)
    n_min = max(1, int(np.ceil(n_total / per_min)))
    in_fault = np.zeros(n_total, dtype=bool)
    lo, hi = max(0, k_gap0 - int(rate)), min(n_total, k_gap1 + int(rate))
    in_fault[lo:hi] = True  # latency stats leave out 1 s either side of the dropout
    skipped = np.zeros(n_total, dtype=bool)
    skipped[k_gap0:k_gap1] = True
    t_start = sent[sent > 0].min()
    diag = c['diag']
    rows = []
    for i in range(n_min):
        sl = slice(i * per_min, min((i + 1) * per_min, n_total))
        s, g = sent[sl], got[sl]
        live = ~skipped[sl]
        ok = (g > 0) & live & ~in_fault[sl]
        rtt = (g[ok] - s[ok]) * 1e-3
        t_a, t_b = t_start + i * 60e9, t_start + (i + 1) * 60e9
        cb = [float(d['callback_latency_p99_us']) for t, d in diag
              if t_a <= t < t_b and 'callback_latency_p99_us' in d]
        rss_in = [r for r in c['rss'] if i * 60 <= r[0] < (i + 1) * 60] or c['rss'][-1:]
        rows.append({
            'minute': i + 1, 'sent': int(live.sum()),
            'dropped': int(((g == 0) & live).sum()),
            'failsafe answers': int((failsafe[sl] & ~in_fault[sl]).sum()),
            'rtt p50 us': float(np.percentile(rtt, 50)) if rtt.size else float('nan'),
            'rtt p99 us': float(np.percentile(rtt, 99)) if rtt.size else float('nan'),
            'callback p99 us': float(np.median(cb)) if cb else float('nan'),
            'ctrl RSS MB': rss_in[-1][1], 'rec RSS MB': rss_in[-1][2]})
    keys = list(rows[0])
    print()
    print(f'soak, {len(DAMPERS)} dampers at {rate:g} Hz for {c["minutes"]:g} min '
          f'(load average {os.getloadavg()[0]:.2f} at the end, {os.cpu_count()} cores)')
    print(''.join(f'{k:>18s}' for k in keys))
    for r in rows:
        print(''.join(f'{r[k]:>18.1f}' if isinstance(r[k], float) else f'{r[k]:>18d}'
                      for k in keys))
    # Dropout.
    t_last = sent[k_gap0 - 1]
    wd = np.array([t for t in c['watchdog_cmds'] if t > t_last], dtype=np.int64)
    wd_gap = wd[wd < sent[k_gap1]] if k_gap1 < n_total else wd
    first_fs = (wd_gap[0] - t_last) * 1e-6 if wd_gap.size else float('nan')
    after = failsafe[k_gap1:k_gap1 + 50]
    held = int(np.argmin(after)) if not after.all() else after.size
    # The node's counters as of the end of the stream (its end is a sensor timeout too).
    before_end = [d for t, d in diag if t < sent[n_total - 1]]
    last = before_end[-1] if before_end else {}
    first_rss = rows[0]['ctrl RSS MB'], rows[0]['rec RSS MB']
    end_rss = c['rss'][-1][1], c['rss'][-1][2]
    p99_0 = rows[0]['rtt p99 us']
    worst = max(r['rtt p99 us'] for r in rows)
    clean_fs = sum(r['failsafe answers'] for r in rows)
    cb_p99 = ', '.join(f'{r["callback p99 us"]:.0f}' for r in rows)
    print()
    print(f'no crash: controller {"alive" if c["alive"]["controller"] else "DIED"}, '
          f'recorder {"alive" if c["alive"].get("recorder", True) else "DIED"}; exit codes '
          f'{c["codes"]}')
    print(f'RSS growth minute 1 -> end: controller {end_rss[0] - first_rss[0]:+.1f} MB, '
          f'recorder {end_rss[1] - first_rss[1]:+.1f} MB (limit < 10 MB); from the start: '
          f'controller {end_rss[0] - c["rss"][0][1]:+.1f} MB')
    print(f'round trip p99: minute 1 {p99_0:.0f} us, worst minute {worst:.0f} us '
          f'({100 * (worst / p99_0 - 1):+.0f} %, limit +20 %); callback p99 per minute '
          f'{cb_p99} us')
    print(f'failsafe on clean input: {clean_fs} answers; node failsafe_entries before the '
          f'end of the stream {last.get("failsafe_entries", "?")} (1 = the dropout), '
          f'samples_rejected '
          f'{last.get("samples_rejected", "?")}; dropped outside the dropout '
          f'{sum(r["dropped"] for r in rows)}')
    print(f'dropout {1e3 * c["gap"]:g} ms: first failsafe command {first_fs:.1f} ms after the '
          f'last sample (limit sensor_timeout + one sample period = 21 ms), {wd_gap.size} '
          f'watchdog commands in the gap; after it {held} answers still failsafe '
          f'(recovery_samples = 10), then control')
    print(f'watchdog commands in the gap, ms after the last sample: '
          f'{np.round((wd_gap - t_last) * 1e-6, 1).tolist()}')
    ws = np.array(c['watchdog_stamps'][:len(wd_gap) + 0], dtype=np.int64)
    node_side = float('nan')
    if wd_gap.size and ws.size:
        sel = [i for i, t in enumerate(c['watchdog_cmds']) if t in set(wd_gap.tolist())]
        ws = np.array([c['watchdog_stamps'][i] for i in sel], dtype=np.int64)
        print(f'  of which delivery (arrival here - the node clock stamp), ms: '
              f'{np.round((ws[:, 0] - ws[:, 1]) * 1e-6, 2).tolist()}')
        # Where the detection time goes: the stamp of the first watchdog command is the
        # node's clock when it sent it (the same system clock as this process's time_ns).
        node_side = (ws[0, 1] - c['wall_last']) * 1e-6
        print(f'  first failsafe: the node sent it {node_side:.2f} ms after this process '
              f'sent the last sample (transit of the sample + sensor_timeout + the '
              f'lateness of the watchdog), it arrived here {(ws[0, 0] - ws[0, 1]) * 1e-6:.2f} '
              f'ms later; sensor_timeout = 20 ms')
    t_end = sent[n_total - 1]
    wds = np.array(c['watchdog_cmds'], dtype=np.int64)
    stray = wds[(wds < t_end) & ~((wds > t_last) & (wds < sent[k_gap1]))]
    tail = wds[wds > t_end]
    # Was the input clean? The sender (this process) can stall too under CPU load; a gap in
    # the stream of sensor_timeout or more is a real sensor dropout for the node.
    live = np.flatnonzero(sent > 0)
    gaps = np.diff(sent[live]) * 1e-6
    gaps[np.searchsorted(live, k_gap1) - 1] = 0.0  # the injected dropout
    stalls = gaps[gaps >= 20.0]
    episodes = int(np.sum(np.diff(stray) > 50e6)) + 1 if stray.size else 0
    print(f'sender stalls (stream gaps >= 20 ms besides the dropout): {stalls.size}, longest '
          f'{gaps.max():.1f} ms; watchdog episodes outside the dropout: {episodes}')
    print(f'watchdog commands during the run outside the dropout: {stray.size} (0 on clean '
          f'input); after the stream ended: first {(tail[0] - t_end) * 1e-6:.1f} ms after '
          f'the last sample, then {tail.size - 1} more' if tail.size else
          f'watchdog commands during the run outside the dropout: {stray.size}')
    print(f'controller CPU {100 * c["cpu"] / c["wall"]:.1f} % of a core over {c["wall"]:.0f} s')
    rec = c['done'].get('recorder', {})
    if rec:
        print(f'recorder: {rec.get("messages")} messages, {rec.get("flushes")} flushes, '
              f'counts {rec.get("counts")}')
    # Where the dropped samples were lost: the node counts what it handled (its exit
    # report), so the rest of the dropped were lost on the way back to this process.
    n_sent = int((sent > 0).sum())
    handled = c['done'].get('controller', {}).get('samples_handled')
    lost_in = n_sent - int(handled) if handled is not None else None
    n_dropped = sum(r['dropped'] for r in rows)
    if lost_in is not None:
        print(f'dropped {n_dropped}: the node handled {handled} of {n_sent} samples sent, so '
              f'{lost_in} were lost on the way to the node and {n_dropped - lost_in} on the '
              f'way back (its commands); a late answer is not dropped')
    ok_all = (got > 0) & ~skipped & ~in_fault
    rtt_all = (got[ok_all] - sent[ok_all]) * 1e-3
    entries = int(last.get('failsafe_entries', 0)) if last else 0
    return {'dropped': n_dropped,
            'of which lost before the node': lost_in if lost_in is not None else '?',
            'failsafe entries on clean input': max(entries - 1, 0) if wd_gap.size else entries,
            'failsafe answers on clean input': clean_fs,
            'rtt p50 us': float(np.percentile(rtt_all, 50)) if rtt_all.size else float('nan'),
            'rtt p99 us': float(np.percentile(rtt_all, 99)) if rtt_all.size else float('nan'),
            'rtt max us': float(rtt_all.max()) if rtt_all.size else float('nan'),
            'dropout detected ms': first_fs, 'of which until the node sent ms': node_side,
            'sender stalls': int(stalls.size),
            'realtime': c['done'].get('controller', {}).get('realtime', '?')}


def main():
    """Run the soak (or the handler timing) and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--minutes', type=float, default=10.0)
    ap.add_argument('--rate', type=float, default=1000.0)
    ap.add_argument('--fault-at', type=float, default=None,
                    help='seconds into the run of the dropout (default: the middle)')
    ap.add_argument('--gap', type=float, default=0.1, help='dropout length, s (0.1)')
    ap.add_argument('--no-recorder', action='store_true')
    ap.add_argument('--executor', default='events', choices=('events', 'single'))
    ap.add_argument('--handler-cost', type=int, default=0, metavar='N')
    ap.add_argument('--modes', default='curve',
                    help='with --handler-cost: the laws, one after the other (curve)')
    ap.add_argument('--root', default=str(ROOT), help='checkout to import damper_control from')
    ap.add_argument('--watchdog', type=int, default=0, metavar='N',
                    help='instead: time N dropouts of 30 ms (rt options, under --load)')
    ap.add_argument('--before', default='', help='with --watchdog: also a checkout to '
                    'compare with, in the same call')
    ap.add_argument('--load', type=int, default=2, help='CPU-bound processes beside (2)')
    ap.add_argument('--sender-priority', type=int, default=60,
                    help='SCHED_FIFO priority of this sender (0: normal)')
    ap.add_argument('--runs', choices=('both', 'plain', 'rt'), default='both')
    ap.add_argument('--rt-priority', type=int, default=50,
                    help="the controller's rt_priority in the rt run")
    ap.add_argument('--rt-cpus', default='', help="the controller's rt_cpus in the rt run")
    args = ap.parse_args()
    sys.path.insert(0, str(Path(args.root).resolve()))
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    if args.watchdog:
        roots = {'this checkout': ROOT}
        if args.before:
            roots = {'before (--before)': Path(args.before).resolve(), **roots}
        rt = [f'rt_priority:={args.rt_priority}', 'rt_mlockall:=true']
        from damper_control.ros import realtime
        load = start_load(args.load)
        try:
            if args.sender_priority:
                realtime.apply(args.sender_priority)
            res = watchdog_timing(args.watchdog, roots, rt)
        finally:
            for p in load:
                p.kill()
                p.wait()
        _print_watchdog(res, rt)
        return
    if args.handler_cost:
        for mode in args.modes.split(','):
            for kind in ('clean', 'nan', 'reordered'):
                r = handler_cost(args.handler_cost, kind, mode)
                body = f', body_motion p50 {r["body p50 us"]:.2f} us' if r['body p50 us'] \
                    else ''
                print(f'sample handler in-process ({r["source"]}), mode {mode}: '
                      f'{r["samples"]} {kind} samples of {len(DAMPERS)} dampers: p50 '
                      f'{r["p50 us"]:.2f} us, p99 {r["p99 us"]:.2f} us, mean '
                      f'{r["mean us"]:.2f} us{body} (load average '
                      f'{os.getloadavg()[0]:.2f})', flush=True)
        return
    from damper_control.ros import realtime
    load = start_load(args.load)
    try:
        if args.sender_priority:
            res = realtime.apply(args.sender_priority)
            print(f'sender: {realtime.summary(res)}; {args.load} CPU-bound load processes',
                  flush=True)
        rt_opts = [f'rt_priority:={args.rt_priority}', 'rt_mlockall:=true']
        if args.rt_cpus:
            rt_opts.append(f'rt_cpus:={args.rt_cpus}')
        runs = {'plain': (), 'rt': tuple(rt_opts)}
        chosen = ('plain', 'rt') if args.runs == 'both' else (args.runs,)
        results = {}
        for name in chosen:
            results[name] = soak(args.minutes, args.rate, args.fault_at, args.gap,
                                 not args.no_recorder, args.executor, runs[name])
    finally:
        for p in load:
            p.kill()
            p.wait()
    print()
    print(f'soak under load: {args.minutes:g} min x {len(chosen)} runs, {args.load} CPU-bound '
          f'processes, sender SCHED_FIFO {args.sender_priority or "off"} '
          f'({os.cpu_count()} cores)')
    keys = [k for k in next(iter(results.values())) if k != 'realtime']
    print(f'{"":34s}' + ''.join(f'{name:>16s}' for name in chosen))
    for k in keys:
        print(f'{k:34s}' + ''.join(
            f'{results[n][k]:>16.1f}' if isinstance(results[n][k], float)
            else f'{results[n][k]!s:>16}' for n in chosen))
    for n in chosen:
        print(f'{n}: controller real-time options: {results[n]["realtime"]}')
    print('targets with the options: 0 dropped, 0 failsafe entries on clean input, rtt p99 '
          '<= 1.5 ms, dropout detected within sensor_timeout + one period = 21 ms')


if __name__ == '__main__':
    main()
