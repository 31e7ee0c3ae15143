"""Write an identified damper: the map file (config format) and a plant configuration.

:func:`map_text` gives ``config/dampers/NAME.yaml`` in the format of
:func:`damper_control.core.damper_map.load_map`, its ``current_effect`` (stiffening or
softening, as identified) stated, with ``provenance`` (``measured: true``,
the files and their SHA-256, the temperature, the residuals per current row, the
hysteresis, the velocity range, the gas force and friction, the valve, warnings and a
``quality`` of ``good`` or ``poor``). :func:`plant_text` gives a plant parameter file
(``--plant-config``) that extends a vehicle configuration with the map and the valve. The
text is checked by loading it back before anything is written; files go through
:func:`damper_control.core.fileio.atomic_write_text` (whole or not at all).
"""

import hashlib
import os

import yaml

from damper_control.core.damper_map import DamperMapError, map_from_dict
from damper_control.core.fileio import atomic_write_text
from damper_control.ident.characteristic import IdentificationError


def file_hash(path):
    """Return the SHA-256 (hex) of a file's bytes."""
    h = hashlib.sha256()
    with open(path, 'rb') as fh:
        for block in iter(lambda: fh.read(1 << 20), b''):
            h.update(block)
    return h.hexdigest()


def _num(x, digits=6):
    return float(f'{float(x):.{digits}g}')


def _row(values, decimals=2):
    return '[' + ', '.join(f'{round(float(v), decimals):g}' for v in values) + ']'


def provenance(ident, files):
    """Return the provenance mapping of an identified damper; files: [(role, path)]."""
    valve = {k: (_num(v) if isinstance(v, float) else v) for k, v in ident.valve.items()
             if not isinstance(v, (list, dict))}
    for k, v in ident.valve.items():
        if isinstance(v, list):
            valve[k] = [_num(a) for a in v]
        elif isinstance(v, dict):
            valve[k] = {a: _num(b) for a, b in v.items()}
    gf = ident.gas
    return {
        'measured': True,
        'tool': 'identify_damper',
        'method': 'peak-velocity points per test and direction, F_gas(x) and friction '
                  'removed, monotone fit (lsq_linear on non-negative increments)',
        'files': [{'role': role, 'path': os.fspath(path), 'sha256': file_hash(path)}
                  for role, path in files],
        'temperature': {k: _num(v, 4) for k, v in ident.temperature.items()},
        'velocity_range': {k: [_num(a, 4) for a in v]
                           for k, v in ident.velocity_range.items()},
        'gas_force': {'force0_N': _num(gf.force0, 5), 'length_m': _num(gf.length, 4),
                      'polytropic_index': _num(gf.index, 4), 'rms_N': _num(gf.rms, 3),
                      'x_range_m': [_num(a, 4) for a in gf.x_range]},
        'friction_N': _num(gf.friction, 4),
        'hysteresis': {k: (_num(v, 4) if isinstance(v, float) else v)
                       for k, v in ident.hysteresis.items()},
        'residuals': [{'current_A': _num(r['current'], 4), 'n': r['n'],
                       'rms_N': _num(r['rms_N'], 3), 'rms_percent': _num(r['rms_percent'], 3),
                       'worst_N': _num(r['worst_N'], 3),
                       'worst_percent': _num(r['worst_percent'], 3),
                       'worst_at_m_s': _num(r['worst_at_velocity'], 4)}
                      for r in ident.residuals],
        'residuals_note': 'every stroke against the map: fit error and scatter together',
        'valve': valve,
        'valve_steps': [{'direction': 'up' if st.direction > 0 else 'down',
                         'velocity_m_s': _num(st.velocity, 4),
                         'time_constant_s': _num(st.time_constant, 4),
                         'delay_ms': _num(1e3 * st.delay, 3),
                         'residual_percent': _num(st.residual, 3)} for st in ident.steps],
        'quality': 'poor' if ident.poor else 'good',
        'warnings': list(ident.warnings),
    }


def map_text(ident, files):
    """Return the map file's text; checked by loading it back (DamperMapError inside)."""
    prov = provenance(ident, files)
    lines = [
        f'# Damper map {ident.name}: identified from dyno tests by identify_damper.',
        f'# Holds at {prov["temperature"].get("corrected_to_degC", prov["temperature"].get("mean_degC", "unknown"))} degC; '  # noqa: E501
        f'quality: {prov["quality"]}.' + (' WARNING: a poor fit, see provenance.residuals.'
                                          if ident.poor else ''),
        '# Sign convention: v > 0 extension (rebound), F > 0 resists it.',
        'damper_map:',
        f'  name: {ident.name}',
        '  units: {velocity: m/s, current: A, force: N}',
        f'  current_effect: {ident.current_effect}   # identified from the data: the force '
        f'{"rises" if ident.sign > 0 else "falls"} with the current',
        f'  velocities: {_row(ident.velocities, 4)}',
        f'  currents: {_row(ident.currents, 4)}',
        '  forces:                      # one row per current, N at the velocities above',
    ]
    for cur, row in zip(ident.currents, ident.forces):
        lines.append(f'    - {_row(row)}   # {cur:g} A')
    lines += [f'  deenergized: {_row(ident.deenergized)}   # 0 A, tested apart',
              '  inverse:',
              f'    reference_velocity: {ident.v_ref:g}',
              '  provenance:']
    body = yaml.safe_dump(prov, sort_keys=False, default_flow_style=None, width=95)
    lines += ['    ' + ln for ln in body.splitlines()]
    text = '\n'.join(lines) + '\n'
    try:
        map_from_dict(yaml.safe_load(text)['damper_map'], f'identified map {ident.name}')
    except DamperMapError as exc:  # rounding for the file must keep the map valid
        raise IdentificationError(f'the map as written would be invalid: {exc}') from None
    return text


def plant_text(ident, map_path, base):
    """Return a plant configuration extending ``base`` with the map and the valve."""
    lines = [f'# A vehicle configuration with the damper identified as {ident.name} '
             '(identify_damper).',
             'plant_node:', '  ros__parameters:', f'    base: {base}', '    damper:',
             f'      map: {os.path.abspath(map_path)}']
    if ident.valve:
        lines += [f'      valve_time_constant: {_num(ident.valve["time_constant_s"])}   # s',
                  f'      command_delay: {ident.valve["command_delay_samples"]}   # samples of '
                  f'{ident.valve["plant_dt_s"]:g} s ({ident.valve["delay_ms"]:.3g} ms fitted)']
    return '\n'.join(lines) + '\n'


def write_map(ident, files, path):
    """Write the map file whole (core/fileio); ``-> the text``."""
    text = map_text(ident, files)
    atomic_write_text(path, text)
    return text
