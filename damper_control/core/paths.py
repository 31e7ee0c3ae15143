"""Where the shipped config lives: the source tree, or share/damper_control when installed."""

import os
from pathlib import Path
import sys


def config_dir():
    """Return the config directory.

    Order: ``$DAMPER_CONTROL_CONFIG``, the source tree (editable/pip quick start), the ament
    share directory of an install (colcon or pip), ``sys.prefix/share/damper_control``.
    """
    env = os.environ.get('DAMPER_CONTROL_CONFIG')
    if env:
        return Path(env)
    src = Path(__file__).resolve().parents[2] / 'config'
    if (src / 'quarter_car.yaml').is_file():
        return src
    try:
        from ament_index_python.packages import get_package_share_directory
        share = Path(get_package_share_directory('damper_control')) / 'config'
        if share.is_dir():
            return share
    except Exception:  # not on an ament prefix: fall through
        pass
    return Path(sys.prefix) / 'share' / 'damper_control' / 'config'


def config_path(*parts):
    """Path of a file under the config directory; FileNotFoundError naming it if absent."""
    path = config_dir().joinpath(*parts)
    if not path.is_file():
        raise FileNotFoundError(f'config file not found: {path}')
    return path


def source_hash():
    """Return the SHA-256 (hex) of the package's Python sources: the code's identity.

    Over every ``.py`` file of ``damper_control`` and ``sim_plant`` (path and content, in
    path order). The version string is the same across development builds; this changes
    with any edit, so a cached result made by other code is not taken for this code's.
    """
    import hashlib
    root = Path(__file__).resolve().parents[2]
    digest = hashlib.sha256()
    for pkg in ('damper_control', 'sim_plant'):
        for path in sorted((root / pkg).rglob('*.py')):
            digest.update(path.relative_to(root).as_posix().encode() + b'\0')
            digest.update(path.read_bytes() + b'\0')
    return digest.hexdigest()


def file_hash(path):
    """Return the SHA-256 (hex) of a file's bytes."""
    import hashlib
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _named_files(path, seen, depth=0):
    """Add ``path`` and the YAML files its string values name (base:, map:) to ``seen``."""
    import yaml
    path = Path(path).resolve()
    if path in seen or depth > 8 or not path.is_file():
        return
    seen.add(path)
    try:
        doc = yaml.safe_load(path.read_text(encoding='utf-8'))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return
    stack = [doc]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
        elif isinstance(item, str) and item.endswith(('.yaml', '.yml')):
            for base in (path.parent, config_dir()):
                if (base / item).is_file():
                    _named_files(base / item, seen, depth + 1)
                    break


def inputs_identity(files=()):
    """Return a SHA-256 (hex) of the code, config/ and ``files``: what made a result.

    Over :func:`source_hash`, every file under config/ (path and content), each of ``files``
    and every YAML file they name (a plant configuration's ``base:`` and damper ``map:``,
    recursively). A cached result whose identity differs was made by other code or inputs.
    """
    import hashlib
    digest = hashlib.sha256(source_hash().encode())
    root = config_dir()
    for path in sorted(p for p in root.rglob('*') if p.is_file()):
        digest.update(path.relative_to(root).as_posix().encode() + b'\0')
        digest.update(path.read_bytes() + b'\0')
    seen: set = set()
    for f in files:
        if f:
            _named_files(f, seen)
    for path in sorted(seen):
        digest.update(str(path).encode() + b'\0' + file_hash(path).encode())
    return digest.hexdigest()
