"""AUTOSAR E2E: the profiles against the specification's examples, the state machine."""

from crccheck.crc import Crc16CcittFalse, Crc8Base, Crc8SaeJ1850
import pytest

from damper_control.can.e2e import Profile, Receiver, SmConfig, SmState, Status


class _Crc8Zero(Crc8Base):
    """CRC-8 0x1D, start 0x00, no final XOR: Profile 11's CRC as PRS describes it.

    Crc_CalculateCRC8 is called with start value 0xFF and IsFirstCall FALSE: its start XOR
    and final XOR cancel.
    """

    _width = 8
    _poly = 0x1D
    _initvalue = 0x00
    _xoroutput = 0x00


def test_crc_check_values():
    # the catalogue's check values of the two polynomials
    assert Crc8SaeJ1850.calc(b'123456789') == 0x4B
    assert Crc16CcittFalse.calc(b'123456789') == 0x29B1


def test_p05_against_the_specification_examples():
    # PRS E2E Protocol, Profile 5 protocol examples: Data ID 0x1234, 8 bytes of zeros
    p = Profile('P05', 0x1234)
    d = bytearray(8)
    p.protect(d, 0)
    assert bytes(d) == bytes.fromhex('1cca000000000000')
    p.protect(d, 1)
    assert bytes(d) == bytes.fromhex('cf8d010000000000')
    # the same CRC from the polynomial: data after the CRC, then the Data ID little-endian
    crc = Crc16CcittFalse.calc(bytes(d[2:]) + bytes([0x34, 0x12]))
    assert bytes(d[:2]) == crc.to_bytes(2, 'little')
    assert p.crc_ok(d) and p.counter(d) == 1
    d[5] ^= 0x01
    assert not p.crc_ok(d)
    # another Data ID does not pass (masquerading)
    d[5] ^= 0x01
    assert not Profile('P05', 0x1235).crc_ok(d)


def test_p11_against_the_specification_examples():
    # PRS Profile 11 examples, DataIDMode BOTH, Data ID 0x123: counter 0 -> CRC 0xcc,
    # counter 1 -> 0x91
    p = Profile('P11', 0x123)
    d = bytearray(8)
    p.protect(d, 0)
    assert bytes(d) == bytes.fromhex('cc00000000000000')
    p.protect(d, 1)
    assert bytes(d) == bytes.fromhex('9101000000000000')
    # from the polynomial: Data ID low, high, then the data after the CRC byte
    assert d[0] == _Crc8Zero.calc(bytes([0x23, 0x01]) + bytes(d[1:]))
    # the profile's CRC is not the catalogue's CRC-8/SAE-J1850 (start and XOR differ)
    assert d[0] != Crc8SaeJ1850.calc(bytes([0x23, 0x01]) + bytes(d[1:]))
    # NIBBLE mode: the Data ID's high nibble travels in byte 1, the CRC has 0x00 for it
    n = Profile('P11', 0x123, nibble=True)
    e = bytearray(8)
    n.protect(e, 0)
    assert e[1] >> 4 == 0x1
    assert e[0] == _Crc8Zero.calc(bytes([0x23, 0x00]) + bytes(e[1:]))
    e[1] = (e[1] & 0x0F) | 0x20  # a wrong nibble is a wrong Data ID
    assert not n.crc_ok(e)


def test_p11_counter_wraps_at_15():
    p = Profile('P11', 0x42)
    r = Receiver(p, 8, SmConfig(min_ok_init=1, window_init=1))
    for k in range(40):
        d = bytearray(8)
        p.protect(d, k % 15)
        assert d[1] & 0x0F <= 14
        assert r.check(d) == (True, None), k


def _frames(p, counters, length=8):
    out = []
    for c in counters:
        d = bytearray(length)
        d[-1] = c & 0xFF  # some data
        p.protect(d, c)
        out.append(bytes(d))
    return out


def test_counter_statuses():
    p = Profile('P05', 0x100, max_delta=2)
    r = Receiver(p, 8)
    got = []
    for d in _frames(p, [0, 1, 1, 3, 7, 8]):
        r.check(d)
        got.append(r.status)
    assert got == [Status.OK, Status.OK, Status.REPEATED, Status.OKSOMELOST,
                   Status.WRONGSEQUENCE, Status.OK]


def test_state_machine_init_valid_invalid_and_back():
    p = Profile('P05', 0x100)
    sm = SmConfig(window_init=3, window_valid=5, window_invalid=5, min_ok_init=2,
                  max_error_init=0, min_ok_valid=2, max_error_valid=2, min_ok_invalid=4,
                  max_error_invalid=0)
    r = Receiver(p, 8, sm)
    good = _frames(p, range(40))
    assert r.state is SmState.NODATA
    # a CRC error while nothing was received keeps NODATA
    bad = bytearray(good[0])
    bad[4] ^= 0xFF
    assert r.check(bytes(bad)) == (False, 'crc') and r.state is SmState.NODATA
    # first good frame: INIT, refused for the state; the second: VALID
    assert r.check(good[0]) == (False, 'state') and r.state is SmState.INIT
    assert r.check(good[1]) == (True, None) and r.state is SmState.VALID
    # two errors within the window are tolerated, the third makes it INVALID
    k = 2
    for _ in range(2):
        assert r.check(bytes(bad)) == (False, 'crc')
        assert r.state is SmState.VALID
    assert r.check(bytes(bad)) == (False, 'crc')
    assert r.state is SmState.INVALID
    # back to VALID only with 4 OK and no error in the last 5
    states = []
    for _ in range(5):
        k += 1
        states.append(r.check(good[k])[0])
    assert states == [False, False, False, False, True]
    assert r.state is SmState.VALID
    assert r.counts['crc'] == 4 and r.counts['state'] == 5


def test_length_refused():
    p = Profile('P05', 0x100)
    r = Receiver(p, 8, SmConfig(min_ok_init=1))
    assert r.check(bytes(7)) == (False, 'length')
    assert r.counts['length'] == 1


def test_bad_profiles():
    with pytest.raises(ValueError, match='profile'):
        Profile('P99')
    with pytest.raises(ValueError, match='data_id'):
        Profile('P05', 0x10000)
    with pytest.raises(ValueError, match='max_delta'):
        Profile('P11', 1, max_delta=15)
    with pytest.raises(ValueError, match='min_ok_init'):
        SmConfig(min_ok_init=4, window_init=3)


def test_defaults_tolerate_an_isolated_error_and_refuse_a_burst():
    p = Profile('P05', 0x100)
    r = Receiver(p, 8)
    good = _frames(p, range(60))
    bad = bytearray(good[0])
    bad[4] ^= 0xFF
    assert r.check(good[0]) == (True, None)  # NODATA -> INIT -> VALID on the first OK
    assert r.check(bytes(bad)) == (False, 'crc') and r.state is SmState.VALID
    assert r.check(good[2]) == (True, None)  # a lost frame (delta 2) and back
    for _ in range(3):  # a burst: three errors within the window of 5
        r.check(bytes(bad))
    assert r.state is SmState.INVALID
    got = [r.check(good[k])[0] for k in range(3, 10)]
    # INVALID -> VALID on 3 OK with no error in the last 5: the 5th good frame
    assert got == [False, False, False, False, True, True, True]
