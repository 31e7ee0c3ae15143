"""Both ends of the bus without a bus: sensor frames to samples, setpoints, the ECU."""

import math
from pathlib import Path

import numpy as np
import pytest

from damper_control.can import contract
from damper_control.can.bridge import ControllerLink
from damper_control.can.ecu import (CoilCurrent, DTC_INTERNAL, DTC_NONE, DTC_SETPOINT_LOST,
                                    EcuLink, EcuParams, SetpointSupervisor)

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'can'
CORNERS = ['FL', 'FR', 'RL', 'RR']
STEP = 0.2 / 4096  # the 12-bit ride-height ADC over +-0.1 m


def _pair(name='damper_fd.yaml'):
    c = contract.load(CONFIG / name)
    return c, ControllerLink(c, CORNERS), EcuLink(c, CORNERS)


def _deliver(ctl, frames, t_ns, drop=()):
    out = None
    for fid, data, _ in frames:
        if fid in drop:
            continue
        s = ctl.on_frame(fid, data, t_ns)
        if s is not None:
            out = s
    return out


def test_fd_samples_carry_adc_codes_and_stamps_exactly():
    c, ctl, ecu = _pair()
    rng = np.random.default_rng(1)
    period = 2_000_000
    for k in range(300):
        codes = rng.integers(0, 4096, 4)
        pos = -0.1 + codes * STEP  # what the plant's ADC returns
        vel = rng.uniform(-1, 1, 4)
        s = _deliver(ctl, ecu.sensor_frames(k * period, pos, vel, np.array([0.5, 0, -0.5])),
                     k * period + 400_000)
        assert s.stamp_ns == k * period  # the 32-bit microsecond stamp, unwrapped
        assert np.array_equal(s.position, pos)
        assert np.allclose(s.velocity, vel, atol=0.5e-4)
        assert s.causes == [None] * 4
    # velocity not measured: the absent raw, no velocity array in the sample
    s = _deliver(ctl, ecu.sensor_frames(300 * period, pos, None), 300 * period)
    assert s.velocity is None and s.accel is None


def test_classic_stamps_wrap_and_unwrap():
    c, ctl, ecu = _pair('damper_classic.yaml')
    period = 10_000_000  # 100 Hz: the 16-bit microsecond stamp wraps every 6.5 samples
    for k in range(50):
        s = _deliver(ctl, ecu.sensor_frames(k * period, np.zeros(4)), k * period + 10)
        assert s.stamp_ns == k * period


def test_ten_missed_periods_reach_that_corner_only():
    c, ctl, ecu = _pair('damper_classic.yaml')
    period = 10_000_000
    fr = c.messages['SensorFR'].frame_id
    causes = []
    for k in range(40):
        drop = (fr,) if k >= 10 else ()
        s = _deliver(ctl, ecu.sensor_frames(k * period, np.full(4, 0.01)), k * period,
                     drop=drop)
        causes.append(list(s.causes))
        assert all(x is None for i, x in enumerate(s.causes) if i != 1)
    # FR's last frame came at k = 9: held (stale) up to 10 periods, a timeout after
    fr_causes = [x[1] for x in causes]
    assert fr_causes[:20] == [None] * 20
    assert fr_causes[20:] == ['timeout'] * 20
    assert ctl.corner_counts[1]['stale'] == 10 and ctl.corner_counts[1]['timeout'] == 20
    assert ctl.diagnostics()['corner.FR.cause'] == 'timeout'
    assert ctl.poll(39 * period) == [1]


def test_refused_frames_fault_their_corner_at_once_and_recover():
    c, ctl, ecu = _pair('damper_classic.yaml')
    period = 10_000_000
    rl = c.messages['SensorRL'].frame_id
    old = None
    for k in range(12):
        frames = ecu.sensor_frames(k * period, np.full(4, 0.02))
        if k == 5:  # a bit flipped on the bus
            frames = [(f, bytes([d[0] ^ 0x40]) + d[1:] if f == rl else d, fd)
                      for f, d, fd in frames]
        if k == 8:  # a replayed (repeated) frame of k = 7
            frames = [(f, old if f == rl else d, fd) for f, d, fd in frames]
        s = _deliver(ctl, frames, k * period)
        if k == 7:
            old = next(d for f, d, _ in frames if f == rl)
        expect = {5: 'crc', 8: 'counter'}.get(k)
        assert s.causes[2] == expect, k
        assert s.causes[0] is None and s.causes[1] is None and s.causes[3] is None
        assert math.isnan(s.position[2]) == (expect is not None)
    assert ctl.counts['SensorRL'] == {'crc': 1, 'counter': 1}


def test_a_sensor_fault_bit_and_a_short_frame():
    c, ctl, ecu = _pair()
    sid = c.messages['Sensors'].frame_id
    s = _deliver(ctl, ecu.sensor_frames(0, np.zeros(4), faults=[0, 0, 1, 0]), 0)
    assert s.causes == [None, None, 'fault', None]
    frames = ecu.sensor_frames(2_000_000, np.zeros(4))
    frames = [(f, d[:-1] if f == sid else d, fd) for f, d, fd in frames]
    s = _deliver(ctl, frames, 2_000_000)
    assert s.causes == ['length'] * 4 and s.stamp_ns == 2_000_000


def test_setpoints_round_trip_at_the_dbc_resolution():
    c, ctl, ecu = _pair()
    coef = np.array([512.34, 1000.0, 1999.96, 2500.0])
    cur = np.array([0.3, 0.55555, 1.6, 0.0])
    frames = ctl.setpoints(123 * 2_000_000, coef, cur, mode=1)
    assert [f for f, _, _ in frames] == [c.messages['Setpoints'].frame_id]
    for fid, data, _ in frames:
        ecu.on_frame(fid, data)
    got = ecu.take_setpoint()
    assert np.allclose(got, cur, atol=0.5e-4, rtol=0) and np.allclose(
        ecu.coefficient, coef, atol=0.05, rtol=0)
    assert ecu.setpoint_stamp_ns == 123 * 2_000_000
    assert np.isnan(ecu.take_setpoint()).all()  # taken: nothing new until the next frame
    # a corrupted setpoint frame is not used
    fid, data, _ = ctl.setpoints(124 * 2_000_000, coef, cur)[0]
    ecu.on_frame(fid, data[:10] + bytes([data[10] ^ 1]) + data[11:])
    assert np.isnan(ecu.take_setpoint()).all() and ecu.counts == {'crc': 1}


def test_ecu_fallback_sequence():
    p = EcuParams(hold_cycles=3, fallback_current=0.9, ramp_rate=20.0, recover_cycles=3)
    dt = 0.002
    sup = SetpointSupervisor(p, 1, dt)
    seq = [1.5] * 3 + [None] * 12 + [0.4] * 4
    out, states = [], []
    for v in seq:
        out.append(float(sup.step(None if v is None else np.array([v]))[0]))
        states.append(sup.state[0])
    assert out[:3] == [1.5] * 3 and states[:3] == ['normal'] * 3
    # held for 3 cycles, then ramped by 20 A/s * 2 ms = 0.04 A per cycle to 0.9 A
    assert out[3:6] == [1.5] * 3 and states[3:6] == ['hold'] * 3
    assert out[6:9] == pytest.approx([1.46, 1.42, 1.38])
    assert states[6] == 'fallback' and sup.dtc == DTC_SETPOINT_LOST
    assert out[14] == pytest.approx(1.5 - 9 * 0.04)
    # back to normal on the 3rd valid setpoint in a row; the DTC stays stored
    assert states[15:] == ['fallback', 'fallback', 'normal', 'normal']
    assert out[17] == 0.4 and sup.dtc == DTC_SETPOINT_LOST
    # out-of-range setpoints are not valid; an internal fault de-energizes until reset
    sup.internal_fault()
    assert sup.step(np.array([1.0]))[0] == 0.0 and sup.state == ['deenergized']
    assert sup.dtc == DTC_INTERNAL and sup.ecu_state() == 3
    sup.reset()
    assert sup.dtc == DTC_NONE and sup.step(np.array([1.0]))[0] == 1.0


def test_a_missing_setpoint_never_de_energizes():
    sup = SetpointSupervisor(EcuParams(), 2, 0.002)
    for _ in range(1000):
        out = sup.step(None)
    assert np.all(out == 0.9) and sup.state == ['fallback'] * 2


def test_coil_current_step_response_closed_form():
    p = EcuParams(coil_omega=2 * math.pi * 80.0, coil_zeta=0.6)
    dt = 1e-4
    coil = CoilCurrent(p, 1, dt)
    w, z = p.coil_omega, p.coil_zeta
    wd = w * math.sqrt(1 - z * z)
    got = np.array([coil.step(np.array([1.0]))[0] for _ in range(400)])
    t = dt * np.arange(1, 401)
    exact = 1 - np.exp(-z * w * t) * (np.cos(wd * t) + z * w / wd * np.sin(wd * t))
    assert np.allclose(got, exact, atol=1e-12)
    # the overshoot of a second-order loop: exp(-pi z / sqrt(1 - z^2)) = 9.48 %
    assert got.max() - 1 == pytest.approx(math.exp(-math.pi * z / math.sqrt(1 - z * z)),
                                          abs=1e-4)


def test_bad_ecu_params():
    with pytest.raises(ValueError, match='fallback_current'):
        EcuParams(fallback_current=3.0)
    with pytest.raises(ValueError, match='coil'):
        EcuParams(coil_zeta=1.0)
