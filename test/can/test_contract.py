"""The DBC and signal map: the shipped contract, a foreign DBC, and every bad input."""

from pathlib import Path

import pytest
import yaml

from damper_control.can import contract
from damper_control.can.bridge import ControllerLink
from damper_control.can.contract import ContractError

CONFIG = Path(__file__).resolve().parents[2] / 'config' / 'can'
FD_MAP = CONFIG / 'damper_fd.yaml'
CLASSIC_MAP = CONFIG / 'damper_classic.yaml'
FORD_MAP = CONFIG / 'examples' / 'ford_suspension_data.yaml'


def test_shipped_maps_load():
    fd = contract.load(FD_MAP)
    assert fd.bus.fd and fd.rate == 500 and list(fd.corners) == ['FL', 'FR', 'RL', 'RR']
    assert {m.profile.name for m in fd.messages.values()} == {'P05'}
    classic = contract.load(CLASSIC_MAP)
    assert not classic.bus.fd and {m.profile.name for m in classic.messages.values()} == {
        'P11'}
    # every message of the package's own DBCs is protected and in the map
    for c in (fd, classic):
        assert {m.name for m in c.db.messages} == set(c.messages)


def test_ford_suspension_data_needs_only_a_map():
    c = contract.load(FORD_MAP)
    link = ControllerLink(c, ['FL', 'FR', 'RL', 'RR'])
    msg = c.db.get_message_by_name('Suspension_Data')
    raw = {s.name: 0 for s in msg.signals}
    raw.update(SuspFrnt_L_Actl=256, SuspFrntRight_L_Actl=511, SuspRear_L_Actl=0,
               SuspRearRight_L_Actl=510)
    s = link.on_frame(570, msg.encode(raw, scaling=False, strict=False), 7_000_000)
    # raw 256: 256 * 0.782779 - 200 mm; raw 511 ("Faulty") is that corner's fault
    assert s.position[0] == pytest.approx((256 * 0.782779 - 200) * 1e-3)
    assert s.causes == [None, 'invalid', None, None]
    assert s.position[2] == pytest.approx(-0.2) and s.position[3] == pytest.approx(
        (510 * 0.782779 - 200) * 1e-3)
    assert s.stamp_ns == 7_000_000  # no stamp signal: the receive time
    assert s.velocity is None


def _copy(tmp_path, map_path=FD_MAP, edit=None, dbc_edit=None):
    """Copy a map and its DBC to tmp_path, apply edits; return the new map's path."""
    doc = yaml.safe_load(Path(map_path).read_text())
    dbc = Path(map_path).parent / doc['dbc']
    text = dbc.read_text()
    if dbc_edit:
        text = dbc_edit(text)
    (tmp_path / dbc.name).write_text(text)
    doc['dbc'] = dbc.name
    if edit:
        edit(doc)
    out = tmp_path / 'map.yaml'
    out.write_text(yaml.safe_dump(doc))
    return out


def _error(path):
    with pytest.raises(ContractError) as info:
        contract.load(path)
    text = str(info.value)
    assert '\n' not in text
    return text


def test_dbc_that_does_not_parse(tmp_path):
    p = _copy(tmp_path, dbc_edit=lambda t: t.replace('BO_ 256 Sensors: 32 ECU',
                                                     'BO_ 256 Sensors 32 ECU'))
    text = _error(p)
    assert 'damper_fd.dbc' in text and 'cannot parse' in text


def test_overlapping_signals(tmp_path):
    # Height_FR moved onto Height_FL's bits
    p = _copy(tmp_path, dbc_edit=lambda t: t.replace(' SG_ Height_FR : 80|16',
                                                     ' SG_ Height_FR : 72|16'))
    text = _error(p)
    assert 'damper_fd.dbc' in text and 'Height_F' in text and 'overlap' in text.lower()


def test_missing_dbc(tmp_path):
    p = _copy(tmp_path, edit=lambda d: d.update(dbc='nowhere.dbc'))
    assert 'nowhere.dbc' in _error(p)


def test_map_names_an_absent_message_or_signal(tmp_path):
    p = _copy(tmp_path, edit=lambda d: d['messages'].update(Nothing={'period': 'sample'}))
    text = _error(p)
    assert "messages.Nothing: message 'Nothing' is not in" in text

    def bad_signal(d):
        d['corners']['FR']['position']['signal'] = 'Sensors.Height_XX'
    text = _error(_copy(tmp_path, edit=bad_signal))
    assert "corners.FR.position: signal 'Height_XX' is not in message 'Sensors'" in text


def test_scale_that_cannot_hold_the_range(tmp_path):
    def wide(d):
        d['corners']['FL']['position']['range'] = [-0.5, 3.5]
    text = _error(_copy(tmp_path, edit=wide))
    assert 'corners.FL.position' in text and 'Sensors.Height_FL' in text and 'range' in text
    # the Ford heights hold +-0.2 m: a map asking for +-0.3 m is refused

    def ford_wide(d):
        d['corners']['FL']['position']['range'] = [-0.3, 0.3]
    ford = tmp_path / 'ford'
    ford.mkdir()
    text = _error(_copy(ford, FORD_MAP, edit=ford_wide))
    assert 'SuspFrnt_L_Actl' in text and '9 bits' in text


def test_signal_over_the_e2e_header(tmp_path):
    def header(d):
        d['messages']['Sensors']['e2e']['offset'] = 1  # header now over byte 3 (faults)
    text = _error(_copy(tmp_path, edit=header))
    assert 'overlaps the P05 header' in text


def test_schedule_over_the_load_limit(tmp_path):
    text = _error(_copy(tmp_path, edit=lambda d: d.update(rate=1000)))
    assert 'rate' in text and '1000 Hz' in text and 'over the limit of 50 %' in text
    assert 'highest rate within it: 792 Hz' in text
    # the same schedule passes with a higher limit
    contract.load(_copy(tmp_path, edit=lambda d: d.update(rate=1000, load_limit=0.7)))


def test_fd_message_on_a_classic_bus(tmp_path):
    def classic(d):
        d['bus'].pop('data_bitrate')
    assert 'is a CAN FD frame, the bus is classic' in _error(_copy(tmp_path, edit=classic))


def test_unknown_profile_and_keys(tmp_path):
    def prof(d):
        d['messages']['Sensors']['e2e']['profile'] = 'XOR8'
    assert 'messages.Sensors.e2e' in _error(_copy(tmp_path, edit=prof))
    assert 'unknown keys' in _error(_copy(tmp_path, edit=lambda d: d.update(colour=1)))


def test_inputs_are_not_touched(tmp_path):
    p = _copy(tmp_path, edit=lambda d: d.update(rate=1000))
    before = {f.name: f.read_bytes() for f in tmp_path.iterdir()}
    _error(p)
    assert {f.name: f.read_bytes() for f in tmp_path.iterdir()} == before


def test_corner_not_in_the_map():
    with pytest.raises(ValueError, match="corner 'XX' is not in the map"):
        ControllerLink(contract.load(FD_MAP), ['XX'])
