"""The production split's two ends: the ECU switches whole curves at a sample, never half."""

from pathlib import Path

import numpy as np
import pytest

from damper_control.can import budget, contract as can_contract, curve_link, split, timing
from damper_control.can.bridge import MODES
from damper_control.can.contract import ContractError
from damper_control.core import curves, damper_map as dmap, laws

ROOT = Path(__file__).resolve().parents[2]
MAP = ROOT / 'config' / 'can' / 'damper_split.yaml'
C_MIN, C_MAX = 500.0, 2000.0


@pytest.fixture(scope='module')
def contract():
    return can_contract.load(MAP)


@pytest.fixture(scope='module')
def two_curves():
    a, _ = curves.load_curve(ROOT / 'config' / 'curves' / 'quarter_car_D.yaml')
    b, _ = curves.load_curve(ROOT / 'config' / 'curves' / 'quarter_car_B.yaml')
    return a, b


@pytest.fixture(scope='module')
def inverse():
    return dmap.load_map(ROOT / 'config' / 'dampers' / 'quarter_car_cdc.yaml').inverse_arrays()


def make_ecu(contract, inverse, curve):
    return split.SplitEcu(contract, 4, C_MIN, C_MAX, inverse, 15.0, 0.9, curve)


def expected(curve, v):
    """Return the curve's coefficient at v, clamped to the damper (the law, apart)."""
    return laws.evaluate(laws.CURVE, np.asarray(curve.packed), v, c_min=C_MIN, c_max=C_MAX)


def deliver(ecu, frames, t_ns=0):
    for fid, data, _ in frames:
        ecu.on_frame(fid, data, t_ns)


def test_the_split_map_loads_and_its_budget_is_by_hand(contract):
    assert contract.curve_segment == 'CurveSegment' and contract.rate == 100
    b = budget.split_budget(contract)
    # FD 500k/2M, 11-bit, worst-case stuffing (test_timing.py derives them by hand): 8
    # bytes 123 us, 16 bytes 163 us, 32 bytes 245.5 us, 64 bytes 405.5 us
    fd = timing.FD_500K_2M
    for n, us in ((8, 123.0), (16, 163.0), (32, 245.5), (64, 405.5)):
        assert timing.frame_time(fd, n) * 1e6 == pytest.approx(us, abs=1e-9)
    # every 10 ms: SplitCommand, VehicleSpeed (8), Sensors (32), EcuStatus (16), a segment
    # (64); ControllerStatus (8) every 100 ms
    by_hand = (123.0 * 2 + 245.5 + 163.0 + 405.5) / 10000 + 123.0 / 100000
    assert b.load == pytest.approx(by_hand, abs=1e-12)
    assert b.load_idle == pytest.approx(by_hand - 405.5 / 10000, abs=1e-12)
    # the segment is the lowest priority: blocked by nothing, behind every other frame
    # once (all periods are 10 ms or longer, far above the busy period)
    assert b.response['CurveSegment'] == pytest.approx(
        (123.0 * 3 + 245.5 + 163.0 + 405.5) * 1e-6, abs=1e-12)
    assert b.transfer_time(4) == pytest.approx(0.030 + b.response['CurveSegment'])


def test_a_map_without_a_64_byte_segment_is_refused(tmp_path):
    text = MAP.read_text().replace('curve_segment: CurveSegment', 'curve_segment: EcuStatus')
    (tmp_path / 'm.yaml').write_text(text)
    (tmp_path / 'damper_split.dbc').write_text((MAP.parent / 'damper_split.dbc').read_text())
    with pytest.raises(ContractError, match='curve_segment: message .EcuStatus.: a curve '
                       'segment is a 64-byte CAN FD frame'):
        can_contract.load(tmp_path / 'm.yaml')


def test_the_switch_is_atomic_at_a_sample(contract, inverse, two_curves):
    a, b = two_curves
    ecu = make_ecu(contract, inverse, a)
    sender = split.SplitSender(contract)
    version = sender.offer(b)
    v = np.array([-0.3, -0.05, 0.1, 0.35])
    seen = []
    for k in range(12):
        out = ecu.cycle(k * 1_000_000, np.zeros(4), v)
        seen.append((ecu.curve_version, ecu.coefficient.copy(), out.copy()))
        if k < 8:
            deliver(ecu, sender.tick(split.CURVE_MODE, 3))  # one period's frames per cycle
    n = len(curve_link.segments(b, version))
    for k, (ver, coef, _) in enumerate(seen):
        # cycles up to the one that follows the last segment run a, all four corners
        curve = a if k <= n - 1 else b
        assert ver == (0 if curve is a else version)
        assert np.array_equal(coef, expected(curve, v)), k
    assert ecu.road_class == 3 and ecu.refused().get('curve.stale', 0) > 0  # the repeats


def test_frames_lost_or_cut_keep_the_previous_curve(contract, inverse, two_curves):
    a, b = two_curves
    ecu = make_ecu(contract, inverse, a)
    sender = split.SplitSender(contract)
    sender.offer(b)
    v = np.full(4, 0.2)
    # every second frame of the segment stream lost, then the stream cut: never whole
    sent = [sender.tick(split.CURVE_MODE, 3) for _ in range(3)]
    for i, frames in enumerate(sent):
        deliver(ecu, frames if i != 1 else frames[:1])
        ecu.cycle(i * 1_000_000, np.zeros(4), v)
        assert ecu.curve is a and np.array_equal(ecu.coefficient, expected(a, v))
    assert ecu.curve_version == 0


def test_a_wrong_version_is_never_used(contract, inverse, two_curves):
    a, b = two_curves
    ecu = make_ecu(contract, inverse, a)
    sender = split.SplitSender(contract)
    sender.offer(b)
    for _ in range(4):
        deliver(ecu, sender.tick(split.CURVE_MODE, 3))
    ecu.cycle(0, np.zeros(4), np.zeros(4))
    assert ecu.curve_version == 1
    # an older version (a restarted package that counts from 1 again) is refused whole
    old = split.SplitSender(contract)
    old.offer(a)
    for _ in range(4):
        deliver(ecu, old.tick(split.CURVE_MODE, 3))
    ecu.cycle(1_000_000, np.zeros(4), np.zeros(4))
    got = ecu.refused()
    assert ecu.curve.identity == b.identity
    # its E2E counter restarted too: the first segment a counter jump, the others stale
    assert got['CurveSegment.counter'] == 1 and got['curve.stale'] == 3
    # a restarted package that heard the ECU's report offers after it: accepted
    old.acked = ecu.curve_version
    assert old.offer(a) == 2
    for _ in range(4):
        deliver(ecu, old.tick(split.CURVE_MODE, 3))
    ecu.cycle(2_000_000, np.zeros(4), np.zeros(4))
    assert ecu.curve.identity == a.identity and ecu.curve_version == 2


def test_bad_crcs_are_refused_and_counted(contract, inverse, two_curves):
    a, b = two_curves
    ecu = make_ecu(contract, inverse, a)
    sender = split.SplitSender(contract)
    sender.offer(b)
    ticks = [sender.tick(split.CURVE_MODE, 3) for _ in range(11)]
    # round 1 (ticks 0-3): a bit flipped on the wire in segment 2: the frame's E2E CRC
    # refuses it; segment 3's E2E is right but its payload is not the curve's (a fault
    # before the E2E layer): it is kept, so round 2's segment 2 (tick 6) completes a wrong
    # curve, which the CRC-32 of the whole curve refuses; round 3 (ticks 7-10) is clean
    fid, data, fd = ticks[2][1]
    flipped = bytearray(data)
    flipped[40] ^= 0x10
    ticks[2][1] = (fid, bytes(flipped), fd)
    fid, data, fd = ticks[3][1]
    forged = bytearray(data)
    forged[14] ^= 0x01  # inside the curve (the last segment holds 6 of its 162)
    contract.messages['CurveSegment'].profile.protect(forged, data[2])  # its own counter
    ticks[3][1] = (fid, bytes(forged), fd)
    v = np.array([-0.3, -0.05, 0.1, 0.35])
    used = []
    for k, frames in enumerate(ticks):
        deliver(ecu, frames)
        ecu.cycle(k * 1_000_000, np.zeros(4), v)
        used.append(ecu.curve)
        # never anything but a whole, checked curve: a's values or b's, exactly
        assert (np.array_equal(ecu.coefficient, expected(a, v))
                or np.array_equal(ecu.coefficient, expected(b, v)))
    assert all(c is a for c in used[:10]) and used[10].identity == b.identity
    got = ecu.refused()
    assert got['CurveSegment.crc'] == 1 and got['curve.crc'] == 1


def test_modes_and_the_command_timeout(contract, inverse, two_curves):
    a, _ = two_curves
    ecu = make_ecu(contract, inverse, a)
    sender = split.SplitSender(contract)
    v = np.full(4, 0.1)
    deliver(ecu, sender.tick(MODES.index('passive'), 3), 0)
    assert np.array_equal(ecu.cycle(0, np.zeros(4), v), np.full(4, 0.9))
    assert np.isnan(ecu.coefficient).all()
    deliver(ecu, sender.tick(MODES.index('skyhook'), 3), 10_000_000)  # not on its own
    ecu.cycle(10_000_000, np.zeros(4), v)
    assert ecu.refused()['mode'] == 1 and ecu.mode == MODES.index('passive')
    deliver(ecu, sender.tick(split.CURVE_MODE, 3), 20_000_000)
    ecu.cycle(20_000_000, np.zeros(4), v)
    assert np.array_equal(ecu.coefficient, expected(a, v))
    # no command for 10 periods (100 ms): counted once; the ECU keeps its curve
    for t in range(30, 200, 10):
        ecu.cycle(t * 1_000_000, np.zeros(4), v)
    assert ecu.refused()['timeout'] == 1
    assert np.array_equal(ecu.coefficient, expected(a, v))


def test_no_curve_holds_the_fallback_current(contract, inverse):
    ecu = make_ecu(contract, inverse, None)
    assert np.array_equal(ecu.cycle(0, np.zeros(4), np.full(4, 0.3)), np.full(4, 0.9))
    assert ecu.curve_version is None


def test_a_set_is_offered_per_class_and_speed_step(contract):
    from damper_control.core.curve_set import load_curve_set
    cset = load_curve_set(ROOT / 'config' / 'curves' / 'quarter_car_set.yaml')
    sender = split.SplitSender(contract)
    sched = split.SetSchedule(sender, cset, speed_step_kmh=5.0)
    got = [sched.update(rc, kmh) for rc, kmh in
           ((2, 50.0), (2, 51.0), (2, 53.0), (4, 53.0), (split.ROAD_UNKNOWN, 90.0))]
    assert got == [1, None, 2, 3, 4]  # 51 km/h is still the 50 step, 53 the 55 one
    # at a grid cell the set's own curve; between two speeds the coefficient blend
    cell = split.set_curve(cset, 2, 50.0)
    assert np.array_equal(cell.packed, cset.curve('C', 50.0).packed)
    mid = split.set_curve(cset, 2, 60.0)
    want = 0.5 * (np.asarray(cset.curve('C', 50.0).coefficients)
                  + np.asarray(cset.curve('C', 70.0).coefficients))
    assert np.allclose(mid.coefficients, want, rtol=0, atol=1e-9)
    # the unknown class is the set's default grade (E here)
    assert sched.key == (4, 90.0) and cset.default_grade == 'E'
