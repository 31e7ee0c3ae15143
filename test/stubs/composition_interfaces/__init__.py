"""Stand-in for composition_interfaces, which is not on PyPI (tests only).

launch_ros imports ``composition_interfaces.srv`` (LoadNode, UnloadNode, ListNodes) at
import time for composable nodes; this package starts plain Node actions only, so the
three names need to exist, not to work. ``make venv`` puts this folder on the venv's path
when the vendored launch sources are installed; on a ROS machine the real package wins.
"""
