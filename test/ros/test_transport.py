"""ros.transport: domains, the nodes' parameters, and no process left on any exit path.

Truth: real DDS participants (a domain with one is in use), the nodes' own parameter
services queried during a run on the domain run_ros chose (conftest ``param_probe``), the
scenario the run was given, and /proc (conftest ``proc_scan``): no live child of this
process and no process holding the run's domain once run_ros has returned or raised.
"""

import dataclasses
import os
import random
import signal

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.parameter import Parameter, parameter_dict_from_yaml_file  # noqa: E402, I202

from damper_control.bag import read_series  # noqa: E402
from damper_control.ros import transport  # noqa: E402
from damper_control.ros.plant_node import PlantNode  # noqa: E402
from sim_plant.scenario import (load_scenario_plant, reference_for,  # noqa: E402
                                Scenario, strategy_law)


# ------------------------------------------------------------------------ domains

def test_a_domain_with_a_live_participant_is_in_use():
    d = transport.pick_domain_id()
    assert d in transport.DOMAIN_RANGE and not transport.domain_in_use(d)
    ctx = rclpy.Context()
    rclpy.init(context=ctx, domain_id=d)
    try:
        node = rclpy.create_node('domain_probe', context=ctx)
        assert transport.domain_in_use(d)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


def test_pick_domain_id_skips_the_domains_in_use_in_its_order(monkeypatch):
    order = list(transport.DOMAIN_RANGE)
    random.Random(5).shuffle(order)
    busy = set(order[:3])
    monkeypatch.setattr(transport, 'domain_in_use', lambda d: d in busy)
    assert transport.pick_domain_id(random.Random(5)) == order[3]
    monkeypatch.setattr(transport, 'domain_in_use', lambda d: True)
    with pytest.raises(transport.RosRunError, match='no free ROS_DOMAIN_ID in 100..232'):
        transport.pick_domain_id()


def test_run_domains_stay_clear_of_the_ones_tests_and_users_set():
    # conftest picks 5..94, a user's default is 0; 232 is the last the RTPS port map allows.
    assert min(transport.DOMAIN_RANGE) == 100 and max(transport.DOMAIN_RANGE) == 232
    assert 7400 + 250 * 232 + 10 + 2 * 4 + 1 < 65536 < 7400 + 250 * 233


def test_exit_text_names_signals_and_codes():
    assert transport._exit_text(-signal.SIGKILL) == 'was killed by SIGKILL'
    assert transport._exit_text(2) == 'exited with code 2'
    assert transport._exit_text(-99) == 'was killed by signal 99'


# -------------------------------------------------------------- parameters of the nodes

@pytest.mark.parametrize('scn', [
    Scenario(strategy='passive', passive_c=1875.0, seed=4, speed_kmh=72.0, duration=2.0,
             plant_overrides=(('quarter_car.sprung_mass', 351.5),)),
    Scenario(strategy='skyhook', road='sweep', sweep_amplitude=0.02, duration=3.0),
    Scenario(model='truck', strategy='sh_add', road_grade='C', duration=1.0),
], ids=['passive', 'skyhook-sweep', 'truck'])
def test_the_parameter_files_describe_the_scenario(tmp_path, scn):
    plant, scn = load_scenario_plant(scn)
    plant_p, ctrl_p, rec_p, curve = transport.node_parameters(scn, plant, 'lockstep',
                                                              tmp_path / 'bag')
    # Through the files the nodes get, parsed by rclpy's own parameter-file reader.
    files = {}
    for node, values in (('plant_node', plant_p), ('controller_node', ctrl_p),
                         ('recorder_node', rec_p)):
        path = transport._write_params(tmp_path / f'{node}.yaml', node, values)
        files[node] = {k: Parameter.from_parameter_msg(v).value
                       for k, v in parameter_dict_from_yaml_file(path).items()}
    law, params, desc = strategy_law(scn, plant)
    p = files['plant_node']
    assert (p['model'], p['road'], p['road_grade'], p['seed']) == (
        scn.model, scn.road, scn.road_grade, scn.seed)
    assert (p['speed_kmh'], p['duration'], p['dt']) == (scn.speed_kmh, scn.duration, scn.dt)
    assert p['sweep_amplitude'] == scn.sweep_amplitude
    assert list(p['reference_damping']) == reference_for(plant, law, params)[0].tolist()
    c = files['controller_node']
    assert c['mode'] == desc['mode'] and list(c['dampers']) == list(plant.damper_names)
    assert (c['c_min'], c['c_max']) == (plant.c_min, plant.c_max)
    if scn.strategy == 'passive':
        assert c['passive_c'] == c['failsafe_c'] == 1875.0  # the scenario's, unclamped
    assert curve is None
    assert files['recorder_node']['bag'] == str(tmp_path / 'bag')
    # A plant node given those parameters plays that very scenario (overrides included).
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = PlantNode(context=ctx, parameter_overrides=[
            Parameter(k, value=v) for k, v in files['plant_node'].items()])
        # The plant knows no law: every other field of the scenario is the same.
        assert dataclasses.replace(node.scenario, strategy=scn.strategy,
                                   passive_c=scn.passive_c) == scn
        np.testing.assert_array_equal(node.plant.A, plant.A)
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


def test_bad_arguments_are_refused_before_any_process(tmp_path, proc_scan):
    before = set(proc_scan.children())
    with pytest.raises(ValueError, match="pace 'fast'"):
        transport.run_ros(Scenario(), tmp_path / 'a', pace='fast')
    with pytest.raises(ValueError, match=r"unknown nodes \['planet'\]"):
        transport.run_ros(Scenario(duration=0.1), tmp_path / 'b', node_params={'planet': {}})
    (tmp_path / 'c').mkdir()
    (tmp_path / 'c' / 'x').write_text('x')
    with pytest.raises(FileExistsError, match='not empty'):
        transport.run_ros(Scenario(duration=0.1), tmp_path / 'c')
    assert set(proc_scan.children()) == before


# ------------------------------------------------------------------ runs over DDS

class _Seen(Exception):
    """Raised from the progress callback once the running nodes were inspected."""


def test_the_running_nodes_have_the_scenario_s_parameters_on_a_domain_of_their_own(
        tmp_path, proc_scan, param_probe):
    scn = Scenario(strategy='passive', passive_c=1200.0, seed=11, speed_kmh=65.0,
                   duration=120.0)
    seen = {}
    before = set(proc_scan.children())  # e.g. multiprocessing's resource tracker

    def inspect(k, n):
        if seen:
            return
        kids = set(proc_scan.children()) - before
        domains = {proc_scan.environ(pid).get('ROS_DOMAIN_ID') for pid in kids}
        (d,) = domains
        seen['domain'], seen['children'] = int(d), len(kids)
        probe = param_probe(domain_id=int(d))
        seen['plant'] = probe.get('/plant_node', ['model', 'seed', 'speed_kmh', 'duration',
                                                  'pace', 'reference_damping'])
        seen['controller'] = probe.get('/controller_node', ['mode', 'passive_c', 'dampers'])
        seen['recorder'] = probe.get('/recorder_node', ['bag'])
        seen['nodes'] = probe.node_names(
            expect=('controller_node', 'plant_node', 'recorder_node'))
        raise _Seen()
    with pytest.raises(_Seen):
        transport.run_ros(scn, tmp_path / 'bag', progress=inspect, timeout=300)
    d = seen['domain']
    assert d in transport.DOMAIN_RANGE and d != int(os.environ['ROS_DOMAIN_ID'])
    assert seen['children'] == 3
    # Nobody else on that domain: exactly the run's three nodes.
    assert seen['nodes'] == ['controller_node', 'plant_node', 'recorder_node']
    p = seen['plant']
    assert (p['model'], p['seed'], p['speed_kmh'], p['duration'], p['pace']) == (
        'quarter_car', 11, 65.0, 120.0, 'lockstep')
    assert list(p['reference_damping']) == [1200.0]
    assert seen['controller']['mode'] == 'passive'
    assert seen['controller']['passive_c'] == 1200.0
    assert list(seen['controller']['dampers']) == ['qc']
    assert seen['recorder']['bag'] == str(tmp_path / 'bag')
    # An exception of the caller's own stops every process and still closes the bag.
    assert set(proc_scan.children()) - before == set()
    assert proc_scan.settled(d) == []
    assert read_series(tmp_path / 'bag')['complete']


def test_a_refused_node_fails_the_run_by_name_and_leaves_no_process(tmp_path, proc_scan):
    domain = transport.pick_domain_id()
    before = set(proc_scan.children())
    with pytest.raises(transport.RosRunError, match='plant_node: .*speed_kmh'):
        transport.run_ros(Scenario(duration=1.0), tmp_path / 'bag', domain_id=domain,
                          timeout=300, node_params={'plant': {'speed_kmh': 1000.0}})
    assert set(proc_scan.children()) - before == set()
    assert proc_scan.settled(domain) == []


def test_a_finished_run_leaves_no_process(tmp_path, proc_scan):
    before = set(proc_scan.children())
    summary = transport.run_ros(Scenario(strategy='passive_min', duration=0.3),
                                tmp_path / 'bag', timeout=300)
    assert set(proc_scan.children()) - before == set()
    assert proc_scan.settled(summary['domain_id'], timeout=1.0) == []
    assert summary['domain_id'] in transport.DOMAIN_RANGE
    assert summary['samples'] == 300 and summary['missed'] == summary['timeouts'] == 0
    assert summary['recorded']['/suspension/damping_cmd'] == 300
