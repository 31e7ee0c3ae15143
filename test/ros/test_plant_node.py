"""ros.plant_node: parameters through the real services, refusals, and a lockstep run.

The node runs in this process on the session's ROS_DOMAIN_ID, its parameters are read
through its parameter services (conftest ``param_probe``), and a test node answers its
samples over DDS. Truth: the scenario the parameters describe, run by
:func:`damper_control.tools.inproc.run_inproc` (the plant must publish exactly its series),
the counts of what the test node itself did or left undone, and the exit code of a real
process.
"""

import math

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.parameter import Parameter  # noqa: E402, I202 (after the skip)
from sensor_msgs.msg import JointState  # noqa: E402

from conftest import NodeRig  # noqa: E402
from damper_control.ros import msgs as ros_msgs  # noqa: E402
from damper_control.ros.plant_node import NODE_PARAMETERS, PlantNode  # noqa: E402
from damper_control.tools.inproc import run_inproc  # noqa: E402
from sim_plant.road import build_road  # noqa: E402
from sim_plant.scenario import plant_fields, Scenario  # noqa: E402


class _Rig(NodeRig):
    """A PlantNode and a test node that answers its samples, in one context and executor."""

    def __init__(self, overrides=(), answer=None):
        super().__init__(lambda ctx: PlantNode(context=ctx, parameter_overrides=list(overrides)),
                         'plant_test_peer')
        qos = ros_msgs.qos_profile('reliable')
        self.cmd = self.peer.create_publisher(JointState, ros_msgs.TOPIC_DAMPING_CMD, qos)
        self.samples = []
        self.answer = answer
        self.peer.create_subscription(JointState, ros_msgs.TOPIC_RIDE_HEIGHT, self._on_ride,
                                      qos)

    def _on_ride(self, msg):
        s = ros_msgs.joint_arrays(msg)
        self.samples.append(s)
        reply = self.answer(len(self.samples) - 1, s) if self.answer else None
        if reply is not None:
            names, c = reply
            self.cmd.publish(ros_msgs.joint_state_msg(s['stamp_ns'], names, effort=c))

    def run(self):
        return self.node.run(self.ex, ros_msgs.StopFlag(signals=()))


@pytest.fixture
def rig():
    r = _Rig([Parameter('duration', value=0.05)])
    yield r
    r.close()


# ------------------------------------------------------------------ descriptors

# The ranges the node states for its numeric parameters (inclusive).
RANGES = {
    'speed_kmh': (0.1, 500.0), 'duration': (0.01, 1.0e6), 'seed': (0, 2 ** 31 - 1),
    'dt': (0.0, 0.01), 'sweep_amplitude': (1e-06, 1.0), 'sweep_f_start': (0.001, 1e3),
    'sweep_f_end': (0.001, 1e3), 'command_timeout': (0.0001, 60.0),
    'startup_timeout': (0.0, 3600.0), 'wait_ride_height_subscribers': (0, 100),
    'wait_record_subscribers': (0, 100), 'max_consecutive_timeouts': (0, 10 ** 9),
    'progress_interval': (0.0, 3600.0), 'qos_depth': (1, 100000),
    'inject_divergence_at': (-1.0, 1.0e6),
}


def test_every_parameter_is_read_only_and_described(rig, param_probe):
    probe = param_probe(context=rig.ctx, executor=rig.ex)
    own = ('use_sim_time', 'start_type_description_service')  # rclpy's own, not the node's
    names = [n for n in probe.names('plant_node') if n not in own]
    # 23 of the plant itself, the 3 real-time options, route (road-adaptive drives),
    # wait_twist_subscribers, plant_config (vehicle configurations), allow_implausible
    # (physical ranges) and faults (run_scenario --fault).
    assert len(names) == 31 and {'faults', 'allow_implausible'} <= set(names)
    for name, d in probe.describe('plant_node', names).items():
        assert d.read_only, name
        assert d.description, name


def test_the_declared_parameters_are_the_scenario_fields_and_the_nodes_own(rig, param_probe):
    """The scenario's parameters are declared from its fields: a new field needs no edit here."""
    probe = param_probe(context=rig.ctx, executor=rig.ex)
    own = ('use_sim_time', 'start_type_description_service')  # rclpy's own, not the node's
    names = {n for n in probe.names('plant_node') if n not in own}
    fields = {f.name for f in plant_fields()}
    node_own = {spec[0] for spec in NODE_PARAMETERS}
    assert not fields & node_own
    assert names == fields | node_own
    given = {k: v for k, v in Scenario().to_params().items() if k != 'duration'}
    assert probe.get('plant_node', list(given)) == given


def test_the_node_runs_the_scenario_its_parameters_mirror():
    scn = Scenario(road='sweep', speed_kmh=72.0, duration=0.02, seed=11, dt=0.0005,
                   sweep_amplitude=0.005, sweep_f_start=2.0, sweep_f_end=30.0,
                   plant_overrides=(('quarter_car.sprung_mass', 351.5),))
    r = _Rig([Parameter(k, value=v) for k, v in scn.to_params().items()])
    try:
        assert r.node.scenario == scn
    finally:
        r.close()


def test_the_numeric_ranges_are_the_stated_ones_and_hold_the_defaults(rig, param_probe):
    probe = param_probe(context=rig.ctx, executor=rig.ex)
    described = probe.describe('plant_node', list(RANGES))
    values = probe.get('plant_node', list(RANGES))
    for name, (lo, hi) in RANGES.items():
        d = described[name]
        (r,) = d.floating_point_range if isinstance(lo, float) else d.integer_range
        assert (r.from_value, r.to_value) == (lo, hi), name
        if name != 'duration':  # the rig runs 0.05 s
            assert lo <= values[name] <= hi, name


def test_the_dt_range_is_the_one_a_scenario_accepts():
    lo, hi = RANGES['dt']
    Scenario(dt=hi)
    with pytest.raises(ValueError):
        Scenario(dt=hi * 1.001)


def test_a_change_through_the_service_is_refused_and_nothing_changes(rig, param_probe):
    probe = param_probe(context=rig.ctx, executor=rig.ex)
    (res,) = probe.set('plant_node', [Parameter('speed_kmh', value=60.0)])
    assert not res.successful and 'read-only' in res.reason
    assert probe.get('plant_node', ['speed_kmh']) == {'speed_kmh': 50.0}
    assert rig.node.scenario.speed_kmh == 50.0


# ------------------------------------------------------------------ refused at start

@pytest.mark.parametrize('name, value', [
    ('speed_kmh', 1000.0), ('speed_kmh', 0.0), ('dt', 0.02), ('seed', -1),
    ('command_timeout', 0.0), ('qos_depth', 0)])
def test_an_out_of_range_parameter_is_refused_at_start(name, value):
    # A ValueError naming the parameter (the scenario's message for scenario fields), which
    # node_main turns into one line and exit 2.
    with pytest.raises(ValueError, match=name):
        _Rig([Parameter(name, value=value)])


@pytest.mark.parametrize('name, value, words', [
    ('pace', 'fast', "pace: 'fast' is not one of"),
    ('reference_damping', [1000.0, 1000.0], 'reference_damping: expected'),
    ('reference_damping', [1000.0, math.nan], 'reference_damping'),
    ('plant_overrides', ['quarter_car.mass=3'], "no parameter 'mass'"),
    ('plant_overrides', ['quarter_car.sprung_mass'], 'is not SECTION.NAME=NUMBER'),
    ('model', 'bus', "model.*'bus'"),
    ('road_grade', 'Z', "road grade 'Z'"),
    ('publish_first', 'clock', 'publish_first'),
    ('cmd_qos', 'fast', 'cmd_qos'),
])
def test_a_parameter_that_makes_no_sense_is_refused_at_start(name, value, words):
    with pytest.raises(ValueError, match=words):
        _Rig([Parameter(name, value=value)])


def test_a_refused_plant_process_exits_2_with_one_line(launcher):
    # Two at once (a declared range, the model config), started in parallel.
    cases = {'speed_kmh:=1000.0': '(speed_kmh): 1000.0 km/h: expected a number in',
             'plant_overrides:=[quarter_car.sprung_mass=-1.0]': 'quarter_car.sprung_mass'}
    procs = {arg: launcher.node('plant_node', arg) for arg in cases}
    for arg, words in cases.items():
        out, err = procs[arg].communicate(timeout=120)
        assert procs[arg].returncode == 2, (arg, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith('plant_node: ') and words in lines[0], \
            (arg, err)
        assert '"event": "error"' in out


# ------------------------------------------------------------------ the run

def test_the_node_plays_the_scenario_its_parameters_describe():
    r = _Rig([Parameter('duration', value=0.3), Parameter('seed', value=9),
              Parameter('speed_kmh', value=70.0), Parameter('reference_damping', value=[1000.0])],
             answer=lambda k, s: (('qc',), [1000.0]))
    try:
        want = Scenario(strategy='passive', passive_c=1000.0, duration=0.3, seed=9,
                        speed_kmh=70.0, dt=0.001)
        assert r.node.scenario == Scenario(duration=0.3, seed=9, speed_kmh=70.0, dt=0.001)
        np.testing.assert_array_equal(r.node.stepper._road,
                                      build_road(r.node.scenario, r.node.plant))
        summary = r.run()
    finally:
        r.close()
    assert summary['state'] == 'done' and summary['samples'] == 300
    assert (summary['timeouts'], summary['missed'], summary['commands']) == (0, 0, 300)
    ref = run_inproc(want).result
    got = r.samples
    assert [s['stamp_ns'] for s in got] == [k * 1_000_000 for k in range(300)]
    # The series of the inproc run, to the bit: same road, same step, same commands.
    np.testing.assert_array_equal([s['velocity'][0] for s in got], ref.v_d[0, :, 0])
    np.testing.assert_array_equal([s['position'][0] for s in got], ref.deflection[0, :, 0])


def test_unanswered_samples_and_bad_commands_are_counted_and_the_run_goes_on():
    # Even samples answered; odd ones get a command for a damper the plant does not have.
    def answer(k, s):
        return (('qc',), [700.0]) if k % 2 == 0 else (('zz',), [700.0])
    r = _Rig([Parameter('duration', value=0.04), Parameter('command_timeout', value=0.05)],
             answer=answer)
    try:
        summary = r.run()
    finally:
        r.close()
    assert summary['state'] == 'done' and summary['samples'] == len(r.samples) == 40
    assert summary['missed'] == 20 and summary['bad_commands'] == 20
    assert summary['commands'] == 20
    assert summary['timeouts'] >= 20  # an answer later than 50 ms (a loaded host) adds one
