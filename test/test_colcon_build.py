"""colcon builds the package as a ROS install would: executables where `ros2 run` looks."""

import configparser
import os
from pathlib import Path
import shutil
import subprocess
import sys

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _console_scripts(tmp):
    # setup.py is the truth: ask setuptools for the entry points it declares.
    subprocess.run([sys.executable, 'setup.py', '-q', 'egg_info', '--egg-base', str(tmp)],
                   cwd=ROOT, capture_output=True, text=True, check=True)
    parser = configparser.ConfigParser()
    parser.read(tmp / 'damper_control.egg-info' / 'entry_points.txt')
    return sorted(parser['console_scripts'])


@pytest.fixture(scope='module')
def install(tmp_path_factory):
    colcon = Path(sys.executable).with_name('colcon')
    if not colcon.exists():
        pytest.skip('colcon is not installed in this environment')
    ws = tmp_path_factory.mktemp('ws')
    src = ws / 'src' / 'damper_control'
    files = subprocess.run(['git', 'ls-files', '--cached', '--others', '--exclude-standard'],
                           cwd=ROOT, capture_output=True, text=True, check=True).stdout.split()
    for rel in files:
        if (ROOT / rel).is_file():
            (src / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(ROOT / rel, src / rel)
    res = subprocess.run([str(colcon), '--log-base', str(ws / 'log'), 'build', '--base-paths',
                          str(ws / 'src'), '--build-base', str(ws / 'build'), '--install-base',
                          str(ws / 'install')], cwd=ws, capture_output=True, text=True,
                         timeout=300)
    assert res.returncode == 0, res.stdout + res.stderr
    return ws / 'install' / 'damper_control'


def test_every_console_script_is_installed_where_ros2_run_looks(install, tmp_path):
    scripts = _console_scripts(tmp_path)
    assert 'run_scenario' in scripts and 'analyze_bag' in scripts
    for name in scripts:
        exe = install / 'lib' / 'damper_control' / name
        assert exe.is_file() and os.access(exe, os.X_OK), name


def test_ament_index_marker_package_xml_and_config_are_installed(install):
    share = install / 'share'
    assert (share / 'ament_index' / 'resource_index' / 'packages' / 'damper_control').is_file()
    assert (share / 'damper_control' / 'package.xml').is_file()
    assert (share / 'damper_control' / 'config' / 'quarter_car.yaml').is_file()
    assert list((share / 'damper_control' / 'config' / 'curves').glob('*.yaml'))


def test_installed_executable_runs_from_the_install_tree(install, tmp_path):
    env = _install_env(install)
    exe = install / 'lib' / 'damper_control' / 'run_scenario'
    res = subprocess.run([str(exe), '--transport', 'inproc', '--strategy', 'curve',
                          '--duration', '1', '--out', str(tmp_path / 'bag')], env=env,
                         cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    # The code ran from the install tree and found the installed config there.
    assert str(install) in subprocess.run(
        [sys.executable, '-c', 'import damper_control.core.paths as p; print(p.config_dir())'],
        env=env, cwd=tmp_path, capture_output=True, text=True).stdout


def _install_env(install):
    site = next((install / 'lib').glob('python3*/site-packages'))
    env = dict(os.environ, PYTHONPATH=str(site),
               AMENT_PREFIX_PATH=f'{install}{os.pathsep}{sys.prefix}')
    env.pop('DAMPER_CONTROL_CONFIG', None)
    return env


def test_install_tree_starts_both_nodes(install, tmp_path):
    import json
    import signal
    env = _install_env(install)
    lib = install / 'lib' / 'damper_control'
    ctrl = subprocess.Popen([str(lib / 'controller_node')], env=env, cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        first = json.loads(ctrl.stdout.readline())
        assert first['event'] == 'ready'
        ctrl.send_signal(signal.SIGINT)
        assert ctrl.wait(timeout=30) == 0
    finally:
        if ctrl.poll() is None:
            ctrl.kill()
            ctrl.wait()
    res = subprocess.run([str(lib / 'plant_node'), '--ros-args', '-p', 'duration:=0.05', '-p',
                          'pace:=realtime', '-p', 'wait_ride_height_subscribers:=0'],
                         env=env, cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert res.returncode == 0, res.stderr
    events = [json.loads(line) for line in res.stdout.splitlines() if line.startswith('{')]
    assert any(e.get('state') == 'done' for e in events), res.stdout
