"""SecOC-style authenticated setpoints: 1000 spoofed and 1000 replayed frames, 0 accepted."""

import os

from cryptography.hazmat.primitives.ciphers import algorithms
from cryptography.hazmat.primitives.cmac import CMAC
import numpy as np
import pytest

from damper_control.can import secoc

KEY = bytes.fromhex('2b7e151628aed2a6abf7158809cf4f3c')


def test_cmac_is_rfc4493():
    # RFC 4493, example 2 (the library the MAC comes from)
    c = CMAC(algorithms.AES(KEY))
    c.update(bytes.fromhex('6bc1bee22e409f96e93d7e117393172a'))
    assert c.finalize().hex() == '070a16b46b4d4144f79bdd9dd04a287c'


def _stream(n, rng, data_len=24):
    tx = secoc.Sender(KEY, 0x0F0)
    return [tx.protect(rng.bytes(data_len)) for _ in range(n)], tx


def test_authentic_frames_pass_with_four_bytes_more():
    rng = np.random.default_rng(1)
    frames, _ = _stream(600, rng)  # the 8-bit truncated FV wraps twice
    rx = secoc.Receiver(KEY, 0x0F0, fv=0)
    for f in frames:
        data, cause = rx.verify(f)
        assert cause is None and len(data) == len(f) - secoc.OVERHEAD == 24
    assert rx.fv == 600 and rx.counts['accepted'] == 600


def test_1000_spoofed_frames_none_accepted():
    rng = np.random.default_rng(2)
    frames, _ = _stream(50, rng)
    rx = secoc.Receiver(KEY, 0x0F0, fv=0)
    for f in frames[:10]:
        rx.verify(f)
    accepted = 0
    for i in range(1000):
        kind = i % 3
        if kind == 0:  # a forged frame: random data, FV byte and MAC
            f = rng.bytes(28)
        elif kind == 1:  # a genuine next frame with one data bit flipped
            f = bytearray(frames[10])
            f[int(rng.integers(0, 24))] ^= 1 << int(rng.integers(0, 8))
            f = bytes(f)
        else:  # the right data, a MAC made with another key
            other = secoc.Sender(bytes(16), 0x0F0, fv=10)
            f = other.protect(frames[10][:24])
        accepted += rx.verify(f)[1] is None
    assert accepted == 0
    assert rx.verify(frames[10])[1] is None  # the genuine frame still passes


def test_1000_replayed_frames_none_accepted():
    rng = np.random.default_rng(3)
    frames, _ = _stream(1100, rng)
    rx = secoc.Receiver(KEY, 0x0F0, fv=0)
    for f in frames[:1000]:
        assert rx.verify(f)[1] is None
    replayed = [rx.verify(f)[1] for f in frames[:1000]]
    assert replayed.count(None) == 0
    assert set(replayed) <= {'mac', 'freshness'}
    # interleaved: each new frame, then the one before it again
    for i in range(1000, 1100):
        assert rx.verify(frames[i])[1] is None
        assert rx.verify(frames[i - 1])[1] is not None


def test_acceptance_window():
    rng = np.random.default_rng(4)
    frames, _ = _stream(60, rng)
    rx = secoc.Receiver(KEY, 0x0F0, window=16, fv=0)
    assert rx.verify(frames[0])[1] is None
    assert rx.verify(frames[10])[1] is None   # 9 lost: within the window
    assert rx.verify(frames[40]) == (None, 'freshness')  # 29 lost: beyond it


def test_resynchronisation_after_an_ecu_reset():
    rng = np.random.default_rng(5)
    tx = secoc.Sender(KEY, 0x0F0)
    rx = secoc.Receiver(KEY, 0x0F0, fv=0)
    for _ in range(5):
        assert rx.verify(tx.protect(rng.bytes(8)))[1] is None
    old_sync = tx.sync_frame()
    for _ in range(300):
        rx.verify(tx.protect(rng.bytes(8)))
    rx.reset()
    assert rx.verify(tx.protect(rng.bytes(8))) == (None, 'unsynchronized')
    assert rx.sync(old_sync) is False  # below the floor kept through the reset
    forged = bytearray(tx.sync_frame())
    forged[7] ^= 0x40
    assert rx.sync(bytes(forged)) is False
    assert rx.sync(tx.sync_frame()) is True
    assert rx.verify(tx.protect(rng.bytes(8)))[1] is None


def test_key_files(tmp_path):
    p = tmp_path / 'setpoint.key'
    secoc.write_key(p, KEY)
    assert os.stat(p).st_mode & 0o777 == 0o600
    assert secoc.load_key(p) == KEY
    os.chmod(p, 0o644)
    with pytest.raises(secoc.SecOcError, match='readable by others'):
        secoc.load_key(p)
    with pytest.raises(FileExistsError):
        secoc.write_key(p, KEY)
    bad = tmp_path / 'bad.key'
    bad.write_text('not hex\n')
    os.chmod(bad, 0o600)
    with pytest.raises(secoc.SecOcError, match='32 hex digits'):
        secoc.load_key(bad)
