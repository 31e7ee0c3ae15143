"""The layers are folders and imports run one way: checked on every module, by folder.

Every ``import`` and ``from ... import`` statement of every module is read with :mod:`ast`
(function-local imports included, since a lazy import is still a dependency), its target
resolved to a folder, and the pair checked against the table below: a module may import its
own folder and the folders of lower ranks, never a peer (another folder of its rank) nor a
higher one. A new module lands in a layer by the folder it is put in; no name pattern has
to be kept up to date, and a folder of the table that does not exist yet checks nothing.
"""

import ast
from pathlib import Path
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]

# Rank of each folder, lowest first: a module may import its own folder and the ranks below;
# folders of one rank are peers and import none of each other. The CAN wire contract (can)
# is ROS-free beside the bag format; the run's users (tools, optim, ros, ident: damper
# identification from dyno tests) stand side by side on the plant, the CLIs above them all.
LAYERS = (
    ('damper_control.core', 0),
    ('damper_control.bag', 1),
    ('damper_control.can', 1),
    ('sim_plant', 2),
    ('damper_control.tools', 3),
    ('damper_control.optim', 3),
    ('damper_control.ros', 3),
    ('damper_control.ident', 3),
    ('damper_control.cli', 4),
)
ROS_FOLDER = 'damper_control.ros'
# ROS client libraries and generated interfaces: only the ROS folder may import them.
# (ament_index_python is a plain file lookup and may be used anywhere.)
ROS_ROOTS = ('rclpy', 'rosidl_runtime_py', 'rmw', 'launch', 'launch_ros', 'rosgraph_msgs',
             'builtin_interfaces', 'rcl_interfaces', 'lifecycle_msgs')
ROS_SUFFIXES = ('_msgs', '_srvs', '_interfaces')


def _module_name(path):
    rel = path.relative_to(ROOT).with_suffix('')
    parts = list(rel.parts)
    if parts[-1] == '__init__':
        parts.pop()
    return '.'.join(parts)


def _modules():
    files = sorted((ROOT / 'damper_control').rglob('*.py')) + sorted(
        (ROOT / 'sim_plant').rglob('*.py'))
    return [(f, _module_name(f)) for f in files]


def _imports(path, module):
    """Return the absolute names imported by ``path`` (module ``module``), with line numbers."""
    tree = ast.parse(path.read_text(), str(path))
    package = module if path.name == '__init__.py' else module.rpartition('.')[0]
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(a.name, node.lineno) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split('.')
                base = base[:len(base) - node.level + 1]
                target = '.'.join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            found.append((target, node.lineno))
            # 'from damper_control import core' imports the subpackage damper_control.core
            found += [(f'{target}.{a.name}', node.lineno) for a in node.names]
    return found


def _layer(name):
    for prefix, rank in LAYERS:
        if name == prefix or name.startswith(prefix + '.'):
            return prefix, rank
    return None


def _is_ros(name):
    root = name.split('.')[0]
    return root in ROS_ROOTS or root.endswith(ROS_SUFFIXES)


def test_every_module_has_a_layer():
    homeless = [m for _, m in _modules()
                if m not in ('damper_control', 'sim_plant') and _layer(m) is None]
    assert not homeless, f'modules outside every layer folder: {homeless}'
    assert len(_modules()) > 30  # the walk found the package


def _wrong_way(own, target):
    """Say why folder ``own`` may not import folder ``target`` (None: it may)."""
    if target[1] > own[1]:
        return f'{target[0]} is above it'
    if target[1] == own[1] and target[0] != own[0]:
        return f'{target[0]} is a peer of it'
    return None


def test_imports_run_one_way():
    bad = []
    for path, module in _modules():
        own = _layer(module)
        for name, line in _imports(path, module):
            target = _layer(name)
            if own is None or target is None:
                continue
            why = _wrong_way(own, target)
            if why:
                bad.append(f'{path.relative_to(ROOT)}:{line}: {own[0]} imports {name} ({why})')
    assert not bad, '\n'.join(bad)


def test_ros_only_in_the_ros_folder():
    bad = []
    for path, module in _modules():
        if module == ROS_FOLDER or module.startswith(ROS_FOLDER + '.'):
            continue
        for name, line in _imports(path, module):
            if _is_ros(name):
                bad.append(f'{path.relative_to(ROOT)}:{line}: imports {name}')
    assert not bad, '\n'.join(bad)


@pytest.mark.parametrize('name, expected', [
    ('damper_control.core.laws', 0), ('damper_control.bag.cdr', 1), ('sim_plant.models', 2),
    ('damper_control.can.wire', 1), ('damper_control.ident.fit', 3),
    ('damper_control.ros.controller_node', 3), ('damper_control.cli.demo', 4)])
def test_the_check_sees_the_folders(name, expected):
    assert _layer(name)[1] == expected
    assert _is_ros('rclpy.node') and _is_ros('sensor_msgs.msg') and _is_ros('std_srvs.srv')
    assert not _is_ros('numpy') and not _is_ros('ament_index_python.packages')


def test_the_check_catches_an_upward_import(tmp_path):
    """A core module importing the plant is what the walk must report (it can fail)."""
    fake = tmp_path / 'x.py'
    fake.write_text('def f():\n    from sim_plant import simulate\n'
                    'from ..tools import inproc\n')
    names = [n for n, _ in _imports(fake, 'damper_control.core.x')]
    assert 'sim_plant.simulate' in names and 'damper_control.tools.inproc' in names
    assert all(_layer(n)[1] > 0 for n in names if _layer(n))


@pytest.mark.parametrize('own, target, allowed', [
    ('damper_control.ros.transport', 'damper_control.tools.inproc', False),
    ('damper_control.optim.objective', 'damper_control.ros.msgs', False),
    ('damper_control.ident.fit', 'damper_control.optim.pso', False),
    ('damper_control.can.wire', 'damper_control.bag.cdr', False),
    ('damper_control.ident.fit', 'damper_control.bag.reader', True),
    ('damper_control.can.wire', 'damper_control.core.dampers', True),
    ('damper_control.ros.transport', 'sim_plant.scenario', True),
    ('damper_control.cli.run_scenario', 'damper_control.ros.transport', True),
    ('damper_control.tools.inproc', 'damper_control.tools.run_bag', True)])
def test_peers_import_none_of_each_other(own, target, allowed):
    """Folders of one rank are peers: an import between two of them is refused (it can fail)."""
    assert (_wrong_way(_layer(own), _layer(target)) is None) == allowed


@pytest.mark.slow  # a subprocess importing every module: minutes on cold caches
def test_non_ros_layers_import_without_ros():
    """Importing any module outside the ROS folder loads no ROS package, even transitively."""
    mods = [m for _, m in _modules() if not (m == ROS_FOLDER or m.startswith(ROS_FOLDER + '.'))]
    code = (
        'import importlib, sys\n'
        'class Block:\n'
        '    def find_spec(self, name, path=None, target=None):\n'
        f'        root = name.split(".")[0]\n'
        f'        if root in {ROS_ROOTS!r} or root.endswith({ROS_SUFFIXES!r}):\n'
        '            raise ImportError("ROS import below the ROS folder: " + name)\n'
        'sys.meta_path.insert(0, Block())\n'
        f'for m in {mods!r}:\n'
        '    importlib.import_module(m)\n'
        'print("ok")\n')
    res = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                         text=True, timeout=600)  # a hang guard: cold numba caches
    assert res.returncode == 0 and res.stdout.strip() == 'ok', res.stderr
