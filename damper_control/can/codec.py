"""Frames to signals and back, with each message's E2E protection (ROS-free).

:class:`Codec` encodes a message from SI field values (through the map's scale and offset
and the DBC's factor and offset, rounded to the raw integer, clamped to the signal's bits)
and protects it (counter and CRC); it decodes a received payload after the E2E check of a
per-message :class:`~damper_control.can.e2e.Receiver`. Raw integers go through cantools
(``scaling=False``), the scaling is the DBC's linear ``raw * factor + offset``.
"""

from dataclasses import dataclass
import math
from typing import Optional

from damper_control.can import e2e, secoc


@dataclass(frozen=True)
class Decoded:
    """A received frame: message name, accepted by its checks, the refusal cause, raws."""

    name: str
    accepted: bool
    cause: Optional[str]
    raw: dict


def raw_of(sig, phys):
    """Return the raw integer of a DBC physical value: rounded, clamped to the signal."""
    if sig.is_float:
        return float(phys)
    r = round((phys - sig.offset) / sig.scale)
    lo = -(1 << (sig.length - 1)) if sig.is_signed else 0
    hi = (1 << (sig.length - 1)) - 1 if sig.is_signed else (1 << sig.length) - 1
    return min(max(int(r), lo), hi)


def phys_of(sig, raw):
    """Return the DBC physical value of a raw integer (cantools' linear conversion)."""
    return raw * sig.scale + sig.offset


class Codec:
    """Encode and decode the messages of a :class:`~damper_control.can.contract.Contract`.

    ``keys``: ``{message: 16-byte key}`` for the map's SecOC messages (each needs one). An
    authenticated message is E2E-protected, then authenticated (``PDU || FV || MAC``,
    zero-padded to the frame's length); a received one is verified before its E2E check,
    and refused as ``mac``, ``freshness``, ``unsynchronized`` or ``length``. Both ends of a
    new session start at freshness value 0.
    """

    def __init__(self, contract, keys=None):
        self.contract = contract
        self._msgs = {name: contract.db.get_message_by_name(name) for name in contract.messages}
        self._counter = dict.fromkeys(contract.messages, 0)
        self.receivers = {name: e2e.Receiver(spec.profile, spec.length, spec.sm)
                          for name, spec in contract.messages.items()}
        self.authenticators: dict = {}
        self.verifiers: dict = {}
        keys = {} if keys is None else dict(keys)
        for name, spec in contract.messages.items():
            if spec.secoc is None:
                continue
            if name not in keys:
                raise ValueError(f'{contract.path}: message {name!r} is authenticated '
                                 '(secoc): it needs a key')
            sec = spec.secoc
            self.authenticators[name] = secoc.Sender(keys[name], sec.data_id, fv=0)
            self.verifiers[name] = secoc.Receiver(keys[name], sec.data_id, sec.window, fv=0)

    def message(self, name):
        """Return the cantools message of a map message."""
        return self._msgs[name]

    def signal(self, ref):
        """Return the cantools signal of a :class:`~damper_control.can.contract.SignalRef`."""
        return self._msgs[ref.message].get_signal_by_name(ref.signal)

    def raw_for(self, ref, si):
        """Return the raw value that carries the SI value ``si`` (NaN: the invalid raw)."""
        sig = self.signal(ref)
        if si is None or (isinstance(si, float) and math.isnan(si)):
            if ref.absent is not None:
                return ref.absent
            if ref.invalid:
                return ref.invalid[0]
            return raw_of(sig, 0.0)
        return raw_of(sig, ref.to_phys(si))

    def si_of(self, ref, raw):
        """Return the SI value of a raw (NaN for an invalid raw, None for the absent raw)."""
        if ref.absent is not None and raw == ref.absent:
            return None
        if raw in ref.invalid:
            return math.nan
        return ref.to_si(phys_of(self.signal(ref), raw))

    def encode(self, name, raw):
        """Return the protected payload of message ``name`` from raw signal values.

        Signals not in ``raw`` are 0; the E2E counter advances by one per call.
        """
        msg = self._msgs[name]
        values = {s.name: raw.get(s.name, 0) for s in msg.signals}
        return self.protect(name, msg.encode(values, scaling=False, padding=False,
                                             strict=False))

    def protect(self, name, payload):
        """Return ``payload`` (the message's bytes) with its E2E header; the counter advances."""
        spec = self.contract.messages[name]
        data = bytearray(payload)
        count = self._counter[name]
        spec.profile.protect(data, count)
        self._counter[name] = (count + 1) % spec.profile.counter_modulo
        auth = self.authenticators.get(name)
        if auth is None:
            return bytes(data)
        return auth.protect(data).ljust(spec.wire_length, b'\x00')

    def decode(self, frame_id, data):
        """Check and decode a received payload; None for an identifier not in the map."""
        spec = self.contract.by_id.get(frame_id)
        if spec is None:
            return None
        verifier = self.verifiers.get(spec.name)
        if verifier is not None:
            if len(data) != spec.wire_length:
                return Decoded(spec.name, False, 'length', {})
            pdu, cause = verifier.verify(bytes(data[:spec.length + secoc.OVERHEAD]))
            if pdu is None:
                return Decoded(spec.name, False, cause, {})
            data = pdu
        accepted, cause = self.receivers[spec.name].check(data)
        if not accepted and cause == 'length':
            return Decoded(spec.name, False, cause, {})
        raw = self._msgs[spec.name].decode(bytes(data), decode_choices=False, scaling=False)
        return Decoded(spec.name, accepted, cause, raw)
