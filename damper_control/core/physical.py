"""The physical ranges of the plant parameters: impossible values refused, implausible flagged.

Two tiers per parameter, in SI units (the parameter files' units):

- *possible* (:attr:`Range.lo`, :attr:`Range.hi`): outside it the value is not physics
  (a negative mass, a delay of hours on a damper bus, a 64-bit ADC): always refused;
- *plausible* (:attr:`Range.p_lo`, :attr:`Range.p_hi`): what passenger cars, trucks and
  off-highway machines have (a quarter car's sprung mass of 50 kg to 30 t). Outside it a
  value is refused unless the run says ``--allow-implausible`` (then it is one warning
  line): a typo of three zeros is caught, a study of an odd vehicle is still possible.

:data:`RANGES` is the one table; :func:`check` applies it to a parameter mapping
(``section.name -> value``) and :func:`markdown_table` writes it for docs/models.md (a test
keeps the two equal). Bounds are inclusive unless :attr:`Range.open_lo` says the lower one
is not (a mass must be > 0).
"""

from dataclasses import dataclass
import math


class ImplausibleWarning(UserWarning):
    """A plant value outside what vehicles have, accepted by an explicit override."""


@dataclass(frozen=True)
class Range:
    """One parameter's two tiers: possible [lo, hi] and plausible [p_lo, p_hi], its unit."""

    unit: str
    lo: float
    hi: float
    p_lo: float
    p_hi: float
    open_lo: bool = False
    note: str = ''

    def possible(self, x):
        """Return whether ``x`` can be physics at all."""
        return (x > self.lo if self.open_lo else x >= self.lo) and x <= self.hi

    def plausible(self, x):
        """Return whether ``x`` lies within what vehicles have."""
        return self.p_lo <= x <= self.p_hi


_INF = math.inf
_MASS = 'kg'
# Shared kinds, then the table. Where a field exists on both models it has one entry.
_DELAY = Range('s', 0.0, 10.0, 0.0, 0.1, note='a first-order lag; 0: none')
_NOISE_V = Range('m/s', 0.0, 10.0, 0.0, 0.5, note='RMS, white')
_NOISE_X = Range('m', 0.0, 1.0, 0.0, 0.01, note='RMS, white')
_C = Range('N s/m', 0.0, 1.0e6, 50.0, 2.0e5, note='damper setting (c_min < c_max)')
_GEOM = Range('m', -50.0, 50.0, -15.0, 15.0, note='from the chassis centroid')
_HALF = Range('m', 0.0, 10.0, 0.1, 2.5, open_lo=True, note='half spacing')

RANGES = {
    'quarter_car.sprung_mass': Range(_MASS, 0.0, 1.0e6, 50.0, 30000.0, True),
    'quarter_car.unsprung_mass': Range(_MASS, 0.0, 1.0e5, 5.0, 5000.0, True),
    'quarter_car.spring_stiffness': Range('N/m', 0.0, 1.0e9, 5.0e3, 5.0e6, True),
    'quarter_car.tyre_stiffness': Range('N/m', 0.0, 1.0e10, 5.0e4, 2.0e7, True),
    'quarter_car.c_min': _C,
    'quarter_car.c_max': _C,
    'quarter_car.actuator_time_constant': _DELAY,
    'quarter_car.velocity_noise_std': _NOISE_V,
    'quarter_car.position_noise_std': _NOISE_X,
    'truck.m_w': Range(_MASS, 0.0, 1.0e5, 20.0, 5000.0, True, 'axle share per wheel'),
    'truck.k_w': Range('N/m', 0.0, 1.0e10, 1.0e5, 2.0e7, True),
    'truck.m_f': Range(_MASS, 0.0, 1.0e7, 500.0, 200000.0, True, 'chassis'),
    'truck.I_fxx': Range('kg m^2', 0.0, 1.0e9, 100.0, 1.0e6, True),
    'truck.I_fyy': Range('kg m^2', 0.0, 1.0e10, 1.0e3, 1.0e7, True),
    'truck.k_s': Range('N/m', 0.0, 1.0e9, 1.0e4, 5.0e6, True),
    'truck.c_s': Range('N s/m', 0.0, 1.0e7, 0.0, 2.0e5, note='passive chassis damper'),
    'truck.m_c': Range(_MASS, 0.0, 1.0e6, 100.0, 10000.0, True, 'cabin'),
    'truck.I_cxx': Range('kg m^2', 0.0, 1.0e8, 50.0, 5.0e4, True),
    'truck.I_cyy': Range('kg m^2', 0.0, 1.0e8, 50.0, 5.0e4, True),
    'truck.k_c': Range('N/m', 0.0, 1.0e9, 1.0e3, 1.0e6, True),
    'truck.c_min': _C,
    'truck.c_max': _C,
    'truck.x_axle_1': _GEOM,
    'truck.x_axle_2': _GEOM,
    'truck.x_axle_3': _GEOM,
    'truck.y_wheel': _HALF,
    'truck.x_cab': _GEOM,
    'truck.x_mount': _HALF,
    'truck.y_mount': _HALF,
    'truck.actuator_time_constant': _DELAY,
    'truck.velocity_noise_std': _NOISE_V,
    'truck.position_noise_std': _NOISE_X,
    'road.n0': Range('cycles/m', 0.0, 10.0, 0.1, 0.1, True, 'ISO 8608: 0.1'),
    'road.n00': Range('cycles/m', 0.0, 10.0, 0.005, 0.05, True, 'lower cut-off of eq. 4'),
    'damper.valve_time_constant': _DELAY,
    'damper.command_delay': Range('samples', 0, 10000, 0, 50,
                                  note='bus and compute; at 1 kHz: 10 s possible, 50 ms '
                                  'plausible'),
    'damper.slew_limit': Range('A/s', 0.0, _INF, 1.0, _INF, True, 'inf: none'),
    'sensors.adc_bits': Range('bits', 0, 32, 0, 24, note='0: ideal (no ADC)'),
    'sensors.adc_lo': Range('m', -10.0, 10.0, -0.5, 0.5),
    'sensors.adc_hi': Range('m', -10.0, 10.0, -0.5, 0.5),
    'sensors.position_noise_std': _NOISE_X,
    'sensors.position_bias': Range('m', -1.0, 1.0, -0.05, 0.05),
    'sensors.sample_period': Range('samples', 1, 10000, 1, 100),
    'sensors.accel_noise_std': Range('m/s^2', 0.0, 1000.0, 0.0, 5.0, note='RMS, white'),
    'sensors.accel_bias': Range('m/s^2', -1000.0, 1000.0, -2.0, 2.0),
    'dt': Range('s', 0.0, 1.0, 1.0e-5, 0.01, True, 'simulation and sensor step'),
}

OVERRIDE = '--allow-implausible'


def _fmt(x):
    return 'inf' if x == _INF else '-inf' if x == -_INF else f'{x:g}'


def check(values, allow_implausible=False, where=''):
    """Check ``{section.name: value}`` against :data:`RANGES`: ``-> [warning text]``.

    Names not in the table and non-numbers are skipped (the models check types). Raises
    ValueError for an impossible value, and for an implausible one unless
    ``allow_implausible`` (then its text is returned, one line each).
    """
    warn = []
    prefix = f'{where}: ' if where else ''
    for key, value in values.items():
        rng = RANGES.get(key)
        if rng is None or isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        if math.isnan(value) or not rng.possible(value):
            low = '(' if rng.open_lo else '['
            raise ValueError(f'{prefix}{key} = {_fmt(value)} {rng.unit}: impossible (outside '
                             f'{low}{_fmt(rng.lo)}, {_fmt(rng.hi)}])')
        if not rng.plausible(value):
            text = (f'{prefix}{key} = {_fmt(value)} {rng.unit}: implausible, outside '
                    f'[{_fmt(rng.p_lo)}, {_fmt(rng.p_hi)}] (what cars, trucks and off-highway '
                    'machines have)')
            if not allow_implausible:
                raise ValueError(f'{text}; {OVERRIDE} runs it anyway')
            warn.append(text)
    return warn


def markdown_table():
    """Return the table of :data:`RANGES` in Markdown (docs/models.md holds it)."""
    lines = ['| parameter | unit | possible | plausible | note |', '|---|---|---|---|---|']
    for key, r in RANGES.items():
        low = '(' if r.open_lo else '['
        lines.append(f'| `{key}` | {r.unit} | {low}{_fmt(r.lo)}, {_fmt(r.hi)}] | '
                     f'[{_fmt(r.p_lo)}, {_fmt(r.p_hi)}] | {r.note} |')
    return '\n'.join(lines)


if __name__ == '__main__':  # python -m damper_control.core.physical > the docs' table
    print(markdown_table())
