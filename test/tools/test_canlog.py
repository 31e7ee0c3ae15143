"""A run's CAN log to a bag and back: the same analyze_bag figures, cut and bad logs."""

from pathlib import Path

import can
import numpy as np
import pytest

from damper_control.bag import BagReader, cdr, read_series, topics
from damper_control.tools import canlog
from damper_control.tools.analysis import bag_metrics
from damper_control.tools.canrun import run_can
from damper_control.tools.run_bag import write_run_bag
from sim_plant.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]
FD_MAP = ROOT / 'config' / 'can' / 'damper_fd.yaml'
VEHICLE = str(ROOT / 'config' / 'quarter_car_vehicle.yaml')
FIGURES = ('weighted_rms', 'rms', 'vdv', 'crest_factor')


@pytest.fixture(scope='module')
def run(tmp_path_factory):
    scn = Scenario(plant_config=VEHICLE, duration=2.0, dt=0.002,
                   plant_overrides=(('damper.command_delay', 1),))
    r = run_can(scn, FD_MAP)
    d = tmp_path_factory.mktemp('can')
    write_run_bag(d / 'run', r.run)
    return r, d


def _write_log(frames, path):
    with can.Logger(str(path)) as w:
        for m in frames:
            w.on_message_received(m)
    return path


@pytest.mark.parametrize('suffix', ['.log', '.asc', '.blf', '.mf4'])
def test_log_to_bag_gives_the_runs_figures(run, tmp_path, suffix):
    if suffix == '.mf4':
        pytest.importorskip('asammdf', reason='MF4 needs asammdf (the mf4 extra)')
    r, d = run
    log = _write_log(r.frames, tmp_path / ('run' + suffix))
    summary = canlog.log_to_bag(log, FD_MAP, tmp_path / 'bag', dampers=['qc'])
    n = r.run.n_steps
    assert summary['samples'] == n and summary['commands'] == n
    assert summary['frames'] == 3 * n and summary['refused'] == {}
    assert summary['incomplete'] is None
    _, ref = bag_metrics(d / 'run')
    _, got = bag_metrics(tmp_path / 'bag')
    # body acceleration travels at 0.001 m/s^2: the comfort figures agree to 1e-5
    for key in FIGURES:
        assert got[key] == pytest.approx(ref[key], rel=1e-5), key
    assert got['travel_rms'] == ref['travel_rms']  # ride heights exact (ADC codes)
    assert got['current_mean']['qc'] == pytest.approx(ref['current_mean']['qc'], abs=1e-4)
    a, b = read_series(d / 'run'), read_series(tmp_path / 'bag')
    assert np.array_equal(a['t_ns'], b['t_ns'])
    assert np.array_equal(a['position'], b['position'])
    assert np.array_equal(a['cmd_stamp_ns'], b['cmd_stamp_ns'])
    assert np.allclose(a['command'], b['command'], atol=0.05, rtol=0)
    # the raw frames are in the bag, one candump line each
    reader = BagReader(tmp_path / 'bag')
    lines = [cdr.decode_string(data) for _t, _ty, _l, data in
             reader.messages((topics.TOPIC_CAN_FRAMES,))]
    assert len(lines) == 3 * n and lines[0].split()[2].startswith('0F0##1')


def test_refused_frames_stay_marked_in_the_raw_topic(run, tmp_path):
    r, _ = run
    frames = list(r.frames)
    k = next(i for i, f in enumerate(frames) if f.arbitration_id == 0x100 and f.timestamp > 1)
    bad = frames[k]
    data = bytearray(bad.data)
    data[10] ^= 0x01  # one bit of a ride height
    frames[k] = can.Message(timestamp=bad.timestamp, arbitration_id=0x100, data=bytes(data),
                            is_fd=True, bitrate_switch=True)
    log = _write_log(frames, tmp_path / 'bad.log')
    summary = canlog.log_to_bag(log, FD_MAP, tmp_path / 'bag', dampers=['qc'])
    assert summary['refused'] == {'crc': 1}
    reader = BagReader(tmp_path / 'bag')
    lines = [cdr.decode_string(d) for _t, _ty, _l, d in
             reader.messages((topics.TOPIC_CAN_FRAMES,))]
    marked = [ln for ln in lines if 'refused=' in ln]
    assert len(marked) == 1 and marked[0].endswith('; refused=crc')
    series = read_series(tmp_path / 'bag')
    assert np.isnan(series['position']).sum() == 1  # that sample's corner, as the node sees


@pytest.mark.parametrize('suffix', ['.log', '.asc', '.blf'])
def test_a_cut_log_converts_up_to_the_cut(run, tmp_path, suffix):
    r, _ = run
    whole = _write_log(r.frames, tmp_path / ('whole' + suffix)).read_bytes()
    cut = tmp_path / ('cut' + suffix)
    cut.write_bytes(whole[:len(whole) // 2 + 7])
    summary = canlog.log_to_bag(cut, FD_MAP, tmp_path / 'bag', dampers=['qc'])
    assert summary['incomplete'] is not None
    assert 0.4 * r.run.n_steps < summary['samples'] < 0.6 * r.run.n_steps
    meta = BagReader(tmp_path / 'bag').metadata
    assert 'the log was cut' in meta['custom_data']['damper_control.incomplete']


def test_bad_logs_write_nothing(run, tmp_path):
    r, _ = run
    with pytest.raises(canlog.CanLogError, match='unknown CAN log format'):
        canlog.log_to_bag(tmp_path / 'x.pcap', FD_MAP, tmp_path / 'bag')
    with pytest.raises(canlog.CanLogError, match='no such file'):
        canlog.log_to_bag(tmp_path / 'none.log', FD_MAP, tmp_path / 'bag')
    # frames of another bus: no sample of the map
    other = [can.Message(timestamp=0.001 * i, arbitration_id=0x7FF, data=bytes(8))
             for i in range(10)]
    log = _write_log(other, tmp_path / 'other.log')
    with pytest.raises(canlog.CanLogError, match='no sample'):
        canlog.log_to_bag(log, FD_MAP, tmp_path / 'bag')
    assert not (tmp_path / 'bag').exists()
    # an empty directory of the user's stays, empty
    empty = tmp_path / 'empty'
    empty.mkdir()
    with pytest.raises(canlog.CanLogError, match='no sample'):
        canlog.log_to_bag(log, FD_MAP, empty)
    assert empty.is_dir() and not any(empty.iterdir())
    # a directory holding other files is refused before anything is touched
    keep = tmp_path / 'keep'
    keep.mkdir()
    (keep / 'notes.txt').write_text('mine')
    with pytest.raises(FileExistsError):
        canlog.log_to_bag(_write_log(r.frames, tmp_path / 'ok.log'), FD_MAP, keep,
                          overwrite=True)
    assert (keep / 'notes.txt').read_text() == 'mine'


def test_bag_to_log_round_trips(run, tmp_path):
    r, d = run
    log = _write_log(r.frames, tmp_path / 'run.log')
    canlog.log_to_bag(log, FD_MAP, tmp_path / 'bag', dampers=['qc'])
    n = canlog.bag_to_log(tmp_path / 'bag', tmp_path / 'back.blf')
    assert n == len(r.frames)
    back = list(can.LogReader(str(tmp_path / 'back.blf')))
    assert [bytes(m.data) for m in back] == [bytes(m.data) for m in r.frames]
    assert [m.arbitration_id for m in back] == [m.arbitration_id for m in r.frames]
    with pytest.raises(canlog.CanLogError, match='exists'):
        canlog.bag_to_log(tmp_path / 'bag', tmp_path / 'back.blf')


def test_a_simulated_bag_exported_through_the_map(run, tmp_path):
    r, d = run
    with pytest.raises(canlog.CanLogError, match='give the signal map'):
        canlog.bag_to_log(d / 'run', tmp_path / 'sim.log')
    canlog.bag_to_log(d / 'run', tmp_path / 'sim.log', map_path=FD_MAP)
    canlog.log_to_bag(tmp_path / 'sim.log', FD_MAP, tmp_path / 'bag', dampers=['qc'])
    a, b = read_series(d / 'run'), read_series(tmp_path / 'bag')
    assert np.array_equal(a['position'], b['position'])
    assert np.allclose(a['current'], b['current'], atol=0.5e-4, rtol=0)


def test_an_output_over_an_input_is_refused(run, tmp_path):
    r, d = run
    log = _write_log(r.frames[:30], tmp_path / 'in.log')
    with pytest.raises(canlog.CanLogError, match='must not be, contain or lie inside'):
        canlog.log_to_bag(log, FD_MAP, tmp_path, overwrite=True)  # the bag would hold it
    assert log.exists()
    with pytest.raises(canlog.CanLogError, match='lie inside'):
        canlog.bag_to_log(d / 'run', d / 'run' / 'x.log', map_path=FD_MAP)


def test_a_setpoint_stamped_before_the_sensor_clocks_zero_is_refused_not_fatal(run, tmp_path):
    """A setpoint whose stamp unwraps before 0 (another clock) is marked; the rest converts."""
    from damper_control.can import contract as can_contract
    from damper_control.can.bridge import ControllerLink
    r, _ = run
    contract = can_contract.load(FD_MAP)
    link = ControllerLink(contract, list(contract.corners)[:1])
    # 3000 s wraps (32 bits of us: 4295 s) to 1295 s before the first sample's stamp
    link.setpoints(0, [1500.0], [1.0])
    (fid, data, is_fd), = link.setpoints(3000 * 10**9, [1500.0], [1.0])
    frames = list(r.frames)
    k = [i for i, f in enumerate(frames) if f.arbitration_id == fid][1]
    # the second setpoint (the link's E2E counter is the run's second one)
    frames[k] = can.Message(timestamp=frames[k].timestamp, arbitration_id=fid, data=data,
                            is_fd=is_fd, bitrate_switch=is_fd)
    log = _write_log(frames, tmp_path / 'other_clock.log')
    summary = canlog.log_to_bag(log, FD_MAP, tmp_path / 'bag', dampers=['qc'])
    n = r.run.n_steps
    assert summary['refused'] == {'setpoint_stamp_before_zero': 1}
    assert summary['samples'] == n and summary['commands'] == n - 1
    series = read_series(tmp_path / 'bag')
    assert series['cmd_stamp_ns'].min() >= 0 and len(series['t_ns']) == n
