"""launch/car.launch.py with the real ``ros2 launch``: controller and CAN bridge in order.

The ECU simulator runs in the bridge's process on python-can's virtual bus (the chain
controller over DDS -> bridge -> bus -> ECU -> plant, without a car); skipped where the
``ros2`` command is absent.
"""

import os
from pathlib import Path
import shutil
import signal
import subprocess
import sys
import time

import pytest

ROOT = Path(__file__).resolve().parents[2]
LAUNCH_FILE = ROOT / 'launch' / 'car.launch.py'
ROS2 = shutil.which('ros2') or str(Path(sys.executable).with_name('ros2'))


def test_car_launch_file_compiles():
    import py_compile
    py_compile.compile(str(LAUNCH_FILE), doraise=True)


def _env(offset):
    """Return the environment: the run's own domain plus ``offset``, discovery local."""
    env = dict(os.environ)
    env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    base = int(os.environ.get('ROS_DOMAIN_ID', '0'))
    env['ROS_DOMAIN_ID'] = str((base + offset) % 101)
    return env


@pytest.mark.skipif(not os.path.exists(ROS2), reason='no ros2 command (make venv without '
                    'the vendored ROS 2 sources)')
def test_ros2_launch_car_brings_up_controller_then_bridge_and_commands_flow(tmp_path):
    import rclpy

    from damper_control.bag.cdr import decode_joint_state
    from damper_control.ros import msgs as ros_msgs
    env = _env(0)
    ctx, node, ex, rides, cmds, diags = _probe(env, 'car_launch_probe')
    launch = subprocess.Popen(
        [ROS2, 'launch', 'damper_control', 'car.launch.py',
         'ecu_simulator:=quarter_car_vehicle.yaml', 'ecu_duration:=600.0',
         f'bag:={tmp_path / "bag"}', f'can_log:={tmp_path / "car.log"}'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True)
    try:
        end = time.monotonic() + 120
        while len(cmds) < 300:  # the plant steps at 500 Hz on the controller's currents
            assert launch.poll() is None, launch.stdout.read()[-3000:]
            assert time.monotonic() < end, f'{len(rides)} samples, {len(cmds)} commands'
            ex.spin_once(timeout_sec=0.1)
        bridge = None
        # The bridge's 1 Hz diagnostics: the latest may be from before its activation or
        # before its first frames (300 commands take 0.6 s), when the E2E state is still
        # nodata: wait (bounded) for one sent while active after 100 samples (past the E2E
        # state machine's init window).
        while bridge is None or bridge.get('state') != 'active' or int(
                bridge.get('samples_published', '0')) < 100:
            assert time.monotonic() < end, f'the bridge reports {bridge}'
            ex.spin_once(timeout_sec=0.1)
            for d in diags:
                for s in d.status:
                    if s.name.startswith('can_bridge_node'):
                        bridge = {kv.key: kv.value for kv in s.values}
        assert bridge['bus.state'] == 'active'
        assert bridge['Sensors.e2e_state'] == 'valid'
    finally:
        out = _stop(launch)
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    assert launch.returncode == 0, out[-3000:]
    # the order: the controller configured, then the bridge, the bridge activated last
    lines = out.splitlines()

    def first(text):
        i = next((i for i, ln in enumerate(lines) if text in ln), None)
        assert i is not None, f'no {text!r} in the output:\n{out[-3000:]}'
        return i
    assert first('configured: mode curve') < first('can_bridge_node: configured') < first(
        'can_bridge_node: active'), out[-3000:]
    r = [decode_joint_state(d) for d in rides]
    c = [decode_joint_state(d) for d in cmds]
    assert r[0].names == ('qc',) and c[0].names == ('qc',)
    stamps = [m.stamp_ns for m in r]
    gaps = sorted({b - a for a, b in zip(stamps, stamps[1:])})
    assert stamps == sorted(stamps) and stamps[1] - stamps[0] == 2_000_000, gaps[:10]
    # every command answers a sample the bridge published, but the controller's watchdog
    # fail-safe (stamped on the sensor clock after the last sample) when the samples stop.
    # The probe's ride-height subscription may match the bridge after its first samples
    # (no durability on a sensor stream; 1.5 s on one CI run) while the commands' matched
    # from the start: a command from before the probe's first sample answers a sample on
    # the 2 ms grid of the sensor clock, one inside its span a sample it saw.
    known = set(stamps)
    early = [m for m in c if m.stamp_ns < stamps[0]]
    extra = [m for m in c if m.stamp_ns >= stamps[0] and m.stamp_ns not in known]
    seen = (f'{len(r)} samples {stamps[0]}..{stamps[-1]}, {len(c)} commands ({len(early)} '
            f'before the first sample seen), extra '
            f'{[(m.stamp_ns, float(m.effort[0])) for m in extra[:10]]}\n{out[-3000:]}')
    assert all(m.stamp_ns >= 0 and m.stamp_ns % 2_000_000 == 0 for m in early), seen
    assert len(extra) <= 0.01 * len(c), seen
    assert all(float(m.effort[0]) == 1.1 for m in extra), seen  # failsafe_current
    assert all(stamps[0] < m.stamp_ns < stamps[-1] + 10**9 for m in extra), seen
    # the drive's bag (the recorder) and its bus log (the bridge): analyze_bag and canlog
    from damper_control.bag import BagReader
    from damper_control.tools import canlog
    counts = BagReader(tmp_path / 'bag').message_counts()
    assert counts[ros_msgs.TOPIC_RIDE_HEIGHT] >= 300, (counts, out[-3000:])
    assert counts[ros_msgs.TOPIC_DAMPER_CURRENT] >= 300, (counts, out[-3000:])
    summary = canlog.log_to_bag(tmp_path / 'car.log',
                                ROOT / 'config' / 'can' / 'damper_fd.yaml',
                                tmp_path / 'from_log', dampers=['qc'])
    assert summary['samples'] >= 300 and summary['commands'] >= 250, summary
    assert summary['refused'] == {}, summary


@pytest.mark.skipif(not os.path.exists(ROS2), reason='no ros2 command (make venv without '
                    'the vendored ROS 2 sources)')
def test_lockstep_car_chain_over_dds_equals_the_run_over_can(tmp_path):
    """Lockstep over DDS and the bus: the bag is the in-process run over CAN's, bit for bit.

    controller_node (DDS) -> can_bridge_node -> bus -> ECU simulator (plant): its bag's ride
    heights and valve currents equal tools/canrun's of the same scenario, every sample.
    """
    import numpy as np

    from damper_control.bag import read_series
    from damper_control.tools.canrun import run_can
    from sim_plant.scenario import Scenario
    env = _env(0)
    launch = subprocess.Popen(
        [ROS2, 'launch', 'damper_control', 'car.launch.py',
         'ecu_simulator:=quarter_car_vehicle.yaml', 'ecu_duration:=1.0', 'ecu_pace:=lockstep',
         f'bag:={tmp_path / "bag"}'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True)
    try:
        out, _ = launch.communicate(timeout=240)  # the ECU's road ends: the bridge exits
    except subprocess.TimeoutExpired:
        os.killpg(launch.pid, signal.SIGINT)
        out, _ = launch.communicate(timeout=60)
    bag = read_series(tmp_path / 'bag')
    n = bag['position'].shape[0]
    assert 495 <= n <= 500, out[-3000:]  # 1 s at 500 Hz (the very last may miss the bag)
    scn = Scenario(plant_config=str(ROOT / 'config' / 'quarter_car_vehicle.yaml'),
                   curve=str(ROOT / 'config' / 'curves' / 'quarter_car_vehicle_D.yaml'),
                   duration=1.0, dt=0.002, plant_overrides=(('damper.command_delay', 1),))
    ref = run_can(scn, ROOT / 'config' / 'can' / 'damper_fd.yaml')
    assert np.array_equal(bag['t_ns'], np.arange(n) * 2_000_000)
    assert np.array_equal(bag['position'], ref.run.measured['position'][:n])
    k = bag['current'].shape[0]
    assert k >= n - 1 and np.array_equal(bag['current'], ref.run.currents[:k])
    assert np.array_equal(bag['cmd_stamp_ns'][:n], bag['t_ns'][:len(bag['cmd_stamp_ns'])])
    # every ECU cycle had the setpoint of its sample (none went on after a wait): the
    # bridge's last status line
    import json
    done = [json.loads(ln.partition('] ')[2]) for ln in out.splitlines()
            if ln.startswith('[can_bridge_node') and '"event": "done"' in ln]
    assert done and done[-1]['samples'] == 500 and done[-1]['timeouts'] == 0, done


@pytest.mark.skipif(not os.path.exists(ROS2), reason='no ros2 command (make venv without '
                    'the vendored ROS 2 sources)')
def test_ros2_launch_car_with_the_production_split(tmp_path):
    # the split map: the bridge alone, sending the curve to the ECU simulator, which runs it
    import rclpy

    from damper_control.ros import msgs as ros_msgs
    env = _env(2)
    ctx, node, ex, rides, _, diags = _probe(env, 'car_split_probe')
    launch = subprocess.Popen(
        [ROS2, 'launch', 'damper_control', 'car.launch.py', 'signal_map:=can/damper_split.yaml',
         'ecu_simulator:=quarter_car_vehicle.yaml', 'ecu_duration:=600.0', 'road_class:=D',
         f'bag:={tmp_path / "bag"}'],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
        start_new_session=True)
    out = ''
    try:
        end = time.monotonic() + 120
        bridge = {}
        while bridge.get('split.ecu_curve') != '1' or len(rides) < 30:
            assert launch.poll() is None, launch.stdout.read()[-3000:]
            assert time.monotonic() < end, f'{len(rides)} samples, the bridge: {bridge}'
            ex.spin_once(timeout_sec=0.1)
            for d in diags:
                for s in d.status:
                    if s.name.startswith('can_bridge_node'):
                        bridge = {kv.key: kv.value for kv in s.values}
        assert bridge['state'] == 'active' and bridge['split.offered_curve'] == '1'
    finally:
        out = _stop(launch)
        node.destroy_node()
        rclpy.shutdown(context=ctx)
    assert launch.returncode == 0, out[-3000:]
    assert 'controller_node' not in out and 'can_bridge_node: active' in out, out[-3000:]
    from damper_control.bag import BagReader
    reader = BagReader(tmp_path / 'bag')
    assert reader.message_counts()[ros_msgs.TOPIC_RIDE_HEIGHT] >= 30
    assert reader.metadata['custom_data']['damper_control.transport'] == 'can_split'


def _probe(env, name):
    """Return a probe on the launch's domain: ``(ctx, node, executor, rides, currents, diags)``."""
    import rclpy
    from diagnostic_msgs.msg import DiagnosticArray
    from sensor_msgs.msg import JointState

    from damper_control.ros import msgs as ros_msgs
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=int(env['ROS_DOMAIN_ID']))
    node = rclpy.create_node(name, context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(node)
    rides, cmds, diags = [], [], []
    qos = ros_msgs.qos_profile('reliable', ros_msgs.RUN_DEPTH)
    node.create_subscription(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, rides.append, qos,
                             raw=True)
    node.create_subscription(JointState, ros_msgs.TOPIC_DAMPER_CURRENT, cmds.append, qos,
                             raw=True)
    node.create_subscription(DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS, diags.append, qos)
    return ctx, node, ex, rides, cmds, diags


def _stop(launch):
    """Stop a ros2 launch (SIGINT, bounded; then SIGKILL to its group); return its output."""
    if launch.poll() is None:
        launch.send_signal(signal.SIGINT)
        try:
            launch.wait(timeout=60)
        except subprocess.TimeoutExpired:
            os.killpg(launch.pid, signal.SIGKILL)
            launch.wait()
    out = launch.stdout.read()
    launch.stdout.close()
    return out
