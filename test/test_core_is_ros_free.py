"""The numeric core imports neither rclpy nor any ROS message package."""

from pathlib import Path
import re
import subprocess
import sys

ROOT = Path(__file__).resolve().parents[1]
ADAPTER = re.compile(r'(_node|^ros_|recorder)')


def _core_modules():
    mods = []
    for pkg in ('sim_plant', 'damper_control'):
        for f in sorted((ROOT / pkg).glob('*.py')):
            if not ADAPTER.search(f.stem):
                mods.append(f'{pkg}.{f.stem}' if f.stem != '__init__' else pkg)
    return mods


def test_core_modules_import_without_ros():
    mods = _core_modules()
    assert 'sim_plant.simulate' in mods and 'damper_control.laws' in mods
    code = (
        'import importlib, sys\n'
        'class Block:\n'
        '    def find_spec(self, name, path=None, target=None):\n'
        '        if name.split(".")[0] in ("rclpy", "sensor_msgs", "geometry_msgs",'
        ' "std_msgs", "rosgraph_msgs", "diagnostic_msgs"):\n'
        '            raise ImportError("ROS import from the core: " + name)\n'
        'sys.meta_path.insert(0, Block())\n'
        f'for m in {mods!r}:\n'
        '    importlib.import_module(m)\n'
        'print("ok")\n')
    res = subprocess.run([sys.executable, '-c', code], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert res.returncode == 0 and res.stdout.strip() == 'ok', res.stderr
