"""The bus budget of the shipped schedules: load, response times, delay, the highest rate.

:func:`budget` analyses a contract's schedule at a sample rate on a bus (its own or another
one, e.g. the classic layout on J1939 at 250 kbit/s with 29-bit identifiers);
:func:`markdown_table` renders the table of docs/can.md (a test keeps the two equal).

The command delay: a sample leaves the ECU at its instant; the controller has its frame
after the sensor frames' worst-case response time, answers after ``compute`` and its
setpoint frames reach the ECU after their response time. The ECU applies a setpoint at its
next cycle, so the plant's ``command_delay`` is ``ceil(latency / period)`` samples.
"""

import dataclasses
import math
import os

from damper_control.can import contract as _contract, timing

RATES = (100, 200, 500, 1000)
COMPUTE_S = 200e-6   # the controller's answer time budgeted (bench_controller: ~0.1 ms)


@dataclasses.dataclass(frozen=True)
class Budget:
    """One schedule at one rate: load, worst response times (s), latency, delay (samples)."""

    bus: str
    rate: float
    load: float
    r_sensor: float
    r_setpoint: float
    latency: float
    command_delay: float
    schedulable: bool


def _on(contract, bus):
    return contract if bus is None else dataclasses.replace(contract, bus=bus)


def budget(contract, rate, bus=None, compute=COMPUTE_S):
    """Return the :class:`Budget` of ``contract``'s schedule at ``rate`` Hz (on ``bus``)."""
    c = _on(contract, bus)
    frames = c.frames(rate)
    res = {r.name: r for r in timing.response_times(c.bus, frames)}
    # the frames on the control path: those with ride heights, those with a command
    rx = {f['position'].message for f in c.corners.values()}
    tx = {f[k].message for f in c.corners.values() for k in ('current', 'coefficient')
          if k in f}
    r_sensor = max(res[n].R for n in rx)
    r_setpoint = max(res[n].R for n in tx)
    latency = r_sensor + compute + r_setpoint
    period = 1.0 / rate
    ok = all(r.schedulable for r in res.values())
    delay = math.ceil(latency / period - 1e-9) if math.isfinite(latency) else math.inf
    return Budget(c.bus.name, rate, timing.bus_load(c.bus, frames), r_sensor, r_setpoint,
                  latency, delay, ok)


def max_rate(contract, bus=None, load_limit=0.5):
    """Return the highest rate (Hz) of the schedule within ``load_limit`` on ``bus``."""
    c = _on(contract, bus)
    return timing.max_rate(c.bus, c.frames, load_limit)


def _ms(x):
    return f'{1e3 * x:.3f}' if math.isfinite(x) else 'inf'


def markdown_table(rows):
    """Return the markdown table of ``rows``: ``[(layout, contract, bus or None)]``."""
    out = ['| layout and bus | rate (Hz) | load (%) | R sensor (ms) | R setpoint (ms) | '
           'latency (ms) | command_delay (samples) | deadlines met |',
           '|---|---:|---:|---:|---:|---:|---:|---|']
    limits = []
    for label, contract, bus in rows:
        for rate in RATES:
            b = budget(contract, rate, bus)
            delay = b.command_delay if math.isfinite(b.command_delay) else 'inf'
            out.append(f'| {label} | {rate} | {100 * b.load:.1f} | {_ms(b.r_sensor)} | '
                       f'{_ms(b.r_setpoint)} | {_ms(b.latency)} | {delay} | '
                       f'{"yes" if b.schedulable else "no"} |')
        limits.append(f'| {label} | {max_rate(contract, bus)} |')
    out += ['', '| layout and bus | highest rate within 50 % load (Hz) |', '|---|---:|']
    return '\n'.join(out + limits) + '\n'


def shipped_rows(config_dir):
    """Return the rows of docs/can.md: FD, classic, the classic layout on J1939, the truck's."""
    fd = _contract.load(os.path.join(config_dir, 'can', 'damper_fd.yaml'), rate=100)
    classic = _contract.load(os.path.join(config_dir, 'can', 'damper_classic.yaml'), rate=100)
    truck = _contract.load(os.path.join(config_dir, 'can', 'damper_j1939.yaml'), rate=100)
    j1939 = timing.Bus('J1939 250k', 250e3, extended=True)
    return [('CAN FD 500k/2M, damper_fd (3 frames/sample)', fd, None),
            ('classic 500k, damper_classic (11 frames/sample)', classic, None),
            ('J1939 250k 29-bit, the classic layout', classic, j1939),
            ('J1939 250k 29-bit, damper_j1939 (truck cab, 5 frames/sample)', truck, None)]


@dataclasses.dataclass(frozen=True)
class SplitBudget:
    """The production split's schedule: load with and without a curve transfer, R (s).

    ``load``: every message on its period, a curve segment every period (a transfer
    running all the time: the worst case); ``load_idle``: without curve segments;
    ``response``: ``{message: worst-case response time}``; ``segment_period``: s.
    """

    bus: str
    load: float
    load_idle: float
    response: dict
    segment_period: float

    def transfer_time(self, n_segments):
        """Return the worst-case time (s) from an offer until a curve's last segment is in."""
        return (n_segments - 1) * self.segment_period + self.response['segment']


def split_budget(contract):
    """Return the :class:`SplitBudget` of a split map (one with ``curve_segment``)."""
    if contract.curve_segment is None:
        raise ValueError(f'{contract.path}: not a split map (no curve_segment)')
    frames = contract.frames()
    idle = [f for f in frames if f.name != contract.curve_segment]
    res = {r.name: r.R for r in timing.response_times(contract.bus, frames)}
    res['segment'] = res[contract.curve_segment]
    seg = next(f for f in frames if f.name == contract.curve_segment)
    return SplitBudget(contract.bus.name, timing.bus_load(contract.bus, frames),
                       timing.bus_load(contract.bus, idle), res, seg.period)


def split_markdown(contract, n_segments):
    """Return docs/can.md's table of the split's schedule (a curve of ``n_segments``)."""
    b = split_budget(contract)
    rows = ['| message | ID | bytes | period (ms) | frame (us) | R (ms) |',
            '|---|---|---:|---:|---:|---:|']
    C = {r.name: r.C for r in contract.timing()}
    for name, spec in contract.messages.items():
        period = contract.period if math.isnan(spec.period) else spec.period
        rows.append(f'| {name} | 0x{spec.frame_id:03X} | {spec.length} | {1e3 * period:g} | '
                    f'{1e6 * C[name]:.1f} | {_ms(b.response[name])} |')
    rows += ['', f'Bus load {100 * b.load:.1f} % while a curve travels (a segment every '
             f'period), {100 * b.load_idle:.1f} % otherwise;',
             f'a curve of {n_segments} segments is in {_ms(b.transfer_time(n_segments))} ms '
             'after its offer.']
    return '\n'.join(rows) + '\n'
