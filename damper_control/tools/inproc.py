"""Running a :class:`~sim_plant.scenario.Scenario` in this process (no ROS here).

:func:`run_inproc` runs it with the batched kernel (the same step the DDS nodes use), in one
pass; :func:`prepare_inproc` and :meth:`InprocStream.parts` in parts of bounded size with the
same bits; a vehicle configuration (``plant_config``: real damper and sensors) runs sample
by sample (:func:`run_stepwise`). The run's description (the scenario, its law, road and
noise) is below, in :mod:`sim_plant.scenario` and :mod:`sim_plant.road`.
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from damper_control.core import damper_map as dmap, laws
from damper_control.core.estimator import VelocityEstimator
from damper_control.core.metrics import SUM_BLOCK
from sim_plant.hardware import make_stepper
from sim_plant.road import build_road, NoiseParts, RoadParts
from sim_plant.scenario import (controller_defaults, load_scenario_plant, n_steps_of,
                                reference_for, Scenario, sensor_noise, strategy_law)
from sim_plant.simulate import SimResult, simulate_batch


@dataclass(frozen=True)
class InprocRun:
    """The outcome of :func:`run_inproc`.

    The filled scenario, its plant and law, the batch result (P = 1) and the sensor noise
    the law saw (v_noise, p_noise: (N, m)). With real hardware (:func:`run_stepwise`) also
    ``measured``: what the sensors reported, ``position`` (N, m), ``velocity`` (N, m) or
    None (position only), ``zs_ddot`` (N, m), and what the controller made of it,
    ``v_estimate`` (N, m); ``currents`` (N, m) the valve currents commanded (None without
    a map). ``result.command`` is the law's coefficient, ``result.applied`` the valve's
    effective command (A with a map).
    """

    scenario: Scenario
    plant: object
    law: int
    params: np.ndarray
    description: dict
    result: object
    v_noise: np.ndarray
    p_noise: np.ndarray
    measured: Optional[dict] = None
    currents: Optional[np.ndarray] = None

    @property
    def n_steps(self):
        """Number of samples N of the run."""
        return self.v_noise.shape[0]

    def parts(self):
        """Yield the run as its one part ``(result, v_noise, p_noise)`` (InprocStream.parts)."""
        yield self.result, self.v_noise, self.p_noise


# Steps per part of a streamed run (16 384, ~16 s at 1 kHz: a few MB of series for the
# truck), a whole number of the streamed sums' blocks (core.metrics.SUM_BLOCK, 4096).
CHUNK_STEPS = 4 * SUM_BLOCK


@dataclass(frozen=True)
class InprocStream:
    """A run prepared to be simulated in parts (:meth:`parts`): the scenario, plant and law.

    Nothing of the run's length is held: each part's road and sensor noise are made as
    it is simulated (:class:`RoadParts`, :class:`NoiseParts`).
    """

    scenario: Scenario
    plant: object
    law: int
    params: np.ndarray
    description: dict

    @property
    def n_steps(self):
        """Number of samples N of the run."""
        return n_steps_of(self.scenario)

    def simulate(self, road, v_noise, k0=0, x0=None, c0=None):
        """Simulate from sample k0 on the road rows ``(k + 1, r)``: ``-> SimResult``.

        v_noise ``(k, m)``; x0, c0: the state and damping at k0 (None: the run's start).
        The clipped-LQ law keeps a state per damper, which the batched kernel has not: it
        runs sample by sample (:func:`run_inproc`), and this refuses it (ValueError).
        """
        if self.law == laws.CLIPPED_LQ:
            raise ValueError('clipped_lq runs sample by sample through the guard '
                             '(run_inproc), not in the batched kernel')
        return simulate_batch(self.plant, self.scenario.dt, road, self.law,
                              self.params[None, :], v_noise=v_noise,
                              c_ref=reference_for(self.plant, self.law, self.params), x0=x0,
                              c0=c0, k0=k0)

    def parts(self, n_steps=CHUNK_STEPS):
        """Yield the run as consecutive parts ``(SimResult, v_noise, p_noise)`` of <= n_steps.

        Each part starts where the last ended (state and damping in effect) on the road and
        noise the single pass draws, so the parts are the single pass's series cut up, bit
        for bit; only one part (and the road's pre-roll) is held at a time.
        """
        if isinstance(n_steps, bool) or not isinstance(n_steps, int) or n_steps < 1:
            raise ValueError(f'n_steps: expected an integer >= 1, got {n_steps!r}')
        road = RoadParts(self.scenario, self.plant, piece=n_steps)
        noise = NoiseParts(self.scenario, self.plant, self.n_steps)
        x0 = c0 = None
        for k0 in range(0, self.n_steps, n_steps):
            k1 = min(self.n_steps, k0 + n_steps)
            v_noise, p_noise = noise.window(k0, k1)
            res = self.simulate(road.rows(k0, k1), v_noise, k0, x0, c0)
            x0, c0 = res.x_end[0], res.applied_end[0]
            yield res, v_noise, p_noise


def prepare_inproc(scn):
    """Load the plant and law of a scenario: ``-> InprocStream``."""
    plant, scn = load_scenario_plant(scn)
    law, params, desc = strategy_law(scn, plant)
    return InprocStream(scn, plant, law, params, desc)


def run_inproc(scn):
    """Run a scenario in this process with the batched kernel, in one pass: ``-> InprocRun``.

    Holds the whole series, road and noise; :func:`prepare_inproc` and
    :meth:`InprocStream.parts` run it in parts of bounded size with the same bits. A vehicle
    configuration (hardware not ideal) runs sample by sample instead (:func:`run_stepwise`),
    and so does the clipped-LQ law, through the node's own guard
    (:func:`damper_control.tools.faulted.run_faulted` without faults: its Kalman filter is
    the node's, sample for sample).
    """
    st = prepare_inproc(scn)
    if st.law == laws.CLIPPED_LQ:
        from damper_control.tools.faulted import run_faulted
        return run_faulted(scn, faults=())
    z = build_road(st.scenario, st.plant)
    if not st.plant.hardware.ideal:
        return run_stepwise(st, z)
    v_noise, p_noise = sensor_noise(st.scenario, st.plant, z.shape[0] - 1)
    return InprocRun(st.scenario, st.plant, st.law, st.params, st.description,
                     st.simulate(z, v_noise), v_noise, p_noise)


def run_stepwise(st, road, control=None):
    """Run an :class:`InprocStream` sample by sample with its real hardware: ``-> InprocRun``.

    ``road``: the run's road ``(N + 1, r)`` (:func:`build_road`). ``control``: None for the
    law's coefficients, else a callable ``control(k, sample, v, c)`` that fills ``c (m,)``
    (N s/m) for sample k from the sensor sample and the controller's v_d ``v (m,)`` (a
    curve set's scheduler: :func:`damper_control.tools.drive.run_scheduled`).

    Per sample, what the controller node does with the same message: v_d from the sensor,
    or estimated from the positions (:class:`~damper_control.core.estimator.VelocityEstimator`,
    ``velocity_cutoff_hz`` of config/controller.yaml) when the sensor reports position
    only; the law's coefficient; with a damper map its valve current
    (:func:`damper_control.core.damper_map.currents_for_coefficients`). The plant is
    :class:`sim_plant.hardware.HardwareStepper`; its compiled batch twin
    (:func:`sim_plant.hardware.simulate_batch_hw`) gives the same bits.
    """
    scn, plant = st.scenario, st.plant
    m, n = plant.n_dampers, plant.n_states
    stepper = make_stepper(plant, scn.dt, road, seed=scn.seed,
                           c_ref=reference_for(plant, st.law, st.params))
    N = stepper.n_steps
    mp = plant.hardware.damper_map
    est = VelocityEstimator(m, float(controller_defaults()['velocity_cutoff_hz']))
    X, XD = np.empty((1, N, n)), np.empty((1, N, n))
    CMD, APP = np.empty((1, N, m)), np.empty((1, N, m))
    pos, zsa, v_est = np.empty((N, m)), np.empty((N, m)), np.empty((N, m))
    vel = np.empty((N, m)) if plant.hardware.ride_height_velocity else None
    cur = np.empty((N, m)) if mp is not None else None
    v, c = np.empty(m), np.empty(m)
    code, p = int(st.law), np.ascontiguousarray(st.params, dtype=np.float64)
    inverse = mp.inverse_arrays() if mp is not None else None
    for k in range(N):
        s = stepper.sample()
        X[0, k], XD[0, k] = stepper.x, stepper.xdot
        pos[k], zsa[k] = s.deflection, s.zs_ddot
        if s.v_d is None:
            est.update(s.deflection, int(round(k * scn.dt * 1e9)), v)
        else:
            v[:] = s.v_d
            if vel is not None:  # always: the stepper gives v_d only with a velocity sensor
                vel[k] = s.v_d
        v_est[k] = v
        if control is None:
            laws.commands(code, p, v, s.zs_dot, s.zs_ddot, s.zu_dot, float(plant.c_min),
                          float(plant.c_max), c)
        else:
            control(k, s, v, c)
        CMD[0, k] = c
        if inverse is None or cur is None:  # both are None exactly when mp is
            stepper.step(c)
        else:
            dmap.currents_for_coefficients(*inverse, v, c, cur[k])
            stepper.step(cur[k])
        APP[0, k] = stepper.applied
    res = SimResult(plant, float(scn.dt), np.arange(N) * scn.dt, X, XD, CMD, APP, road)
    zeros = np.zeros((N, m))
    return InprocRun(scn, plant, st.law, st.params, st.description, res, zeros, zeros,
                     {'position': pos, 'velocity': vel, 'zs_ddot': zsa, 'v_estimate': v_est},
                     cur)
