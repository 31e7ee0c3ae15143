"""Bench the closed loop over DDS: a 50 s lockstep quarter-car run (target <= 30 s wall).

Runs :func:`damper_control.ros.transport.run_ros` (three processes, bag recorded) on the
default scenario (curve strategy, ISO class D at 50 km/h) and prints wall time (whole run:
start, loop, stop), the plant's loop time, start-up and shut-down, timeouts and the CPU
seconds of each node. Then, on shorter runs (``--compare-duration``, 10 s), side by side:

- executors: SingleThreadedExecutor vs rclpy.experimental.EventsExecutor in all three nodes;
- QoS of the controller loop: reliable (the lockstep default) vs best effort (sensor QoS on
  the controller's ride_height and the plant's damping_cmd subscriptions). In lockstep a lost
  sample or command costs a full command timeout (1 s) and breaks the equality with inproc.

Usage: ``python bench/bench_lockstep.py [--duration 50] [--compare-duration 10]
[--no-compare]``.
"""

import argparse
import os
from pathlib import Path
import shutil
import sys
import tempfile

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from damper_control.ros.transport import run_ros  # noqa: E402
from sim_plant.scenario import Scenario  # noqa: E402


def _run(duration, **kw):
    tmp = Path(tempfile.mkdtemp(prefix='bench_lockstep_'))
    try:
        r = run_ros(Scenario(duration=duration), tmp / 'bag', timeout=30 + 10 * duration, **kw)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    n = r['samples']
    return {
        'simulated s': duration,
        'wall s': r['wall_time'],
        'loop s': r['loop_time'],
        'loop us/sample': 1e6 * r['loop_time'] / max(n, 1),
        'start-up s': r['startup_time'],
        'shut-down s': r['shutdown_time'],
        'timeouts': r['timeouts'],
        'samples recorded': min(v for k, v in r['recorded'].items() if k != '/diagnostics'),
        'cpu plant s': r['plant']['cpu_time'],
        'cpu controller s': float(r['controller'].get('cpu_time', 'nan')),
        'cpu recorder s': r['recorder']['cpu_time'],
        'callback p99 us': float(r['controller'].get('callback_latency_p99_us', 'nan')),
    }


def _table(title, cols):
    print(title)
    keys = list(next(iter(cols.values())))
    width = max(len(k) for k in keys)
    print(' ' * width + ''.join(f'{c:>18s}' for c in cols))
    for k in keys:
        cells = ''
        for c in cols.values():
            v = c[k]
            cells += f'{v:>18.2f}' if isinstance(v, float) else f'{v!s:>18s}'
        print(f'{k:<{width}s}{cells}')
    print()


def main():
    """Run the benches and print the tables."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--duration', type=float, default=50.0)
    ap.add_argument('--compare-duration', type=float, default=10.0)
    ap.add_argument('--no-compare', action='store_true')
    args = ap.parse_args()
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    main_run = _run(args.duration)
    _table(f'lockstep over DDS, quarter car, {args.duration:g} s simulated (target wall '
           f'<= 30 s for 50 s; load average {os.getloadavg()[0]:.2f})', {'default': main_run})
    if args.no_compare:
        return
    d = args.compare_duration
    _table(f'executors, {d:g} s lockstep', {
        'single (all)': _run(d, executor='single'),
        'events (all)': _run(d, executor='events')})
    _table(f'controller-loop QoS, {d:g} s lockstep', {
        'reliable': _run(d, qos='reliable'),
        'best effort': _run(d, qos='sensor')})


if __name__ == '__main__':
    main()
