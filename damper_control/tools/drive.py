"""Road-adaptive drives: a curve set scheduled by the online road estimate, in this process.

:func:`run_scheduled` runs a :class:`~sim_plant.scenario.Scenario` whose curve
file is a curve set (``curve_set:``) through the same per-step plant the DDS plant node
uses (:class:`sim_plant.simulate.PlantStepper`) with the commands of
:class:`damper_control.core.road_estimate.RoadScheduler`: the estimate from the ride-height
signals and the commanded damping, the speed from the scenario (the route's segment speed,
else ``speed_kmh``). ``oracle=True`` gives the scheduler the route's true class instead of
the estimate (the same blending). The result is an :class:`~damper_control.tools.inproc.InprocRun`
(so the bag writer and the metrics take it as they are) and a :class:`RoadTrace` per block.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np
from scipy.signal import lfilter

from damper_control.bag.topics import stamp_ns
from damper_control.core import laws
from damper_control.core import road_estimate as re
from damper_control.core.road_schedule import prefer_shipped, schedule_params
from damper_control.tools.inproc import InprocRun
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


def run_scheduled(scn, oracle=False, params=None, table=None, z=None):
    """Run a curve-set scenario with the road scheduler: ``-> (InprocRun, RoadTrace)``.

    ``params`` (ScheduleParams) defaults to config/controller.yaml; ``table`` (the plant's
    :func:`~damper_control.core.road_estimate.response_table`) is built when not given.
    ``oracle``: True gives the route's true class, a number a fixed class coordinate (the
    true Gq of a road made another way). ``z`` (N + 1, r): the road in place of the
    scenario's (e.g. a scaled one, or one with an event; the scenario still gives speed and
    noise).
    """
    plant, scn = load_scenario_plant(scn)
    cset = load_schedule(scn, plant)
    params = schedule_params() if params is None else params
    # The shipped table where it is the plant's: the node's, bit for bit on any machine.
    table = prefer_shipped(scn.model, re.response_table(plant)) if table is None else table
    z = build_road(scn, plant) if z is None else z
    n_steps, m = z.shape[0] - 1, plant.n_dampers
    v_noise, p_noise = sensor_noise(scn, plant, n_steps)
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
    c_ref = np.full((1, m), 0.5 * (plant.c_min + plant.c_max))
    stepper = PlantStepper(plant, scn.dt, z, c_ref=c_ref, v_noise=v_noise, p_noise=p_noise)
    sched = re.RoadScheduler(cset, table, m, scn.dt, params)
    X = np.empty((n_steps, plant.n_states))
    XD = np.empty_like(X)
    CMD = np.empty((n_steps, m))
    nb = sched.estimator.n_block
    trace: tuple[list, ...]  # t, gq, grade, fallback, q per block
    trace = ([], [], [], [], [])
    out = np.empty(m)
    for k in range(n_steps):
        # Sensor time as a node reads it from the header stamp (ns): the same float, so
        # that the scheduler's time comparisons (dwell, staleness) agree with controller_node.
        t = stamp_ns(k, scn.dt) * 1e-9
        sample = stepper.sample()
        X[k] = stepper.x
        XD[k] = stepper.xdot
        if grades is not None and (k == 0 or grades[k] != grades[k - 1]):
            sched.set_oracle(grades[k])
        sched.set_speed(t, speed[k])
        CMD[k] = sched.command(t, sample.deflection, sample.v_d, out)
        stepper.step(out)
        if k % nb == nb - 1:
            for lst, val in zip(trace, (t, sched.gq, sched.grade, sched.fallback, sched.q)):
                lst.append(val)
    # The applied damping: the stepper's clamp and exact first-order lag, replayed.
    clipped = np.clip(CMD, plant.c_min, plant.c_max)
    alpha = lag_alpha(plant.actuator_time_constant, scn.dt)
    applied = clipped if alpha == 1.0 else lfilter(
        [alpha], [1.0, alpha - 1.0], clipped, axis=0,
        zi=np.full((1, m), (1.0 - alpha) * plant.c_min))[0]
    res = SimResult(plant, float(scn.dt), np.arange(n_steps) * scn.dt, X[None], XD[None],
                    CMD[None], applied[None], z)
    desc = dict(schedule_description(scn, cset, oracle), road_switches=sched.switches)
    run = InprocRun(scn, plant, laws.CURVE, np.array(cset.cells[0][0].packed), desc, res,
                    v_noise, p_noise)
    t_, gq, grade, fallback, q = (np.array(x) for x in trace)
    tr = RoadTrace(t_, gq, grade, fallback, sched.switches, q, sched.estimator.events)
    return run, tr
