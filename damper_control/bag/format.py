"""The rosbag2 MCAP format as this package writes and reads it: constants, QoS, YAML.

Shared by :mod:`~damper_control.bag.writer`, :mod:`~damper_control.bag.reader` and
:mod:`~damper_control.bag.recover`; the package docstring describes the layout.
"""

from __future__ import annotations

from types import MappingProxyType

import yaml

from damper_control.bag.topics import (ACCEL_STAMPED, bag_qos, CLOCK, JOINT_STATE,
                                       TOPIC_BODY_ACCEL, TOPIC_CLOCK, TOPIC_DAMPING_CMD,
                                       TOPIC_RIDE_HEIGHT)


# The topics read_series decodes (a bag may hold others, see bag.topics.RUN_TOPICS).
SERIES_TOPICS = MappingProxyType({
    TOPIC_RIDE_HEIGHT: JOINT_STATE,
    TOPIC_DAMPING_CMD: JOINT_STATE,
    TOPIC_BODY_ACCEL: ACCEL_STAMPED,
    TOPIC_CLOCK: CLOCK,
})

METADATA_VERSION = 9
ROS_DISTRO = 'jazzy'
DEFAULT_CHUNK_SIZE = 256 * 1024
METADATA_FILE = 'metadata.yaml'

MCAP_MAGIC = b'\x89MCAP0\r\n'


class MessageDefinitionError(LookupError):
    """A message type's .msg file (or one of its dependencies) cannot be found or read."""


class BagRecoveryWarning(RuntimeWarning):
    """An MCAP file was incomplete (writer killed): messages were recovered from what is there."""


# --------------------------------------------------------------------------------- QoS

_QOS_KEYS = ('history', 'depth', 'reliability', 'durability', 'deadline', 'lifespan',
             'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions')
_QOS_ENUMS = MappingProxyType({
    'history': ('keep_last', 'keep_all', 'system_default', 'unknown'),
    'reliability': ('reliable', 'best_effort', 'system_default', 'best_available', 'unknown'),
    'durability': ('volatile', 'transient_local', 'system_default', 'best_available',
                   'unknown'),
    'liveliness': ('automatic', 'manual_by_topic', 'system_default', 'best_available',
                   'unknown'),
})


def qos_profiles(qos) -> list[dict]:
    """Offered QoS profiles (rosbag2 metadata v9 form) from a preset or YAML.

    ``qos``: ``'sensor'`` (keep_last 5, best_effort, volatile: rclpy's
    qos_profile_sensor_data), ``'reliable'`` (keep_last 10, reliable, volatile: the default
    profile), a YAML string of a list of profiles, or such a list. Returns fresh dicts.
    """
    if qos == 'sensor':
        return bag_qos('sensor', 5)
    if qos == 'reliable':
        return bag_qos('reliable', 10)
    if isinstance(qos, str):
        try:
            qos = yaml.safe_load(qos)
        except yaml.YAMLError as exc:
            raise ValueError(
                f"qos is neither 'sensor', 'reliable' nor valid YAML: {exc}") from None
    if not isinstance(qos, list):
        raise ValueError("qos must be 'sensor', 'reliable' or a YAML list of QoS profiles")
    out = []
    for i, prof in enumerate(qos):
        if not isinstance(prof, dict):
            raise ValueError(f'qos profile {i} must be a mapping, got {type(prof).__name__}')
        missing = [k for k in _QOS_KEYS if k not in prof]
        if missing:
            raise ValueError(f'qos profile {i} lacks key(s) {", ".join(missing)}')
        for key, allowed in _QOS_ENUMS.items():
            if prof[key] not in allowed:
                raise ValueError(f'qos profile {i}: {key}={prof[key]!r} is not one of '
                                 f'{", ".join(allowed)}')
        for key in ('deadline', 'lifespan', 'liveliness_lease_duration'):
            d = prof[key]
            if not (isinstance(d, dict) and isinstance(d.get('sec'), int)
                    and isinstance(d.get('nsec'), int)):
                raise ValueError(f'qos profile {i}: {key} must be {{sec: int, nsec: int}}')
        if not isinstance(prof['depth'], int) or prof['depth'] < 0:
            raise ValueError(f'qos profile {i}: depth must be an int >= 0')
        if not isinstance(prof['avoid_ros_namespace_conventions'], bool):
            raise ValueError(f'qos profile {i}: avoid_ros_namespace_conventions must be a bool')
        out.append({k: (dict(prof[k]) if isinstance(prof[k], dict) else prof[k])
                    for k in _QOS_KEYS})
    return out


class _BlockDumper(yaml.SafeDumper):
    """Block-style YAML with indented sequences (as yaml-cpp writes metadata.yaml)."""

    def increase_indent(self, flow=False, indentless=False):
        return super().increase_indent(flow, False)


def dump_yaml(obj) -> str:
    return yaml.dump(obj, Dumper=_BlockDumper, default_flow_style=False, sort_keys=False,
                     allow_unicode=True, width=1 << 16)
