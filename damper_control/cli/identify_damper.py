"""identify_damper: a damper map and its valve from dynamometer files (docs/damper.md).

``identify_damper --characteristic SINE.csv --gas SLOW.csv --steps STEPS.csv --out
config/dampers/NAME.yaml`` reads the peak-velocity tests, the slow strokes and the current
steps, and writes the map (config format, ``measured: true``, provenance) and, with
``--plant-out``, a plant configuration for ``--plant-config``. ``--dyno MAP --dyno-out
DIR`` writes a virtual dyno's files of a known damper instead (for a test campaign's
plan). Exit codes: 0 written (warnings on stderr), 1 bad input (nothing written), 2 usage.
"""

import argparse
import json
import os
import sys

import numpy as np

from damper_control.cli import errors
from damper_control.core.fileio import atomic_write_text
from damper_control.ident import damper_file, dynofile
from damper_control.ident.identify import identify, Options

PROG = 'identify_damper'


def _pairs(items, what):
    out = {}
    for item in items:
        key, sep, value = item.partition('=')
        if not sep or not key or not value:
            raise errors.UsageError(f'--{what} {item!r}: expected ROLE=VALUE')
        out[key] = value
    return out


def build_parser():
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    p.add_argument('--characteristic', nargs='+', metavar='CSV',
                   help='sine tests at constant currents (0 A among them)')
    p.add_argument('--gas', metavar='CSV', help='slow triangular strokes at two speeds')
    p.add_argument('--steps', nargs='+', default=[], metavar='CSV',
                   help='current steps during constant-velocity strokes')
    p.add_argument('--out', metavar='YAML', help='the map file to write')
    p.add_argument('--name', help='the map name (default: the --out file stem)')
    p.add_argument('--columns', metavar='YAML', help='column names and units (docs)')
    p.add_argument('--column', action='append', default=[], metavar='ROLE=NAME')
    p.add_argument('--unit', action='append', default=[], metavar='ROLE=UNIT')
    p.add_argument('--velocity-channel', action='store_true',
                   help='the files carry velocity, not displacement')
    p.add_argument('--current-sign', choices=['auto', 'stiffening', 'softening'],
                   default='auto')
    p.add_argument('--friction', type=float, metavar='N',
                   help='seal friction from a seal test (default: from the slow strokes)')
    p.add_argument('--reference-velocity', type=float, default=0.052, metavar='M_S',
                   help="the inverse's reference velocity (default 0.052 m/s)")
    p.add_argument('--knots', metavar='V,V,...',
                   help='the velocity grid (|v|, m/s; default: dense at 0.01-0.1 m/s)')
    p.add_argument('--poor-fit-percent', type=float, default=3.0, metavar='PCT',
                   help='RMS residual of a row above which the fit is poor (written, '
                   'warned; default 3)')
    p.add_argument('--temperature-coefficient', type=float, default=0.0, metavar='PER_K')
    p.add_argument('--reference-temperature', type=float, metavar='DEGC')
    p.add_argument('--plant-out', metavar='YAML', help='also write a plant configuration')
    p.add_argument('--base', default='quarter_car_vehicle.yaml',
                   help='the vehicle configuration --plant-out extends')
    p.add_argument('--plot', metavar='DIR', help='write PNG figures into DIR (matplotlib)')
    p.add_argument('--json', action='store_true', help='print the provenance as JSON')
    g = p.add_argument_group('virtual dyno')
    g.add_argument('--dyno', metavar='MAP', help='a map file: the true damper to test')
    g.add_argument('--dyno-out', metavar='DIR')
    g.add_argument('--kind', choices=['map', 'softening', 'mr'], default='map')
    g.add_argument('--seed', type=int, default=1)
    return errors.add_debug_option(p)


def _run_dyno(args):
    from damper_control.core.damper_map import load_map
    from sim_plant import dyno
    if not args.dyno_out:
        raise errors.UsageError('--dyno needs --dyno-out DIR')
    damper = dyno.DynoDamper(dyno.Characteristic(load_map(args.dyno), args.kind))
    proto = dyno.Protocol(gas_current=0.0 if args.kind == 'mr' else 0.3)
    recs = dyno.run_campaign(damper, proto, np.random.default_rng(args.seed))
    for role, path in dyno.write_records(recs, args.dyno_out).items():
        print(f'{role}: {path}')
    return errors.EXIT_OK


def _main(argv):
    args = build_parser().parse_args(argv)
    if args.dyno:
        return _run_dyno(args)
    if not args.characteristic or not args.out:
        raise errors.UsageError('need --characteristic CSV... and --out YAML (or --dyno)')
    if args.plant_out and args.plant_out == args.out:
        raise errors.UsageError('--plant-out must differ from --out')
    for opt, path in (('--out', args.out), ('--plant-out', args.plant_out)):
        if path and not os.path.isdir(os.path.dirname(os.path.abspath(path))):
            raise errors.UsageError(f'{opt} {path}: no such directory (checked before any '
                                    'work)')
    spec = dynofile.spec_from_yaml(args.columns) if args.columns else dynofile.ColumnSpec()
    names = dict(spec.names, **_pairs(args.column, 'column'))
    units = dict(spec.units, **_pairs(args.unit, 'unit'))
    spec = dynofile.ColumnSpec(names, units,
                               'velocity' if args.velocity_channel else spec.motion)
    name = args.name or args.out.rsplit('/', 1)[-1].rsplit('.', 1)[0]
    knots = Options.knots
    if args.knots:
        try:
            knots = tuple(sorted(float(k) for k in args.knots.split(',')))
        except ValueError:
            raise errors.UsageError(f'--knots {args.knots!r}: expected numbers, e.g. '
                                    '0.01,0.05,0.1,0.3,1') from None
        if len(knots) < 2 or knots[0] <= 0:
            raise errors.UsageError(f'--knots {args.knots!r}: expected two or more '
                                    'velocities > 0')
    opts = Options(name=name, current_sign=args.current_sign, v_ref=args.reference_velocity,
                   knots=knots, poor_fit_percent=args.poor_fit_percent,
                   temperature_coefficient=args.temperature_coefficient,
                   reference_temperature=args.reference_temperature, friction=args.friction)
    files = [('characteristic', f) for f in args.characteristic]
    files += [('gas', args.gas)] if args.gas else []
    files += [('steps', f) for f in args.steps]
    char = [dynofile.read_dyno_file(f, spec) for f in args.characteristic]
    gas = dynofile.read_dyno_file(args.gas, spec) if args.gas else None
    steps = [dynofile.read_dyno_file(f, spec) for f in args.steps]
    ident = identify(char, gas, steps, opts)
    text = damper_file.map_text(ident, files)
    plant = damper_file.plant_text(ident, args.out, args.base) if args.plant_out else None
    atomic_write_text(args.out, text)
    if plant is not None:
        atomic_write_text(args.plant_out, plant)
    for w in ident.warnings:
        sys.stderr.write(f'{PROG}: warning: {w}\n')
    if args.plot:
        from damper_control.tools import ident_plots as plots
        for path in plots.write_figures(ident, args.plot):
            print(f'figure: {path}')
    if args.json:
        print(json.dumps(damper_file.provenance(ident, files), indent=1))
    else:
        worst = max(ident.residuals, key=lambda r: r['rms_percent'])
        print(f'{args.out}: {ident.currents.size} currents + 0 A, velocities '
              f'{ident.velocity_range["compression"][0]:.3g}..'
              f'{ident.velocity_range["rebound"][1]:.3g} m/s, worst row RMS '
              f'{worst["rms_percent"]:.2f} % at {worst["current"]:g} A')
        if ident.valve:
            print(f'valve: time constant {1e3 * ident.valve["time_constant_s"]:.2f} ms, delay '
                  f'{ident.valve["delay_ms"]:.2f} ms ({ident.valve["n_steps"]} steps)')
        if plant is not None:
            print(f'plant configuration: {args.plant_out}')
    return errors.EXIT_OK


def main(argv=None):
    """Run identify_damper; ``-> exit code``."""
    from damper_control.tools.plots import PlotsUnavailable
    return errors.run_tool(PROG, _main, argv, known=(PlotsUnavailable,))


if __name__ == '__main__':
    sys.exit(main())
