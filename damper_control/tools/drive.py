"""Road-adaptive drives: a curve set scheduled by the online road estimate, in this process.

:func:`run_scheduled` runs a :class:`~sim_plant.scenario.Scenario` whose curve
file is a curve set (``curve_set:``) through the same per-step plant the DDS plant node
uses (:class:`sim_plant.simulate.PlantStepper`; a vehicle configuration's
:class:`sim_plant.hardware.HardwareStepper` by way of
:func:`~damper_control.tools.inproc.run_stepwise`) with the commands of
:class:`damper_control.core.road_estimate.RoadScheduler`: the estimate from the ride-height
signals and the damping (commanded, or with a damper map the force of the map at the
valve's lagged current), the speed from the scenario (the route's segment speed, else
``speed_kmh``). ``oracle=True`` gives the scheduler the route's true class instead of
the estimate (the same blending). The result is an :class:`~damper_control.tools.inproc.InprocRun`
(so the bag writer and the metrics take it as they are) and a :class:`RoadTrace` per block.
"""

from dataclasses import dataclass, replace
from typing import Optional

import numpy as np
from scipy.signal import lfilter

from damper_control.bag.topics import stamp_ns
from damper_control.core import damper_map as dmap, laws
from damper_control.core import road_estimate as re
from damper_control.core.road_schedule import prefer_shipped, schedule_params
from damper_control.tools.inproc import InprocRun, InprocStream, run_stepwise
from sim_plant.hardware import initial_command
from sim_plant.road import build_road
from sim_plant.scenario import (load_scenario_plant, load_schedule, schedule_description,
                                sensor_noise, vehicle_speed)
from sim_plant.simulate import lag_alpha, PlantStepper, SimResult


@dataclass(frozen=True)
class RoadTrace:
    """The scheduler at every block end: arrays t (s), gq (m^3), grade, fallback, (n_blocks,).

    switches: the class changes over the run; q: the continuous scheduling variable (class
    units, NaN in the class schedule or before an estimate), (n_blocks,); events: the
    events kept out of the estimate.
    """

    t: np.ndarray
    gq: np.ndarray
    grade: np.ndarray
    fallback: np.ndarray
    switches: int
    q: Optional[np.ndarray] = None
    events: int = 0


def run_scheduled(scn, oracle=False, params=None, table=None, z=None, know_damper=True):
    """Run a curve-set scenario with the road scheduler: ``-> (InprocRun, RoadTrace)``.

    ``params`` (ScheduleParams) defaults to config/controller.yaml; ``table`` (the plant's
    :func:`~damper_control.core.road_estimate.response_table`) is built when not given.
    ``oracle``: True gives the route's true class, a number a fixed class coordinate (the
    true Gq of a road made another way). ``z`` (N + 1, r): the road in place of the
    scenario's (e.g. a scaled one, or one with an event; the scenario still gives speed and
    noise).

    A vehicle configuration (``plant_config`` with a damper map, valve or ADC) steps the
    plant the file describes, sample by sample, as
    :func:`~damper_control.tools.inproc.run_stepwise` does for a single law (v_d estimated
    from the ride heights where the sensor reports position only, valve currents through
    the map's inverse). There ``know_damper`` gives the estimate the damper that acts (the
    plant's map at its valve's lagged current,
    :class:`~damper_control.core.damper_map.ActingDamper`); False: the commanded
    coefficient, as if applied.
    """
    plant, scn = load_scenario_plant(scn)
    cset = load_schedule(scn, plant)
    params = schedule_params() if params is None else params
    # The shipped table where it is the plant's: the node's, bit for bit on any machine.
    if table is None:
        table = prefer_shipped(scn.model, re.response_table(plant))
        if table.cv2 is None and params.block_clip:  # another plant: its block scatter too
            table = re.response_table(plant, block_s=params.block_s)
    z = build_road(scn, plant) if z is None else z
    n_steps, m = z.shape[0] - 1, plant.n_dampers
    speed = vehicle_speed(scn, n_steps)
    route = scn.route_spec
    grades = None
    if oracle is not True and oracle is not False:
        grades = np.full(n_steps, float(oracle))
    elif oracle:
        if route is None:
            grades = np.full(n_steps, scn.road_grade)
        else:
            letters = np.array([s.grade for s in route.segments])
            grades = letters[route.segment_index(np.arange(n_steps) * scn.dt)]
    hw = plant.hardware
    damper = None
    if know_damper and not hw.ideal and (hw.damper_map is not None or not hw.valve.ideal):
        damper = dmap.ActingDamper(hw.damper_map, hw.valve, m, scn.dt, initial_command(plant))
    sched = re.RoadScheduler(cset, table, m, scn.dt, params, damper=damper)
    nb = sched.estimator.n_block
    trace: tuple[list, ...]  # t, gq, grade, fallback, q per block
    trace = ([], [], [], [], [])

    def control(k, deflection, v_d, out):
        # Sensor time as a node reads it from the header stamp (ns): the same float, so
        # that the scheduler's time comparisons (dwell, staleness) agree with controller_node.
        t = stamp_ns(k, scn.dt) * 1e-9
        if grades is not None and (k == 0 or grades[k] != grades[k - 1]):
            sched.set_oracle(grades[k])
        sched.set_speed(t, speed[k])
        sched.command(t, deflection, v_d, out)
        if k % nb == nb - 1:
            for lst, val in zip(trace, (t, sched.gq, sched.grade, sched.fallback, sched.q)):
                lst.append(val)

    if hw.ideal:
        run = _run_ideal(scn, plant, cset, z, control)
    else:
        run = run_stepwise(InprocStream(scn, plant, laws.CURVE,
                                        np.array(cset.cells[0][0].packed), {}), z,
                           lambda k, s, v, c: control(k, s.deflection, v, c))
    desc = dict(schedule_description(scn, cset, oracle), road_switches=sched.switches)
    if damper is not None:
        desc['road_damper'] = 'acting (map at the lagged current)'
    run = replace(run, description=desc)
    t_, gq, grade, fallback, q = (np.array(x) for x in trace)
    tr = RoadTrace(t_, gq, grade, fallback, sched.switches, q, sched.estimator.events)
    return run, tr


def _run_ideal(scn, plant, cset, z, control):
    """Step the ideal plant (:class:`PlantStepper`) with ``control``: ``-> InprocRun``."""
    n_steps, m = z.shape[0] - 1, plant.n_dampers
    v_noise, p_noise = sensor_noise(scn, plant, n_steps)
    c_ref = np.full((1, m), 0.5 * (plant.c_min + plant.c_max))
    stepper = PlantStepper(plant, scn.dt, z, c_ref=c_ref, v_noise=v_noise, p_noise=p_noise)
    X = np.empty((n_steps, plant.n_states))
    XD = np.empty_like(X)
    CMD = np.empty((n_steps, m))
    out = np.empty(m)
    for k in range(n_steps):
        sample = stepper.sample()
        X[k] = stepper.x
        XD[k] = stepper.xdot
        control(k, sample.deflection, sample.v_d, out)
        CMD[k] = out
        stepper.step(out)
    # The applied damping: the stepper's clamp and exact first-order lag, replayed.
    clipped = np.clip(CMD, plant.c_min, plant.c_max)
    alpha = lag_alpha(plant.actuator_time_constant, scn.dt)
    applied = clipped if alpha == 1.0 else lfilter(
        [alpha], [1.0, alpha - 1.0], clipped, axis=0,
        zi=np.full((1, m), (1.0 - alpha) * plant.c_min))[0]
    res = SimResult(plant, float(scn.dt), np.arange(n_steps) * scn.dt, X[None], XD[None],
                    CMD[None], applied[None], z)
    return InprocRun(scn, plant, laws.CURVE, np.array(cset.cells[0][0].packed), {}, res,
                     v_noise, p_noise)
