"""A long fuzz of controller_node's handlers: the CI fuzz (test/ros/test_fuzz_controller.py).

Same strategies, oracle and checks as the test (it imports them): arbitrary ride_height
messages (names, lengths, NaN/inf/huge values, stamps, cut and random bytes, watchdog ticks)
on a curve-mode node, ride_height and body_motion on a skyhook node, and random parameter
changes. Every command must carry the node's damper names and stay within [c_min, c_max];
a valid damper gets the curve's value, a bad one failsafe_c. Prints examples per second and
how often each fault cause was hit. Exit code 1 on a failure (hypothesis prints the
shrunk example).

Usage: ``python bench/fuzz_controller.py [--examples 200000] [--body 20000] [--params 5000]
[--seed N]``.
"""

import argparse
import os
from pathlib import Path
import sys
import time

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / 'test' / 'ros'))  # the CI fuzz's module


def main():
    """Run the three fuzzes with the requested example counts."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('--examples', type=int, default=200000, help='ride_height examples')
    ap.add_argument('--body', type=int, default=20000, help='body-mode examples')
    ap.add_argument('--params', type=int, default=5000, help='parameter-change examples')
    ap.add_argument('--seed', type=int, default=None, help='hypothesis seed (default random)')
    args = ap.parse_args()
    os.environ.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    os.environ.setdefault('ROS_DOMAIN_ID', str(5 + os.getpid() % 90))
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    import hypothesis
    from hypothesis import HealthCheck, settings
    import rclpy

    import test_fuzz_controller as fz

    def configured(test, n):
        s = settings(max_examples=n, deadline=None, database=None,
                     suppress_health_check=list(HealthCheck))
        inner = test.hypothesis.inner_test
        wrapped = s(hypothesis.given(**test.hypothesis._given_kwargs)(inner))
        if args.seed is not None:
            wrapped = hypothesis.seed(args.seed)(wrapped)
        return wrapped

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    curve = fz.make_node(ctx, recovery_samples=2)
    body = fz.make_node(ctx, mode='skyhook', recovery_samples=2)
    runs = [
        ('ride_height, curve mode',
         fz.test_fuzzed_ride_height_never_raises_and_stays_within_limits, args.examples, curve),
        ('ride_height + body_motion, skyhook',
         fz.test_fuzzed_body_motion_and_ride_height_in_a_body_mode, args.body, body),
        ('parameter changes',
         fz.test_fuzzed_parameter_changes_keep_the_limits_and_are_all_or_nothing, args.params,
         curve),
    ]
    failed = False
    try:
        for title, test, n, node in runs:
            if n <= 0:
                continue
            t0 = time.perf_counter()
            try:
                configured(test, n)(node)
                verdict = 'passed'
            except Exception as exc:  # hypothesis re-raises the shrunk failure
                verdict = f'FAILED: {type(exc).__name__}: {exc}'
                failed = True
            dt = time.perf_counter() - t0
            print(f'{title}: {n} examples in {dt:.1f} s ({n / dt:.0f}/s): {verdict}',
                  flush=True)
        for name, node in (('curve node', curve), ('skyhook node', body)):
            g = node._guard  # the counters live on the node's SampleGuard (core/guard.py)
            hits = ', '.join(f'{k} {v}' for k, v in g.faults.items() if v) or 'none'
            print(f'{name}: handled {g.handled}, rejected {g.rejected}, failsafe '
                  f'commands {g.failsafe_sent}, failsafe entries {g.failsafe_entries}; '
                  f'faults by cause {hits}')
    finally:
        curve.destroy_node()
        body.destroy_node()
        rclpy.shutdown(context=ctx)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
