"""Run a scenario over DDS: plant, controller and recorder as three separate ROS 2 processes.

:func:`run_ros` is what ``run_scenario --transport ros`` calls. It

1. derives everything from the same :class:`~sim_plant.scenario.Scenario` the inproc
   runner uses (the law and its ``c_ref`` from :func:`sim_plant.scenario.strategy_law` /
   :func:`sim_plant.scenario.reference_for`, the plant's scenario parameters from
   :meth:`Scenario.to_params <sim_plant.scenario.Scenario.to_params>`), writes one ROS
   parameter file per node;
2. starts ``recorder_node``, ``controller_node`` and ``plant_node`` as
   ``sys.executable -m <module>`` (works from the venv and from an install) on a free
   ROS_DOMAIN_ID of their own with ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST;
3. follows the plant's status lines (progress, done, error) until the run ends;
4. stops the controller, then the recorder (which drains and finalizes the bag) with SIGINT,
   bounded waits, then SIGTERM and SIGKILL of the process group; the same clean-up runs on
   every exit path (error, timeout, KeyboardInterrupt), and each child has
   PR_SET_PDEATHSIG = SIGTERM so that not even a killed parent leaves orphans.

QoS: in lockstep every subscription is RELIABLE (KEEP_LAST, depth RUN_DEPTH = 10 000):
best effort lost samples in a lockstep loop (measured in bench/bench_lockstep.py: each loss
costs a full command timeout and breaks the equality with inproc). Realtime runs use the
sensor QoS (best effort) for the controller, as a vehicle would.
"""

import collections
import contextlib
import ctypes
import dataclasses
import json
import os
from pathlib import Path
import queue
import random
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np
import yaml

from damper_control.bag import check_bag_dir
from damper_control.bag.topics import (CAR_TOPICS, CURRENT_TOPIC, RUN_DEPTH, RUN_TOPICS,
                                       TOPIC_DAMPER_CURRENT)
from damper_control.core import laws
from damper_control.core.curves import load_curve, read_node_params
from sim_plant.scenario import (is_scheduled, load_scenario_plant, load_schedule, provenance,
                                reference_for, scenario_json, schedule_description,
                                strategy_law)

PACES = ('lockstep', 'realtime')
# Runs take domains apart from the ones tests and users set (0 and 5..95): a node that
# joined a run's domain by chance once fed the recorder a foreign sample. 232 is the
# highest domain id the default RTPS port mapping allows.
DOMAIN_RANGE = range(100, 233)
_PORT_BASE, _DOMAIN_GAIN, _UNICAST_OFFSET = 7400, 250, 10  # RTPS well-known ports


class RosRunError(RuntimeError):
    """A node failed or the run did not finish; the message names the node and the cause."""


class RosRunTimeout(RosRunError, TimeoutError):
    """The run exceeded run_ros's ``timeout`` (both a RosRunError and a TimeoutError)."""


# ------------------------------------------------------------------------ domain ids

def _port_free(port):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        s.bind(('0.0.0.0', port))
        return True
    except OSError:
        return False
    finally:
        s.close()


def domain_in_use(domain_id, participants=4):
    """Return whether a DDS participant on this host holds one of the domain's ports.

    RTPS gives participant p of domain d the metatraffic port 7410 + 250 d + 2 p; with
    discovery on LOCALHOST those are the sockets a running ROS 2 node keeps bound.
    """
    base = _PORT_BASE + _DOMAIN_GAIN * domain_id + _UNICAST_OFFSET
    return not all(_port_free(base + 2 * p) and _port_free(base + 2 * p + 1)
                   for p in range(participants))


def pick_domain_id(rng=None):
    """Return a ROS_DOMAIN_ID in 100..232 that no DDS participant here uses (random order)."""
    ids = list(DOMAIN_RANGE)
    (rng or random.Random(os.getpid() ^ time.monotonic_ns())).shuffle(ids)
    for d in ids:
        if not domain_in_use(d):
            return d
    raise RosRunError('no free ROS_DOMAIN_ID in 100..232 on this host')


# ------------------------------------------------------------------------- processes

def _pdeathsig():  # runs in the child between fork and exec
    try:
        ctypes.CDLL('libc.so.6', use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


class _Child:
    """One node process: stdout parsed as JSON status lines, stderr to a log file."""

    def __init__(self, name, module, args, env, log_dir, events):
        self.name = name
        self.log_path = Path(log_dir) / f'{name}.log'
        self._log = open(self.log_path, 'w', encoding='utf-8')
        self.lines = collections.deque(maxlen=50)
        self._interrupted = False
        self.times = {}  # event -> perf_counter() of its arrival
        self.last = {}
        cmd = [sys.executable, '-m', module] + list(args)
        self.proc = subprocess.Popen(
            cmd, stdout=subprocess.PIPE, stderr=self._log, stdin=subprocess.DEVNULL,
            env=env, text=True, bufsize=1, start_new_session=True,
            preexec_fn=_pdeathsig if sys.platform.startswith('linux') else None)
        self._thread = threading.Thread(target=self._read, args=(events,), daemon=True,
                                        name=f'{name}-stdout')
        self._thread.start()

    def _read(self, events):
        for line in self.proc.stdout:
            line = line.strip()
            if not line:
                continue
            try:
                ev = json.loads(line)
            except ValueError:
                self.lines.append(line)
                continue
            if isinstance(ev, dict) and 'event' in ev:
                self.times[ev['event']] = time.perf_counter()
                self.last[ev['event']] = ev
                events.put((self.name, ev))
            else:
                self.lines.append(line)

    def alive(self):
        return self.proc.poll() is None

    def interrupt(self):
        """Send SIGINT (a node's clean stop) without waiting."""
        self._interrupted = True
        if self.proc.poll() is None:
            try:
                self.proc.send_signal(signal.SIGINT)
            except ProcessLookupError:
                pass

    def stop(self, grace):
        """SIGINT, wait ``grace`` s, SIGTERM the group, 3 s, SIGKILL the group; -> code."""
        for sig, wait in ((signal.SIGINT, grace), (signal.SIGTERM, 3.0),
                          (signal.SIGKILL, 5.0)):
            if self.proc.poll() is not None:
                break
            try:
                if sig == signal.SIGINT:
                    if not self._interrupted:
                        self.proc.send_signal(sig)
                else:
                    os.killpg(self.proc.pid, sig)
            except ProcessLookupError:
                break
            try:
                self.proc.wait(timeout=wait)
            except subprocess.TimeoutExpired:
                continue
        code = self.proc.wait()
        self._thread.join(timeout=2.0)
        self._log.close()
        return code

    def tail(self, n=15):
        try:
            text = self.log_path.read_text(encoding='utf-8', errors='replace')
        except OSError:
            text = ''
        lines = [ln for ln in text.splitlines() if ln.strip()][-n:] + list(self.lines)[-5:]
        return '\n'.join(lines)


def _write_params(path, node, values):
    with open(path, 'w', encoding='utf-8') as fh:
        yaml.safe_dump({node: {'ros__parameters': values}}, fh, sort_keys=False)
    return str(path)


# Fast DDS (2.14) participants announce themselves 5 times at 100 ms, then every 3 s: a node
# whose participant comes up after that window (slow imports) waited up to 3 s to be
# discovered. 100 initial announcements (10 s) make late joiners match in ~0.1 s.
_FASTDDS_XML = '''<?xml version="1.0" encoding="UTF-8" ?>
<dds xmlns="http://www.eprosima.com">
  <profiles>
    <participant profile_name="damper_control_run" is_default_profile="true">
      <rtps>
        <builtin>
          <discovery_config>
            <initialAnnouncements>
              <count>100</count>
              <period><sec>0</sec><nanosec>100000000</nanosec></period>
            </initialAnnouncements>
          </discovery_config>
        </builtin>
      </rtps>
    </participant>
    <data_writer profile_name="damper_control_writer" is_default_profile="true">
      <times>
        <heartbeatPeriod><sec>0</sec><nanosec>20000000</nanosec></heartbeatPeriod>
      </times>
    </data_writer>
  </profiles>
</dds>
'''


def _env(domain_id, log_dir=None):
    env = dict(os.environ)
    if log_dir is not None and not env.get('FASTRTPS_DEFAULT_PROFILES_FILE'):
        xml = Path(log_dir) / 'fastdds_discovery.xml'
        xml.write_text(_FASTDDS_XML, encoding='utf-8')
        env['FASTRTPS_DEFAULT_PROFILES_FILE'] = str(xml)
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env.pop('ROS_STATIC_PEERS', None)
    env.pop('ROS_LOCALHOST_ONLY', None)
    env.setdefault('AMENT_PREFIX_PATH', sys.prefix)
    env['PYTHONUNBUFFERED'] = '1'
    # The nodes' bags must equal the inproc run's bit for bit: OpenBLAS sizes its thread
    # pool from the CPU affinity (which rt_cpus changes), so each node runs one thread.
    env['OPENBLAS_NUM_THREADS'] = '1'
    root = str(Path(__file__).resolve().parents[2])
    env['PYTHONPATH'] = os.pathsep.join(p for p in (root, env.get('PYTHONPATH')) if p)
    return env


# -------------------------------------------------------------------------- the run

# Publisher and recorder histories of a run (see bag.topics.RUN_DEPTH).
RECORD_DEPTH = RUN_DEPTH


def node_parameters(scn, plant, pace, bag_dir, *, overwrite=False, qos=None):
    """Return the nodes' parameters for a scenario: ``-> (plant, controller, recorder, curve)``.

    ``curve`` is the curve parameter file of the run (None for other modes): its parameters
    are in ``controller`` (under the file's own node name or ``/**``, as the inproc run reads
    it; the scenario's values win), so the DDS controller runs the curve inproc runs.
    ``qos`` overrides the controller's subscription QoS ('sensor'/'reliable').

    A curve set (:func:`sim_plant.scenario.is_scheduled`) goes to the controller as
    ``curve_set_file`` (its first cell as the ``curve.*`` placeholder that the set's blend
    replaces, the set's limits as c_min, c_max: the clamp of
    :func:`damper_control.tools.drive.run_scheduled`) with ``speed_kmh``;
    on a route the plant publishes the speed on /vehicle/twist before every sample and
    waits for the controller's subscription. ``curve`` is then the set file.
    """
    scheduled = is_scheduled(scn)
    if scheduled:
        cset = load_schedule(scn, plant)
        law, params, desc = laws.CURVE, np.zeros(1), schedule_description(scn, cset)
    else:
        law, params, desc = strategy_law(scn, plant)
    c_ref = reference_for(plant, law, params)[0]
    qos = qos or ('reliable' if pace == 'lockstep' else 'sensor')
    plant_p = dict(scn.to_params(), **{
        'pace': pace, 'reference_damping': [float(x) for x in c_ref],
        'wait_ride_height_subscribers': 2, 'wait_record_subscribers': 1,
        'progress_interval': 0.5, 'cmd_qos': 'reliable' if qos == 'reliable' else 'sensor',
        'command_timeout': 1.0, 'max_consecutive_timeouts': 100,
        'publish_first': 'body_motion' if laws.NEEDS_BODY[desc['mode']] else 'ride_height',
        'qos_depth': RECORD_DEPTH,
        'wait_twist_subscribers': 1 if scheduled and scn.route is not None else 0,
    })
    ctrl_p = {
        'mode': desc['mode'], 'dampers': list(plant.damper_names), 'model': scn.model,
        # The plant's limits, as the inproc kernel clamps with them.
        'c_min': float(plant.c_min), 'c_max': float(plant.c_max),
        'qos': qos, 'wait_cmd_subscribers': 2, 'use_sim_time': True,
        # No fail-safe command at the stop: the bag ends as the inproc one does.
        'failsafe_on_stop': False,
        'qos_depth': RECORD_DEPTH,
    }
    if law == laws.PASSIVE:
        ctrl_p['passive_c'] = float(params[0])
        ctrl_p['failsafe_c'] = float(params[0])
    elif law == laws.SH_ADD:
        ctrl_p['sh_add_alpha'] = float(params[0])
    elif law == laws.CLIPPED_LQ:
        ctrl_p['lq_file'] = os.path.abspath(desc['lq_file'])
    curve = desc.get('curve_file')
    if scheduled:
        ctrl_p.update({'curve_set_file': os.path.abspath(curve), 'speed_kmh': float(
            scn.speed_kmh), 'curve': cset.cells[0][0].to_params(), 'c_min': float(cset.c_min),
            'c_max': float(cset.c_max)})
    elif curve:
        # The curve as inproc reads it (floats: a file's integer coefficients would be the
        # wrong type for the controller's double arrays), the file's other parameters as
        # they are, the scenario's values over both.
        raw = {k: v for k, v in read_node_params(curve).items()
               if k != 'curve' and not str(k).startswith('curve.')}
        ctrl_p = dict(raw, curve=load_curve(curve)[0].to_params(), **ctrl_p)
    custom = provenance(scn, desc, plant, 'ros', pace)
    rec_p = {'bag': str(bag_dir), 'overwrite': bool(overwrite), 'qos_depth': RECORD_DEPTH,
             'custom_data': [f'{k}={v}' for k, v in custom.items()]}
    if plant.hardware.damper_map is not None:
        # The controller answers with valve currents too (the plant takes those); the
        # recorder keeps them beside the coefficients.
        ctrl_p['damper_map'] = plant.hardware.map_file
        rec_p['topics'] = [t for t, _ in RUN_TOPICS + (CURRENT_TOPIC,)]
    return plant_p, ctrl_p, rec_p, curve


def run_ros(scenario, out_dir, *, pace='lockstep', progress=None, timeout=None,
            domain_id=None, executor=None, overwrite=False, qos=None, keep_logs=False,
            node_params=None):
    """Run ``scenario`` as three ROS 2 processes over DDS and record it to ``out_dir``.

    ``pace``: 'lockstep' (deterministic, as fast as the loop allows; equals inproc) or
    'realtime'. ``progress(k, n)`` is called with samples done / total (from the plant's
    status lines, about twice a second). ``timeout``: wall-clock limit of the whole run, s
    (None: no limit). ``domain_id``: force a ROS_DOMAIN_ID (default: a free one).
    ``executor``: 'single'/'events' for all three nodes, or a dict by node ('plant',
    'controller', 'recorder'); default: each node's own (the measured faster one).
    ``overwrite``: replace an existing bag in ``out_dir``. ``qos``: the controller's
    subscription QoS (default reliable in lockstep, sensor in realtime). ``node_params``:
    extra ROS parameters by node (``{'plant': {'inject_divergence_at': 1.0}}``, keys
    'plant', 'controller', 'recorder'), over the ones derived from the scenario.

    Returns a summary dict: ``bag`` (path), ``samples``, ``commands`` (received by the
    plant), ``recorded`` (messages per topic in the bag), ``timeouts`` (lockstep answers
    that did not come in time), ``late`` (realtime: commands that were not the answer of
    the previous sample when the plant stepped), ``missed`` (samples never answered),
    ``overruns`` (realtime steps started a period late), ``run_counts`` (what the bag's
    metadata custom_data holds of them, see recorder_node), ``wall_time`` (s, whole run incl.
    start and stop), ``loop_time`` (s, the plant's loop), ``domain_id``, ``pace``,
    ``c_limits`` (the damper's (c_min, c_max), N s/m), ``startup_time``/``shutdown_time``,
    ``plant``/``controller``/``recorder`` (the nodes' own summaries). Raises
    FloatingPointError when the plant diverges, :class:`RosRunError` (a RuntimeError) when a
    node fails (the message names it and how it ended), :class:`RosRunTimeout` (RosRunError
    and TimeoutError) past ``timeout``; the processes are stopped on every path (also
    KeyboardInterrupt) and the bag is finalized up to that point when the recorder lives:
    the error message says whether it was. :func:`summary_line` formats the counts.
    """
    if pace not in PACES:
        raise ValueError(f'pace {pace!r}: expected one of {list(PACES)}')
    t0 = time.perf_counter()
    # Everything is checked before a process starts: the scenario, the bag's place, the law.
    plant, scn = load_scenario_plant(scenario)
    out_dir = Path(out_dir).absolute()
    check_bag_dir(out_dir, overwrite)
    plant_p, ctrl_p, rec_p, _ = node_parameters(scn, plant, pace, out_dir,
                                                overwrite=overwrite, qos=qos)
    extra = dict(node_params or {})
    unknown = set(extra) - {'plant', 'controller', 'recorder'}
    if unknown:
        raise ValueError(f'node_params: unknown nodes {sorted(unknown)} (plant, controller, '
                         'recorder)')
    plant_p.update(extra.get('plant', {}))
    ctrl_p.update(extra.get('controller', {}))
    rec_p.update(extra.get('recorder', {}))
    domain = pick_domain_id() if domain_id is None else int(domain_id)
    log_dir = Path(tempfile.mkdtemp(prefix='damper_ros_run_'))
    env = _env(domain, log_dir)
    if not isinstance(executor, dict):
        executor = dict.fromkeys(('plant', 'controller', 'recorder'), executor)

    def ex_args(name):
        return ['--executor', executor[name]] if executor.get(name) else []
    events = queue.Queue()
    with _supervised(log_dir, keep_logs) as children:
        for key, name, params in (('recorder', 'recorder_node', rec_p),
                                  ('controller', 'controller_node', ctrl_p),
                                  ('plant', 'plant_node', plant_p)):
            _start(children, key, name, params, ex_args(key), env, log_dir, events)
        plant_done = _follow(children, events, progress, t0, timeout)
        t_end = time.perf_counter()
        rec_done = _finish(children)
        counts = rec_done['counts']
        return {
            'bag': rec_done['bag'], 'transport': 'ros', 'pace': pace, 'domain_id': domain,
            'c_limits': (float(plant.c_min), float(plant.c_max)),
            'samples': plant_done['samples'], 'commands': plant_done['commands'],
            'timeouts': plant_done['timeouts'], 'late': plant_done['late'],
            'missed': plant_done.get('missed', 0), 'overruns': plant_done.get('overruns', 0),
            'ride_sent': plant_done.get('ride_sent', plant_done['samples']),
            'run_counts': rec_done.get('run', {}),
            'recorded': counts, 'wall_time': time.perf_counter() - t0,
            'startup_time': children['plant'].times.get('started', t0) - t0,
            'ready_times': {c.name: c.times.get('ready', c.times.get('started', t0)) - t0
                            for c in children.values()},
            'shutdown_time': time.perf_counter() - t_end,
            'loop_time': plant_done['wall_time'], 'plant': plant_done, 'recorder': rec_done,
            'controller': children['controller'].last.get('done', {}),
        }


# --------------------------------------------------------------- the run over CAN

def can_node_parameters(scn, plant, can_map, bag_dir, *, can_log='', overwrite=False,
                        channel='damper_control_run'):
    """Return the nodes' parameters of a lockstep run over CAN: ``-> (bridge, ctrl, rec)``.

    ``scn``: the filled scenario (its ``dt`` the map's sample period, its
    ``damper.command_delay`` the whole loop's, as :func:`damper_control.tools.canrun.run_can`
    takes them). The controller is :func:`node_parameters`' (the law inproc runs) on the
    wall clock: no /clock in a car's chain, the ECU simulator's lockstep paces it (and the
    sensor timeout is 10 s: no watchdog between two samples); it listens to ride_height once
    both readers of its currents (the bridge, the recorder) matched. The bridge runs the
    ECU simulator with the scenario itself (``ecu_scenario``) and waits for the controller
    and the recorder before the first cycle. The recorder keeps
    :data:`damper_control.bag.topics.CAR_TOPICS`.
    """
    _, ctrl_p, rec_p, _ = node_parameters(scn, plant, 'lockstep', bag_dir,
                                          overwrite=overwrite)
    ctrl_p.update({'use_sim_time': False, 'sensor_timeout': 10.0, 'wait_cmd_subscribers': 2})
    ecu = dataclasses.replace(scn, **{k: os.path.abspath(getattr(scn, k))
                                      for k in ('plant_config', 'curve', 'route')
                                      if getattr(scn, k) is not None})
    bridge_p = {
        'signal_map': os.path.abspath(can_map), 'interface': 'virtual', 'channel': channel,
        'dampers': list(plant.damper_names), 'ecu_simulator': ecu.plant_config,
        'ecu_scenario': scenario_json(ecu), 'ecu_duration': float(scn.duration),
        'ecu_pace': 'lockstep', 'wait_subscribers': 2, 'qos': 'reliable',
        # a cycle that goes on without its setpoint spoils the run (run_scenario refuses
        # it): wait as long as the controller's sensor timeout
        'ecu_lockstep_timeout': 10.0,
        'can_log': str(can_log or '')}
    desc = strategy_law(scn, plant)[2]
    rec_p['topics'] = list(CAR_TOPICS)
    rec_p['custom_data'] = [f'{k}={v}' for k, v in provenance(
        scn, desc, plant, 'can', 'lockstep').items()] + [
        f'damper_control.can_map={os.path.abspath(can_map)}',
        'damper_control.chain=controller_node > can_bridge_node > bus > ECU simulator']
    return bridge_p, ctrl_p, rec_p


def run_can_ros(scenario, out_dir, can_map, *, can_log=None, progress=None, timeout=None,
                domain_id=None, overwrite=False, keep_logs=False):
    """Run ``scenario`` over DDS and CAN: controller_node -> can_bridge_node -> bus -> ECU.

    Three processes, as :func:`run_ros` runs them: recorder_node, controller_node and
    can_bridge_node with the damper-ECU simulator (the plant behind the ECU on python-can's
    virtual bus, in the bridge's process), in lockstep: the bag's ride heights, commands
    and currents equal :func:`damper_control.tools.canrun.run_can`'s of the same scenario
    bit for bit (docs/can.md). ``scenario``: filled as ``run_scenario --transport can``
    fills it (the map's rate, the schedule's delay); ``can_log``: also write every frame
    the bridge saw (python-can's writer by suffix), in place only once the run is done.

    Everything is checked before a process starts (the map at the scenario's rate, the
    vehicle configuration, the bag's place: ValueError, ContractError, FileExistsError).
    Returns the summary of :func:`run_ros` (``samples``, ``commands``, ``timeouts``: the
    ECU's lockstep cycles that went on without a setpoint, ``recorded``, ...) with
    ``transport`` 'can' and ``can_log``; raises RosRunError / RosRunTimeout like it.
    """
    from damper_control.can import contract as can_contract
    from sim_plant import can_vehicle
    t0 = time.perf_counter()
    plant, scn = load_scenario_plant(scenario)
    contract = can_contract.load(can_map, rate=1.0 / scn.dt)
    can_vehicle.build(scn, contract)  # a vehicle configuration whose dampers the map has
    out_dir = Path(out_dir).absolute()
    check_bag_dir(out_dir, overwrite)
    domain = pick_domain_id() if domain_id is None else int(domain_id)
    log_dir = Path(tempfile.mkdtemp(prefix='damper_can_run_'))
    log_tmp = ''
    if can_log:
        log_tmp = str(log_dir / ('frames' + ''.join(Path(can_log).suffixes)))
    bridge_p, ctrl_p, rec_p = can_node_parameters(
        scn, plant, can_map, out_dir, can_log=log_tmp, overwrite=overwrite,
        channel=f'damper_control_run_{domain}')
    env = _env(domain, log_dir)
    events = queue.Queue()
    with _supervised(log_dir, keep_logs) as children:
        for key, name, params in (('recorder', 'recorder_node', rec_p),
                                  ('controller', 'controller_node', ctrl_p),
                                  ('bridge', 'can_bridge_node', bridge_p)):
            _start(children, key, name, params, [], env, log_dir, events)
        done = _follow(children, events, progress, t0, timeout, lead='bridge')
        rec_done = _finish(children)
        if can_log:
            from damper_control.core.fileio import atomic_output
            with atomic_output(can_log) as tmp:
                shutil.copyfile(log_tmp, tmp)
        return {
            'bag': rec_done['bag'], 'transport': 'can', 'pace': 'lockstep',
            'domain_id': domain, 'c_limits': (float(plant.c_min), float(plant.c_max)),
            'samples': done['samples'], 'commands': done['commands'],
            'timeouts': done['timeouts'], 'late': 0, 'missed': done['samples'] - min(
                done['samples'], rec_done['counts'].get(TOPIC_DAMPER_CURRENT, 0)),
            'overruns': 0, 'run_counts': rec_done.get('run', {}),
            'recorded': rec_done['counts'], 'wall_time': time.perf_counter() - t0,
            'can_log': os.path.abspath(can_log) if can_log else None,
            'bridge': done, 'recorder': rec_done,
            'controller': children['controller'].last.get('done', {}),
        }


@contextlib.contextmanager
def _supervised(log_dir, keep_logs):
    """Yield the run's children ``{key: _Child}``; every child is stopped on every path.

    A RosRunError or FloatingPointError gets the bag's state appended (finalized or not,
    the node logs' place); the logs are removed after a run that ended well.
    """
    children = {}
    ok = False
    try:
        yield children
        ok = True
    except (RosRunError, FloatingPointError) as exc:
        _stop_all(children)
        note = _bag_note(children.get('recorder'), log_dir)
        raise type(exc)(f'{exc}\n{note}') from None
    finally:
        _stop_all(children)
        if ok and not keep_logs:
            shutil.rmtree(log_dir, ignore_errors=True)


def _start(children, key, name, params, args, env, log_dir, events):
    """Start node ``name`` as ``children[key]`` with its parameter file (logs at warn)."""
    params_file = _write_params(log_dir / f'{key}.yaml', name, params)
    children[key] = _Child(name, f'damper_control.ros.{name}', list(args) + [
        '--ros-args', '--log-level', 'warn', '--params-file', params_file], env, log_dir,
        events)


def _finish(children):
    """Stop controller and recorder after the lead's end: ``-> the recorder's 'done'``.

    Both at once: the controller keeps its writer until the recorder acknowledged its last
    messages, and the recorder drains until nothing more arrives. RosRunError if the
    recorder did not finalize the bag or the controller failed.
    """
    for name in ('controller', 'recorder'):
        children[name].interrupt()
    ctrl_code = children['controller'].stop(grace=10.0)
    rec_code = children['recorder'].stop(grace=20.0)
    rec_done = children['recorder'].last.get('done')
    if rec_done is None:
        raise RosRunError(f'recorder_node {_exit_text(rec_code)} without finalizing the '
                          f'bag:\n{children["recorder"].tail()}')
    if ctrl_code not in (0, -signal.SIGINT):
        raise RosRunError(f'controller_node {_exit_text(ctrl_code)} while stopping:\n'
                          f'{children["controller"].tail()}')
    return rec_done


def _stop_all(children):
    """Stop every child still running: the lead first, the recorder last (it drains)."""
    for name in ('plant', 'bridge', 'controller'):
        if name in children:
            children[name].stop(grace=3.0)
    if 'recorder' in children:
        children['recorder'].stop(grace=20.0)


def _bag_note(recorder, log_dir):
    if recorder is None:
        return f'(no recorder was started; logs in {log_dir})'
    done = recorder.last.get('done')
    if done is not None:
        return (f'(bag {done["bag"]} finalized with {done["messages"]} messages up to this '
                f'point; node logs in {log_dir})')
    return (f'(the recorder did not finalize the bag: read it with analyze_bag or rewrite it '
            f'with analyze_bag DIR --recover OUT; node logs in {log_dir})')


def _exit_text(code):
    """Describe a process's return code: 'exited with code 1', 'was killed by SIGKILL'."""
    if code is not None and code < 0:
        try:
            return f'was killed by {signal.Signals(-code).name}'
        except ValueError:
            return f'was killed by signal {-code}'
    return f'exited with code {code}'


def summary_line(summary):
    """One line of a run's counts: samples, commands, timeouts, late, missed, overruns."""
    return (f'{summary["pace"]} run over DDS: {summary["samples"]} samples, '
            f'{summary["commands"]} commands; lockstep timeouts {summary["timeouts"]}, late '
            f'{summary["late"]}, missed {summary.get("missed", 0)}, overruns '
            f'{summary.get("overruns", 0)}; wall {summary["wall_time"]:.1f} s, bag '
            f'{summary["bag"]}')


def _follow(children, events, progress, t0, timeout, lead='plant'):
    """Wait for the lead's end (the plant's, or the bridge's with its ECU simulator).

    Returns its 'done' summary or raises (the caller cleans up).
    """
    plant = children[lead]
    while True:
        if timeout is not None and time.perf_counter() - t0 > timeout:
            raise RosRunTimeout(f'ROS run exceeded its timeout of {timeout} s '
                                f'(plant at {plant.last.get("progress", {}).get("k", 0)} '
                                'samples)')
        try:
            name, ev = events.get(timeout=0.2)
        except queue.Empty:
            name, ev = None, None
        if (ev is not None and name == plant.name and ev['event'] == 'progress'
                and progress is not None):
            progress(ev['k'], ev['n'])
        if not plant.alive():
            plant._thread.join(timeout=2.0)  # its last status lines
            return _plant_outcome(plant, progress)
        for key in ('controller', 'recorder'):
            child = children[key]  # the lead's partners: neither may end first
            if not child.alive():
                child._thread.join(timeout=2.0)
                raise RosRunError(f'{child.name} {_exit_text(child.proc.returncode)} in the '
                                  f'middle of the run (plant at '
                                  f'{plant.last.get("progress", {}).get("k", 0)} samples); '
                                  f'its last output:\n{child.tail()}')


def _plant_outcome(plant, progress):
    code = plant.proc.wait()
    done = plant.last.get('done')
    err = plant.last.get('error')
    if done is not None and done.get('state') == 'done' and code == 0:
        if progress is not None:
            progress(done['samples'], done['n_samples'])
        return done
    if err is not None:
        if err.get('kind') == 'FloatingPointError':
            raise FloatingPointError(err['message'])
        raise RosRunError(f'{plant.name}: {err["message"]}')
    state = done.get('state') if done else 'unknown'
    raise RosRunError(f'{plant.name} {_exit_text(code)} in state {state!r}:\n{plant.tail()}')
