"""A closed-loop run with sensor faults, through the controller node's own guard.

:func:`run_faulted` steps the plant sample by sample (``sim_plant.hardware.make_stepper``,
ideal or vehicle hardware), corrupts what the controller is sent as
:class:`damper_control.core.faults.FaultPlan` says, and answers each sample with
:class:`damper_control.tools.replay.GuardEngine`: the node's
:class:`~damper_control.core.guard.SampleGuard`, built from the same parameters the node
gets for this scenario, its watchdog run on simulation time (the node's clock in a
lockstep run). A sample without an answer (a dropout) keeps the
last command until the watchdog's failsafe_c. The run carries, in ``measured``, what was
sent (``sent``, ``body_sent`` (N,) bool) and the controller's ``diagnostics``: one
``/diagnostics`` message as the node publishes it (its status and one per damper) at
every change of a damper's stage, once a second and at the end, ``[(stamp_ns, CDR
bytes)]``, which the bag records and ``analyze_bag`` reads (failsafe time, stages over
time).
"""

import numpy as np

from damper_control.bag.cdr import encode_diagnostic_array
from damper_control.core import laws
from damper_control.core.faults import FaultPlan, parse_fault
from damper_control.tools.inproc import InprocRun, InprocStream, prepare_inproc
from damper_control.tools.replay import controller_values, GuardEngine
from damper_control.tools.run_bag import stamp_step_ns
from sim_plant.hardware import make_stepper
from sim_plant.road import build_road
from sim_plant.scenario import (is_scheduled, load_scenario_plant, load_schedule, provenance,
                                reference_for, schedule_description, sensor_noise,
                                vehicle_speed)
from sim_plant.simulate import SimResult

NODE = 'controller_node'  # the status names of the node's /diagnostics
LEVELS = {'ok': 0, 'substitute': 1, 'failsafe': 2, 'latched': 2, 'stale': 3}


def _diagnostics(stamp, guard):
    """Return the node's /diagnostics of ``guard`` at ``stamp`` (ns) as CDR bytes."""
    stages = guard.damper_stages()
    worst = max((LEVELS[s] for _, s in stages), default=0)
    own = (worst, f'{NODE}: damper control', guard.failsafe_reason() or 'ok',
           'damper_control', [('failsafe_entries', str(guard.failsafe_entries)),
                              ('latches', str(guard.latches))]
           + [(f'fault.{k}', str(v)) for k, v in guard.faults.items() if v])
    per = [(LEVELS[stage], f'{NODE}: damper {name}', stage, 'damper_control',
            [('stage', stage), ('failsafe_entries', str(int(guard.entries[i]))),
             ('failsafe_samples', str(int(guard.failsafe_samples[i]))),
             ('substituted', str(int(guard.substituted[i])))])
           for i, (name, stage) in enumerate(stages)]
    return encode_diagnostic_array(stamp, [own] + per)


def _prepare(scn):
    """Return the plant and law of a scenario, a curve set's too: ``-> InprocStream``.

    A set's law is the curve law on its first cell, which the node's scheduler replaces by
    its blend at once (as :func:`damper_control.tools.drive.run_scheduled` records it).
    """
    if not is_scheduled(scn):
        return prepare_inproc(scn)
    plant, scn = load_scenario_plant(scn)
    cset = load_schedule(scn, plant)
    return InprocStream(scn, plant, laws.CURVE, np.array(cset.cells[0][0].packed),
                        schedule_description(scn, cset))


def run_faulted(scn, faults=None):
    """Run ``scn`` through the guard with its faults: ``-> InprocRun``.

    ``faults``: a tuple of :class:`~damper_control.core.faults.Fault`; None takes the
    scenario's own (``Scenario.faults``). A curve set is scheduled by the node's own
    scheduler inside the guard (:class:`~damper_control.tools.replay.GuardEngine`), on the
    scenario's speed: ``speed_kmh`` as the node's parameter, a route's speed as the
    node's /vehicle/twist.
    """
    if faults is None:
        faults = tuple(parse_fault(f) for f in scn.faults or ())
    st = _prepare(scn)
    scn, plant = st.scenario, st.plant
    road = build_road(scn, plant)
    m, n = plant.n_dampers, plant.n_states
    names = plant.damper_names
    plan = FaultPlan(faults, names, float(scn.duration))
    meta = {'custom_data': provenance(scn, st.description, plant, 'inproc')}
    values, _ = controller_values(meta, names)
    if values.get('curve_set_file'):
        values['speed_kmh'] = float(scn.speed_kmh)  # as run_ros sets the node's parameter
    got = {}

    def emit(stamp, out):
        got['c'] = out.copy()
        cur = engine.current
        if cur is not None:
            got['i'] = cur.copy()
    engine = GuardEngine(values, emit)
    guard = engine._guard
    c_ref = reference_for(plant, st.law, st.params)
    # The ideal sensors' noise, as plant_node draws it (zeros when the model has none).
    v_noise, p_noise = sensor_noise(scn, plant, road.shape[0] - 1)
    stepper = make_stepper(plant, scn.dt, road, seed=scn.seed, c_ref=c_ref, v_noise=v_noise,
                           p_noise=p_noise)
    N = stepper.n_steps
    dt_ns = stamp_step_ns(scn.dt)
    if engine.road is not None and scn.route is not None:  # the route's /vehicle/twist
        engine.speed = (np.arange(N) * dt_ns * 1e-9, vehicle_speed(scn, N))
    c = np.full(m, float(values['failsafe_c']))  # before the first answer: failsafe_c
    i_cmd = np.full(m, float(values.get('failsafe_current', 0.0)))
    X, XD = np.empty((1, N, n)), np.empty((1, N, n))
    CMD, APP = np.empty((1, N, m)), np.empty((1, N, m))
    pos, zsa = np.empty((N, m)), np.empty((N, m))
    vel = np.empty((N, m)) if plant.hardware.ride_height_velocity else None
    cur = np.empty((N, m)) if guard.valve is not None else None
    sent, body_sent = np.ones(N, dtype=bool), np.ones(N, dtype=bool)
    diags, last_stages, next_report = [], None, 0
    motion_v, motion_a = np.zeros(2 * m), np.zeros(2 * m)
    for k in range(N):
        s = stepper.sample()
        X[0, k], XD[0, k] = stepper.x, stepper.xdot
        stamp, t = k * dt_ns, k * scn.dt
        p = np.array(s.deflection, dtype=float)
        v = None if s.v_d is None else np.array(s.v_d, dtype=float)
        sent[k] = plan.ride(t, p, v)
        pos[k], zsa[k] = p, s.zs_ddot
        if vel is not None:
            vel[k] = v
        got.clear()
        body_sent[k] = plan.body_sent(t)
        if engine.needs_body and body_sent[k]:
            motion_v[0::2], motion_v[1::2], motion_a[0::2] = s.zs_dot, s.zu_dot, s.zs_ddot
            engine.body(stamp, None, motion_v, motion_a)
        if sent[k]:
            engine.ride(stamp, None, p, () if v is None else v)
        engine.tick(stamp)  # the watchdog on simulation time, as a lockstep node
        if 'c' in got:
            c = got['c']
            if 'i' in got:
                i_cmd = got['i']
        CMD[0, k] = c
        if cur is None:
            stepper.step(c)
        else:
            cur[k] = i_cmd
            stepper.step(i_cmd)
        APP[0, k] = stepper.applied if cur is not None else stepper._c_prev
        stages = tuple(sg for _, sg in guard.damper_stages())
        if stages != last_stages or stamp >= next_report:
            diags.append((stamp, _diagnostics(stamp, guard)))
            last_stages = stages
            next_report = stamp + 1_000_000_000
    if N and diags[-1][0] != (N - 1) * dt_ns:  # the last report, as the node's at its end
        diags.append(((N - 1) * dt_ns, _diagnostics((N - 1) * dt_ns, guard)))
    res = SimResult(plant, float(scn.dt), np.arange(N) * scn.dt, X, XD, CMD, APP, road)
    zeros = np.zeros((N, m))
    measured = {'position': pos, 'velocity': vel, 'zs_ddot': zsa, 'v_estimate': zeros,
                'sent': sent, 'body_sent': body_sent, 'diagnostics': diags}
    return InprocRun(scn, plant, st.law, st.params, st.description, res, zeros, zeros,
                     measured, cur)
