"""rosbag2 bags (storage MCAP) written and read without rosbag2 or rclpy.

The bag layer sits on the numeric core and below everything else:

- :mod:`~damper_control.bag.topics`: the topic contract (names, types, depths, stamps);
- :mod:`~damper_control.bag.cdr`: CDR codecs of the project's messages;
- :mod:`~damper_control.bag.msgdefs`: message definitions and type hashes, read from the
  installed interface packages;
- :mod:`~damper_control.bag.format`: the rosbag2 MCAP constants, QoS profiles, YAML;
- :mod:`~damper_control.bag.writer`, :mod:`~damper_control.bag.reader`,
  :mod:`~damper_control.bag.recover`: writing, reading (also cut-short files), rewriting;
- :mod:`~damper_control.tools.run_bag`: a simulated run as a bag, with its provenance.

rosbag2 bags (storage MCAP) written and read without rosbag2 or rclpy.

A bag is a directory ``<out_dir>/`` holding ``<basename>_0.mcap`` (basename = the directory's
name) and ``metadata.yaml``, laid out as ROS 2 Jazzy's rosbag2 with the MCAP storage plugin
writes them, for any rosbag2 reader (checked in the tests with rosbags and mcap_ros2):

- MCAP profile ``ros2``; one schema per message type, named ``pkg/msg/Name``, encoding
  ``ros2msg``, data = the complete message definition (:func:`message_definition`);
- one channel per topic, message encoding ``cdr``, channel metadata
  ``offered_qos_profiles`` (a YAML string) and ``topic_type_hash`` (RIHS01 hash, from the
  type's ``.json`` next to its ``.msg``; empty if absent);
- a ``rosbag2`` metadata record (``serialized_metadata``) and a ``metadata.yaml``
  (``rosbag2_bagfile_information``, version 9, ``ros_distro: jazzy``), written on close,
  the latter atomically. Chunks are uncompressed (rosbag2's default), with CRCs.

Topic contract of the project (header stamps are simulation time, in ns):

- ``/suspension/ride_height``, sensor_msgs/msg/JointState: name = damper names (m,);
  position = suspension deflection per damper (m); velocity = damper relative velocity v_d
  (m/s, extension positive); effort empty.
- ``/suspension/damping_cmd``, sensor_msgs/msg/JointState: name = damper names (m,);
  effort = commanded damping coefficient c (N s/m); position and velocity empty.
- ``/suspension/body_accel``, geometry_msgs/msg/AccelStamped: linear (m/s^2), angular
  (rad/s^2) of the body.
- ``/clock``, rosgraph_msgs/msg/Clock: the simulation clock.

A bag may hold other topics too (e.g. ``/suspension/body_motion``); :func:`read_series`
decodes the three suspension topics above. The log time of each message is the time it was
recorded (the simulation time for the inproc runner).

:class:`BagReader` reads the MCAP in non-seeking stream mode and so also reads a file whose
writer was killed (no summary, no footer, a truncated last chunk): every complete message
record, even inside the cut chunk, is recovered, and :attr:`BagReader.stats` reports how many
(a :class:`BagRecoveryWarning` is issued too). A killed writer loses only what was still in
memory: at most one chunk (``chunk_size`` bytes); :meth:`BagWriter.flush` bounds it.
"""

from damper_control.bag.format import (BagRecoveryWarning, MessageDefinitionError, qos_profiles,
                                       SERIES_TOPICS)
from damper_control.bag.msgdefs import message_definition, type_description_hash
from damper_control.bag.reader import (BagMessage, BagReader, read_diagnostics,
                                       read_joint_topic, read_messages, read_series, ReadStats)
from damper_control.bag.recover import recover_bag
from damper_control.bag.topics import (ACCEL_STAMPED, CLOCK, JOINT_STATE, TOPIC_BODY_ACCEL,
                                       TOPIC_CLOCK, TOPIC_DAMPING_CMD, TOPIC_RIDE_HEIGHT)
from damper_control.bag.writer import BagWriter, check_bag_dir

__all__ = [
    'ACCEL_STAMPED', 'BagMessage', 'BagReader', 'BagRecoveryWarning', 'BagWriter',
    'check_bag_dir', 'CLOCK',
    'JOINT_STATE', 'MessageDefinitionError', 'ReadStats', 'SERIES_TOPICS', 'TOPIC_BODY_ACCEL',
    'TOPIC_CLOCK', 'TOPIC_DAMPING_CMD', 'TOPIC_RIDE_HEIGHT', 'message_definition',
    'qos_profiles', 'read_diagnostics', 'read_joint_topic', 'read_messages', 'read_series',
    'recover_bag', 'type_description_hash',
]
