"""The shipped Foxglove layout: every plotted path exists in the topic contract's messages.

The truth for the message fields is rosbags' own Jazzy type store (not our codecs).
"""

import json
import re

from rosbags.typesys import get_typestore, Stores

from damper_control.bag import topics
from damper_control.core.paths import config_path

STORE = get_typestore(Stores.ROS2_JAZZY)
TYPES = dict(topics.TOPIC_TYPES, **{topics.TOPIC_REPLAY_CMD: topics.JOINT_STATE})


def _leaves(node):
    if isinstance(node, str):
        return [node]
    return _leaves(node['first']) + _leaves(node['second'])


def _resolve(msg_type, fields):
    """Follow ``fields`` (names, ``[i]`` indexes) through the type store's definitions."""
    for field in fields:
        name, index = re.fullmatch(r'([a-z_]+)(\[\d+\])?', field).groups()
        defs = dict(STORE.fielddefs[msg_type][1])
        assert name in defs, (msg_type, name)
        kind, spec = defs[name]
        if index:
            assert kind.name == 'SEQUENCE' and spec[0][1][0] == 'float64', (msg_type, name)
            msg_type = 'float64'
        elif kind.name == 'NAME':  # a nested message
            msg_type = spec
        else:
            assert kind.name == 'BASE' and spec[0] == 'float64', (msg_type, name)
            msg_type = 'float64'
    assert msg_type == 'float64', f'{fields} ends in a message, not a number'
    return msg_type


def test_every_panel_is_placed_and_every_path_resolves():
    doc = json.loads(config_path('foxglove', 'damper_control.json').read_text())
    leaves = _leaves(doc['layout'])
    assert sorted(leaves) == sorted(doc['configById'])
    plotted = set()
    for panel, cfg in doc['configById'].items():
        if panel.startswith('Plot!'):
            for entry in cfg['paths']:
                topic, _, rest = entry['value'].partition('.')
                assert topic in TYPES, topic
                _resolve(TYPES[topic], rest.split('.'))
                plotted.add(topic)
        else:
            assert cfg['topicPath'] in TYPES
    # The layout shows what the issue asks for: ride height, commands, body acceleration.
    assert {topics.TOPIC_RIDE_HEIGHT, topics.TOPIC_DAMPING_CMD,
            topics.TOPIC_BODY_ACCEL} <= plotted
