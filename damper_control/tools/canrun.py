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
"""

from dataclasses import dataclass
import itertools

import can
import numpy as np

from damper_control.can import contract as can_contract
from damper_control.can.bridge import ControllerLink, NS_PER_S
from damper_control.core import damper_map as dmap, laws
from damper_control.core.estimator import VelocityEstimator
from damper_control.tools.inproc import InprocRun
from sim_plant import can_vehicle
from sim_plant.scenario import controller_defaults
from sim_plant.simulate import SimResult

_CHANNELS = itertools.count()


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
            lost_setpoints=None):
    """Run ``scn`` (a vehicle configuration) over CAN; ``-> CanRun``.

    ``map_path``: the signal map, run at the rate 1 / ``scn.dt`` (its schedule checked at
    that rate). The plant's ``command_delay`` d (>= 1) is the whole loop's: the plant runs
    with d - 1. ``lost_setpoints``: ``(t0, duration)`` s, the setpoint frames of that window
    never reach the bus (the ECU's hold and fallback).
    """
    from sim_plant.scenario import load_scenario_plant
    rate = 1.0 / load_scenario_plant(scn)[1].dt
    contract = can_contract.load(map_path, rate=rate)
    st = can_vehicle.build(scn, contract, ecu=ecu)
    plant, road, corners, vehicle = st.plant, st.road, st.corners, st.vehicle
    stepper = vehicle.stepper
    link = ControllerLink(contract, corners)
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
