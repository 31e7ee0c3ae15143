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
