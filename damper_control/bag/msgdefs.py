"""Message definitions and RIHS01 type hashes, read from the installed interface packages.

The ``.msg`` files under ``share/<pkg>/msg/`` of every ament prefix (the venv here, or
``/opt/ros/jazzy``) and the type-description ``.json`` that rosidl generates next to them:
no definition is kept as a string in this package.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
import re
import sys


from damper_control.bag.format import MessageDefinitionError

_DELIMITER = '=' * 80 + '\n'
_MAX_DEPTH = 50
_PRIMITIVES = frozenset((
    'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
    'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'))
# Field types of a .msg, as rosbag2's LocalMessageDefinitionSource matches them.
_FIELD_TYPE = re.compile(r'(?:^|\n)\s*([a-zA-Z0-9_/]+)(?:\[[^\]]*\])?\s+')
_ROS_NAME = r'[a-zA-Z][a-zA-Z0-9_]*'
_TYPE_2 = re.compile(rf'^({_ROS_NAME})/({_ROS_NAME})$')
_TYPE_3 = re.compile(rf'^({_ROS_NAME})/({_ROS_NAME})/({_ROS_NAME})$')


# --------------------------------------------------------------------- message definitions

def _split_type(msg_type: str) -> tuple[str, str, str]:
    if not isinstance(msg_type, str):
        raise TypeError(f'message type must be a str, got {type(msg_type).__name__}')
    m = _TYPE_3.match(msg_type)
    if m:
        return m.group(1), m.group(2), m.group(3)
    m = _TYPE_2.match(msg_type)
    if m:
        return m.group(1), 'msg', m.group(2)
    raise ValueError(f'invalid message type {msg_type!r}: expected pkg/msg/Name or pkg/Name')


def _share_dirs() -> list[Path]:
    """``<prefix>/share`` for each AMENT_PREFIX_PATH entry, then ``sys.prefix/share``."""
    prefixes = [p for p in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep) if p]
    prefixes.append(sys.prefix)
    seen, out = set(), []
    for p in prefixes:
        share = Path(p) / 'share'
        if share not in seen:
            seen.add(share)
            out.append(share)
    return out


def _interface_file(msg_type: str, suffix: str) -> Path | None:
    pkg, ns, name = _split_type(msg_type)
    for share in _share_dirs():
        path = share / pkg / ns / (name + suffix)
        if path.is_file():
            return path
    return None


def _load_msg(msg_type: str) -> tuple[str, list[str]]:
    """Return the raw .msg text of a type and its non-primitive field types (sorted)."""
    path = _interface_file(msg_type, '.msg')
    if path is None:
        pkg, ns, name = _split_type(msg_type)
        tried = ', '.join(str(s / pkg / ns / (name + '.msg')) for s in _share_dirs())
        raise MessageDefinitionError(
            f'no .msg definition for {msg_type!r} (set AMENT_PREFIX_PATH to the prefix that '
            f'holds share/{pkg}/{ns}/{name}.msg); tried: {tried}')
    try:
        text = path.read_bytes().decode('utf-8')
    except (OSError, UnicodeDecodeError) as exc:
        raise MessageDefinitionError(f'cannot read {path}: {exc}') from None
    pkg = _split_type(msg_type)[0]
    deps = set()
    for m in _FIELD_TYPE.finditer(text):
        field_type = m.group(1)
        if field_type in _PRIMITIVES:
            continue
        deps.add(field_type if '/' in field_type else f'{pkg}/{field_type}')
    return text, sorted(deps)


def message_definition(msg_type: str) -> str:
    """Return the complete ``ros2msg`` definition of ``msg_type`` as rosbag2 stores it.

    The type's .msg text, then for each dependency (depth first, in sorted order, each
    once) a line of 80 ``=``, a line ``MSG: pkg/Name`` and that type's .msg text; blocks are
    joined by a newline. Files come from ``<prefix>/share/<pkg>/msg/<Name>.msg`` for each
    AMENT_PREFIX_PATH prefix, then ``sys.prefix``. Raises :class:`MessageDefinitionError`.
    """
    seen: set[str] = set()

    def full_text(name: str, depth: int) -> str:
        if depth <= 0:
            raise MessageDefinitionError(
                f'dependency depth limit reached resolving {msg_type!r} (cyclic definitions?)')
        text, deps = _load_msg(name)
        parts = [text]
        for dep in deps:
            if dep not in seen:
                seen.add(dep)
                parts.append(f'\n{_DELIMITER}MSG: {dep}\n')
                parts.append(full_text(dep, depth - 1))
        return ''.join(parts)

    return full_text(msg_type, _MAX_DEPTH)


def type_description_hash(msg_type: str) -> str:
    """Return the RIHS01 type hash of ``msg_type`` (from its ``.json``), or ''."""
    path = _interface_file(msg_type, '.json')
    if path is None:
        return ''
    pkg, ns, name = _split_type(msg_type)
    full = f'{pkg}/{ns}/{name}'
    try:
        hashes = json.loads(path.read_text('utf-8')).get('type_hashes', [])
        return next((h['hash_string'] for h in hashes if h.get('type_name') == full), '')
    except (OSError, ValueError, AttributeError, KeyError, TypeError):
        return ''
