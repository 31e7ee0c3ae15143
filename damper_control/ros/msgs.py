"""The topic contract in code: names, QoS, stamps and message <-> numpy conversions.

Shared by ``controller_node``, ``plant_node`` and ``recorder_node`` (and their tests). The
per-sample paths of the nodes exchange serialized CDR bytes (raw subscriptions, publishing
bytes): :class:`JointLayout` packs and unpacks one fixed JointState layout with a single
``struct`` call, :func:`read_joint_state` is the general (slower) decoder that reorders by
name. The message-object helpers (:func:`joint_state_msg`, :func:`joint_arrays`, ...) serve
tests and tools.

Topics (header stamps are simulation time, sample k at ``round(k dt 1e9)`` ns):

============================= ================================ =================================
topic                         type                             content
============================= ================================ =================================
``/suspension/ride_height``   sensor_msgs/msg/JointState       name = dampers (m,); position =
                                                               deflection from static (m);
                                                               velocity = v_d (m/s, extension +)
``/suspension/damping_cmd``   sensor_msgs/msg/JointState       name = dampers; effort = c (N s/m);
                                                               stamp = the answered sample's
``/suspension/body_accel``    geometry_msgs/msg/AccelStamped   linear.z heave (m/s^2), angular.x
                                                               roll, angular.y pitch (rad/s^2)
``/suspension/body_motion``   sensor_msgs/msg/JointState       names ``<d>/sprung``,
                                                               ``<d>/unsprung`` per damper (2m,);
                                                               velocity = absolute vertical
                                                               velocity (m/s); effort = absolute
                                                               vertical acceleration (m/s^2, a
                                                               documented reuse); position
                                                               empty (all zero: not sent)
``/clock``                    rosgraph_msgs/msg/Clock          simulation time
``/diagnostics``              diagnostic_msgs/DiagnosticArray  1 Hz status of each node
============================= ================================ =================================

QoS: every publisher is RELIABLE, KEEP_LAST (depth ``DEFAULT_DEPTH``), VOLATILE, which
matches both best-effort and reliable subscribers. Subscribers choose: ``'sensor'``
(BEST_EFFORT, VOLATILE like rclpy's ``qos_profile_sensor_data``, but KEEP_LAST
``SENSOR_DEPTH`` = 20 instead of 5) or ``'reliable'``; a lockstep run uses ``'reliable'``
everywhere (see :mod:`damper_control.ros.transport`).
"""

import signal
import struct
import sys
import threading
import time

import numpy as np

from damper_control.bag.cdr import (decode_joint_state, encode_joint_state, joint_state_struct,
                                    JointStateEncoder)
# The damper names' contract lives with the sample guard (core); re-exported for the nodes.
from damper_control.core.guard import body_motion_names, check_damper_names  # noqa: F401

TOPIC_RIDE_HEIGHT = '/suspension/ride_height'
TOPIC_DAMPING_CMD = '/suspension/damping_cmd'
TOPIC_BODY_ACCEL = '/suspension/body_accel'
TOPIC_BODY_MOTION = '/suspension/body_motion'
TOPIC_CLOCK = '/clock'
TOPIC_DIAGNOSTICS = '/diagnostics'

JOINT_STATE = 'sensor_msgs/msg/JointState'
ACCEL_STAMPED = 'geometry_msgs/msg/AccelStamped'
CLOCK = 'rosgraph_msgs/msg/Clock'
DIAGNOSTIC_ARRAY = 'diagnostic_msgs/msg/DiagnosticArray'

# Every topic of a run, in the order the recorder (and the inproc bag writer, run_bag.py)
# writes messages of equal stamp.
RUN_TOPICS = (
    (TOPIC_CLOCK, CLOCK),
    (TOPIC_RIDE_HEIGHT, JOINT_STATE),
    (TOPIC_BODY_MOTION, JOINT_STATE),
    (TOPIC_BODY_ACCEL, ACCEL_STAMPED),
    (TOPIC_DAMPING_CMD, JOINT_STATE),
    (TOPIC_DIAGNOSTICS, DIAGNOSTIC_ARRAY),
)

FRAME_ID = 'base_link'     # every message's header frame (as the inproc bag writer)
DEFAULT_DEPTH = 100        # publisher history (KEEP_LAST); lockstep has one sample in flight
# Best-effort history depth. qos_profile_sensor_data has 5: at 1 kHz a 5 ms stall of the
# taking thread then loses samples (bench_controller: 2-4 of 60000); 20 rides out 20 ms.
SENSOR_DEPTH = 20
NS_PER_S = 1_000_000_000

_STAMP = struct.Struct('<iI')


def stamp_ns(k, dt):
    """Return the header stamp (int ns) of sample k at step dt (s): ``round(k * dt * 1e9)``."""
    return int(round(k * dt * 1e9))


def stamp_of(data):
    """Return the header stamp (int ns) of serialized Header-first messages and of Clock.

    JointState, AccelStamped, DiagnosticArray and Clock all start with a
    builtin_interfaces/Time right after the 4-byte CDR header.
    """
    sec, nsec = _STAMP.unpack_from(data, 4)
    return sec * NS_PER_S + nsec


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


def bag_qos(kind='reliable', depth=DEFAULT_DEPTH):
    """Return our publishers' offered QoS in rosbag2 metadata form (a list of one profile)."""
    inf = {'sec': 9223372036, 'nsec': 854775807}
    return [{'history': 'keep_last', 'depth': int(depth),
             'reliability': 'best_effort' if kind == 'sensor' else 'reliable',
             'durability': 'volatile', 'deadline': dict(inf), 'lifespan': dict(inf),
             'liveliness': 'automatic', 'liveliness_lease_duration': dict(inf),
             'avoid_ros_namespace_conventions': False}]


# -------------------------------------------------------------------- raw JointState

class JointLayout:
    """One fixed serialized JointState layout: frame, names and the three array lengths.

    ``encode(stamp_ns, position, velocity, effort)`` -> bytes; ``unpack(data)`` -> a tuple
    ``(stamp_ns, floats)`` with the position, velocity and effort values concatenated
    (``(n_position + n_velocity + n_effort,)``), or None when ``data`` is not this layout
    (other names, frame or lengths: use :func:`read_joint_state`). ``n_* = -1`` means m.
    """

    __slots__ = ('names', 'frame_id', 'n_position', 'n_velocity', 'n_effort', 'size',
                 '_encoder', '_struct', '_block', '_counts')

    def __init__(self, names, n_position=-1, n_velocity=-1, n_effort=0, frame_id=FRAME_ID):
        self._encoder = JointStateEncoder(frame_id, tuple(names), n_position, n_velocity,
                                          n_effort)
        enc = self._encoder
        self.names = enc.names
        self.frame_id = frame_id
        self.n_position, self.n_velocity, self.n_effort = (enc.n_position, enc.n_velocity,
                                                           enc.n_effort)
        sizes = (self.n_position, self.n_velocity, self.n_effort)
        # The names block as the codec writes it: serialize once, then cut at the first count.
        probe = encode_joint_state(0, frame_id, self.names)
        block_end = _names_block_end(frame_id, self.names)
        self._block = probe[12:block_end]
        self._struct = joint_state_struct(block_end, sizes, unpack=True)
        self.size = self._struct.size
        self._counts = sizes

    def encode(self, stamp, position=(), velocity=(), effort=()):
        """Serialize one message (arrays of the layout's lengths) to CDR bytes."""
        return self._encoder.encode(stamp, position, velocity, effort)

    def unpack(self, data):
        """``bytes -> (stamp_ns, values tuple)`` or None if the layout differs."""
        if len(data) < self.size or not data.startswith(self._block, 12):
            return None
        vals = self._struct.unpack_from(data)
        np_, nv, ne = self._counts
        if vals[2] != np_ or vals[3 + np_] != nv or vals[4 + np_ + nv] != ne:
            return None
        return (vals[0] * NS_PER_S + vals[1],
                vals[3:3 + np_] + vals[4 + np_:4 + np_ + nv] + vals[5 + np_ + nv:])


def _names_block_end(frame_id, names):
    """Return the offset where a JointState's frame id and name strings end (CDR rules)."""
    end = 12 + 4 + len(frame_id.encode('utf-8')) + 1
    end += (-end) % 4 + 4
    for n in names:
        end += (-end) % 4
        end += 4 + len(n.encode('utf-8')) + 1
    return end


def read_joint_state(data, names):
    """General decoder: serialized JointState -> ``(stamp_ns, position, velocity, effort)``.

    Each array is ``(m,)`` in the order of ``names`` (m,), or None when the message leaves it
    empty. Raises ValueError naming the problem (a name missing, a length mismatch, bad CDR).
    """
    msg = decode_joint_state(data)
    index = {n: i for i, n in enumerate(msg.names)}
    try:
        order = [index[n] for n in names]
    except KeyError as exc:
        raise ValueError(f'JointState lacks joint {exc.args[0]!r} (has {list(msg.names)})') \
            from None
    out = []
    for field in ('position', 'velocity', 'effort'):
        arr = getattr(msg, field)
        if arr.size == 0:
            out.append(None)
        elif arr.size != len(msg.names):
            raise ValueError(f'JointState {field} has {arr.size} values for '
                             f'{len(msg.names)} names')
        else:
            out.append(arr[order])
    return (msg.stamp_ns, *out)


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
