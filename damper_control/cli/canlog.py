"""canlog: CAN logs and bags, the bus budget, a signal map checked.

Subcommands:

- ``canlog to-bag LOG --map MAP --out BAG``: a CAN log (candump .log, .asc, .blf, .csv,
  .trc, .mf4) to a bag of the package's topics plus the raw frames (``/can/frames``), for
  ``analyze_bag``; a cut log converts up to the cut and the bag says so;
- ``canlog to-log BAG --out LOG [--map MAP]``: a bag as a CAN log (format by suffix);
- ``canlog check MAP [--rate HZ]``: load a signal map and its DBC with every check, print
  the schedule's load and worst-case response times;
- ``canlog budget``: the timing table of docs/can.md.

Bad input (a DBC that does not parse, a map naming what the DBC lacks, a schedule over the
load limit, an unknown log format, ...): one line naming the file, exit 1, nothing written.
"""

import argparse
import sys

from damper_control.cli import errors

PROG = 'canlog'


def build_parser():
    """Return the argument parser."""
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest='command', required=True)
    b = sub.add_parser('to-bag', help='a CAN log to a bag')
    b.add_argument('log')
    b.add_argument('--map', required=True, help='the signal map (YAML) of the DBC')
    b.add_argument('--out', required=True, help='the bag directory to write')
    b.add_argument('--dampers', help='damper names, comma-separated, one per map corner '
                   '(default: the corner names)')
    b.add_argument('--overwrite', action='store_true')
    g = sub.add_parser('to-log', help='a bag to a CAN log')
    g.add_argument('bag')
    g.add_argument('--out', required=True, help='the log to write (format by suffix)')
    g.add_argument('--map', help='the signal map, for a bag without /can/frames')
    g.add_argument('--overwrite', action='store_true')
    c = sub.add_parser('check', help='check a signal map and print its schedule')
    c.add_argument('map')
    c.add_argument('--rate', type=float, help="sample rate (Hz), default the map's")
    sub.add_parser('budget', help="print docs/can.md's timing table")
    for s in (b, g, c):
        errors.add_debug_option(s)
    return errors.add_debug_option(p)


def main(argv=None):
    """Console entry point; returns the exit code (0 done, 1 failed, 2 bad arguments)."""
    return errors.run_tool(PROG, _main, argv)


def _main(argv):
    args = build_parser().parse_args([a for a in argv if a != errors.DEBUG_OPTION])
    out = sys.stdout
    if args.command == 'to-bag':
        from damper_control.tools import canlog
        dampers = None if args.dampers is None else [
            d.strip() for d in args.dampers.split(',') if d.strip()]
        s = canlog.log_to_bag(args.log, args.map, args.out, dampers=dampers,
                              overwrite=args.overwrite)
        refused = ', '.join(f'{k} {v}' for k, v in sorted(s['refused'].items())) or 'none'
        out.write(f'{s["path"]}: {s["samples"]} samples, {s["commands"]} commands, '
                  f'{s["frames"]} frames (refused: {refused})\n')
        if s['incomplete']:
            out.write(f'incomplete: {s["incomplete"]}\n')
    elif args.command == 'to-log':
        from damper_control.tools import canlog
        n = canlog.bag_to_log(args.bag, args.out, map_path=args.map, overwrite=args.overwrite)
        out.write(f'{args.out}: {n} frames\n')
    elif args.command == 'check':
        from damper_control.can import contract, timing
        c = contract.load(args.map, rate=args.rate)
        load = timing.bus_load(c.bus, c.frames())
        out.write(f'{c.path}: {len(c.messages)} messages, {len(c.corners)} corners, '
                  f'{c.rate:g} Hz, bus load {100 * load:.1f} % (limit '
                  f'{100 * c.load_limit:.0f} %, highest rate {c.max_rate()} Hz)\n')
        for r in c.timing():
            out.write(f'  {r.name:<20} 0x{r.can_id:03X}  C {1e6 * r.C:7.1f} us  '
                      f'T {1e3 * r.period:8.3f} ms  R {1e6 * r.R:7.1f} us\n')
    else:
        from damper_control.can import budget
        from damper_control.core.paths import config_dir
        out.write(budget.markdown_table(budget.shipped_rows(config_dir())))
    return errors.EXIT_OK


if __name__ == '__main__':
    sys.exit(main())
