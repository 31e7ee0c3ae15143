"""A vehicle run over CAN in one process: plant and ECU, a python-can bus, the controller.

:func:`run_can` runs a scenario with a vehicle configuration sample by sample like
:func:`damper_control.tools.inproc.run_stepwise`, but every value between plant and
controller travels as a frame of the signal map's DBC over a python-can bus (the
``virtual`` interface by default: in process, no hardware):

    plant + ECU (sim_plant.can_vehicle) --sensor/status frames--> bus --> ControllerLink
    --sample--> the controller's step (v_d estimate, law, valve current) --> setpoint frames
    --> bus --> ECU: applied at its next cycle

The ECU's cycle adds one sample of delay: the plant runs with ``command_delay - 1``, so the
run equals the inproc vehicle run with the same rate and ``command_delay`` where the DBC
carries the values exactly (ride height as the ADC's codes, currents as doubles); the
shipped DBC's 0.1 mA current resolution makes a small, bounded difference (tested).

The frames are stamped with simulation time: sample instant plus the frame's worst-case
response time from the schedule analysis (the virtual bus has no bit timing), and kept as
the run's CAN log (:attr:`CanRun.frames`), writable by any python-can writer.

:func:`run_split` runs the production split instead: the ECU runs the curve law on its own
sensors at the plant's rate, the bus carries mode, road class and the curve
(:mod:`damper_control.can.split`, docs/can.md).
"""

from dataclasses import dataclass
import itertools

import can
import numpy as np

from damper_control.can import contract as can_contract
from damper_control.can.bridge import ControllerLink, MODES, NS_PER_S
from damper_control.core import damper_map as dmap, laws
from damper_control.core.estimator import VelocityEstimator
from damper_control.tools.inproc import InprocRun
from sim_plant import can_vehicle
from sim_plant.scenario import controller_defaults
from sim_plant.simulate import SimResult

_CHANNELS = itertools.count()
MODES_INDEX = {name: i for i, name in enumerate(MODES)}


@dataclass
class CanRun:
    """A run over CAN and what the bus saw.

    ``run``: as :class:`~damper_control.tools.inproc.InprocRun`; ``frames``: the frames of
    the bus ``[can.Message]`` (simulation time); per sample ``measured_current`` ``(N, m)``
    (A, the coil model), ``applied_by_ecu`` ``(N, m)`` (A, the supervisor's output) and
    ``ecu_state`` ``(N,)``; ``diagnostics``: the controller link's counts.
    """

    run: InprocRun
    frames: list
    measured_current: np.ndarray
    applied_by_ecu: np.ndarray
    ecu_state: np.ndarray
    diagnostics: dict


def run_can(scn, map_path, *, interface='virtual', channel=None, ecu=None, keep_frames=True,
            lost_setpoints=None, keys=None):
    """Run ``scn`` (a vehicle configuration) over CAN; ``-> CanRun``.

    ``map_path``: the signal map, run at the rate 1 / ``scn.dt`` (its schedule checked at
    that rate). The plant's ``command_delay`` d (>= 1) is the whole loop's: the plant runs
    with d - 1. ``lost_setpoints``: ``(t0, duration)`` s, the setpoint frames of that window
    never reach the bus (the ECU's hold and fallback). ``keys``: ``{message: key}`` for a
    map with SecOC-authenticated messages (both ends use them).
    """
    from sim_plant.scenario import load_scenario_plant
    _stateless(scn)
    rate = 1.0 / load_scenario_plant(scn)[1].dt
    contract = can_contract.load(map_path, rate=rate)
    st = can_vehicle.build(scn, contract, ecu=ecu, keys=keys)
    plant, road, corners, vehicle = st.plant, st.road, st.corners, st.vehicle
    stepper = vehicle.stepper
    link = ControllerLink(contract, corners, keys)
    timing = {r.can_id: r.R for r in contract.timing()}
    channel = f'damper_control_run_{next(_CHANNELS)}' if channel is None else channel
    kw: dict = {'preserve_timestamps': True} if interface == 'virtual' else {}
    fd = contract.bus.fd
    ecu_bus = can.Bus(interface=interface, channel=channel, fd=fd, **kw)
    ctl_bus = can.Bus(interface=interface, channel=channel, fd=fd, **kw)
    try:
        return _loop(st, plant, road, stepper, vehicle, link, timing, ecu_bus, ctl_bus,
                     keep_frames, lost_setpoints)
    finally:
        ecu_bus.shutdown()
        ctl_bus.shutdown()


def _stateless(scn):
    """Refuse clipped_lq: its Kalman filter is a state the CAN loops (laws.commands) lack."""
    if scn.strategy == 'clipped_lq':
        raise ValueError('--transport can: clipped_lq runs in controller_node (--transport '
                         'ros) or inproc, not over CAN')


def _message(fid, data, is_fd, t, extended):
    return can.Message(timestamp=t, arbitration_id=fid, data=data, is_fd=is_fd,
                       bitrate_switch=is_fd, is_extended_id=extended)


def _drain(bus, limit=1000):
    """Yield the frames waiting on ``bus`` (non-blocking, at most ``limit``)."""
    for _ in range(limit):
        msg = bus.recv(timeout=0)
        if msg is None:
            return
        yield msg


def _loop(st, plant, road, stepper, vehicle, link, timing, ecu_bus, ctl_bus, keep_frames,
          lost):
    scn = st.scenario
    m, n = plant.n_dampers, plant.n_states
    N = stepper.n_steps
    mp = plant.hardware.damper_map
    est = VelocityEstimator(m, float(controller_defaults()['velocity_cutoff_hz']))
    fs = float(controller_defaults()['failsafe_current'])
    ext = link.contract.bus.extended
    X, XD = np.empty((1, N, n)), np.empty((1, N, n))
    CMD, APP = np.empty((1, N, m)), np.empty((1, N, m))
    pos, zsa, v_est = np.empty((N, m)), np.empty((N, m)), np.empty((N, m))
    vel = np.empty((N, m)) if plant.hardware.ride_height_velocity else None
    cur = np.empty((N, m))
    meas, by_ecu, state = np.empty((N, m)), np.empty((N, m)), np.empty(N, np.int8)
    lost_k = (-1, -1)
    if lost is not None:
        lost_k = (int(round(lost[0] / scn.dt)), int(round((lost[0] + lost[1]) / scn.dt)))
    v, c = np.empty(m), np.empty(m)
    last_pos = np.zeros(m)
    code, p = int(st.law), np.ascontiguousarray(st.params, dtype=np.float64)
    inverse = mp.inverse_arrays()  # the map's inverse, as run_stepwise calls it
    frames = []
    step_ns = int(round(scn.dt * NS_PER_S))
    for k in range(N):
        t_ns = k * step_ns
        t = t_ns / NS_PER_S
        for fid, data, is_fd in vehicle.cycle(t_ns):
            ecu_bus.send(_message(fid, data, is_fd, t + timing[fid], ext))
        s = vehicle.last_sample
        X[0, k], XD[0, k] = stepper.x, stepper.xdot
        meas[k], state[k] = vehicle.measured, vehicle.supervisor.ecu_state()
        by_ecu[k] = vehicle.applied
        sample = None
        for msg in _drain(ctl_bus):
            if keep_frames:
                frames.append(msg)
            got = link.on_frame(msg.arbitration_id, msg.data,
                                int(round(msg.timestamp * NS_PER_S)))
            if got is not None:
                sample = got
        if sample is None:
            raise RuntimeError(f'run over CAN: no sample at k = {k}')
        pos[k], zsa[k] = sample.position, s.zs_ddot
        ok = ~np.isnan(sample.position)
        last_pos[ok] = sample.position[ok]
        if sample.velocity is None:
            est.update(last_pos, sample.stamp_ns, v)
        else:
            v[:] = sample.velocity
            if vel is not None:
                vel[k] = sample.velocity
        v_est[k] = v
        laws.commands(code, p, v, s.zs_dot, s.zs_ddot, s.zu_dot, float(plant.c_min),
                      float(plant.c_max), c)
        dmap.currents_for_coefficients(*inverse, v, c, cur[k])
        cur[k][~ok] = fs  # a corner without a valid sample: the fail-safe current
        CMD[0, k] = c
        for fid, data, is_fd in link.setpoints(sample.stamp_ns, c, cur[k], mode=1):
            if not lost_k[0] <= k < lost_k[1]:
                ctl_bus.send(_message(fid, data, is_fd, t + timing[fid], ext))
        for msg in _drain(ecu_bus):
            if keep_frames:
                frames.append(msg)
            vehicle.on_frame(msg.arbitration_id, msg.data)
        vehicle.advance()
        APP[0, k] = stepper.applied
    res = SimResult(plant, float(scn.dt), np.arange(N) * scn.dt, X, XD, CMD, APP, road)
    zeros = np.zeros((N, m))
    run = InprocRun(scn, plant, st.law, st.params, st.description, res, zeros, zeros,
                    {'position': pos, 'velocity': vel, 'zs_ddot': zsa, 'v_estimate': v_est},
                    cur)
    frames.sort(key=lambda f: f.timestamp)
    return CanRun(run, frames, meas, by_ecu, state, link.diagnostics())


@dataclass
class SplitRun:
    """A run in the production split and what the bus saw.

    ``run``: as :class:`~damper_control.tools.inproc.InprocRun` (``result.command`` the
    ECU's coefficient, NaN where it held the fallback current; ``currents`` its valve
    currents); ``frames``: the bus's frames; per sample ``curve_version`` ``(N,)`` (the
    version the ECU ran, -1: none) and ``measured_current`` ``(N, m)``; ``refused``: the
    ECU's refusal counts; ``offers``: ``[(t, version)]`` the package's offers;
    ``segments_sent``: curve segments the package sent.
    """

    run: InprocRun
    frames: list
    curve_version: np.ndarray
    measured_current: np.ndarray
    refused: dict
    offers: list
    segments_sent: int


def run_split(scn, map_path, *, interface='virtual', channel=None, ecu=None, flashed=True,
              offers=None, mode='curve', road_class=None, frame_filter=None,
              keep_frames=True, speed_step_kmh=5.0):
    """Run ``scn`` (a curve on a vehicle configuration) in the production split; -> SplitRun.

    The ECU (:class:`sim_plant.can_vehicle.SplitVehicle`) runs the curve law at the
    plant's rate on its own sensors; the package sends mode, road class and curves over a
    python-can bus (``virtual`` by default) once per link period (the map's rate).
    ``flashed``: the ECU boots with the scenario's curve (else with none); ``offers``:
    ``[(t, curve)]`` curves the package offers from time t s (None: the scenario's curve at
    0 s); ``road_class``: an ISO 8608 letter (None: the scenario's road grade, along its
    route if it has one); ``frame_filter(k, frame_id, data) -> data or None``: what becomes
    of each frame the package sends at sample k (None: lost), for fault injection. Frames
    are stamped with their send time plus their worst-case response time (the schedule
    analysis): the ECU takes a frame at its first cycle at or after that stamp.

    A curve set (``--curve`` a set file): the package offers the set's curve of the road
    class and speed it knows (:class:`damper_control.can.split.SetSchedule`, speed in steps
    of ``speed_step_kmh``; here the scenario's own class and speed, the oracle, as
    ``schedule: oracle`` runs do), the ECU flashed with that of the start.
    """
    _stateless(scn)
    from damper_control.can.split import (ROAD_CLASSES, ROAD_UNKNOWN, set_curve,
                                          SetSchedule, SplitSender)
    from damper_control.core import curves
    from sim_plant.scenario import (is_scheduled, load_scenario_plant, load_schedule,
                                    n_steps_of, schedule_description, strategy_law,
                                    vehicle_speed)
    plant0, scn0 = load_scenario_plant(scn)
    if scn0.strategy != 'curve':
        raise ValueError(f'the production split runs a curve, not {scn0.strategy!r}')
    contract = can_contract.load(map_path)
    n = n_steps_of(scn0)
    if road_class is not None:
        grades = np.full(n, road_class, dtype=object)
    elif scn0.route is not None:
        route = scn0.route_spec
        seg = route.segment_index(np.arange(n) * scn0.dt)
        grades = np.array([g.grade for g in route.segments], dtype=object)[seg]
    else:
        grades = np.full(n, scn0.road_grade, dtype=object)
    rcs = np.array([ROAD_CLASSES.index(g) if isinstance(g, str) and g in ROAD_CLASSES
                    else ROAD_UNKNOWN for g in grades])
    sender = SplitSender(contract)
    schedule = None
    if is_scheduled(scn0):
        if offers is not None:
            raise ValueError('the production split: offers, or a curve set, not both')
        schedule = SetSchedule(sender, load_schedule(scn0, plant0), speed_step_kmh)
        speeds = 3.6 * vehicle_speed(scn0, n)
        curve = set_curve(schedule.cset, rcs[0] if rcs[0] != ROAD_UNKNOWN
                          else ROAD_CLASSES.index(schedule.cset.default_grade), speeds[0])
        st = can_vehicle.build_split(scn, contract, curve, ecu=ecu, flashed=flashed,
                                     description=schedule_description(scn0, schedule.cset,
                                                                      oracle=True))
        offers = []
    else:
        speeds = None
        curve, _ = curves.load_curve(strategy_law(scn0, plant0)[2]['curve_file'])
        st = can_vehicle.build_split(scn, contract, curve, ecu=ecu, flashed=flashed)
        offers = [(0.0, curve)] if offers is None else list(offers)
    channel = f'damper_control_split_{next(_CHANNELS)}' if channel is None else channel
    kw: dict = {'preserve_timestamps': True} if interface == 'virtual' else {}
    ecu_bus = can.Bus(interface=interface, channel=channel, fd=True, **kw)
    ctl_bus = can.Bus(interface=interface, channel=channel, fd=True, **kw)
    try:
        return _split_loop(st, contract, sender, offers, MODES_INDEX[mode], rcs, ecu_bus,
                           ctl_bus, frame_filter, keep_frames, (schedule, speeds))
    finally:
        ecu_bus.shutdown()
        ctl_bus.shutdown()


def _split_loop(st, contract, sender, offers, mode, rcs, ecu_bus, ctl_bus, frame_filter,
                keep_frames, scheduled):
    scn, plant, vehicle = st.scenario, st.plant, st.vehicle
    stepper, ecu = vehicle.stepper, vehicle.ecu
    timing = {r.can_id: r.R for r in contract.timing()}
    ext = contract.bus.extended
    m, n = plant.n_dampers, plant.n_states
    N = stepper.n_steps
    X, XD = np.empty((1, N, n)), np.empty((1, N, n))
    CMD, APP = np.empty((1, N, m)), np.empty((1, N, m))
    pos, zsa, v_est = np.empty((N, m)), np.empty((N, m)), np.empty((N, m))
    vel = np.empty((N, m)) if plant.hardware.ride_height_velocity else None
    cur, meas = np.empty((N, m)), np.empty((N, m))
    version = np.empty(N, np.int32)
    pending = sorted(offers, key=lambda o: o[0])
    offered, frames, inbox = [], [], []
    for k in range(N):
        # the inproc run's stamp of sample k (the estimator sees the same intervals)
        t_ns = int(round(k * scn.dt * NS_PER_S))
        t = t_ns / NS_PER_S
        inbox.extend(_drain(ecu_bus))
        while inbox and inbox[0].timestamp <= t + 1e-12:  # arrived before this cycle
            msg = inbox.pop(0)
            if keep_frames:
                frames.append(msg)
            vehicle.on_frame(msg.arbitration_id, msg.data, int(round(msg.timestamp * NS_PER_S)))
        for fid, data, is_fd in vehicle.cycle(k, t_ns):
            ecu_bus.send(_message(fid, data, is_fd, t + timing[fid], ext))
        s = vehicle.last_sample
        X[0, k], XD[0, k] = stepper.x, stepper.xdot
        pos[k], zsa[k], v_est[k] = s.deflection, s.zs_ddot, ecu.v
        if vel is not None:
            vel[k] = s.v_d
        CMD[0, k], cur[k], meas[k] = ecu.coefficient, ecu.out, vehicle.coil.out
        version[k] = -1 if ecu.curve_version is None else ecu.curve_version
        vehicle.advance()
        APP[0, k] = stepper.applied
        for msg in _drain(ctl_bus):  # the ECU's reports
            if keep_frames:
                frames.append(msg)
            sender.on_frame(msg.arbitration_id, msg.data)
        if k % vehicle.every == 0:  # the package's period
            while pending and pending[0][0] <= t + 1e-12:
                offered.append((t, sender.offer(pending.pop(0)[1])))
            schedule, speeds = scheduled
            if schedule is not None:
                v_new = schedule.update(rcs[k], speeds[k])
                if v_new is not None:
                    offered.append((t, v_new))
            for fid, data, is_fd in sender.tick(mode, rcs[k]):
                if frame_filter is not None:
                    data = frame_filter(k, fid, data)
                if data is not None:
                    ctl_bus.send(_message(fid, data, is_fd, t + timing[fid], ext))
    res = SimResult(plant, float(scn.dt), np.arange(N) * scn.dt, X, XD, CMD, APP, st.road)
    zeros = np.zeros((N, m))
    run = InprocRun(scn, plant, st.law, st.params, st.description, res, zeros, zeros,
                    {'position': pos, 'velocity': vel, 'zs_ddot': zsa, 'v_estimate': v_est},
                    cur)
    frames.sort(key=lambda f: f.timestamp)
    return SplitRun(run, frames, version, meas, ecu.refused(), offered, sender.sent_segments)
