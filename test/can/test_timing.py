"""CAN timing against published and hand-computed figures, and against a bus simulation."""

import heapq
import math

import numpy as np
import pytest

from damper_control.can import timing
from damper_control.can.timing import Bus, Frame, frame_bits, frame_time, response_times


@pytest.mark.parametrize('s', range(9))
def test_classic_frame_bits_match_davis_closed_form(s):
    # Davis et al. 2007, below eq. 1: C = (55 + 10 s) tau (11-bit), (80 + 10 s) tau (29-bit)
    assert frame_bits(s)[0] == 55 + 10 * s
    assert frame_bits(s, extended=True)[0] == 80 + 10 * s
    assert frame_bits(s)[1] == 0


def test_classic_eight_bytes_as_the_issue_states():
    # 111 bits without stuffing, 135 worst case, 222-270 us at 500 kbit/s
    assert frame_bits(8, stuffing=False) == (111, 0)
    assert frame_bits(8) == (135, 0)
    bus = timing.CLASSIC_500K
    assert frame_time(bus, 8, stuffing=False) == pytest.approx(222e-6)
    assert frame_time(bus, 8) == pytest.approx(270e-6)
    # one frame per millisecond is 27 % of the bus
    assert timing.bus_load(bus, [Frame('x', 1, 8, 1e-3)]) == pytest.approx(0.27)


def test_fd_frame_bits_counted_field_by_field():
    # 8 bytes, 11-bit ID, no stuffing. Nominal: SOF 1, ID 11, RRS, IDE, FDF, res, BRS (17)
    # + ACK 1, ACK delimiter 1, EOF 7, IFS 3 (12) = 29. Data: ESI 1, DLC 4, 64 data, stuff
    # count 4, CRC-17, 6 fixed stuff bits, CRC delimiter 1 = 97.
    assert frame_bits(8, fd=True, stuffing=False) == (29, 97)
    # 64 bytes: CRC-21 with 7 fixed stuff bits: 5 + 512 + 4 + 21 + 7 + 1 = 550
    assert frame_bits(64, fd=True, stuffing=False) == (29, 550)
    # 16 bytes is the last CRC-17 length, 20 the first CRC-21
    assert frame_bits(16, fd=True, stuffing=False)[1] == 5 + 128 + 4 + 17 + 6 + 1
    assert frame_bits(20, fd=True, stuffing=False)[1] == 5 + 160 + 4 + 21 + 7 + 1
    # worst-case dynamic stuffing over SOF..data: 8 bytes -> L = 17 + 5 + 64 = 86,
    # floor(85 / 4) = 21 stuff bits, floor(16 / 4) = 4 of them counted at the nominal rate
    assert frame_bits(8, fd=True) == (33, 97 + 17)
    # 29-bit: 36 arbitration bits (SRR and the 18-bit extension added)
    assert frame_bits(8, fd=True, extended=True, stuffing=False) == (48, 97)
    assert frame_bits(8, fd=True, extended=True) == (48 + 8, 97 + (105 // 4 - 8))


def test_fd_lengths_round_up_and_bad_lengths_refused():
    assert timing.fd_length(9) == 12 and timing.fd_length(33) == 48
    assert frame_bits(9, fd=True) == frame_bits(12, fd=True)
    with pytest.raises(ValueError, match='at most 64'):
        frame_bits(65, fd=True)
    with pytest.raises(ValueError, match='at most 8'):
        frame_bits(9)
    with pytest.raises(ValueError, match='non-negative'):
        frame_bits(-1)


def test_fd_time_at_500k_2m():
    # 8 bytes worst case: 33 bits at 2 us + 114 bits at 0.5 us = 123 us
    assert frame_time(timing.FD_500K_2M, 8) == pytest.approx(123e-6)
    # the same frame without a faster data phase is slower than a classic one
    slow = Bus('fd 500/500', 500e3, 500e3)
    assert frame_time(slow, 8) > frame_time(timing.CLASSIC_500K, 8)


def test_davis_example_three_messages():
    # Davis et al. 2007, section 3: A, B, C with C = 1 ms, T = 2.5, 3.5, 3.5 ms. The original
    # analysis gave R_C = 3 ms; the second instance of C in the busy period has 3.5 ms.
    tau = 1.0 / 125e3
    bus = Bus('x', 125e3)
    C = frame_time(bus, 8)
    # scale the periods so that C is 1 time unit exactly
    frames = [Frame('A', 1, 8, 2.5 * C), Frame('B', 2, 8, 3.5 * C), Frame('C', 3, 8, 3.5 * C)]
    r = response_times(bus, frames)
    assert [x.name for x in r] == ['A', 'B', 'C']
    assert r[2].R == pytest.approx(3.5 * C)
    assert r[0].R == pytest.approx(2 * C)   # blocked by one lower frame, then sent
    assert r[1].R == pytest.approx(3 * C)
    assert tau < C


def test_three_equal_frames_by_hand():
    # three 270 us frames every 1 ms at 500 k: highest B = 270, R = 540; middle 810; lowest
    # B = 0, w = 540, R = 810
    bus = timing.CLASSIC_500K
    frames = [Frame(n, i, 8, 1e-3) for i, n in enumerate('abc')]
    R = [x.R for x in response_times(bus, frames)]
    assert R == pytest.approx([540e-6, 810e-6, 810e-6])


def test_overload_is_unschedulable_and_ids_must_differ():
    bus = timing.CLASSIC_500K
    frames = [Frame(str(i), i, 8, 250e-6) for i in range(2)]
    assert all(math.isinf(x.R) and not x.schedulable for x in response_times(bus, frames))
    with pytest.raises(ValueError, match='distinct'):
        response_times(bus, [Frame('a', 1, 8, 1e-3), Frame('b', 1, 8, 1e-3)])


def _simulate(bus, frames, horizon):
    """Return each frame's worst simulated response: an event simulation, not the analysis.

    Non-preemptive fixed-priority bus; every frame released at 0 and then periodically; for
    frame m the longest lower-priority frame starts at 0 (the critical instant), lower
    frames are otherwise ignored (they only delay m while m is not queued).
    """
    order = sorted(frames, key=lambda f: f.can_id)
    C = [frame_time(bus, f.n_bytes) for f in order]
    worst = []
    for m in range(len(order)):
        releases = sorted((j * order[k].period, k) for k in range(m + 1)
                          for j in range(int(horizon / order[k].period) + 1))
        t = max(C[m + 1:], default=0.0)
        i, queue, w = 0, [], 0.0
        while i < len(releases) or queue:
            while i < len(releases) and releases[i][0] <= t:
                heapq.heappush(queue, (releases[i][1], releases[i][0]))
                i += 1
            if not queue:
                t = releases[i][0]
                continue
            k, rel = heapq.heappop(queue)  # arbitration: the lowest identifier wins
            t += C[k]
            if k == m:
                w = max(w, t - rel)
        worst.append(w)
    return worst


def test_analysis_bounds_a_simulated_bus():
    rng = np.random.default_rng(5)
    bus = timing.FD_500K_2M
    for _ in range(20):
        n = int(rng.integers(2, 6))
        periods = rng.choice([1e-3, 2e-3, 2.5e-3, 5e-3, 10e-3], size=n)
        sizes = rng.choice([8, 16, 24, 32, 64], size=n)
        frames = [Frame(str(i), i, int(sizes[i]), float(periods[i])) for i in range(n)]
        if timing.bus_load(bus, frames) > 0.9:
            continue
        R = [x.R for x in response_times(bus, frames)]
        sim = _simulate(bus, frames, horizon=20e-3)
        for r, s in zip(R, sim):
            assert s <= r + 1e-12
            assert s > 0


def test_max_rate_under_the_load_limit():
    bus = timing.CLASSIC_500K

    def one_frame(rate):
        return [Frame('x', 1, 8, 1.0 / rate)]
    # 270 us per frame: 50 % allows 1851 Hz (0.4998), not 1852
    assert timing.max_rate(bus, one_frame) == 1851
    assert timing.max_rate(bus, lambda r: [Frame('x', 1, 8, 1.0 / r),
                                           Frame('y', 2, 8, 1.0 / r)]) == 925
