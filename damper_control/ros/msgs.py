"""ROS plumbing shared by the nodes: rclpy QoS profiles, message objects, executors, stops.

The topic contract itself (names, types, depths, stamps) lives in
:mod:`damper_control.bag.topics` and the fixed-layout CDR codec (:class:`JointLayout`,
:func:`read_joint_state`) in :mod:`damper_control.bag.cdr`, both ROS-free; they are
re-exported here so that a node needs one import. The per-sample paths of the nodes exchange
serialized CDR bytes (raw subscriptions, publishing bytes). The message-object helpers
(:func:`joint_state_msg`, :func:`joint_arrays`, ...) serve tests and tools.
"""


import signal
import sys
import threading
import time

import numpy as np

from damper_control.bag.cdr import JointLayout, read_joint_state  # noqa: F401
from damper_control.bag.topics import (  # noqa: F401
    ACCEL_STAMPED, bag_qos, body_motion_names, check_damper_names, CLOCK, CURRENT_TOPIC,
    DEFAULT_DEPTH, DIAGNOSTIC_ARRAY, DIAGNOSTICS_DEPTH, FRAME_ID, JOINT_STATE, NS_PER_S,
    RECORDER_DEPTH, RUN_DEPTH, RUN_TOPICS, SENSOR_DEPTH, stamp_ns, stamp_of, TOPIC_BODY_ACCEL,
    TOPIC_BODY_MOTION, TOPIC_CLOCK, TOPIC_DAMPER_CURRENT, TOPIC_DAMPING_CMD,
    TOPIC_DIAGNOSTICS, TOPIC_RIDE_HEIGHT, TOPIC_TYPES, TOPIC_VEHICLE_TWIST)


# ------------------------------------------------------------------------------ QoS

def qos_profile(kind='reliable', depth=DEFAULT_DEPTH):
    """Return a QoSProfile: ``'sensor'`` (best effort) or ``'reliable'``, KEEP_LAST depth."""
    from rclpy.qos import (DurabilityPolicy, HistoryPolicy, QoSProfile,
                           ReliabilityPolicy)
    if kind not in ('sensor', 'reliable'):
        raise ValueError(f"qos {kind!r}: expected 'sensor' or 'reliable'")
    rel = ReliabilityPolicy.BEST_EFFORT if kind == 'sensor' else ReliabilityPolicy.RELIABLE
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=int(depth), reliability=rel,
                      durability=DurabilityPolicy.VOLATILE)


# ---------------------------------------------------------------- message objects

def to_time(stamp):
    """Return the builtin_interfaces/Time of an int ns stamp."""
    from builtin_interfaces.msg import Time
    sec, nsec = divmod(int(stamp), NS_PER_S)
    return Time(sec=sec, nanosec=nsec)


def from_time(t):
    """Return the int ns of a builtin_interfaces/Time."""
    return int(t.sec) * NS_PER_S + int(t.nanosec)


def joint_state_msg(stamp, names, position=None, velocity=None, effort=None,
                    frame_id=FRAME_ID):
    """Build a sensor_msgs/JointState; arrays ``(m,)`` or None (left empty)."""
    from sensor_msgs.msg import JointState
    msg = JointState()
    msg.header.stamp = to_time(stamp)
    msg.header.frame_id = frame_id
    msg.name = list(names)
    for field, arr in (('position', position), ('velocity', velocity), ('effort', effort)):
        if arr is not None:
            setattr(msg, field, [float(x) for x in np.asarray(arr, dtype=np.float64)])
    return msg


def joint_arrays(msg):
    """Convert a JointState to ``stamp_ns``, ``names`` and float64 arrays (k,) (maybe empty)."""
    return {'stamp_ns': from_time(msg.header.stamp), 'names': tuple(msg.name),
            'position': np.array(msg.position, dtype=np.float64),
            'velocity': np.array(msg.velocity, dtype=np.float64),
            'effort': np.array(msg.effort, dtype=np.float64)}


def accel_stamped_msg(stamp, body_accel, frame_id=FRAME_ID):
    """Build an AccelStamped of body heave, roll, pitch accelerations ``(3,)`` (m/s^2, rad/s^2)."""
    from geometry_msgs.msg import AccelStamped
    a = np.asarray(body_accel, dtype=np.float64)
    msg = AccelStamped()
    msg.header.stamp = to_time(stamp)
    msg.header.frame_id = frame_id
    msg.accel.linear.z = float(a[0])
    msg.accel.angular.x = float(a[1])
    msg.accel.angular.y = float(a[2])
    return msg


def accel_arrays(msg):
    """Convert an AccelStamped to ``(stamp_ns, body (3,) = heave, roll, pitch)``."""
    a = msg.accel
    return from_time(msg.header.stamp), np.array([a.linear.z, a.angular.x, a.angular.y])


def accel_vectors(body_accel):
    """Split body (heave, roll, pitch) ``(3,)`` -> (linear (3,), angular (3,)) of AccelStamped."""
    return (0.0, 0.0, float(body_accel[0])), (float(body_accel[1]), float(body_accel[2]), 0.0)


# ------------------------------------------------------------------- node plumbing

EXECUTORS = ('single', 'events')


def diagnostic_array(node_name, entries, stamp):
    """Return a DiagnosticArray of ``[(suffix, level, message, values)]`` stamped ``stamp`` (ns).

    Each status is named ``'<node_name>: <suffix>'``, hardware id damper_control, ``level``
    a DiagnosticStatus constant's name (OK, WARN, ERROR, STALE), values str -> str.
    """
    from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
    msg = DiagnosticArray()
    msg.header.stamp = to_time(stamp)
    msg.status = [DiagnosticStatus(
        name=f'{node_name}: {suffix}', hardware_id='damper_control',
        level=getattr(DiagnosticStatus, level), message=text,
        values=[KeyValue(key=k, value=v) for k, v in values.items()])
        for suffix, level, text, values in entries]
    return msg


def make_executor(kind):
    """``'single'``: rclpy SingleThreadedExecutor; ``'events'``: rclpy.experimental's."""
    import rclpy.executors
    if kind == 'single':
        return rclpy.executors.SingleThreadedExecutor()
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        return EventsExecutor()
    raise ValueError(f'executor {kind!r}: expected one of {list(EXECUTORS)}')


class StopFlag:
    """SIGINT/SIGTERM set a flag instead of killing the context, so a node can drain.

    Use with ``rclpy.init(signal_handler_options=SignalHandlerOptions.NO)`` and spin with a
    timeout (``executor.spin_once(timeout_sec=...)``) while ``not flag.is_set()``. A second
    signal raises KeyboardInterrupt (the usual escape). Install from the main thread.
    """

    def __init__(self, signals=(signal.SIGINT, signal.SIGTERM)):
        self._event = threading.Event()
        self.signal = None
        for s in signals:
            signal.signal(s, self._handle)

    def _handle(self, signum, frame):
        if self._event.is_set():
            raise KeyboardInterrupt
        self.signal = signum
        self._event.set()

    def set(self):
        """Request a stop from code."""
        self._event.set()

    def is_set(self):
        """Return True once a stop was requested."""
        return self._event.is_set()


def wait_acked(publishers, timeout):
    """Wait until every reliable reader acknowledged all data of ``publishers`` (bounded).

    Polls them together (Publisher.wait_for_all_acked with a zero timeout), so the wait is
    the slowest one's, not the sum. Returns True when all were acknowledged in time.
    """
    from rclpy.duration import Duration
    zero = Duration(seconds=0)
    end = time.monotonic() + timeout
    pending = list(publishers)
    while pending:
        pending = [p for p in pending if not p.wait_for_all_acked(zero)]
        if not pending:
            return True
        if time.monotonic() > end:
            return False
        time.sleep(0.002)
    return True


def settle_heap():
    """Collect once, then freeze every object alive after start-up (gc.freeze).

    With numba, rclpy and numpy loaded a full collection scans ~10^5 objects (30+ ms): a
    pause that best-effort samples do not survive at 1 kHz. Frozen objects are never scanned
    again, so the per-sample path only pays for the few objects it makes itself. Also warms
    the module lookup rclpy's logging does on its first call.
    """
    import gc
    import inspect
    # rclpy's logger finds its caller with inspect, whose first call resolves the path of
    # every loaded module (~15-50 ms): do it now, not in the first log of a fault.
    inspect.getframeinfo(sys._getframe())
    gc.collect()
    gc.freeze()


def shutdown_executor(executor):
    """Shut an executor down before its nodes are destroyed (quietly, bounded)."""
    if executor is None:
        return
    try:
        executor.shutdown(timeout_sec=1.0)
    except Exception:  # already shut down with the context: nothing left to release
        pass


def split_cli(argv, description, extra=None):
    """Parse our own options (those before/outside ``--ros-args``) of a node's argv.

    Returns ``(namespace, argv for rclpy.init)``. ``extra(parser)`` may add options.
    """
    import argparse

    from rclpy.utilities import remove_ros_args
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument('--executor', choices=EXECUTORS, default=None,
                        help='rclpy executor (default: the measured faster one)')
    if extra:
        extra(parser)
    ours = remove_ros_args(args=list(argv))[1:]
    return parser.parse_args(ours), list(argv)


def emit(event, **fields):
    """Print one machine-readable status line (JSON) on stdout, for run_ros."""
    import json
    print(json.dumps({'event': event, **fields}, default=str), flush=True)
