"""run_scenario --transport can-inproc / can: a vehicle run over the bus, its bag, its log.

The chain of processes (``--transport can``) is test/ros/test_run_scenario_can_chain.py;
its bad input, refused before a process starts, is here.
"""

import json
from pathlib import Path

import numpy as np
import pytest

from damper_control.bag import BagReader, read_series
from damper_control.cli import run_scenario
from damper_control.tools import canlog

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = str(ROOT / 'config' / 'quarter_car_vehicle.yaml')
ADC_STEP = 0.2 / 4096


def _run(argv, capsys):
    code = run_scenario.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_a_run_over_can_beside_the_inproc_run(tmp_path, capsys):
    code, out, err = _run(['--transport', 'can-inproc', '--plant-config', VEHICLE, '--duration',
                           '1', '--out', tmp_path / 'can', '--can-log', tmp_path / 'run.log',
                           '--json'], capsys)
    assert code == 0, err
    run = json.loads(out)['run']
    # the map's rate (500 Hz) and the schedule's delay (1 sample) were taken
    assert run['command_delay'] == 1 and run['frames'] == 3 * 500
    meta = BagReader(tmp_path / 'can').metadata['custom_data']
    assert meta['damper_control.transport'] == 'can'
    scenario = json.loads(meta['damper_control.scenario'])
    assert scenario['dt'] == 0.002 and ['damper.command_delay', 1.0] in scenario[
        'plant_overrides']
    # the inproc run of the same scenario: the same samples, ride heights within a code
    code, out, err = _run(['--transport', 'inproc', '--plant-config', VEHICLE, '--duration',
                           '1', '--dt', '0.002', '--set', 'damper.command_delay=1', '--out',
                           tmp_path / 'inproc'], capsys)
    assert code == 0, err
    a, b = read_series(tmp_path / 'inproc'), read_series(tmp_path / 'can')
    assert np.array_equal(a['t_ns'], b['t_ns'])
    d = np.abs(a['position'] - b['position'])
    assert np.all(d <= 1.5 * ADC_STEP) and np.mean(d == 0) > 0.99
    # the CAN log converts back to the run's ride heights
    canlog.log_to_bag(tmp_path / 'run.log', ROOT / 'config' / 'can' / 'damper_fd.yaml',
                      tmp_path / 'back', dampers=['qc'])
    assert np.array_equal(read_series(tmp_path / 'back')['position'], b['position'])


@pytest.mark.parametrize('transport', ['can', 'can-inproc'])
@pytest.mark.parametrize('extra, code, text', [
    (['--can-log', 'x.pcap'], 2, 'unknown CAN log format'),
    (['--dt', '0.001'], 2, 'over the limit of 50 %'),
    (['--can-map', '/nowhere/map.yaml'], 2, '/nowhere/map.yaml'),
    (['--can-map', 'BAD_DBC'], 2, 'bad.dbc'),
    (['--fault', 'dropout@0.05+0.01'], 2, '--fault: not with --transport can'),
    (['--pace', 'realtime'], 2, '--pace: only used with --transport ros'),
])
def test_bad_can_options(tmp_path, capsys, transport, extra, code, text):
    if 'BAD_DBC' in extra:  # a map whose DBC does not parse
        (tmp_path / 'bad.dbc').write_text('BO_ this is not a DBC\n')
        (tmp_path / 'map.yaml').write_text((ROOT / 'config' / 'can' / 'damper_fd.yaml')
                                           .read_text().replace('damper_fd.dbc', 'bad.dbc'))
        extra = ['--can-map', tmp_path / 'map.yaml']
    got, _, err = _run(['--transport', transport, '--plant-config', VEHICLE, '--duration',
                        '0.1', '--out', tmp_path / 'bag'] + extra, capsys)
    assert got == code and text in err and err.count('\n') == 1, err
    assert not (tmp_path / 'bag').exists()


def test_the_chain_without_ros_is_one_line(tmp_path, capsys, monkeypatch):
    import importlib.util
    find_spec = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, 'find_spec',
                        lambda name, *a: None if name == 'rclpy' else find_spec(name, *a))
    got, _, err = _run(['--transport', 'can', '--plant-config', VEHICLE, '--duration', '0.1',
                        '--out', tmp_path / 'bag', '--can-log', tmp_path / 'x.log'], capsys)
    assert got == 2 and 'needs ROS 2 Jazzy (rclpy' in err and 'can-inproc' in err
    assert err.count('\n') == 1, err
    assert not (tmp_path / 'bag').exists() and not (tmp_path / 'x.log').exists()


@pytest.mark.parametrize('extra, code, text', [
    (['--transport', 'inproc', '--can-map', 'x.yaml'], 2, '--can-map: only used with '
     '--transport can'),
])
def test_can_options_without_can(tmp_path, capsys, extra, code, text):
    got, _, err = _run(['--plant-config', VEHICLE, '--duration', '0.1', '--out',
                        tmp_path / 'bag'] + extra, capsys)
    assert got == code and text in err and err.count('\n') == 1, err
    assert not (tmp_path / 'bag').exists()


@pytest.mark.parametrize('transport', ['can', 'can-inproc'])
def test_a_run_over_can_needs_a_vehicle(tmp_path, capsys, transport):
    code, _, err = _run(['--transport', transport, '--duration', '0.1', '--out',
                         tmp_path / 'bag'], capsys)
    assert code == 1 and 'vehicle configuration' in err and err.count('\n') == 1
    assert not (tmp_path / 'bag').exists()


def test_the_production_split_from_the_command_line(tmp_path, capsys):
    # the split map: the ECU runs the curve at the configuration's 1 kHz on its sensors;
    # its bag is the inproc curve run's (the curve travels bit for bit)
    split = ROOT / 'config' / 'can' / 'damper_split.yaml'
    common = ['--strategy', 'curve', '--plant-config', VEHICLE, '--duration', '0.5']
    code, out, err = _run(['--transport', 'can', '--can-map', split, '--out',
                           tmp_path / 'split', '--json'] + common, capsys)
    assert code == 0, err
    run = json.loads(out)['run']
    assert run['curve_offers'] == [[0.0, 1]] and run['can'] == {}
    meta = BagReader(tmp_path / 'split').metadata['custom_data']
    assert meta['damper_control.transport'] == 'can_split'
    code, out, err = _run(['--transport', 'inproc', '--out', tmp_path / 'inproc'] + common,
                          capsys)
    assert code == 0, err
    a, b = read_series(tmp_path / 'inproc'), read_series(tmp_path / 'split')
    for key in ('t_ns', 'position', 'command', 'current'):
        assert np.array_equal(a[key], b[key]), key
    # a split map runs a curve, nothing else
    code, _, err = _run(['--transport', 'can', '--can-map', split, '--plant-config', VEHICLE,
                         '--strategy', 'skyhook', '--duration', '0.1', '--out',
                         tmp_path / 'bad'], capsys)
    assert code == 2 and 'runs a curve' in err and not (tmp_path / 'bad').exists()
