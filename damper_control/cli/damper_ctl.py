"""damper_ctl: operate a running controller_node without ros2cli.

    damper_ctl status                      # stages, law or set and cell, road, faults
    damper_ctl lifecycle get               # ros2 lifecycle get /controller_node
    damper_ctl lifecycle set deactivate    # ros2 lifecycle set /controller_node deactivate
    damper_ctl reset                       # ros2 service call .../reset_failsafe ...
    damper_ctl param get failsafe_c mode   # ros2 param get /controller_node failsafe_c
    damper_ctl param set mode skyhook      # ros2 param set /controller_node mode skyhook
    damper_ctl param list

``--node /ns/controller_node`` picks another controller, ``--timeout S`` bounds every call
(default 5 s). The calls go to the node's real services (its lifecycle, parameter and
``~/reset_failsafe`` services; ``status`` reads its next ``/diagnostics``), on this shell's
``ROS_DOMAIN_ID``. Values of ``param set`` are read as YAML, as ``ros2 param set`` reads
them (``1500``, ``true``, ``[0.1, 0.2]``, ``skyhook``); an integer is sent as a double where
the parameter holds one. Exit codes: 0 done, 1 the node refused or did not answer, 2 usage.
"""

import argparse
import json
import sys

import yaml

from damper_control.cli import errors

PROG = 'damper_ctl'
LEVELS = {0: 'OK', 1: 'WARN', 2: 'ERROR', 3: 'STALE'}


def build_parser():
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter,
                                epilog='\n'.join(__doc__.splitlines()[2:10]))
    p.add_argument('--node', default='/controller_node',
                   help='the controller (default /controller_node)')
    p.add_argument('--timeout', type=float, default=5.0, help='seconds per call (default 5)')
    sub = p.add_subparsers(dest='command', required=True)
    st = sub.add_parser('status', help="each damper's stage, the law or set, road, faults")
    st.add_argument('--json', action='store_true', help='the raw diagnostics as JSON')
    lc = sub.add_parser('lifecycle', help='get or set the lifecycle state')
    lc_sub = lc.add_subparsers(dest='action', required=True)
    lc_sub.add_parser('get')
    lc_set = lc_sub.add_parser('set')
    lc_set.add_argument('transition', choices=['configure', 'activate', 'deactivate',
                                               'cleanup', 'shutdown'])
    sub.add_parser('reset', help='reset a latched fail-safe (~/reset_failsafe)')
    pa = sub.add_parser('param', help='get, set or list parameters')
    pa_sub = pa.add_subparsers(dest='action', required=True)
    pa_get = pa_sub.add_parser('get')
    pa_get.add_argument('names', nargs='+')
    pa_set = pa_sub.add_parser('set')
    pa_set.add_argument('name')
    pa_set.add_argument('value', help='YAML: 1500, true, [0.1, 0.2], skyhook')
    pa_sub.add_parser('list')
    return errors.add_debug_option(p)


def format_status(target, lifecycle, statuses):
    """Text of a controller's status: ``statuses`` as :meth:`ControllerClient.diagnostics`.

    ``[(name, level, message, {key: value})]``: the node's own status first (named
    ``damper control``), then one per damper (``damper <name>``).
    """
    own = next((s for s in statuses if s[0] == 'damper control'), None)
    v = own[3] if own else {}
    head = f', {LEVELS.get(own[1], own[1])}: {own[2]}' if own else ''
    lines = [f'{target}: {lifecycle}{head}']
    mode = v.get('mode')
    if mode:
        if v.get('curve_set'):
            lines.append(f'  mode {mode}, curve set {v["curve_set"]}, cell '
                         f'{v.get("road_cell", "?")}')
        else:
            placeholder = ' (PLACEHOLDER curve)' if v.get('curve_placeholder') == 'true' else ''
            lines.append(f'  mode {mode}, law {v.get("law", "?")}{placeholder}')
    if 'road_class' in v:
        lines.append(f'  road class {v["road_class"]}, Gq {v.get("road_gq")} m^3, '
                     f'{v.get("road_switches")} class changes, fallback '
                     f'{v.get("road_fallback")}')
    if v.get('failsafe') == 'true':
        lines.append(f'  FAILSAFE: {v.get("failsafe_reason")} (dampers '
                     f'{v.get("failsafe_dampers") or "all"}, failsafe_c '
                     f'{v.get("failsafe_c")} N s/m)')
    if 'samples_handled' in v:
        lines.append(f'  samples handled {v["samples_handled"]}, rejected '
                     f'{v.get("samples_rejected")}; failsafe entries '
                     f'{v.get("failsafe_entries")}, latches {v.get("latches")}')
    faults = [(k[len('fault.'):], n) for k, n in v.items()
              if k.startswith('fault.') and n not in ('0', '')]
    lines.append('  faults: ' + (', '.join(f'{k} {n}' for k, n in faults) or 'none')
                 + (f' (last: {v["last_fault"]})' if v.get('last_fault') else ''))
    for name, _, message, kv in statuses:
        if name.startswith('damper ') and name != 'damper control':
            lines.append(f'  {name}: {message}; failsafe entries '
                         f'{kv.get("failsafe_entries", "?")}, failsafe samples '
                         f'{kv.get("failsafe_samples", "?")}, substituted '
                         f'{kv.get("substituted", "?")}')
    return '\n'.join(lines)


def parse_value(text):
    """Read a ``param set`` value as YAML, as ros2 param set does; text stays text."""
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    return text if value is None or isinstance(value, dict) else value


def main(argv=None):
    """Console entry point; returns the exit code (0 done, 1 refused or no answer, 2 usage)."""
    from damper_control.ros.ctl import ControllerUnreachable
    return errors.run_tool(PROG, _main, argv, known=(ControllerUnreachable,))


def _main(argv):
    args = build_parser().parse_args(argv)
    if not args.timeout > 0:
        raise errors.UsageError(f'--timeout {args.timeout}: expected seconds > 0')
    from damper_control.ros.ctl import ControllerClient
    with ControllerClient(args.node, args.timeout) as ctl:
        return _command(args, ctl)


def _command(args, ctl):
    out = sys.stdout
    if args.command == 'status':
        state = ctl.get_state()
        statuses = ctl.diagnostics()
        if args.json:
            out.write(json.dumps({'node': ctl.target, 'lifecycle_state': state, 'statuses': [
                {'name': n, 'level': LEVELS.get(lv, lv), 'message': m, 'values': kv}
                for n, lv, m, kv in statuses]}, indent=2, sort_keys=True) + '\n')
        else:
            out.write(format_status(ctl.target, state, statuses) + '\n')
        return 0
    if args.command == 'lifecycle':
        if args.action == 'get':
            out.write(ctl.get_state() + '\n')
            return 0
        ok, state = ctl.change_state(args.transition)
        out.write(f'{"Transitioning successful" if ok else "Transition refused"}: '
                  f'{args.transition}; now {state}\n')
        return 0 if ok else 1
    if args.command == 'reset':
        ok, message = ctl.reset_failsafe()
        out.write(f'reset_failsafe: {"done" if ok else "refused"}: {message}\n')
        return 0 if ok else 1
    if args.action == 'list':
        out.write('\n'.join(ctl.list_parameters()) + '\n')
        return 0
    if args.action == 'get':
        values = ctl.get_parameters(args.names)
        missing = [n for n, v in values.items() if v is None]
        for name, value in values.items():
            if value is not None:
                out.write(f'{name}: {_show(value)}\n')
        if missing:
            sys.stderr.write(f'{PROG}: {ctl.target} has no parameter {", ".join(missing)}\n')
        return 1 if missing else 0
    ok, reason = ctl.set_parameter(args.name, parse_value(args.value))
    if ok:
        out.write(f'Set parameter successful: {args.name} = {args.value}\n')
        return 0
    sys.stderr.write(f'{PROG}: setting {args.name} refused: {reason}\n')
    return 1


def _show(value):
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_show(x) for x in value) + ']'
    return repr(value) if isinstance(value, str) and value == '' else str(value)


if __name__ == '__main__':
    sys.exit(main())
