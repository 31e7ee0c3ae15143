"""Authenticated setpoints (AUTOSAR SecOC profile 1 style), optional: CMAC, freshness, keys.

An authenticated payload is ``data || FV_trunc (1 byte) || MAC_trunc (3 bytes)``: 4 bytes
more, so it needs CAN FD. The MAC is AES-128-CMAC (``cryptography``) over
``data_id (2 bytes, big endian) || data || FV (8 bytes, big endian)``, truncated to its first
24 bits; only the low 8 bits of the freshness value (a message counter) travel.

Both ends keep the **full** freshness value: the sender counts up; the receiver rebuilds the
candidate FV from its last accepted FV and the truncated byte (the smallest value above the
last one with that low byte), accepts it only within ``window`` of the last one and only
with a matching MAC, and then moves its FV there, so a replayed frame (its FV is not above
the last accepted one, or the rebuilt FV is not the one its MAC was made with) and a forged
one (2^-24 per try) are refused. After an ECU reset the receiver knows no FV: it refuses
every frame (``unsynchronized``) until a **synchronisation frame** (the sender's full FV,
authenticated with the same key) above its floor arrives.

Keys: a file holding 32 hex digits (AES-128), readable by its owner only (mode 0600):
:func:`load_key` refuses a key file that others can read.
"""

import hmac
import os
import stat

from cryptography.hazmat.primitives.ciphers import algorithms
from cryptography.hazmat.primitives.cmac import CMAC

MAC_BYTES = 3
FV_BYTES = 1
OVERHEAD = MAC_BYTES + FV_BYTES
SYNC_TAG = b'SYNC'


class SecOcError(ValueError):
    """A key file that cannot be used: the message names it."""


def load_key(path):
    """Return the 16-byte key of a key file (32 hex digits, mode 0600)."""
    try:
        st = os.stat(path)
        with open(path, encoding='ascii') as fh:
            text = fh.read().strip()
    except (OSError, UnicodeDecodeError) as exc:
        raise SecOcError(f'{path}: cannot read the key: {exc}') from None
    if st.st_mode & (stat.S_IRWXG | stat.S_IRWXO):
        raise SecOcError(f'{path}: the key file is readable by others (mode '
                         f'{stat.S_IMODE(st.st_mode):04o}): chmod 600 it')
    try:
        key = bytes.fromhex(text)
    except ValueError:
        key = b''
    if len(key) != 16:
        raise SecOcError(f'{path}: expected 32 hex digits (an AES-128 key)')
    return key


def write_key(path, key):
    """Create a key file readable by its owner only (refuses to replace one)."""
    if len(key) != 16:
        raise SecOcError('an AES-128 key has 16 bytes')
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    with os.fdopen(fd, 'w', encoding='ascii') as fh:
        fh.write(key.hex() + '\n')


def _mac(key, data_id, data, fv):
    c = CMAC(algorithms.AES(key))
    c.update(int(data_id).to_bytes(2, 'big') + bytes(data) + int(fv).to_bytes(8, 'big'))
    return c.finalize()[:MAC_BYTES]


class Sender:
    """The authenticating end: counts its freshness value up, one per frame."""

    def __init__(self, key, data_id, fv=0):
        self.key = bytes(key)
        self.data_id = int(data_id)
        self.fv = int(fv)

    def protect(self, data):
        """Return ``data || FV_trunc || MAC_trunc`` with the next freshness value."""
        self.fv += 1
        mac = _mac(self.key, self.data_id, data, self.fv)
        return bytes(data) + bytes([self.fv & 0xFF]) + mac

    def sync_frame(self):
        """Return the synchronisation frame: the full FV (8 bytes) and its MAC."""
        fv = self.fv.to_bytes(8, 'big')
        return fv + _mac(self.key, self.data_id, SYNC_TAG + fv, self.fv)


class Receiver:
    """The verifying end (see the module docstring); ``window``: the largest FV step."""

    def __init__(self, key, data_id, window=16, fv=None):
        self.key = bytes(key)
        self.data_id = int(data_id)
        self.window = int(window)
        self.fv = fv
        self.floor = -1 if fv is None else int(fv)
        self.counts = {'accepted': 0, 'mac': 0, 'freshness': 0, 'unsynchronized': 0,
                       'length': 0}

    def reset(self):
        """Reset the ECU: the FV is lost (the floor, kept in non-volatile memory, stays)."""
        self.fv = None

    def _refuse(self, cause):
        self.counts[cause] += 1
        return None, cause

    def verify(self, frame):
        """Return ``(data, None)`` for an authentic fresh frame, else ``(None, cause)``."""
        if len(frame) <= OVERHEAD:
            return self._refuse('length')
        if self.fv is None:
            return self._refuse('unsynchronized')
        data, trunc, mac = frame[:-OVERHEAD], frame[-OVERHEAD], frame[-MAC_BYTES:]
        fv = (self.fv & ~0xFF) | trunc
        if fv <= self.fv:
            fv += 1 << 8
        if fv - self.fv > self.window:
            return self._refuse('freshness')
        if not hmac.compare_digest(bytes(mac), _mac(self.key, self.data_id, data, fv)):
            return self._refuse('mac')
        self.fv = self.floor = fv
        self.counts['accepted'] += 1
        return bytes(data), None

    def sync(self, frame):
        """Take a synchronisation frame; return True when it set the FV."""
        if len(frame) != 8 + MAC_BYTES:
            return False
        fv = int.from_bytes(frame[:8], 'big')
        if fv <= self.floor or (self.fv is not None and fv <= self.fv):
            return False
        if not hmac.compare_digest(bytes(frame[8:]),
                                   _mac(self.key, self.data_id, SYNC_TAG + frame[:8], fv)):
            return False
        self.fv = self.floor = fv
        return True
