"""A vehicle run over CAN (python-can virtual bus, one process) against the inproc run."""

import filecmp
import os
from pathlib import Path
import re

import numpy as np
import pytest
import yaml

from damper_control.tools.canrun import run_can
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]
FD_MAP = ROOT / 'config' / 'can' / 'damper_fd.yaml'
VEHICLE = str(ROOT / 'config' / 'quarter_car_vehicle.yaml')
ADC_STEP = 0.2 / 4096


def _scn(duration=2.0, delay=1):
    # 500 Hz, the FD map's rate; the whole loop's command delay in samples
    return Scenario(plant_config=VEHICLE, duration=duration, dt=0.002,
                    plant_overrides=(('damper.command_delay', delay),))


def _exact_map(tmp_path):
    """Write the shipped FD map with currents as IEEE doubles (the DBC loses nothing)."""
    src = (FD_MAP.parent / 'damper_fd.dbc').read_text()
    src = src.replace('BO_ 240 Setpoints: 24 CTRL', 'BO_ 240 Setpoints: 48 CTRL')
    for i, c in enumerate(['FL', 'FR', 'RL', 'RR']):
        src, n = re.subn(rf' SG_ Current_{c} : \d+\|16@1\+ \(0.0001,0\)',
                         f' SG_ Current_{c} : {64 + 64 * i}|64@1- (1,0)', src)
        assert n == 1
        src, n = re.subn(rf' SG_ Coef_{c} : \d+\|16@1\+', f' SG_ Coef_{c} : {320 + 16 * i}|16@1+',
                         src)
        assert n == 1
    src += '\n' + '\n'.join(f'SIG_VALTYPE_ 240 Current_{c} : 2;' for c in
                            ['FL', 'FR', 'RL', 'RR']) + '\n'
    (tmp_path / 'damper_fd.dbc').write_text(src)
    doc = yaml.safe_load(FD_MAP.read_text())
    (tmp_path / 'exact.yaml').write_text(yaml.safe_dump(doc))
    return tmp_path / 'exact.yaml'


@pytest.fixture(scope='module')
def inproc():
    return run_inproc(_scn())


def _bag(run, parent):
    parent.mkdir()
    return Path(write_run_bag(parent / 'run', run))


def test_exact_dbc_gives_the_inproc_bag(tmp_path, inproc):
    can_run = run_can(_scn(), _exact_map(tmp_path))
    assert np.array_equal(can_run.run.result.x, inproc.result.x)
    a, b = _bag(inproc, tmp_path / 'a'), _bag(can_run.run, tmp_path / 'b')
    names = sorted(os.listdir(a))
    assert names == sorted(os.listdir(b))
    for f in names:
        assert filecmp.cmp(a / f, b / f, shallow=False), f


def test_shipped_dbc_difference_is_the_current_resolution(inproc):
    can_run = run_can(_scn(), FD_MAP)
    r = can_run.run
    # the ride heights travel as the ADC's codes; the controller's currents are the same
    # function of them, and the ECU applies them rounded to 0.1 mA (<= 0.05 mA off)
    dpos = np.abs(r.measured['position'] - inproc.measured['position'])
    assert np.all((dpos == 0) | np.isclose(dpos, ADC_STEP))
    assert np.mean(dpos == 0) > 0.99
    rms = np.sqrt(np.mean(r.result.xdot[0, :, 1] ** 2))
    rms0 = np.sqrt(np.mean(inproc.result.xdot[0, :, 1] ** 2))
    assert abs(rms / rms0 - 1) < 1e-3
    assert can_run.diagnostics['corner.FL.cause'] == 'ok'
    # the bus log: three frames per sample (sensors, ECU status, setpoints), time-ordered
    n = r.n_steps
    assert len(can_run.frames) == 3 * n
    ts = [f.timestamp for f in can_run.frames]
    assert ts == sorted(ts) and ts[-1] < n * 0.002
    assert all(f.is_fd for f in can_run.frames)
    # the measured coil current follows the applied one (lag, overshoot) without being it
    assert np.max(np.abs(can_run.measured_current - r.result.applied[0])) > 0
    assert set(np.unique(can_run.ecu_state)) <= {0, 1}  # hold only before the first setpoint


def test_a_run_over_can_needs_a_delay_and_a_vehicle(tmp_path):
    with pytest.raises(ValueError, match='at least one'):
        run_can(_scn(delay=0), FD_MAP)
    with pytest.raises(ValueError, match='vehicle configuration'):
        run_can(Scenario(duration=0.1, dt=0.002), FD_MAP)


def test_the_truck_over_j1939_is_the_inproc_run():
    # the truck's cab dampers on the J1939 map at its 100 Hz (command delay 1 sample: the
    # ECU's cycle); ride heights travel as the ADC's codes, currents at 0.1 mA
    scn = Scenario(plant_config=str(ROOT / 'config' / 'truck_vehicle.yaml'), model='truck',
                   duration=2.0, dt=0.01, plant_overrides=(('damper.command_delay', 1),))
    r = run_can(scn, ROOT / 'config' / 'can' / 'damper_j1939.yaml')
    ref = run_inproc(scn)
    assert all(f.is_extended_id and not f.is_fd for f in r.frames)
    assert all(v == 'ok' for k, v in r.diagnostics.items() if k.endswith('.cause'))
    # within one ADC code; the currents within the DBC's 0.1 mA
    assert np.abs(r.run.measured['position'] - ref.measured['position']).max() <= ADC_STEP
    assert np.abs(r.run.currents - ref.currents).max() <= 0.5e-4 + 1e-12


def test_a_run_with_authenticated_setpoints_is_the_plain_runs():
    # the SecOC map carries the same values as the plain FD map: the same run, every
    # setpoint verified (none refused) on the ECU's side
    key = {'Setpoints': bytes(range(16))}
    r = run_can(_scn(1.0), ROOT / 'config' / 'can' / 'damper_fd_secoc.yaml', keys=key)
    plain = run_can(_scn(1.0), FD_MAP)
    assert np.array_equal(r.run.measured['position'], plain.run.measured['position'])
    assert np.array_equal(r.applied_by_ecu, plain.applied_by_ecu)
    assert all(len(f.data) == 32 for f in r.frames if f.arbitration_id == 0x0F0)
