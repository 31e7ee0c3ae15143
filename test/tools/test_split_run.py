"""The production split over a python-can virtual bus against the inproc curve run."""

from pathlib import Path

import numpy as np
import pytest

from damper_control.can import contract as can_contract, curve_link
from damper_control.core import curves, laws
from damper_control.tools.canrun import run_split
from damper_control.tools.inproc import run_inproc
from sim_plant.scenario import Scenario

ROOT = Path(__file__).resolve().parents[2]
SPLIT_MAP = ROOT / 'config' / 'can' / 'damper_split.yaml'
VEHICLE = str(ROOT / 'config' / 'quarter_car_vehicle.yaml')
CURVE_D = ROOT / 'config' / 'curves' / 'quarter_car_D.yaml'
CURVE_B = ROOT / 'config' / 'curves' / 'quarter_car_B.yaml'
DT = 0.001                     # the plant's and the ECU's rate (1 kHz); the link's is 100 Hz
EVERY = 10                     # samples per link period


def _scn(duration=1.0):
    return Scenario(plant_config=VEHICLE, strategy='curve', curve=str(CURVE_D),
                    duration=duration, dt=DT)


@pytest.fixture(scope='module')
def inproc_run():
    return run_inproc(_scn(0.6))


@pytest.fixture(scope='module')
def curves_db():
    a, _ = curves.load_curve(CURVE_D)
    b, _ = curves.load_curve(CURVE_B)
    return a, b


@pytest.fixture(scope='module')
def segment_R():
    c = can_contract.load(SPLIT_MAP)
    return {r.name: r.R for r in c.timing()}['CurveSegment']


def _arrival(k_offer, n_segments, R):
    """Return the first ECU cycle after the last segment of an offer at sample k_offer is in."""
    t_last = (k_offer + EVERY * (n_segments - 1)) * DT + R
    return int(np.ceil(t_last / DT - 1e-9))


def _law(curve, v):
    return laws.evaluate(laws.CURVE, np.asarray(curve.packed), v, c_min=500.0, c_max=2000.0)


def test_the_split_gives_the_inproc_curve_runs_commands():
    # the ECU flashed with the scenario's curve, the package sends the same one: the curve
    # travels as its float64 bits and the ECU runs the same law code on the same sensor
    # readings, so the commands are the inproc run's bit for bit (tolerance 0, one process)
    r = run_split(_scn(), SPLIT_MAP)
    ref = run_inproc(_scn())
    assert np.array_equal(r.run.result.command, ref.result.command)
    assert np.array_equal(r.run.currents, ref.currents)
    assert np.array_equal(r.run.result.x, ref.result.x)
    assert r.offers == [(0.0, 1)] and r.refused == {}
    # the package stops sending once the ECU reports version 1 active
    assert set(np.unique(r.curve_version)) == {0, 1}
    assert r.segments_sent <= 4 + 1


def test_an_ecu_without_a_curve_switches_at_one_sample(curves_db, segment_R):
    a, _ = curves_db
    r = run_split(_scn(0.3), SPLIT_MAP, flashed=False)
    k_s = _arrival(0, len(curve_link.segments(a, 1)), segment_R)
    assert (r.curve_version[:k_s] == -1).all() and (r.curve_version[k_s:] == 1).all()
    assert np.array_equal(r.run.currents[:k_s], np.full((k_s, 1), 0.9))  # the fallback
    cmd = r.run.result.command[0]
    assert np.isnan(cmd[:k_s]).all()
    v = r.run.measured['v_estimate']
    assert np.array_equal(cmd[k_s:, 0], _law(a, v[k_s:, 0]))


def _switch(t_offer=0.3, frame_filter=None, duration=0.6):
    a, b = curves.load_curve(CURVE_D)[0], curves.load_curve(CURVE_B)[0]
    return run_split(_scn(duration), SPLIT_MAP, offers=[(0.0, a), (t_offer, b)],
                     frame_filter=frame_filter), a, b


def test_a_new_curve_switches_atomically_at_a_sample(inproc_run, segment_R):
    r, a, b = _switch()
    k_s = _arrival(300, len(curve_link.segments(b, 2)), segment_R)
    changes = np.flatnonzero(np.diff(r.curve_version)) + 1
    assert list(r.curve_version[changes]) == [1, 2] and changes[1] == k_s
    ref = inproc_run.result.command[0]
    cmd, v = r.run.result.command[0], r.run.measured['v_estimate']
    assert np.array_equal(cmd[:k_s], ref[:k_s])            # curve a, as the inproc run
    assert np.array_equal(cmd[k_s:, 0], _law(b, v[k_s:, 0]))  # curve b from k_s on
    assert not np.array_equal(cmd[k_s:, 0], _law(a, v[k_s:, 0]))


def _segment_id():
    return can_contract.load(SPLIT_MAP).messages['CurveSegment'].frame_id


@pytest.mark.parametrize('how', ['last_lost', 'cut', 'bad_crc_always'])
def test_a_half_sent_curve_is_never_used(inproc_run, how):
    seg = _segment_id()
    sent = []

    def lossy(k, fid, data):
        if fid != seg or k < 300:
            return data
        sent.append(k)
        i = (len(sent) - 1) % 4   # the segment's index (curve b: 4 segments)
        if how == 'last_lost' and i == 3:
            return None
        if how == 'cut' and len(sent) > 2:
            return None
        if how == 'bad_crc_always' and i == 1:
            bad = bytearray(data)
            bad[20] ^= 0x01
            return bytes(bad)
        return data

    r, a, b = _switch(frame_filter=lossy)
    # the ECU keeps curve a (version 1) to the end: the commands are the inproc run's
    assert (r.curve_version[60:] == 1).all()
    assert np.array_equal(r.run.result.command, inproc_run.result.command)
    if how == 'bad_crc_always':
        assert r.refused['CurveSegment.crc'] == len(sent) // 4 + (len(sent) % 4 > 1)


def test_a_corrupted_frame_costs_one_round(segment_R):
    seg = _segment_id()
    n = {'k': 0}

    def once(k, fid, data):
        if fid == seg and k >= 300:
            n['k'] += 1
            if n['k'] == 2:  # segment 1 of the first round: a bit flipped on the wire
                bad = bytearray(data)
                bad[33] ^= 0x80
                return bytes(bad)
        return data

    r, a, b = _switch(frame_filter=once)
    n_seg = len(curve_link.segments(b, 2))
    # the segments come round again: segment 1 of round 2 (sent at 300 + 10 (n + 1))
    # completes the curve
    k_s = _arrival(300 + EVERY * n_seg, 2, segment_R)
    assert np.flatnonzero(np.diff(r.curve_version))[-1] + 1 == k_s
    assert r.refused == {'CurveSegment.crc': 1}


def test_a_curve_set_is_scheduled_by_the_package(tmp_path, segment_R):
    # a route C at 50 km/h, then E at 30 km/h: the package offers the set's cell of each
    # (a grid cell: exactly that cell's curve); the ECU switches at one sample after the
    # boundary, as the bus's timing says
    from damper_control.core.curve_set import load_curve_set
    route = tmp_path / 'route.yaml'
    route.write_text('route:\n  name: two\n  segments:\n'
                     '    - {grade: C, speed_kmh: 50, duration_s: 0.3}\n'
                     '    - {grade: E, speed_kmh: 30, duration_s: 0.3}\n')
    set_path = ROOT / 'config' / 'curves' / 'quarter_car_set.yaml'
    scn = Scenario(plant_config=VEHICLE, strategy='curve', curve=str(set_path),
                   route=str(route), dt=DT)
    r = run_split(scn, SPLIT_MAP)
    cset = load_curve_set(set_path)
    c50, e30 = cset.curve('C', 50.0), cset.curve('E', 30.0)
    assert [v for _, v in r.offers] == [1, 2] and r.offers[1][0] == pytest.approx(0.3)
    k_s = _arrival(300, len(curve_link.segments(e30, 2)), segment_R)
    changes = np.flatnonzero(np.diff(r.curve_version)) + 1
    assert r.curve_version[changes[-1]] == 2 and changes[-1] == k_s
    cmd, v = r.run.result.command[0, :, 0], r.run.measured['v_estimate'][:, 0]
    lo, hi = float(r.run.plant.c_min), float(r.run.plant.c_max)
    law = [laws.evaluate(laws.CURVE, np.asarray(c.packed), v, c_min=lo, c_max=hi)
           for c in (c50, e30)]
    assert np.array_equal(cmd[:k_s], law[0][:k_s]) and np.array_equal(cmd[k_s:], law[1][k_s:])
    assert r.run.description['schedule'] == 'oracle'
