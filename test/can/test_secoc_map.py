"""The shipped SecOC map: setpoints authenticated on the map's path, spoofs and replays refused."""

from pathlib import Path

import numpy as np
import pytest

from damper_control.can import budget, contract as can_contract, secoc, timing
from damper_control.can.bridge import ControllerLink
from damper_control.can.contract import ContractError
from damper_control.can.ecu import EcuLink

ROOT = Path(__file__).resolve().parents[2]
MAP = ROOT / 'config' / 'can' / 'damper_fd_secoc.yaml'
PLAIN = ROOT / 'config' / 'can' / 'damper_fd.yaml'
KEY = bytes.fromhex('2b7e151628aed2a6abf7158809cf4f3c')
CORNERS = ['FL', 'FR', 'RL', 'RR']


@pytest.fixture(scope='module')
def contract():
    return can_contract.load(MAP)


def _ends(contract, key=KEY):
    keys = {'Setpoints': key}
    return ControllerLink(contract, CORNERS, keys), EcuLink(contract, CORNERS, keys)


def _command(ctl, k):
    """Return the setpoint frame of sample k (its payload), currents varying with k."""
    cur = 0.3 + 0.001 * (k % 1000) + np.arange(4) * 0.1
    (fid, data, _), = ctl.setpoints(k * 2_000_000, np.full(4, 1000.0), cur, mode=1)
    return fid, data


def _taken(ecu, fid, data):
    ecu.on_frame(fid, data)
    return bool(np.isfinite(ecu.take_setpoint()).any())


def test_the_map_loads_with_four_bytes_more_on_the_setpoints(contract):
    spec = contract.messages['Setpoints']
    assert spec.secoc.data_id == 0x0F0 and spec.secoc.window == 16
    assert spec.length == 24 and spec.wire_length == 32  # 24 + FV 1 + MAC 3 = 28 -> 32
    b, plain = budget.budget(contract, 500), budget.budget(can_contract.load(PLAIN), 500)
    grow = timing.frame_time(contract.bus, 32) - timing.frame_time(contract.bus, 24)
    assert b.load == pytest.approx(plain.load + grow / 0.002, abs=1e-12)
    assert b.command_delay == plain.command_delay == 1
    with pytest.raises(ValueError, match="'Setpoints' is authenticated"):
        ControllerLink(contract, CORNERS)  # no key: no link


def test_secoc_on_a_classic_bus_is_refused(tmp_path):
    text = (ROOT / 'config' / 'can' / 'damper_classic.yaml').read_text().replace(
        'data_id: 0x00f0}}', 'data_id: 0x00f0}, secoc: {data_id: 0x00f0}}', 1)
    (tmp_path / 'm.yaml').write_text(text)
    (tmp_path / 'damper_classic.dbc').write_text(
        (ROOT / 'config' / 'can' / 'damper_classic.dbc').read_text())
    with pytest.raises(ContractError, match='secoc: message .SetpointFL.: SecOC adds 4 '
                       'bytes: CAN FD only'):
        can_contract.load(tmp_path / 'm.yaml')


def test_genuine_setpoints_pass_the_maps_path(contract):
    ctl, ecu = _ends(contract)
    for k in range(600):  # the 8-bit truncated freshness value wraps twice
        fid, data = _command(ctl, k)
        assert len(data) == 32 and _taken(ecu, fid, data)
    assert ecu.counts == {}


def _forge_e2e(contract, pdu, counter):
    """Return a PDU with a right E2E header: Profile 5 is public, anyone can compute it."""
    data = bytearray(pdu)
    contract.messages['Setpoints'].profile.protect(data, counter)
    return bytes(data)


def test_1000_spoofed_frames_none_accepted(contract):
    rng = np.random.default_rng(3)
    ctl, ecu = _ends(contract)
    for k in range(10):
        assert _taken(ecu, *_command(ctl, k))
    fid, genuine = _command(ctl, 10)  # the next genuine frame, held back
    attacker = secoc.Sender(bytes(16), 0x0F0, fv=10)  # the right freshness, a wrong key
    accepted = 0
    for i in range(1000):
        kind = i % 4
        if kind == 0:    # random bytes
            f = rng.bytes(32)
        elif kind == 1:  # the genuine frame with one bit of its PDU flipped
            b = bytearray(genuine)
            b[int(rng.integers(3, 24))] ^= 1 << int(rng.integers(0, 8))
            f = bytes(b)
        elif kind == 2:  # the genuine frame with one bit of FV or MAC flipped
            b = bytearray(genuine)
            b[int(rng.integers(24, 28))] ^= 1 << int(rng.integers(0, 8))
            f = bytes(b)
        else:            # a forged command: E2E right, the next counter, another key's MAC
            pdu = _forge_e2e(contract, bytearray(genuine[:24]), genuine[2])
            pdu = bytearray(pdu)
            pdu[8] ^= 0x40  # another current
            pdu = _forge_e2e(contract, pdu, genuine[2])
            attacker.fv = 10
            f = attacker.protect(pdu).ljust(32, b'\x00')
        accepted += _taken(ecu, fid, f)
    assert accepted == 0
    causes = ecu.counts
    assert set(causes) <= {'mac', 'freshness'} and sum(causes.values()) == 1000
    assert _taken(ecu, fid, genuine)  # the genuine frame still passes


def test_the_same_forgery_passes_e2e_alone():
    # the contrast: on the plain map (E2E only) a forged frame with a right header is taken
    plain = can_contract.load(PLAIN)
    ctl, ecu = ControllerLink(plain, CORNERS), EcuLink(plain, CORNERS)
    fid, data = _command(ctl, 0)
    assert _taken(ecu, fid, data)
    forged = bytearray(data)
    forged[8] ^= 0x40
    assert _taken(ecu, fid, _forge_e2e(plain, forged, data[2] + 1))


def test_1000_replayed_frames_none_accepted(contract):
    rng = np.random.default_rng(4)
    ctl, ecu = _ends(contract)
    sent = []
    for k in range(300):
        fid, data = _command(ctl, k)
        assert _taken(ecu, fid, data)
        sent.append(data)
    accepted = 0
    for i in range(1000):
        old = sent[int(rng.integers(0, len(sent)))]
        accepted += _taken(ecu, fid, old)
        if i % 100 == 99:  # genuine traffic goes on between the replays
            fid, data = _command(ctl, 300 + i // 100)
            assert _taken(ecu, fid, data)
            sent.append(data)
    assert accepted == 0
    assert set(ecu.counts) <= {'mac', 'freshness'} and sum(ecu.counts.values()) == 1000
