"""How a damping curve travels to the ECU (the production split): segmented, checked, atomic.

In the production split the ECU runs the curve lookup on its own sensors and the package
sends it the curve now and then. A curve (:mod:`damper_control.core.curves`, its packed
float64 parameters and limits, bit for bit) is cut into segments of one CAN FD frame
(64 bytes) each:

=======  =====================================================================
bytes    content
=======  =====================================================================
0-2      AUTOSAR E2E Profile 5 header (CRC-16, counter) of the frame
3-4      curve version (uint16, little endian; a new curve, a new version)
5, 6     segment index, segment count (uint8)
7        reserved (0)
8-11     CRC-32 of the whole curve blob (crccheck's CRC-32, little endian)
12-63    52 bytes of the blob (the last segment zero-padded)
=======  =====================================================================

The blob is ``uint16 length || float64 c_min, c_max || the packed parameters``.
:class:`CurveReceiver` keeps the segments of the newest version only (a segment of an older
version is ignored, one of a newer version drops the unfinished set), and switches its
active curve in one assignment only when every segment of a version is in, the blob's CRC-32
matches and the curve builds (its own checks): a half-sent, mixed or corrupted curve is never
used; the previous curve stays until then.
"""

import struct

from crccheck.crc import Crc32
import numpy as np

from damper_control.core import curves, laws

FRAME_BYTES = 64
HEADER = struct.Struct('<HBBBI')   # version, index, count, reserved, crc32 (bytes 3-11)
PAYLOAD = FRAME_BYTES - 12


def curve_blob(curve):
    """Return the bytes of a curve: length, c_min, c_max, the packed parameters (float64)."""
    body = np.concatenate(([curve.c_min, curve.c_max], curve.packed)).astype('<f8').tobytes()
    return struct.pack('<H', len(body)) + body


def curve_of_blob(blob):
    """Rebuild the curve of :func:`curve_blob` (CurveError / ValueError when it is not one)."""
    (n,) = struct.unpack_from('<H', blob)
    vals = np.frombuffer(blob[2:2 + n], dtype='<f8')
    if n % 8 or vals.size < 4:
        raise ValueError(f'a curve blob of {n} bytes')
    c_min, c_max, packed = float(vals[0]), float(vals[1]), vals[2:]
    form = int(packed[0])
    if form == laws.FORM_MULTIPOINT:
        k = int(packed[1])
        if packed.size != 2 + 2 * k:
            raise ValueError('a multipoint curve blob of the wrong length')
        return curves.MultipointCurve(c_min, c_max, packed[2:2 + k], packed[2 + k:])
    raise ValueError(f'curve form {form}: only multipoint curves travel (yet)')


def segments(curve, version, profile=None):
    """Return the frames (64-byte payloads) that carry ``curve`` as ``version``.

    ``profile``: the frame's :class:`~damper_control.can.e2e.Profile` (P05; None: the header
    bytes stay 0); the counter counts the segments.
    """
    blob = curve_blob(curve)
    crc = Crc32.calc(blob)
    chunks = [blob[i:i + PAYLOAD] for i in range(0, len(blob), PAYLOAD)]
    if len(chunks) > 255:
        raise ValueError('a curve of more than 255 segments')
    out = []
    for i, chunk in enumerate(chunks):
        data = bytearray(FRAME_BYTES)
        HEADER.pack_into(data, 3, version & 0xFFFF, i, len(chunks), 0, crc)
        data[12:12 + len(chunk)] = chunk
        if profile is not None:
            profile.protect(data, i)
        out.append(bytes(data))
    return out


def _newer(a, b):
    """Return True when version a is newer than b (serial-number arithmetic, 16 bits)."""
    return b is None or 0 < ((a - b) & 0xFFFF) < 0x8000


class CurveReceiver:
    """The ECU's end: assembles segments, switches the active curve atomically."""

    def __init__(self, active=None, version=None):
        self.active = active
        self.version = version
        self._pending_version = None
        self._parts = {}
        self._count = None
        self.refused = {'crc': 0, 'curve': 0, 'stale': 0, 'format': 0}

    def feed(self, data):
        """Take one segment's payload (already E2E-checked); return True on a switch."""
        if len(data) != FRAME_BYTES:
            self.refused['format'] += 1
            return False
        version, index, count, _, crc = HEADER.unpack_from(data, 3)
        if count == 0 or index >= count:
            self.refused['format'] += 1
            return False
        if not _newer(version, self.version):
            self.refused['stale'] += 1
            return False
        if version != self._pending_version:
            if self._pending_version is not None and not _newer(version,
                                                                self._pending_version):
                self.refused['stale'] += 1
                return False
            self._pending_version, self._parts, self._count = version, {}, count
            self._crc = crc
        if count != self._count or crc != self._crc:
            self.refused['format'] += 1
            return False
        self._parts[index] = bytes(data[12:])
        if len(self._parts) < count:
            return False
        blob = b''.join(self._parts[i] for i in range(count))
        self._pending_version, self._parts = None, {}
        (n,) = struct.unpack_from('<H', blob)
        blob = blob[:2 + n]
        if Crc32.calc(blob) != crc:
            self.refused['crc'] += 1
            return False
        try:
            curve = curve_of_blob(blob)
        except (ValueError, curves.CurveError):
            self.refused['curve'] += 1
            return False
        self.active, self.version = curve, version  # the switch: one step
        return True
