"""Sensor faults injected into a run: what the controller is sent instead of the truth.

A fault is ``KIND[:DAMPER]@START+DURATION`` (seconds of simulation time), e.g.
``dropout@10+0.1`` or ``nan:qc@20+0.5``:

- ``dropout``: no ride_height sample at all (every damper) from START for DURATION;
- ``nan``: the damper's position and velocity are NaN;
- ``stuck``: the damper's values stay those of its last sample before START;
- ``range``: the damper's velocity reads :data:`OUT_OF_RANGE_MPS` (beyond the guard's
  ``max_velocity``), its position ``OUT_OF_RANGE_M`` (beyond ``max_deflection``);
- ``body``: no body_motion message (the body sensor lost; only the body modes use it).

Without ``:DAMPER`` a corner fault hits every damper. :func:`parse_fault` reads one,
:class:`FaultPlan` applies a tuple of them per sample, in place, with no allocation.
"""

from dataclasses import dataclass
import math
import re

import numpy as np

KINDS = ('dropout', 'nan', 'stuck', 'range', 'body')
CORNER_KINDS = ('nan', 'stuck', 'range')
OUT_OF_RANGE_MPS = 10.0  # m/s, twice the default max_velocity (config/controller.yaml)
OUT_OF_RANGE_M = 1.0     # m, twice the default max_deflection
_FORM = re.compile(r'^(?P<kind>[a-z]+)(?::(?P<damper>[A-Za-z0-9_]+))?@(?P<start>[^+]+)'
                   r'\+(?P<duration>.+)$')


class FaultError(ValueError):
    """A fault that cannot be parsed or does not fit the run: the message says why."""


@dataclass(frozen=True)
class Fault:
    """One injected fault: ``kind`` (:data:`KINDS`), ``damper`` ('' = all), SI seconds."""

    kind: str
    damper: str = ''
    start_s: float = 0.0
    duration_s: float = 0.0

    def __post_init__(self):
        if self.kind not in KINDS:
            raise FaultError(f'{self.kind!r}: expected one of {", ".join(KINDS)}')
        if self.damper and self.kind not in CORNER_KINDS:
            raise FaultError(f'{self.kind}: hits the whole sensor, no :DAMPER')
        for name in ('start_s', 'duration_s'):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                    or v < 0 or (name == 'duration_s' and v == 0):
                raise FaultError(f'{self.text()}: {name} expected a finite number of seconds '
                                 f'{">" if name == "duration_s" else ">="} 0, got {v!r}')

    def text(self):
        """Return the fault in its command-line form (``nan:qc@20+0.5``)."""
        where = f':{self.damper}' if self.damper else ''
        return f'{self.kind}{where}@{self.start_s:g}+{self.duration_s:g}'

    def active(self, t):
        """Whether the fault acts on the sample at ``t`` (s): ``start <= t < start + dur``."""
        return self.start_s <= t < self.start_s + self.duration_s


def parse_fault(text):
    """Read ``KIND[:DAMPER]@START+DURATION``: ``-> Fault`` (FaultError naming the problem)."""
    m = _FORM.match(str(text).strip())
    if not m:
        raise FaultError(f'{text!r}: expected KIND[:DAMPER]@START+DURATION (s), e.g. '
                         'dropout@10+0.1 or nan:fl@20+0.5')
    try:
        start, duration = float(m['start']), float(m['duration'])
    except ValueError:
        raise FaultError(f'{text!r}: START and DURATION are seconds') from None
    return Fault(m['kind'], m['damper'] or '', start, duration)


class FaultPlan:
    """The faults of a run applied per sample to the controller's inputs.

    ``faults``: a tuple of :class:`Fault`; ``dampers``: the run's damper names (a corner
    fault naming another is a FaultError); ``duration_s``: the run's length (a fault that
    starts after it is a FaultError: it would do nothing).
    """

    def __init__(self, faults, dampers, duration_s=None):
        self.faults = tuple(faults)
        self.dampers = tuple(dampers)
        for f in self.faults:
            if f.damper and f.damper not in self.dampers:
                raise FaultError(f'{f.text()}: no damper {f.damper!r} (the run has '
                                 f'{", ".join(self.dampers)})')
            if duration_s is not None and f.start_s >= duration_s:
                raise FaultError(f'{f.text()}: starts after the run ({duration_s:g} s)')
        m = len(self.dampers)
        self._cols = [np.arange(m) if not f.damper else np.array([self.dampers.index(f.damper)])
                      for f in self.faults]
        self._held_p = np.zeros(m)
        self._held_v = np.zeros(m)
        self._last_p = np.zeros(m)  # the previous sample's values, as sent
        self._last_v = np.zeros(m)
        self._was = [False] * len(self.faults)

    def ride(self, t, position, velocity):
        """Apply the corner faults at ``t`` to ``position``, ``velocity`` ``(m,)`` in place.

        Returns False when the sample is not sent (a dropout), True otherwise. ``velocity``
        may be None (a position-only sensor).
        """
        sent = True
        for j, f in enumerate(self.faults):
            on = f.active(t)
            cols = self._cols[j]
            if f.kind == 'stuck':
                if on and not self._was[j]:  # hold the values the sensor froze at
                    self._held_p[cols] = self._last_p[cols]
                    if velocity is not None:
                        self._held_v[cols] = self._last_v[cols]
                if on:
                    position[cols] = self._held_p[cols]
                    if velocity is not None:
                        velocity[cols] = self._held_v[cols]
            elif on and f.kind == 'nan':
                position[cols] = math.nan
                if velocity is not None:
                    velocity[cols] = math.nan
            elif on and f.kind == 'range':
                position[cols] = OUT_OF_RANGE_M
                if velocity is not None:
                    velocity[cols] = OUT_OF_RANGE_MPS
            elif on and f.kind == 'dropout':
                sent = False
            self._was[j] = on
        self._last_p[:] = position
        if velocity is not None:
            self._last_v[:] = velocity
        return sent

    def body_sent(self, t):
        """Whether the body_motion message at ``t`` is sent (no ``body`` fault acting)."""
        return not any(f.kind == 'body' and f.active(t) for f in self.faults)
