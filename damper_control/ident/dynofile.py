"""Dyno files: CSV channels with named columns and units, read and checked.

A dyno file is CSV (``,``, ``;`` or tab) with one header line of column names, optionally
preceded by ``#`` comment lines. The channels (roles) and their default column names and
units, all changeable (:class:`ColumnSpec`, from options or a small YAML file)::

    time              s      (s, ms)
    displacement      m      (m, mm)      or velocity m/s (m/s, mm/s)
    force             N      (N, kN)
    current_command   A      (A, mA)
    current_measured  A      (A, mA)      optional
    temperature       degC   (degC)       optional

Every check names the file and the column or row (file lines count from 1, the header
included): a missing column, an unknown role or unit, a value that is not a number, a run
of NaN, a time that does not increase, a magnitude that does not fit the declared unit
(kN declared as N), a displacement channel that is noise.
"""

from dataclasses import dataclass, field
import os

import numpy as np
import yaml

UNITS = {
    'time': {'s': 1.0, 'ms': 1e-3},
    'displacement': {'m': 1.0, 'mm': 1e-3},
    'velocity': {'m/s': 1.0, 'mm/s': 1e-3},
    'force': {'N': 1.0, 'kN': 1e3},
    'current_command': {'A': 1.0, 'mA': 1e-3},
    'current_measured': {'A': 1.0, 'mA': 1e-3},
    'temperature': {'degC': 1.0},
}
DEFAULT_UNITS = {k: next(iter(v)) for k, v in UNITS.items()}
OPTIONAL = ('current_measured', 'temperature')

# Plausible ranges in SI of what a damper on a dyno gives: outside, the unit is wrong.
PLAUSIBLE = {
    'force': (5.0, 1e5, 'peak |force|', 'N'),
    'displacement': (5e-4, 1.0, 'stroke (peak to peak)', 'm'),
    'velocity': (1e-3, 20.0, 'peak |velocity|', 'm/s'),
    'current_command': (0.01, 20.0, 'peak current', 'A'),
    'current_measured': (0.01, 20.0, 'peak current', 'A'),
    'time': (1e-5, 0.1, 'median sample interval', 's'),
}


class DynoFileError(ValueError):
    """A dyno file or its column specification is unusable; the message names where."""


@dataclass(frozen=True)
class ColumnSpec:
    """Column names and units per role; ``names`` / ``units`` override the defaults.

    ``names``: {role: column name}; a role absent uses its own name as the column's.
    ``units``: {role: unit}. ``motion``: 'displacement' or 'velocity' (which channel the
    stroke comes from).
    """

    names: dict = field(default_factory=dict)
    units: dict = field(default_factory=dict)
    motion: str = 'displacement'

    def __post_init__(self):
        for key, table in (('names', self.names), ('units', self.units)):
            unknown = sorted(set(table) - set(UNITS))
            if unknown:
                raise DynoFileError(f'columns: unknown {key[:-1]} roles {unknown} (known: '
                                    f'{sorted(UNITS)})')
        for role, unit in self.units.items():
            if unit not in UNITS[role]:
                raise DynoFileError(f'columns: unit of {role}: {unit!r} is not one of '
                                    f'{list(UNITS[role])}')
        if self.motion not in ('displacement', 'velocity'):
            raise DynoFileError(f'columns: motion: expected displacement or velocity, got '
                                f'{self.motion!r}')

    def column(self, role):
        """Return the column name of a role."""
        return self.names.get(role, role)

    def unit(self, role):
        """Return the unit of a role."""
        return self.units.get(role, DEFAULT_UNITS[role])


def spec_from_yaml(path):
    """Read a column specification file: ``columns: {role: {name: ..., unit: ...}}``.

    Optional ``motion: displacement | velocity``. ``-> ColumnSpec``.
    """
    try:
        with open(path, encoding='utf-8') as fh:
            doc = yaml.safe_load(fh)
    except yaml.YAMLError as exc:
        raise DynoFileError(f'{path}: not valid YAML: {exc}') from None
    if not isinstance(doc, dict) or not isinstance(doc.get('columns'), dict):
        raise DynoFileError(f'{path}: expected a mapping columns: {{role: {{name, unit}}}}')
    unknown = sorted(set(doc) - {'columns', 'motion'})
    if unknown:
        raise DynoFileError(f'{path}: unknown keys {unknown} (known: columns, motion)')
    names, units = {}, {}
    for role, entry in doc['columns'].items():
        if not isinstance(entry, dict) or not set(entry) <= {'name', 'unit'}:
            raise DynoFileError(f'{path}: columns.{role}: expected {{name: ..., unit: ...}}, '
                                f'got {entry!r}')
        if 'name' in entry:
            names[role] = str(entry['name'])
        if 'unit' in entry:
            units[role] = str(entry['unit'])
    try:
        return ColumnSpec(names, units, doc.get('motion', 'displacement'))
    except DynoFileError as exc:
        raise DynoFileError(f'{path}: {exc}') from None


@dataclass(frozen=True)
class DynoData:
    """The channels of one file in SI units, ``(n,)`` each; absent optional ones None.

    ``first_line``: the file line of sample 0 (to name rows in messages); ``source``: path.
    """

    source: str
    time: np.ndarray
    displacement: object
    velocity: object
    force: np.ndarray
    current_command: np.ndarray
    current_measured: object
    temperature: object
    first_line: int

    def line(self, index):
        """Return the 1-based line in the file of a sample index."""
        return self.first_line + int(index)


def _runs(mask):
    """Return ``[(start, stop)]`` of the runs of True in mask (stop exclusive)."""
    d = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1)))


def _delimiter(header):
    for d in (',', ';', '\t'):
        if d in header:
            return d
    return ','


def _bad_row(path, lines, first_line, delim, cols, names):
    """Find the first value that is not a number; returns the message."""
    for k, ln in enumerate(lines):
        parts = ln.rstrip('\r\n').split(delim)
        for c, name in zip(cols, names):
            if c >= len(parts):
                return f'{path}: row {first_line + k}: {len(parts)} fields, column {name!r} ' \
                       'is missing'
            try:
                float(parts[c])
            except ValueError:
                return f'{path}: row {first_line + k} column {name!r}: {parts[c]!r} is not ' \
                       'a number'
    return f'{path}: unreadable numbers'


def read_dyno_file(path, spec=None):
    """Read and check one dyno CSV file: ``-> DynoData`` (SI units).

    DynoFileError with the file and the column or row on any problem (module docstring).
    """
    spec = spec or ColumnSpec()
    path = os.fspath(path)
    with open(path, encoding='utf-8', newline='') as fh:
        text = fh.read().splitlines()
    k = 0
    while k < len(text) and (not text[k].strip() or text[k].lstrip().startswith('#')):
        k += 1
    if k == len(text):
        raise DynoFileError(f'{path}: no header line (column names) found')
    header = text[k]
    delim = _delimiter(header)
    columns = [c.strip() for c in header.split(delim)]
    first_line = k + 2
    body = [ln for ln in text[k + 1:]]
    while body and not body[-1].strip():
        body.pop()
    motion = spec.motion
    roles = ['time', motion, 'force', 'current_command'] + list(OPTIONAL)
    wanted = {}
    for role in roles:
        name = spec.column(role)
        if name in columns:
            wanted[role] = columns.index(name)
        elif role not in OPTIONAL or role in spec.names:
            raise DynoFileError(f'{path}: column {name!r} ({role}) not in the header '
                                f'{columns}')
    if len(body) < 10:
        raise DynoFileError(f'{path}: {len(body)} data rows, need at least 10')
    cols = list(wanted.values())
    try:
        data = np.loadtxt(body, delimiter=delim, usecols=cols, ndmin=2, dtype=np.float64)
    except ValueError:
        raise DynoFileError(_bad_row(path, body, first_line, delim, cols,
                                     [columns[c] for c in cols])) from None
    ch = {}
    for j, role in enumerate(wanted):
        col = data[:, j]
        name = columns[wanted[role]]
        bad = ~np.isfinite(col)
        if bad.any():
            a, b = _runs(bad)[0]
            raise DynoFileError(f'{path}: column {name!r}: not finite (NaN) at rows '
                                f'{first_line + a}-{first_line + b - 1} ({b - a} values)')
        ch[role] = col * UNITS[role][spec.unit(role)]
    t = ch['time']
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.flatnonzero(dt <= 0)[0]) + 1
        raise DynoFileError(f'{path}: column {spec.column("time")!r}: time does not increase '
                            f'at row {first_line + i} ({t[i - 1]:g} then {t[i]:g} s)')
    for role, (lo, hi, what, unit) in PLAUSIBLE.items():
        if role not in ch:
            continue
        col = ch[role]
        value = {'force': lambda c: np.max(np.abs(c)), 'velocity': lambda c: np.max(np.abs(c)),
                 'displacement': lambda c: np.ptp(c), 'time': lambda c: np.median(np.diff(c)),
                 }.get(role, lambda c: np.max(np.abs(c)))(col)
        if role.startswith('current') and value == 0.0:
            continue  # a file of 0 A tests (de-energized) is fine
        if not lo <= value <= hi:
            raise DynoFileError(
                f'{path}: column {spec.column(role)!r} ({role}, declared '
                f'{spec.unit(role)}): {what} {value:.4g} {unit} is implausible for a damper '
                f'on a dyno (expected {lo:g}..{hi:g} {unit}): is the unit right?')
    if motion == 'displacement':
        x = ch['displacement']
        # White-noise level from the second difference (a smooth stroke has almost none).
        noise = np.std(np.diff(x, 2)) / np.sqrt(6.0)
        if np.ptp(x) < 50.0 * noise:
            raise DynoFileError(
                f'{path}: column {spec.column("displacement")!r}: the displacement looks like '
                f'noise (stroke {np.ptp(x) * 1e3:.3g} mm, sample-to-sample noise '
                f'{noise * 1e3:.3g} mm)')
    return DynoData(source=path, time=t, displacement=ch.get('displacement'),
                    velocity=ch.get('velocity'), force=ch['force'],
                    current_command=ch['current_command'],
                    current_measured=ch.get('current_measured'),
                    temperature=ch.get('temperature'), first_line=first_line)


def data_from_record(rec, source=None):
    """Return a virtual dyno's record (:class:`sim_plant.dyno.DynoRecord`) as DynoData.

    The displacement channel, as in the file the dyno writes (the true velocity is not
    passed on); ``source`` names it in messages (default ``<role>.csv``).
    """
    return DynoData(source=source or f'{rec.role}.csv', time=rec.time,
                    displacement=rec.displacement, velocity=None, force=rec.force,
                    current_command=rec.current_command,
                    current_measured=rec.current_measured, temperature=rec.temperature,
                    first_line=2)
