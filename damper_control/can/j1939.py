"""J1939 identifiers: priority, parameter group number (PGN) and source address (SAE J1939-21).

A 29-bit identifier is ``priority (3) | EDP (1) | DP (1) | PF (8) | PS (8) | SA (8)``. With
PF < 240 (PDU1) the PS byte is the destination address, not part of the PGN; with PF >= 240
(PDU2, broadcast) it is the group extension and belongs to the PGN. Proprietary B
(:data:`PROPRIETARY_B`, PGN 0xFF00-0xFFFF) is PDU2: broadcast PGNs a manufacturer defines,
which is what the package's J1939 frames use (``config/can/damper_j1939.dbc``). Frames of up
to 8 bytes need no transport protocol (J1939-21 TP.CM / TP.DT is for 9-1785 bytes).
"""

from typing import NamedTuple

PROPRIETARY_B = range(0xFF00, 0x10000)
PDU2_MIN_PF = 240


class J1939Id(NamedTuple):
    """The parts of a J1939 identifier."""

    priority: int
    pgn: int
    source: int
    destination: object  # the PDU1 destination address, None for PDU2 (broadcast)


def identifier(priority, pgn, source, destination=None):
    """Return the 29-bit identifier of ``priority`` (0-7), ``pgn``, ``source`` (0-253)."""
    if not (0 <= priority <= 7 and 0 <= pgn <= 0x3FFFF and 0 <= source <= 0xFF):
        raise ValueError(f'J1939 identifier: priority {priority!r}, PGN {pgn!r}, source '
                         f'{source!r} out of range')
    pf = (pgn >> 8) & 0xFF
    if pf < PDU2_MIN_PF:
        if destination is None:
            raise ValueError(f'PGN 0x{pgn:04X} is PDU1: it needs a destination address')
        pgn = (pgn & 0x3FF00) | (destination & 0xFF)
    return (priority << 26) | (pgn << 8) | source


def parse(can_id):
    """Return the :class:`J1939Id` of a 29-bit identifier."""
    priority = (can_id >> 26) & 0x7
    pgn = (can_id >> 8) & 0x3FFFF
    source = can_id & 0xFF
    if (pgn >> 8) & 0xFF < PDU2_MIN_PF:
        return J1939Id(priority, pgn & 0x3FF00, source, pgn & 0xFF)
    return J1939Id(priority, pgn, source, None)
