"""The truck's J1939 contract: its identifiers, and its budget against bits counted by hand."""

from pathlib import Path

import pytest

from damper_control.can import budget, contract as can_contract, j1939, timing

ROOT = Path(__file__).resolve().parents[2]
MAP = ROOT / 'config' / 'can' / 'damper_j1939.yaml'
CONTROLLER, ECU, ENGINE = 0xF0, 0x2F, 0x00


@pytest.fixture(scope='module')
def contract():
    return can_contract.load(MAP)


def test_identifiers_by_hand():
    # CCVS1, PGN 65265 = 0xFEF1, priority 6, from the engine (SA 0): the standard 0x18FEF100
    assert j1939.identifier(6, 0xFEF1, 0x00) == 0x18FEF100
    assert j1939.parse(0x18FEF100) == (6, 0xFEF1, 0x00, None)
    # TSC1 (PGN 0, PDU1) from SA 0x0B to the engine (DA 0): 0x0C00000B at priority 3
    assert j1939.identifier(3, 0x0000, 0x0B, destination=0x00) == 0x0C00000B
    assert j1939.parse(0x0C00000B) == (3, 0x0000, 0x0B, 0x00)
    with pytest.raises(ValueError, match='PDU1'):
        j1939.identifier(3, 0xEF00, 0xF0)


def test_the_contract_loads_with_the_trucks_cab_dampers(contract):
    assert contract.bus.extended and not contract.bus.fd and contract.bus.bitrate == 250e3
    assert list(contract.corners) == ['cab_fl', 'cab_fr', 'cab_rl', 'cab_rr']
    want = {'CabSetpointsFront': (3, CONTROLLER), 'CabSetpointsRear': (3, CONTROLLER),
            'CabSensorsFront': (3, ECU), 'CabSensorsRear': (3, ECU),
            'CabEcuStatus': (4, ECU), 'ControllerStatus': (6, CONTROLLER)}
    for name, spec in contract.messages.items():
        assert spec.extended and spec.length <= 8  # one frame each: no transport protocol
        ident = j1939.parse(spec.frame_id)
        if name == 'CCVS1':
            assert ident == (6, 65265, ENGINE, None)
            continue
        assert ident.pgn in j1939.PROPRIETARY_B and ident.destination is None
        assert (ident.priority, ident.source) == want[name]
        assert spec.profile.name == 'P11' and spec.profile.data_id == ident.pgn
    # the rear sensor frame closes a sample: the last ride-height frame to win arbitration
    assert contract.fields['stamp'].message == 'CabSensorsRear'


def test_the_budget_is_the_bits_counted_by_hand(contract):
    # one 8-byte frame, 29-bit identifier: SOF 1, ID 11, SRR 1, IDE 1, ID 18, RTR 1, r1 r0
    # 2, DLC 4, data 64, CRC 15 = 118 stuffable bits with at most floor((118 - 1) / 4) =
    # 29 stuff bits; CRC delimiter 1, ACK 2, EOF 7, IFS 3 = 13 more: 160 bits, 640 us
    stuffable = 1 + 11 + 1 + 1 + 18 + 1 + 2 + 4 + 64 + 15
    bits = stuffable + (stuffable - 1) // 4 + 13
    assert bits == 160 and timing.frame_bits(8, extended=True) == (160, 0)  # (nominal, data)
    c = bits / 250e3
    b = budget.budget(contract, 100)
    # 5 frames every 10 ms, CCVS1 and ControllerStatus every 100 ms
    assert b.load == pytest.approx(5 * c / 0.01 + 2 * c / 0.1, abs=1e-12)
    # the rear sensor frame: blocked by one lower frame, behind 3 higher ones, then its own
    assert b.r_sensor == pytest.approx(5 * c, abs=1e-12)
    assert b.r_setpoint == pytest.approx(3 * c, abs=1e-12)
    assert b.command_delay == 1 and b.schedulable
    # within 50 %: 5 c r + 2 c / 0.1 <= 0.5, r <= 152.25 Hz
    assert budget.max_rate(contract) == 152
