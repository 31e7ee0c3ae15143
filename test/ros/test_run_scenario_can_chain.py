"""run_scenario --transport can: controller_node (DDS) -> can_bridge_node -> bus -> ECU.

Three real processes (recorder_node, controller_node, can_bridge_node with the damper-ECU
simulator), started as run_ros starts its nodes; the truth is the in-process run over CAN of
the same scenario (``--transport can-inproc``, tools.canrun.run_can): the same ride heights,
commands and currents, message for message and byte for byte.
"""

import json
from pathlib import Path

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from damper_control.bag import BagReader, read_series  # noqa: E402
from damper_control.bag.cdr import decode_accel_stamped  # noqa: E402
from damper_control.bag.topics import (TOPIC_BODY_ACCEL, TOPIC_DAMPER_CURRENT,  # noqa: E402
                                       TOPIC_DAMPING_CMD, TOPIC_RIDE_HEIGHT)
from damper_control.cli import run_scenario  # noqa: E402
from damper_control.tools import canlog  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
VEHICLE = str(ROOT / 'config' / 'quarter_car_vehicle.yaml')
MAP = ROOT / 'config' / 'can' / 'damper_fd.yaml'
SENSORS, ECU_STATUS = 0x100, 0x110  # the ECU's frames (config/can/damper_fd.dbc)


def _run(argv, capsys):
    code = run_scenario.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def _payloads(path, can_id):
    import can
    with can.LogReader(str(path)) as reader:
        return [bytes(m.data) for m in reader if m.arbitration_id == can_id]


def test_the_chain_over_dds_and_can_records_the_in_process_run(tmp_path, capsys):
    common = ['--plant-config', VEHICLE, '--duration', '1', '--seed', '3', '--json']
    code, out, err = _run(['--transport', 'can', *common, '--out', tmp_path / 'chain',
                           '--can-log', tmp_path / 'chain.log'], capsys)
    assert code == 0, err
    chain = json.loads(out)
    run = chain['run']
    # the map's rate (500 Hz), the schedule's delay; every ECU cycle had its setpoint
    assert run['samples'] == 500 and run['timeouts'] == 0 and run['command_delay'] == 1
    assert run['transport'] == 'can'
    code, out, err = _run(['--transport', 'can-inproc', *common, '--out',
                           tmp_path / 'inproc', '--can-log', tmp_path / 'inproc.log'], capsys)
    assert code == 0, err
    inproc = json.loads(out)
    a, b = BagReader(tmp_path / 'chain'), BagReader(tmp_path / 'inproc')
    meta = a.metadata['custom_data']
    assert meta['damper_control.transport'] == 'can'
    assert meta['damper_control.scenario'] == b.metadata['custom_data'][
        'damper_control.scenario']
    for topic in (TOPIC_RIDE_HEIGHT, TOPIC_DAMPING_CMD, TOPIC_DAMPER_CURRENT):
        got = [m.data for m in a.messages([topic])]
        want = [m.data for m in b.messages([topic])]
        assert len(got) == 500 and got == want, topic  # the messages' bytes: stamps too
    # body acceleration: the chain's is the sensor frame's (0.001 m/s^2), inproc's the
    # plant's own, so they differ by at most half a step
    acc = [decode_accel_stamped(m.data) for m in a.messages([TOPIC_BODY_ACCEL])]
    ref = [decode_accel_stamped(m.data) for m in b.messages([TOPIC_BODY_ACCEL])]
    assert [x.stamp_ns for x in acc] == [x.stamp_ns for x in ref]
    heave = np.array([x.linear[2] for x in acc])
    assert np.max(np.abs(heave - [x.linear[2] for x in ref])) <= 0.0005 + 1e-12
    wk, wk_ref = chain['metrics']['weighted_rms'], inproc['metrics']['weighted_rms']
    assert abs(wk - wk_ref) <= 1e-4 * wk_ref
    # the bus: the ECU's frames are the in-process run's, byte for byte; the log converts
    # back to the bag's ride heights
    for can_id in (SENSORS, ECU_STATUS):
        got = _payloads(tmp_path / 'chain.log', can_id)
        assert len(got) == 500 and got == _payloads(tmp_path / 'inproc.log', can_id)
    canlog.log_to_bag(tmp_path / 'chain.log', MAP, tmp_path / 'back', dampers=['qc'])
    assert np.array_equal(read_series(tmp_path / 'back')['position'],
                          read_series(tmp_path / 'chain')['position'])
