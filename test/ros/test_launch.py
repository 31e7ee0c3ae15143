"""launch/closed_loop.launch.py: valid everywhere, its description checked where ROS is."""

import importlib.util
from pathlib import Path
import py_compile

import pytest

LAUNCH_FILE = Path(__file__).resolve().parents[2] / 'launch' / 'closed_loop.launch.py'


def test_launch_file_compiles():
    py_compile.compile(str(LAUNCH_FILE), doraise=True)


def _load():
    pytest.importorskip('launch_ros')
    launch = pytest.importorskip('launch')
    if not hasattr(launch, 'LaunchDescription'):
        pytest.skip('the ROS 2 launch package is not installed (only the launch/ folder)')
    spec = importlib.util.spec_from_file_location('closed_loop_launch', LAUNCH_FILE)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return launch, mod


def test_launch_description_declares_the_arguments_and_three_nodes():
    launch, mod = _load()
    desc = mod.generate_launch_description()
    declared = {a.name for a in desc.entities
                if isinstance(a, launch.actions.DeclareLaunchArgument)}
    assert declared == set(mod.ARGS)
    ctx = launch.LaunchContext()
    ctx.launch_configurations.update({k: v for k, (v, _) in mod.ARGS.items()})
    try:
        actions = mod._nodes(ctx)
    except LookupError as exc:  # damper_control not on the ament index of this install
        pytest.skip(f'package share not found: {exc}')
    nodes = [a for a in actions if a.__class__.__name__ == 'Node']
    names = sorted(n.node_executable for n in nodes)
    assert names == ['controller_node', 'plant_node', 'recorder_node']


def test_lifecycle_true_makes_the_launch_drive_the_controllers_transitions():
    launch, mod = _load()
    ctx = launch.LaunchContext()
    ctx.launch_configurations.update({k: v for k, (v, _) in mod.ARGS.items()})
    ctx.launch_configurations['lifecycle'] = 'true'
    try:
        actions = mod._nodes(ctx)
    except LookupError as exc:
        pytest.skip(f'package share not found: {exc}')
    kinds = [a.__class__.__name__ for a in actions]
    assert kinds.count('LifecycleNode') == 1 and kinds.count('Node') == 2
    # the bring-up (configure, then activate, by the node's state) comes after the node
    order = next(a for a in actions if a.__class__.__name__ == 'OpaqueFunction')
    assert actions.index(order) > kinds.index('LifecycleNode')
