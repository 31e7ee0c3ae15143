"""The bus port: bounded retries, bus-off and its recovery, never fatal (a faulty bus)."""

import itertools

import can
import pytest

from damper_control.can.port import BusError, BusPort, FaultyBus, open_bus

_CH = itertools.count()


class _Clock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t


@pytest.fixture
def pair():
    ch = f'test_port_{next(_CH)}'
    tx, rx = can.Bus(interface='virtual', channel=ch), can.Bus(interface='virtual', channel=ch)
    yield FaultyBus(tx), rx
    tx.shutdown()
    rx.shutdown()


def _msg(i):
    return can.Message(arbitration_id=0x100, data=bytes([i % 256] * 8), is_extended_id=False)


def _received(rx):
    out = []
    while (m := rx.recv(timeout=0)) is not None:
        out.append(m.data[0])
    return out


def test_a_full_queue_is_retried_with_a_bound(pair):
    bus, rx = pair
    port = BusPort(bus, retries=2)
    bus.queue_full(2)  # two failures: the second retry goes through
    assert port.send(_msg(1)) is True
    assert port.counts['retried'] == 2 and port.counts['sent'] == 1
    bus.queue_full(5)  # more than the bound: dropped, counted, no exception
    assert port.send(_msg(2)) is False
    assert port.counts['dropped'] == 1 and 'transmit buffer full' in port.last_error
    assert port.send(_msg(3)) is True
    assert _received(rx) == [1, 3] and port.state == 'active'


def test_bus_off_and_recovery(pair):
    bus, rx = pair
    clock = _Clock()
    port = BusPort(bus, retries=1, bus_off_after=3, recovery_period=0.1, clock=clock)
    bus.bus_off(1000)
    for i in range(3):
        assert port.send(_msg(i)) is False
    assert port.state == 'bus_off'
    sends = bus._off
    # in bus-off: no attempt until the recovery period passed
    for i in range(20):
        assert port.send(_msg(i)) is False
    assert bus._off == sends
    clock.t = 0.15
    assert port.send(_msg(9)) is False  # one probe per period, still off
    assert bus._off == sends - 1 and bus.flushed == 1
    bus.bus_off(0)  # the bus is back
    clock.t = 0.2
    assert port.send(_msg(10)) is False  # within the period since the last probe
    clock.t = 0.3
    assert port.send(_msg(11)) is True and port.state == 'active'
    assert port.counts['recovered'] == 1
    assert _received(rx) == [11]
    assert port.diagnostics()['bus.state'] == 'active'


def test_error_passive_is_reported_frames_still_go(pair):
    bus, rx = pair
    port = BusPort(bus)
    bus.state = can.BusState.PASSIVE
    assert port.send(_msg(1)) and port.state == 'error_passive'
    bus.state = can.BusState.ACTIVE
    assert port.send(_msg(2)) and port.state == 'active'
    assert _received(rx) == [1, 2]


def test_dropped_and_corrupted_frames(pair):
    bus, rx = pair
    port = BusPort(bus)
    bus.drop(1)
    bus.corrupt(1, byte=3)
    for i in range(3):
        port.send(_msg(i))
    got = []
    while (m := rx.recv(timeout=0)) is not None:
        got.append(bytes(m.data))
    assert got == [bytes([1, 1, 1, 0, 1, 1, 1, 1]), bytes([2] * 8)]


def test_open_bus_refuses_in_one_line():
    with pytest.raises(BusError, match="interface 'nosuch': not a python-can interface"):
        open_bus('nosuch', 'x')
    with pytest.raises(BusError, match="interface 'socketcan', channel 'vcan_absent_9'"):
        open_bus('socketcan', 'vcan_absent_9')
    bus = open_bus('virtual', 'test_port_open', fd=True, bitrate=500000, data_bitrate=2000000)
    bus.shutdown()


def _bus_pair(kind):
    if kind == 'virtual':
        ch = f'test_port_{next(_CH)}'
        return (open_bus('virtual', ch, fd=True, receive_own_messages=False),
                open_bus('virtual', ch, fd=True))
    try:
        return (open_bus('socketcan', 'vcan0', fd=True), open_bus('socketcan', 'vcan0', fd=True))
    except BusError as exc:
        pytest.skip(f'no vcan0 here (SocketCAN vcan needs the kernel module): {exc}')


@pytest.mark.parametrize('kind', ['virtual', 'socketcan'])
def test_the_fd_link_over_a_bus(kind):
    """ECU frames to samples and setpoints back, through a real python-can bus."""
    from pathlib import Path

    import numpy as np

    from damper_control.can import contract
    from damper_control.can.bridge import ControllerLink
    from damper_control.can.ecu import EcuLink
    c = contract.load(Path(__file__).resolve().parents[2] / 'config' / 'can' / 'damper_fd.yaml')
    corners = list(c.corners)
    ctl, ecu = ControllerLink(c, corners), EcuLink(c, corners)
    a, b = _bus_pair(kind)
    try:
        pa, pb = BusPort(a), BusPort(b)
        pos = -0.1 + np.array([1, 2, 3, 4]) * (0.2 / 4096)
        for k in range(5):
            for fid, data, fd in ecu.sensor_frames(k * 2_000_000, pos):
                assert pa.send(can.Message(arbitration_id=fid, data=data, is_fd=fd,
                                           bitrate_switch=fd, is_extended_id=False))
            got = [ctl.on_frame(m.arbitration_id, m.data, k * 2_000_000) for m in
                   _wait(pb, 1)]
            s = [g for g in got if g is not None][-1]
            assert s.stamp_ns == k * 2_000_000 and np.array_equal(s.position, pos)
    finally:
        a.shutdown()
        b.shutdown()


def _wait(port, n, tries=200):
    import time
    out = []
    for _ in range(tries):  # bounded: a real interface may deliver a little later
        out += port.recv_all()
        if len(out) >= n:
            return out
        time.sleep(0.005)
    return out
