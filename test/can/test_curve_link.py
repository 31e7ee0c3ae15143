"""A curve to the ECU in segments: never a half-sent, mixed or corrupted curve."""

from pathlib import Path

import numpy as np
import pytest

from damper_control.can import curve_link as cl
from damper_control.can.e2e import Profile, Receiver
from damper_control.core import curves

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope='module')
def two_curves():
    a, _ = curves.load_curve(ROOT / 'config' / 'curves' / 'quarter_car_D.yaml')
    b, _ = curves.load_curve(ROOT / 'config' / 'curves' / 'quarter_car_B.yaml')
    assert a.identity != b.identity
    return a, b


def test_a_curve_travels_bit_for_bit(two_curves):
    a, _ = two_curves
    p = Profile('P05', 0x300)
    frames = cl.segments(a, 1, p)
    assert len(frames) >= 2 and all(len(f) == 64 for f in frames)
    rx, e2e_rx = cl.CurveReceiver(), Receiver(p, 64)
    switched = [rx.feed(f) for f in frames if e2e_rx.check(f)[0]]
    assert switched == [False] * (len(frames) - 1) + [True]
    assert rx.version == 1 and rx.active.identity == a.identity
    v = np.linspace(-0.5, 0.5, 101)
    assert np.array_equal(rx.active(v), a(v))


def test_a_half_sent_curve_is_never_used(two_curves):
    a, b = two_curves
    rx = cl.CurveReceiver(active=a, version=1)
    frames = cl.segments(b, 2)
    for f in frames[:-1]:
        assert rx.feed(f) is False
        assert rx.active is a  # the old curve stays until the last segment is in
    # a newer version starts: the unfinished set is dropped, b never becomes active
    newer = cl.segments(b, 3)
    assert rx.feed(newer[0]) is False and rx.active is a
    assert rx.feed(frames[-1]) is False  # the missing segment of version 2, too late
    assert rx.active is a
    for f in newer[1:]:
        rx.feed(f)
    assert rx.active.identity == b.identity and rx.version == 3


def test_out_of_order_and_repeated_segments(two_curves):
    a, _ = two_curves
    rx = cl.CurveReceiver()
    frames = cl.segments(a, 7)
    order = list(reversed(frames)) + frames[:1]
    results = [rx.feed(f) for f in order]
    assert results.count(True) == 1 and rx.active.identity == a.identity
    # the same version again: stale, ignored
    assert rx.feed(frames[0]) is False and rx.refused['stale'] == 2


def test_a_corrupted_segment_is_refused_whole(two_curves):
    a, b = two_curves
    rx = cl.CurveReceiver(active=a, version=1)
    frames = [bytearray(f) for f in cl.segments(b, 2)]
    frames[1][20] ^= 0x04  # a bit the frame's E2E missed: the blob's CRC-32 catches it
    for f in frames:
        rx.feed(bytes(f))
    assert rx.active is a and rx.refused['crc'] == 1


def test_a_blob_that_is_no_curve_is_refused(two_curves):
    a, _ = two_curves
    bad = curves.MultipointCurve(500.0, 2000.0, [0.0, 1.0], [600.0, 700.0])
    # make its coefficients leave [c_min, c_max] and fix the CRC: the curve's own check
    blob = bytearray(cl.curve_blob(bad))
    blob[-8:] = np.array([9999.0]).astype('<f8').tobytes()
    rx = cl.CurveReceiver(active=a, version=4)
    for f in cl_frames_of(blob, 5):
        rx.feed(f)
    assert rx.active is a and rx.refused['curve'] == 1


def cl_frames_of(blob, version):
    """Cut a raw blob into segments as :func:`segments` does (for a forged curve)."""
    from crccheck.crc import Crc32
    chunks = [bytes(blob[i:i + cl.PAYLOAD]) for i in range(0, len(blob), cl.PAYLOAD)]
    out = []
    for i, chunk in enumerate(chunks):
        data = bytearray(64)
        cl.HEADER.pack_into(data, 3, version, i, len(chunks), 0, Crc32.calc(bytes(blob)))
        data[12:12 + len(chunk)] = chunk
        out.append(bytes(data))
    return out
