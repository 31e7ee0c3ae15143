"""The topic contract in one place: names, types, depths, stamps, damper names, bag QoS.

Shared by the nodes (through :mod:`damper_control.ros.msgs`), the inproc bag writer, the
reader and the tools; no ROS import.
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
``/suspension/damper_current`` sensor_msgs/msg/JointState      (only with a damper map) name =
                                                               dampers; effort = valve current
                                                               (A); stamp as damping_cmd
``/clock``                    rosgraph_msgs/msg/Clock          simulation time
``/diagnostics``              diagnostic_msgs/DiagnosticArray  1 Hz status of each node
``/suspension/tyre_load``     sensor_msgs/msg/JointState       opt-in, simulator only
                                                               (``run_scenario
                                                               --record-tyre-load``): name =
                                                               tyres; effort = dynamic tyre
                                                               load (N, compression +)
============================= ================================ =================================

QoS: every publisher is RELIABLE, KEEP_LAST (depth ``DEFAULT_DEPTH``), VOLATILE, which
matches both best-effort and reliable subscribers. Subscribers choose: ``'sensor'``
(BEST_EFFORT, VOLATILE like rclpy's ``qos_profile_sensor_data``, but KEEP_LAST
``SENSOR_DEPTH`` = 20 instead of 5) or ``'reliable'``; a lockstep run uses ``'reliable'``
everywhere (see :mod:`damper_control.ros.transport`). Depths: ``DEFAULT_DEPTH`` (100) for
a node's publishers and subscriptions, ``RECORDER_DEPTH`` (1000) for a recorder started on
its own, ``RUN_DEPTH`` (10 000) for everything in a run started by ``run_scenario``.
"""

import struct
from types import MappingProxyType

# The damper names' rules live in the core (the sample guard needs them and cannot import
# this layer); they are part of the topic contract, hence re-exported here.
from damper_control.core.dampers import body_motion_names, check_damper_names  # noqa: F401

TOPIC_RIDE_HEIGHT = '/suspension/ride_height'
TOPIC_DAMPING_CMD = '/suspension/damping_cmd'
TOPIC_BODY_ACCEL = '/suspension/body_accel'
TOPIC_BODY_MOTION = '/suspension/body_motion'
TOPIC_CLOCK = '/clock'
# The valve currents of a damper map (vehicle configurations): published, recorded and
# written beside damping_cmd only when the damper has a map.
TOPIC_DAMPER_CURRENT = '/suspension/damper_current'
TOPIC_DIAGNOSTICS = '/diagnostics'
# analyze_bag --replay --out: the replayed commands, next to the recorded damping_cmd
TOPIC_REPLAY_CMD = '/suspension/damping_cmd_replay'
# Opt-in (run_scenario --record-tyre-load, inproc): dynamic tyre load per tyre, effort in N.
# Not in RUN_TOPICS: a default bag has no such topic, and with it every other message is the
# default bag's, byte for byte (test/cli/test_analyze_bag.py, test_tyre_load_is_opt_in...).
TOPIC_TYRE_LOAD = '/suspension/tyre_load'
# Vehicle speed for road-adaptive scheduling: linear.x in m/s.
TOPIC_VEHICLE_TWIST = '/vehicle/twist'
# A CAN log converted to a bag (tools/canlog.py): every frame as one candump line
# (std_msgs/String), log time = the frame's time; a frame refused by its checks ends in
# ' ; refused=<cause>'.
TOPIC_CAN_FRAMES = '/can/frames'

JOINT_STATE = 'sensor_msgs/msg/JointState'
ACCEL_STAMPED = 'geometry_msgs/msg/AccelStamped'
CLOCK = 'rosgraph_msgs/msg/Clock'
DIAGNOSTIC_ARRAY = 'diagnostic_msgs/msg/DiagnosticArray'
STRING = 'std_msgs/msg/String'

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

# The optional topic of a run with a damper map, and where it goes in that order: right
# after damping_cmd (the recorder and run_bag.py write it there).
CURRENT_TOPIC = (TOPIC_DAMPER_CURRENT, JOINT_STATE)

# What the car's chain publishes (controller_node and can_bridge_node: no /clock, no
# body_motion, those are the plant node's): the topics of car.launch.py's and of
# run_scenario --transport can's bags.
CAR_TOPICS = (TOPIC_RIDE_HEIGHT, TOPIC_BODY_ACCEL, TOPIC_DAMPING_CMD, TOPIC_DAMPER_CURRENT,
              TOPIC_DIAGNOSTICS)

TOPIC_TYPES = MappingProxyType(dict(RUN_TOPICS))

FRAME_ID = 'base_link'     # every message's header frame (as the inproc bag writer)
DEFAULT_DEPTH = 100        # publisher history (KEEP_LAST); lockstep has one sample in flight
# Best-effort history depth. qos_profile_sensor_data has 5: at 1 kHz a 5 ms stall of the
# taking thread then loses samples (bench_controller: 2-4 of 60000); 20 rides out 20 ms.
SENSOR_DEPTH = 20
RECORDER_DEPTH = 1000      # recorder_node's subscriptions when started on its own
DIAGNOSTICS_DEPTH = 10     # /diagnostics publishers (1 Hz)
# Publisher and recorder histories (KEEP_LAST, reliable) of a run started by run_scenario,
# deep enough for 10 s at 1 kHz: a recorder that falls behind under CPU load (seen: 600 of
# 50 000 samples lost with depth 100 while other work shared the 2 cores) then catches up
# instead of losing samples.
RUN_DEPTH = 10000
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


# ------------------------------------------------------------------ QoS in a bag

# RMW_DURATION_INFINITE as Jazzy records it in metadata.yaml
INFINITE_DURATION = (9223372036, 854775807)


def bag_qos(kind='reliable', depth=DEFAULT_DEPTH):
    """Return an offered QoS in rosbag2 metadata form: a list of one profile (fresh dicts).

    ``kind``: ``'sensor'`` (best effort) or ``'reliable'``; KEEP_LAST ``depth``, VOLATILE,
    infinite deadline, lifespan and lease, as rclpy's profiles are recorded by Jazzy.
    """
    if kind not in ('sensor', 'reliable'):
        raise ValueError(f"qos {kind!r}: expected 'sensor' or 'reliable'")

    def inf():
        return {'sec': INFINITE_DURATION[0], 'nsec': INFINITE_DURATION[1]}
    return [{'history': 'keep_last', 'depth': int(depth),
             'reliability': 'best_effort' if kind == 'sensor' else 'reliable',
             'durability': 'volatile', 'deadline': inf(), 'lifespan': inf(),
             'liveliness': 'automatic', 'liveliness_lease_duration': inf(),
             'avoid_ros_namespace_conventions': False}]
