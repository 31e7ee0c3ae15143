"""run_scenario: run one closed-loop scenario, record it as a rosbag2 bag, print its metrics.

``--transport inproc`` simulates in this process; ``--transport ros`` runs plant, controller
and recorder as separate ROS 2 processes over DDS; ``--transport can`` runs a vehicle
configuration over DDS and a CAN bus (controller_node -> can_bridge_node -> bus -> the
damper-ECU simulator, in lockstep: docs/can.md), ``--transport can-inproc`` the same loop
in this process (plant and ECU, python-can's virtual bus, the controller's step); both at
the signal map's rate and with the bus's command delay unless ``--dt`` /
``--set damper.command_delay=`` say otherwise, and with the same bag. With a
production-split map (``--can-map config/can/damper_split.yaml``) the damper ECU runs the
curve itself on its own sensors at the configuration's rate, and the bus carries the curve,
mode and road class: no controller_node, so either transport runs it in this process.
"""

import argparse
import json
import os
import sys
import time

import numpy as np

from damper_control.bag import read_series, topics
from damper_control.cli import errors
from damper_control.cli.places import check_apart, check_out
from damper_control.core import damper_map
from damper_control.core.faults import FaultPlan, parse_fault
from damper_control.core.metrics import comfort_discard_s
from damper_control.ros.transport import PACES
from damper_control.tools import analysis, drive
from damper_control.tools.inproc import prepare_inproc, run_inproc
from sim_plant.models import MODELS
from sim_plant.scenario import (is_scheduled, load_scenario_plant, load_schedule, parse_overrides
                                as parse_plant_overrides, plant_config_model, Scenario,
                                ScenarioError, STRATEGIES, strategy_law)


PROG = 'run_scenario'
# Runs over the vehicle bus: over DDS and CAN (the nodes), or in this process.
CAN_TRANSPORTS = ('can', 'can-inproc')
# Options that only act with another option's value: (option, its dest, needs, holds).
ONLY_WITH = (
    ('--sweep-amplitude', 'sweep_amplitude', '--road sweep', lambda a: a.road == 'sweep'),
    ('--sweep-f-start', 'sweep_f_start', '--road sweep', lambda a: a.road == 'sweep'),
    ('--sweep-f-end', 'sweep_f_end', '--road sweep', lambda a: a.road == 'sweep'),
    ('--road-grade', 'road_grade', '--road iso', lambda a: a.road != 'sweep'),
    ('--pace', 'pace', '--transport ros', lambda a: a.transport == 'ros'),
    ('--can-map', 'can_map', '--transport can', lambda a: a.transport in CAN_TRANSPORTS),
    ('--can-log', 'can_log', '--transport can', lambda a: a.transport in CAN_TRANSPORTS),
    ('--road-grade', 'road_grade', 'no --route', lambda a: a.route is None),
    ('--speed-kmh', 'speed_kmh', 'no --route', lambda a: a.route is None),
    ('--duration', 'duration', 'no --route', lambda a: a.route is None),
    ('--road', 'road', 'no --route', lambda a: a.route is None),
)


def _default(field):
    return f'(default {getattr(Scenario, field)})'


def build_parser():
    # Scenario options default to None: the Scenario's own defaults apply, and an option that
    # was given can be told from one that was not (to refuse what would do nothing).
    p = argparse.ArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    p.add_argument('--model', choices=list(MODELS), help=_default('model')
                   + " or the --plant-config file's")
    p.add_argument('--plant-config', metavar='FILE', help='plant parameter file in place of '
                   'config/<model>.yaml, e.g. config/quarter_car_vehicle.yaml (a real damper '
                   'and sensors)')
    p.add_argument('--strategy', choices=STRATEGIES, help=_default('strategy'))
    p.add_argument('--passive-c', type=float, help='N s/m, for --strategy passive (within '
                   "the damper's [c_min, c_max])")
    p.add_argument('--curve', help='curve parameter file, for --strategy curve (default: the '
                   "model's class D curve)")
    p.add_argument('--lq-file', help='clipped-LQ law file (damper_limit --write-lq-law), for '
                   "--strategy clipped_lq (default: config/controller.yaml's lq_file)")
    p.add_argument('--road', choices=['iso', 'sweep'], help=_default('road'))
    p.add_argument('--road-grade', help=f'ISO 8608 class A..H, for --road iso '
                   f'{_default("road_grade")}')
    p.add_argument('--speed-kmh', type=float, help=_default('speed_kmh'))
    p.add_argument('--duration', type=float, help=f's {_default("duration")}')
    p.add_argument('--route', help='route file (config/routes/*.yaml): segments of road class '
                   'and speed; sets the road, speed and duration')
    p.add_argument('--seed', type=int, help=_default('seed'))
    p.add_argument('--dt', type=float, help='s (default: the model config, 0.001)')
    p.add_argument('--sweep-amplitude', type=float, help=f'm, for --road sweep '
                   f'{_default("sweep_amplitude")}')
    p.add_argument('--sweep-f-start', type=float, help=f'Hz, for --road sweep '
                   f'{_default("sweep_f_start")}')
    p.add_argument('--sweep-f-end', type=float, help=f'Hz, for --road sweep, below 1 / (2 dt) '
                   f'{_default("sweep_f_end")}')
    p.add_argument('--set', action='append', default=[], metavar='SECTION.NAME=VALUE',
                   help='override a plant parameter of config/<model>.yaml, e.g. '
                   'quarter_car.actuator_time_constant=0.01 (repeatable)')
    p.add_argument('--allow-implausible', action='store_true',
                   help='run plant values outside what vehicles have (each is warned; '
                   'docs/models.md lists the ranges); impossible ones are always refused')
    p.add_argument('--transport', default='ros', choices=['inproc', 'ros', *CAN_TRANSPORTS],
                   help='ros: plant, controller and recorder as ROS 2 processes over DDS '
                   '(default); inproc: one process, same step, same bag; can: a vehicle '
                   'configuration, controller_node over DDS to can_bridge_node, a CAN bus '
                   'and the damper-ECU simulator (lockstep); can-inproc: the same loop over '
                   'the bus in one process, same bag (docs/can.md)')
    p.add_argument('--can-map', help='--transport can / can-inproc: the signal map (default '
                   'config/can/damper_fd.yaml; config/can/damper_split.yaml: the '
                   'production split)')
    p.add_argument('--can-log', help='--transport can / can-inproc: also write the bus as a '
                   'CAN log '
                   '(.log, .asc, .blf, .mf4)')
    p.add_argument('--pace', choices=PACES, help='--transport ros only (default lockstep)')
    p.add_argument('--out', required=True, help='bag directory to create')
    p.add_argument('--overwrite', action='store_true', help='replace an existing bag')
    p.add_argument('--json', action='store_true', help='print metrics as JSON')
    p.add_argument('--fault', action='append', default=[], metavar='KIND[:DAMPER]@T+D',
                   help='a sensor fault from T for D seconds (repeatable): dropout (no '
                   'samples), nan, stuck or range (one damper, or all), body (no body '
                   'motion); e.g. dropout@10+0.1, nan:qc@20+0.5 (docs/faults.md)')
    p.add_argument('--record-tyre-load', action='store_true',
                   help='--transport inproc: record the dynamic tyre load per tyre on '
                   f'{topics.TOPIC_TYRE_LOAD} (off by default; the other messages are the same '
                   'either way)')
    p.add_argument('--seeds', metavar='A-B',
                   help='one run per road seed A..B (or a list 1,5,9): bags OUT/seed_<k>, a '
                   'paired set for analyze_bag --compare')
    return errors.add_debug_option(p)


def _parse_seeds(text):
    """``'101-110'`` or ``'1,5,9'`` -> a list of distinct seeds (ValueError naming it)."""
    try:
        if '-' in text.strip('-'):
            lo, hi = (int(x) for x in text.split('-'))
            seeds = list(range(lo, hi + 1))
        else:
            seeds = [int(x) for x in text.split(',')]
    except ValueError:
        seeds = []
    if not seeds or len(set(seeds)) != len(seeds) or min(seeds) < 0 or len(seeds) > 1000:
        raise errors.UsageError(f'--seeds {text!r}: expected A-B (A <= B) or a list of '
                                'distinct seeds >= 0, at most 1000')
    return seeds


def _run_seeds(args, argv):
    """Run ``argv`` once per seed of ``--seeds`` into OUT/seed_<k>; the first failure stops."""
    seeds = _parse_seeds(args.seeds)
    if args.seed is not None:
        raise errors.UsageError('--seed: not with --seeds (each run takes its seed from '
                                '--seeds); it would do nothing here')
    check_apart([('--out', args.out)], scenario_inputs(scenario_from_args(args)))
    rest, skip = [], False
    for a in argv:
        if skip:
            skip = False
        elif a in ('--seeds', '--out', '--seed'):
            skip = True
        elif not a.startswith(('--seeds=', '--out=', '--seed=')):
            rest.append(a)
    if not args.out or (os.path.exists(args.out) and not os.path.isdir(args.out)):
        raise errors.UsageError(f'--out {args.out!r}: with --seeds, a directory for the '
                                'bags seed_<k> (it exists and is not a directory)')
    import copy
    for k in seeds:  # every argument and every seed's place, before the first run
        first = copy.copy(args)
        first.seed, first.seeds, first.out = k, None, os.path.join(args.out, f'seed_{k}')
        if k == seeds[0]:
            prepare(first, parents=True)
        else:
            check_out(first.out, args.overwrite, parents=True)
    os.makedirs(args.out, exist_ok=True)
    for k in seeds:
        code = main(rest + ['--seed', str(k), '--out', os.path.join(args.out, f'seed_{k}')])
        if code:
            return code
    return 0


def parse_overrides(items):
    """Parse ``--set SECTION.NAME=VALUE`` items: ``-> ((name, float), ...)`` (UsageError).

    :func:`sim_plant.scenario.parse_overrides`, the one reader (plant_node's as well).
    """
    try:
        return parse_plant_overrides(items)
    except ScenarioError as exc:
        raise errors.UsageError(str(exc)) from None


SCENARIO_OPTIONS = ('model', 'strategy', 'passive_c', 'curve', 'road', 'road_grade',
                    'speed_kmh', 'duration', 'seed', 'dt', 'sweep_amplitude', 'sweep_f_start',
                    'sweep_f_end', 'route', 'lq_file')


def model_of(args):
    """Return the model of the arguments: --model, else the --plant-config file's."""
    if args.model is not None or not args.plant_config:
        return args.model or Scenario.model
    try:
        return plant_config_model(args.plant_config)
    except (ValueError, OSError) as exc:
        raise errors.UsageError(f'--plant-config: {exc}') from None


def scenario_from_args(args):
    """Return the Scenario of parsed arguments (the options given; its defaults otherwise)."""
    given = {k: getattr(args, k) for k in SCENARIO_OPTIONS if getattr(args, k) is not None}
    if getattr(args, 'fault', None):
        given['faults'] = tuple(args.fault)
    if getattr(args, 'plant_config', None):
        given['model'] = model_of(args)
        given['plant_config'] = args.plant_config
    return Scenario(plant_overrides=parse_overrides(args.set),
                    allow_implausible=getattr(args, 'allow_implausible', False) or None,
                    **given)


def fault_plan(scn):
    """Return the scenario's faults as :class:`~damper_control.core.faults.Fault` objects."""
    return tuple(parse_fault(f) for f in getattr(scn, 'faults', None) or ())


def check_no_effect(args):
    """Refuse an option that would do nothing for the chosen run (UsageError)."""
    for flag, dest, needs, acts in ONLY_WITH:
        if getattr(args, dest) is not None and not acts(args):
            raise errors.UsageError(f'{flag}: only used with {needs}; it would do nothing here')


def scenario_inputs(scn):
    """Return the files a (filled) scenario reads: ``[(option, path)]`` for check_apart."""
    return [('--curve', scn.curve), ('--plant-config', scn.plant_config),
            ('--route', scn.route), ('--lq-file', scn.lq_file)]


def prepare(args, parents=True):
    """Check every argument and build plant and law before any work: ``-> Scenario``.

    A bad option raises UsageError or ScenarioError, a bad curve file CurveError; a curve
    that optimize_curve marked incomplete or infeasible gets a one-line warning.
    """
    scn = scenario_from_args(args)
    check_no_effect(args)
    if args.record_tyre_load and args.transport != 'inproc':
        raise errors.UsageError('--record-tyre-load: only with --transport inproc (the plant '
                                'node does not publish the tyre load)')
    check_out(args.out, args.overwrite, parents=parents)
    if args.transport in CAN_TRANSPORTS and scn.strategy == 'clipped_lq':
        raise errors.UsageError(f'--transport {args.transport}: clipped_lq runs in '
                                'controller_node (--transport ros) or inproc, not over CAN')
    if args.transport in CAN_TRANSPORTS:
        scn = can_scenario(scn, args)
    if args.transport == 'ros' or args.transport == 'can' and not is_split(args):
        check_ros(args.transport)
    plant, filled = load_scenario_plant(scn)
    check_apart([('--out', args.out)], scenario_inputs(filled))
    if scn.faults:
        try:
            FaultPlan(fault_plan(scn), plant.damper_names, filled.duration)
        except ValueError as exc:
            raise errors.UsageError(f'--fault {exc}') from None
    if is_scheduled(filled):
        load_schedule(filled, plant)
        return scn
    desc = strategy_law(filled, plant)[2]
    if desc['mode'] == 'clipped_lq':
        # The controller (node, or its guard inproc) checks the file against
        # config/<model>.yaml as well as the plant: both must be the file's.
        from damper_control.core import lq as core_lq
        try:
            core_lq.check_lq_file(core_lq.load_lq_file(desc['lq_file']), scn.model,
                                  *core_lq.model_values(scn.model))
        except ValueError as exc:
            raise errors.UsageError(f'--strategy clipped_lq: the controller checks its law '
                                    f'file against config/{scn.model}.yaml (its dt and '
                                    f'plant): {exc}') from None
    if (args.seed is not None and scn.road == 'sweep' and not plant.velocity_noise_std
            and not plant.position_noise_std):
        # Not refused: the same command with a noisy sensor (--set) does use it.
        print(f'{PROG}: warning: --seed: a sweep road and a noise-free sensor draw no random '
              'numbers; it does nothing here', file=sys.stderr)
    for key, what in (('curve_complete', 'an interrupted search (complete: false)'),
                      ('curve_feasible', 'misses its constraints (feasible: false)')):
        if desc.get(key) == 'false':
            print(f'{PROG}: warning: --curve {desc["curve_file"]}: {what}', file=sys.stderr)
    return scn


def check_ros(transport):
    """Refuse ``--transport ros`` / ``can`` where ROS 2 (rclpy) is not importable."""
    import importlib.util
    if importlib.util.find_spec('rclpy') is None:
        other = 'can-inproc' if transport == 'can' else 'inproc'
        raise errors.UsageError(f'--transport {transport}: needs ROS 2 Jazzy (rclpy, not '
                                f'importable here: pip install -r requirements.txt); '
                                f'--transport {other} runs the same loop in this process')


def can_map_of(args):
    """Return the signal map of ``--can-map`` (default config/can/damper_fd.yaml)."""
    from damper_control.core.paths import config_path
    return args.can_map or config_path('can', 'damper_fd.yaml')


def is_split(args):
    """Return True for a production-split map (no controller_node: run in this process)."""
    from damper_control.can import contract
    try:
        return _split_map(can_map_of(args))
    except contract.ContractError:
        return False  # can_scenario said why


def can_scenario(scn, args):
    """Return the scenario of ``--transport can``: the map's rate and the bus's delay.

    ``--dt`` absent: the map's sample period; no ``--set damper.command_delay=``: the
    delay of the schedule's analysis (sensor frame + compute + setpoint frame, docs/can.md),
    so that the simulation and the bus agree. A bad map or log suffix is a UsageError, and
    so is a fault (the bus carries the sensors as they are).
    """
    import dataclasses

    from damper_control.can import budget, contract
    from damper_control.tools.canlog import CanLogError, log_suffix
    try:
        if args.can_log:
            log_suffix(args.can_log)
        if contract.load(can_map_of(args)).curve_segment is not None:
            return split_scenario(scn)
        c = contract.load(can_map_of(args), rate=None if scn.dt is None else 1.0 / scn.dt)
    except (contract.ContractError, CanLogError) as exc:
        raise errors.UsageError(str(exc)) from None
    if scn.faults:
        raise errors.UsageError(f'--fault: not with --transport {args.transport} (a fault '
                                'on the bus is a lost frame: docs/can.md); it would do '
                                'nothing here')
    if scn.dt is None:
        scn = dataclasses.replace(scn, dt=1.0 / c.rate)
    if not any(k == 'damper.command_delay' for k, _ in scn.plant_overrides):
        delay = budget.budget(c, 1.0 / scn.dt).command_delay
        scn = dataclasses.replace(scn, plant_overrides=scn.plant_overrides + (
            ('damper.command_delay', float(delay)),))
    return scn


def split_scenario(scn):
    """Return the scenario of a production-split map: as given (the loop stays in the ECU).

    The plant's rate and ``command_delay`` are the configuration's; only a curve (or a
    curve set, scheduled by the package on the scenario's class and speed) runs.
    """
    if scn.strategy != 'curve':
        raise errors.UsageError('--can-map: a production-split map (curve_segment) runs '
                                'a curve: --strategy curve')
    return scn


def run(scn, out, *, transport='inproc', pace='lockstep', overwrite=False, progress=None,
        tyre_load=False, can_map=None, can_log=None):
    """Run a scenario and record it: ``-> (metrics dict, run info dict)``.

    ``tyre_load`` (inproc only): record the opt-in tyre load topic as well; ``can_map``,
    ``can_log`` (can only): the signal map, a CAN log file to write.
    """
    info = {'transport': transport, 'bag': os.path.abspath(out)}
    metrics = None  # else from the series read back from the bag
    # the comfort convention (core.metrics): what analyze_bag and optimize_curve leave out
    discard = comfort_discard_s(scn.model, scn.duration)
    faults = fault_plan(scn)
    if transport == 'inproc':
        from damper_control.tools.run_bag import stamp_step_ns, write_run_bag, write_stream_bag
        if faults or scn.strategy == 'clipped_lq':
            # Sensor faults, or the clipped-LQ law (its Kalman filter is a state): sample
            # by sample through the node's own guard, its /diagnostics in the bag
            # (tools.faulted).
            from damper_control.tools.faulted import run_faulted
            result = run_faulted(scn, faults)
            write_run_bag(out, result, overwrite=overwrite, tyre_load=tyre_load)
            series = read_series(out)
        elif is_scheduled(scn):
            # A road-adaptive drive: the scheduler runs step by step, in one part.
            result, trace = drive.run_scheduled(scn)
            info['road_switches'] = trace.switches
            write_run_bag(out, result, overwrite=overwrite, tyre_load=tyre_load)
            series = read_series(out)
        elif scn.plant_config is not None and not load_scenario_plant(scn)[0].hardware.ideal:
            # A real damper and sensors: sample by sample (run_stepwise), in one part.
            result = run_inproc(scn)
            write_run_bag(out, result, overwrite=overwrite, tyre_load=tyre_load)
            series = read_series(out)
            # What the controller made of the sensors, against the truth (m/s RMS).
            err = result.measured['v_estimate'] - result.result.v_d[0]
            info['v_estimate_rms_error'] = float(np.sqrt(np.mean(err ** 2)))
            rng = damper_map.measured_range(result.plant.hardware.map_file)
            if rng is not None:  # a measured map: how much of the run it only extrapolates
                info['share_beyond_tested_range'] = damper_map.share_beyond(
                    result.result.v_d[0], rng)
        else:
            # Simulated in parts streamed into the bag and scored part by part as the bag
            # holds them (RunMetrics, the bits of series_metrics): the memory stays flat.
            result = prepare_inproc(scn)
            acc = analysis.RunMetrics(1e9 / stamp_step_ns(result.scenario.dt),
                                      result.plant.damper_names, discard,
                                      c_limits=(result.plant.c_min, result.plant.c_max))
            write_stream_bag(out, result, overwrite=overwrite, sink=acc.add,
                             tyre_load=tyre_load)
            metrics = acc.result()
        limits = (result.plant.c_min, result.plant.c_max)
        info['law'] = result.description
    elif transport == 'can-inproc' or transport == 'can' and _split_map(can_map):
        series, limits = _run_can(scn, out, can_map, can_log, overwrite, info)
    else:
        from damper_control.ros.transport import run_can_ros, run_ros, summary_line
        if transport == 'can':
            summary = run_can_ros(scn, out, can_map, can_log=can_log, progress=progress,
                                  overwrite=overwrite)
            info.update({'command_delay': load_scenario_plant(scn)[0].hardware.valve
                         .command_delay, 'can_log': summary['can_log']})
        else:
            summary = run_ros(scn, out, pace=pace, progress=progress, overwrite=overwrite)
        if progress is not None and hasattr(progress, 'done'):
            progress.done()
        recorded = summary.get('recorded', {})
        sent = {topics.TOPIC_RIDE_HEIGHT: summary.get('ride_sent', summary['samples']),
                topics.TOPIC_BODY_ACCEL: summary['samples']}
        if not faults:  # a dropout's samples have no answer, the watchdog's commands no sample
            sent[topics.TOPIC_DAMPING_CMD] = summary['samples']
        if transport == 'can':
            sent[topics.TOPIC_DAMPER_CURRENT] = summary['samples']
        lost = {t: n - recorded.get(t, 0) for t, n in sent.items()}
        if pace == 'lockstep' and any(v > 0 for v in lost.values()):
            raise RuntimeError(f'the recorder lost messages of a lockstep run: {lost} '
                               f'(bag {out})')
        if transport == 'can' and summary['timeouts']:
            raise RuntimeError(f'{summary["timeouts"]} ECU cycles went on without the '
                               'setpoint of their sample (the lockstep wait timed out): '
                               f'not the lockstep run (bag {out})')
        info.update({k: v for k, v in summary.items()
                     if k in ('samples', 'commands', 'timeouts', 'late', 'missed',
                              'overruns', 'wall_time', 'domain_id', 'pace')})
        info['summary'] = summary_line(summary)
        switches = summary.get('controller', {}).get('road_switches')
        if switches is not None:  # a curve set: the controller's scheduler
            info['road_switches'] = int(switches)
        limits = summary.get('c_limits')
        series = read_series(out)
    if metrics is None:
        metrics = analysis.series_metrics(series, discard, c_limits=limits)
    if tyre_load:
        from damper_control.bag import read_joint_topic
        metrics['tyre_load_rms'] = analysis.tyre_load_rms(read_joint_topic(
            out, topics.TOPIC_TYRE_LOAD))
    return metrics, info


def _split_map(path):
    """Return True for a production-split map (it names a curve_segment message)."""
    from damper_control.can import contract
    return contract.load(path).curve_segment is not None


def _run_can(scn, out, can_map, can_log, overwrite, info):
    """Run over CAN (tools/canrun), write the bag (and the log); -> (series, c limits)."""
    import can

    from damper_control.core.fileio import atomic_output
    from damper_control.can import contract
    from damper_control.tools.canrun import run_can, run_split
    from damper_control.tools.run_bag import write_run_bag
    split = contract.load(can_map).curve_segment is not None
    r = run_split(scn, can_map) if split else run_can(scn, can_map)
    write_run_bag(out, r.run, overwrite=overwrite, transport='can_split' if split else 'can')
    if can_log:
        with atomic_output(can_log) as tmp:
            with can.Logger(tmp) as writer:
                for msg in r.frames:
                    writer.on_message_received(msg)
        info['can_log'] = os.path.abspath(can_log)
    info.update({'law': r.run.description, 'frames': len(r.frames),
                 'command_delay': r.run.plant.hardware.valve.command_delay,
                 'can': ({k: str(v) for k, v in r.refused.items()} if split
                         else r.diagnostics)})
    if split:
        info['curve_offers'] = [[t, v] for t, v in r.offers]
    return read_series(out), (r.run.plant.c_min, r.run.plant.c_max)


class ProgressLine:
    """A one-line progress report on stderr for ROS runs: ``progress(k, n)``.

    On a terminal the line is rewritten in place; into a file or a pipe (a log, a test)
    the first report is one line (the run has started) and :meth:`done` writes the last
    state on another: two lines, not one per report.
    """

    def __init__(self, label, stream=None):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.t0 = time.monotonic()
        self.tty = bool(getattr(self.stream, 'isatty', lambda: False)())
        self.last = None

    def __call__(self, k, n):
        first = self.last is None
        self.last = (k, n)
        if self.tty:
            self._write(k, n)
        elif first:
            self._write(k, n)
            self.stream.write('\n')
            self.stream.flush()

    def _write(self, k, n, word=''):
        elapsed = time.monotonic() - self.t0
        rate = k / elapsed if elapsed > 0 else 0.0
        left = (n - k) / rate if rate > 0 else float('nan')
        self.stream.write(('\r' if self.tty else '')
                          + f'{self.label}: {word}{k}/{n} samples ({100.0 * k / max(n, 1):.0f}'
                          f' %), {rate:.0f} samples/s, {left:.0f} s left ')
        self.stream.flush()

    def done(self):
        if not self.tty and self.last is not None:
            self._write(*self.last, word='done, ')
        if self.tty or self.last is not None:
            self.stream.write('\n')
        self.stream.flush()


def main(argv=None):
    """Console entry point; returns the exit code (0 done, 1 failed, 2 bad arguments)."""
    return errors.run_tool(PROG, _main, argv, usage=(ScenarioError,), known=(RuntimeError,))


def _main(argv):
    args = build_parser().parse_args(argv)
    if args.seeds is not None:
        return _run_seeds(args, sys.argv[1:] if argv is None else list(argv))
    scn = prepare(args)
    pace = args.pace or PACES[0]
    progress = ProgressLine(scn.strategy) if args.transport in ('ros', 'can') else None
    result, info = run(scn, args.out, transport=args.transport, pace=pace,
                       overwrite=args.overwrite, progress=progress,
                       tyre_load=args.record_tyre_load,
                       can_map=can_map_of(args) if args.transport in CAN_TRANSPORTS
                       else None,
                       can_log=args.can_log)
    share = info.get('share_beyond_tested_range', 0.0)
    if share > damper_map.BEYOND_RANGE_WARN_SHARE:
        print(f'{PROG}: warning: {100 * share:.1f} % of the samples are beyond the velocities '
              'the damper map was measured at (more than '
              f'{100 * damper_map.BEYOND_RANGE_WARN_SHARE:g} %): there it extrapolates its '
              'last slope', file=sys.stderr)
    if args.json:
        print(json.dumps({'metrics': result, 'run': info}, indent=2, sort_keys=True))
    else:
        if 'summary' in info:
            print(info['summary'])  # the DDS run's counts: timeouts, late, missed, overruns
        print(f'{scn.strategy}: weighted RMS {result["weighted_rms"]:.4f} m/s^2, '
              f'jerk p-p {result["jerk_p2p"]:.1f} m/s^3, {result["samples"]} samples, '
              f'bag {info["bag"]}')
        print(f'({result["comfort"]})')
    return 0


if __name__ == '__main__':
    sys.exit(main())
