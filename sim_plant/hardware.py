"""The per-step plant with the real damper and sensors of a vehicle configuration.

:class:`HardwareStepper` has the interface of :class:`sim_plant.simulate.PlantStepper`
(``sample()`` at t_k, ``step(command)`` to t_{k+1}) for a plant whose
:class:`~sim_plant.models.Hardware` is not the ideal one:

1. measure at t_k: the damper force of the effective current in effect
   (``F = map(v_d, I_eff)``, or ``c_eff v_d`` without a map), the state derivative, and the
   sensor readings: ride height (deflection) through the ADC (noise, bias, quantization,
   held between its samples), v_d only if the configuration reports it, the sprung
   acceleration with the accelerometer's noise and bias;
2. the command (valve current in A with a map, else a coefficient in N s/m) enters the valve:
   delay, first-order lag and slew limit (:func:`damper_control.core.damper_map.valve_step`);
3. advance the state exactly for the reference damping ``c_ref`` plus the remaining force
   ``F(v_mid, I_eff) - c_ref v_mid`` held over the step, with v_mid the mid-step v_d
   predicted from the derivative with the new force: the discretization of the ideal
   kernel, with the force of the map in place of ``c v_d`` (a linear map gives the ideal
   kernel's series to rounding).

:func:`make_stepper` returns the ideal :class:`PlantStepper` when the hardware is ideal (the
bytes of today) and a :class:`HardwareStepper` otherwise.
"""

import numpy as np

from damper_control.core import damper_map as dmap, laws
from damper_control.core.curves import read_node_params
from damper_control.core.estimator import estimator_step, VelocityEstimator
from damper_control.core.jit import njit, prange
from damper_control.core.paths import config_path
from sim_plant.simulate import (_road2d, _rows, discretize, exact_update, initial_state,
                                PlantStepper, reference_damping, Sample, SimResult)


@njit(inline='always')
def _force(has_map, vel, cur, forces, dead, v, command):
    # Damper force (N): the map at the effective current, else the coefficient times v.
    if has_map:
        return dmap.map_force(vel, cur, forces, dead, v, command)
    return command * v


@njit
def _measure_hw(A, B_road, B_force, C_vd, x, r, has_map, vel, cur, forces, dead, i_eff,
                v_d, f_prev, xdot):
    """Fill v_d (m,), the force in effect f_prev (m,) and x' (n,) at state x, road r."""
    n = x.shape[0]
    m = C_vd.shape[0]
    for i in range(m):
        s = 0.0
        for j in range(n):
            s += C_vd[i, j] * x[j]
        v_d[i] = s
        f_prev[i] = _force(has_map, vel, cur, forces, dead, s, i_eff[i])
    for j in range(n):
        s = 0.0
        for q in range(n):
            s += A[j, q] * x[q]
        for q in range(r.shape[0]):
            s += B_road[j, q] * r[q]
        for i in range(m):
            s += B_force[j, i] * f_prev[i]
        xdot[j] = s


@njit
def _advance_hw(Phi, G0, G1, Gf, B_force, C_vd, x, r0, r1, has_map, vel, cur, forces, dead,
                i_new, c_ref, v_d, f_prev, xdot, dt, x_next, f_new, dforce):
    """One step from x to x_next (n,) with the new effective command i_new (m,)."""
    n = x.shape[0]
    m = i_new.shape[0]
    for i in range(m):
        f_new[i] = _force(has_map, vel, cur, forces, dead, v_d[i], i_new[i])
    for i in range(m):
        dv = 0.0
        for j in range(n):
            xd = xdot[j]
            for q in range(m):
                xd += B_force[j, q] * (f_new[q] - f_prev[q])
            dv += C_vd[i, j] * xd
        v_mid = v_d[i] + 0.5 * dt * dv
        dforce[i] = _force(has_map, vel, cur, forces, dead, v_mid, i_new[i]) \
            - c_ref[i] * v_mid
    exact_update(Phi, G0, G1, Gf, x, r0, r1, dforce, x_next)


def sensor_draws(seed, n_steps, m):
    """Standard-normal draws of the ride-height ADC and the accelerometers, (n_steps, m) each.

    From generators seeded (seed, 2) and (seed, 3): road and the ideal sensor noise
    (seed, 1) stay the same with or without them.
    """
    adc = np.random.default_rng([seed, 2]).standard_normal((n_steps, m))
    acc = np.random.default_rng([seed, 3]).standard_normal((n_steps, m))
    return adc, acc


def command_range(plant):
    """Return the command limits ``(lo, hi)``: [0 A, I_max] with a map, else [c_min, c_max].

    0 A is the de-energized valve (what a dead controller leaves); the inverse never
    commands below I_min.
    """
    mp = plant.hardware.damper_map
    if mp is None:
        return float(plant.c_min), float(plant.c_max)
    return 0.0, mp.current_max


def initial_command(plant):
    """Return the command in effect before the first one: the softest, c_min or its current.

    With a map the softest current: I_min when stiffening, I_max when softening.
    """
    mp = plant.hardware.damper_map
    return float(plant.c_min) if mp is None else mp.softest_current


class HardwareStepper(PlantStepper):
    """The closed-loop step of one copy with the real damper and sensors (module docstring).

    ``adc_noise`` / ``accel_noise`` ``(N, m)``: standard-normal draws (:func:`sensor_draws`),
    scaled here by the configuration's standard deviations. ``applied`` is the effective
    command (A or N s/m) of the latest step, ``force`` the damper force in effect at the
    latest sample (N). Road, discretization, state and ``x`` / ``xdot`` / ``done`` as
    :class:`~sim_plant.simulate.PlantStepper`.
    """

    def __init__(self, plant, dt, road, *, c_ref=None, adc_noise=None, accel_noise=None,
                 x0=None):
        super().__init__(plant, dt, road, c_ref=c_ref, x0=x0)
        hw = plant.hardware
        self.hardware = hw
        m = plant.n_dampers
        zeros = np.zeros((self.n_steps, m))
        self._adc_noise = zeros if adc_noise is None else np.asarray(adc_noise, np.float64)
        self._acc_noise = zeros if accel_noise is None else np.asarray(accel_noise, np.float64)
        mp = hw.damper_map
        self._has_map = mp is not None
        if mp is None:
            mp = dmap.linear_map(plant.c_min, plant.c_max)  # unused arrays of the right type
        self._map = (mp.velocities, mp.currents, mp.forces, mp.deenergized)
        self._lo, self._hi = command_range(plant)
        self.valve = dmap.ValveState(hw.valve, m, dt, initial_command(plant))
        adc = hw.ride_height
        self._adc = (adc.noise_std, adc.bias, adc.lo, adc.resolution, float(adc.n_codes),
                     adc.sample_period)
        self._f = np.empty(m)
        self._f_new = np.empty(m)
        self._cmd = np.empty(m)
        self.applied = self.valve.i_eff.copy()
        self._reading = np.empty(m)

    @property
    def force(self):
        """Damper force in effect at the latest sample ``(m,)`` (N)."""
        return self._f.copy()

    @property
    def v_d(self):
        """True damper relative velocity at the latest sample ``(m,)`` (m/s)."""
        return self._v.copy()

    def sample(self):
        """Measure at t_k: ``-> Sample`` (v_d None when the sensor reports position only)."""
        pl = self.plant
        _measure_hw(pl.A, pl.B_road, pl.B_force, pl.C_vd, self.x, self._road[self.k],
                    self._has_map, *self._map, self.valve.i_eff, self._v, self._f,
                    self._xdot)
        self._measured = True
        k = self.k
        std, bias, lo, step, n_codes, period = self._adc
        if k % period == 0:
            defl = pl.C_defl @ self.x
            for i in range(pl.n_dampers):
                self._reading[i] = dmap.adc_measure(defl[i], std * self._adc_noise[k, i],
                                                    bias, lo, step, n_codes)
        hw = self.hardware
        # Body motion summed as the ideal stepper and the bags sum it (simulate.measured).
        m = pl.n_dampers
        zs, acc, zu, zu_ddot = np.empty(m), np.empty(m), np.empty(m), np.empty(m)
        _rows(pl.C_zs_vel, self.x, zs)
        _rows(pl.C_zs_vel, self._xdot, acc)
        _rows(pl.C_zu_vel, self.x, zu)
        _rows(pl.C_zu_vel, self._xdot, zu_ddot)
        acc += hw.accel_bias + hw.accel_noise_std * self._acc_noise[k]
        return Sample(k, k * self.dt, self._reading.copy(),
                      self._v.copy() if hw.ride_height_velocity else None,
                      zs, acc, zu, pl.C_body @ self._xdot, zu_ddot)

    def step(self, command):
        """Apply ``command`` (m,) (A with a map, else N s/m; clamped) and advance."""
        if self.done:
            raise RuntimeError('plant: simulation already at its end')
        if not self._measured:
            self.sample()
        pl = self.plant
        c = np.asarray(command, dtype=np.float64)
        lo, hi = self._lo, self._hi
        for i in range(pl.n_dampers):
            ci = c[i]
            self._cmd[i] = lo if not ci >= lo else min(ci, hi)
        self.valve.step(self._cmd, self.applied)
        d = self._disc
        _advance_hw(d.Phi[0], d.G_road0[0], d.G_road1[0], d.G_force[0], pl.B_force, pl.C_vd,
                    self.x, self._road[self.k], self._road[self.k + 1], self._has_map,
                    *self._map, self.applied, d.c_ref[0], self._v, self._f, self._xdot,
                    self.dt, self._xn, self._f_new, self._df)
        self.x, self._xn = self._xn, self.x
        self.k += 1
        self._measured = False
        if not np.all(np.isfinite(self.x)) or np.max(np.abs(self.x)) > 1e3:
            raise FloatingPointError(f'plant diverged at t = {self.k * self.dt:.6f} s '
                                     f'(state {self.x.tolist()})')


def make_stepper(plant, dt, road, *, seed=0, c_ref=None, v_noise=None, p_noise=None):
    """Return the per-step plant: :class:`PlantStepper` when the hardware is ideal.

    Otherwise a :class:`HardwareStepper` with the sensor draws of ``seed``
    (:func:`sensor_draws`); v_noise / p_noise are the ideal sensors' noise (N, m).
    """
    if plant.hardware.ideal:
        return PlantStepper(plant, dt, road, c_ref=c_ref, v_noise=v_noise, p_noise=p_noise)
    n = np.asarray(road).shape[0] - 1
    adc, acc = sensor_draws(seed, n, plant.n_dampers)
    return HardwareStepper(plant, dt, road, c_ref=c_ref, adc_noise=adc, accel_noise=acc)


@njit(parallel=True)
def _batch_kernel_hw(A, B_road, B_force, C_vd, C_defl, C_zs, C_zu, Phi, G0, G1, Gf, c_ref,
                     law, params, c_min, c_max, has_map, vel, cur, forces, dead, soft, v_ref,
                     delay, alpha, max_step, lo_cmd, hi_cmd, i0, adc_std, adc_bias, adc_lo,
                     adc_step, adc_codes, period, ride_velocity, acc_std, acc_bias, est_tau,
                     est_gap_ns, road, stamps, adc_noise, acc_noise, x0, dt, X, XD, CMD, CUR, APP):
    P = params.shape[0]
    N = road.shape[0] - 1
    n = x0.shape[0]
    m = C_vd.shape[0]
    for p in prange(P):
        x = x0.copy()
        x_next = np.empty(n)
        xdot = np.empty(n)
        v_d = np.empty(m)
        f_prev = np.empty(m)
        f_new = np.empty(m)
        dforce = np.empty(m)
        zs_dot = np.empty(m)
        zs_ddot = np.empty(m)
        zu_dot = np.empty(m)
        reading = np.empty(m)
        v_meas = np.zeros(m)
        est_x = np.zeros(m)
        est_y = np.zeros(m)
        c_cmd = np.empty(m)
        cmd = np.empty(m)
        applied = np.empty(m)
        buf = np.full((delay, m), i0)
        head = 0
        i_eff = np.full(m, i0)
        pp = params[p]
        for k in range(N):
            _measure_hw(A, B_road, B_force, C_vd, x, road[k], has_map, vel, cur, forces,
                        dead, i_eff, v_d, f_prev, xdot)
            for i in range(m):
                if k % period == 0:
                    d = 0.0
                    for j in range(n):
                        d += C_defl[i, j] * x[j]
                    reading[i] = dmap.adc_measure(d, adc_std * adc_noise[k, i], adc_bias,
                                                  adc_lo, adc_step, adc_codes)
                a = 0.0
                b = 0.0
                g = 0.0
                for j in range(n):
                    a += C_zs[i, j] * x[j]
                    b += C_zu[i, j] * x[j]
                    g += C_zs[i, j] * xdot[j]
                zs_dot[i] = a
                zu_dot[i] = b
                zs_ddot[i] = g + (acc_bias + acc_std * acc_noise[k, i])
            if ride_velocity:
                for i in range(m):
                    v_meas[i] = v_d[i]
            else:
                # The controller's estimator (core.estimator): gap 0 primes it at k = 0.
                gap = stamps[k] - stamps[k - 1] if k > 0 else 0
                estimator_step(est_x, est_y, reading, gap, est_gap_ns, est_tau, v_meas)
            laws.commands(law, pp, v_meas, zs_dot, zs_ddot, zu_dot, c_min, c_max, c_cmd)
            for i in range(m):
                if has_map:
                    ci = dmap.current_for_coefficient(vel, cur, forces, soft, v_ref,
                                                      v_meas[i], c_cmd[i])
                else:
                    ci = c_cmd[i]
                CUR[p, k, i] = ci
                cmd[i] = lo_cmd if not ci >= lo_cmd else min(ci, hi_cmd)
            head = dmap.valve_step(cmd, buf, head, i_eff, alpha, max_step, applied)
            for j in range(n):
                X[p, k, j] = x[j]
                XD[p, k, j] = xdot[j]
            for i in range(m):
                CMD[p, k, i] = c_cmd[i]
                APP[p, k, i] = applied[i]
            _advance_hw(Phi[p], G0[p], G1[p], Gf[p], B_force, C_vd, x, road[k], road[k + 1],
                        has_map, vel, cur, forces, dead, applied, c_ref[p], v_d, f_prev, xdot,
                        dt, x_next, f_new, dforce)
            for j in range(n):
                x[j] = x_next[j]


def simulate_batch_hw(plant, dt, road, law, params, *, seed, c_ref=None, cutoff_hz=None):
    """Simulate P copies of the closed loop with the real hardware on one road.

    The compiled counterpart of :func:`damper_control.tools.inproc.run_stepwise`: per
    sample the sensors (ADC, accelerometer), the controller's estimate of v_d (position-only
    sensor; ``cutoff_hz`` default config/controller.yaml's), the law, the map's inverse,
    the valve and the plant step of :class:`HardwareStepper`. road ``(N + 1, r)``, params
    ``(P, n_params)``, seed: the sensor draws (:func:`sensor_draws`). Returns
    ``(SimResult, currents (P, N, m))``; currents are the commands before the valve (A with
    a map, else the coefficients).
    """
    road = _road2d(plant, road)
    params = np.ascontiguousarray(np.atleast_2d(np.asarray(params, dtype=np.float64)))
    P, N = params.shape[0], road.shape[0] - 1
    n, m = plant.n_states, plant.n_dampers
    hw = plant.hardware
    if c_ref is None:
        c_ref = reference_damping(plant, law, params)
    disc = discretize(plant, dt, c_ref)
    if cutoff_hz is None:
        cutoff_hz = float(read_node_params(config_path('controller.yaml'),
                                           'controller_node')['velocity_cutoff_hz'])
    est = VelocityEstimator(m, cutoff_hz)  # its time constant and gap limit
    adc_noise, acc_noise = sensor_draws(seed, N, m)
    mp = hw.damper_map if hw.damper_map is not None else dmap.linear_map(plant.c_min,
                                                                         plant.c_max)
    lo, hi = command_range(plant)
    adc = hw.ride_height
    valve = dmap.ValveState(hw.valve, m, dt, 0.0)
    stamps = np.round(np.arange(N) * dt * 1e9).astype(np.int64)
    X, XD = np.empty((P, N, n)), np.empty((P, N, n))
    CMD, CUR, APP = np.empty((P, N, m)), np.empty((P, N, m)), np.empty((P, N, m))
    _batch_kernel_hw(
        plant.A, plant.B_road, plant.B_force, plant.C_vd, plant.C_defl, plant.C_zs_vel,
        plant.C_zu_vel, disc.Phi, disc.G_road0, disc.G_road1, disc.G_force, disc.c_ref,
        int(law), params, float(plant.c_min), float(plant.c_max), hw.damper_map is not None,
        mp.velocities, mp.currents, mp.forces, mp.deenergized, mp.softening, float(mp.v_ref),
        hw.valve.command_delay, valve.alpha, valve.max_step, lo, hi, initial_command(plant),
        adc.noise_std, adc.bias, adc.lo, adc.resolution, float(adc.n_codes), adc.sample_period,
        hw.ride_height_velocity, hw.accel_noise_std, hw.accel_bias,
        est.tau, est.max_gap_ns, road, stamps, adc_noise, acc_noise,
        initial_state(plant, road), float(dt), X, XD, CMD, CUR, APP)
    return SimResult(plant, float(dt), np.arange(N) * dt, X, XD, CMD, APP, road), CUR


# Bytes of series one chunk of particles may hold in vehicle_figures (x and x' of P copies).
FIGURES_CHUNK_BYTES = 1 << 28


def vehicle_figures(plant, dt, roads, seeds, law, params, discard_s):
    """Return the optimizer's figures of P copies on a vehicle configuration (road means).

    roads ``(K, N + 1, r)`` with their seeds ``(K,)`` (the sensor draws of each road,
    :func:`sensor_draws`), params ``(P, n_params)``, the first ``discard_s`` s left out.
    Per road :func:`simulate_batch_hw` (the compiled loop, particles in parallel; the
    reference damping mid-range, as a curve's), in chunks of particles whose series fit
    :data:`FIGURES_CHUNK_BYTES`, then :mod:`damper_control.core.metrics` on the series:
    comfort (Wk RMS of the heave, or the body's overall VTV when the model has roll and
    pitch), the worst damper's travel RMS and the worst tyre's dynamic load RMS.
    Returns ``(comfort, travel, tyre)``, each ``(P,)``.
    """
    from damper_control.core import metrics
    params = np.ascontiguousarray(np.atleast_2d(params), dtype=np.float64)
    n_p, m = params.shape[0], plant.n_dampers
    fs = 1.0 / dt
    n_drop = int(round(discard_s * fs))
    rotation = bool(np.any(plant.C_body[1:]))
    out = np.zeros((3, n_p))
    per_copy = 16.0 * roads.shape[1] * (plant.n_states + m)
    chunk = max(1, int(FIGURES_CHUNK_BYTES // per_copy))
    for road, seed in zip(roads, seeds):
        for a in range(0, n_p, chunk):
            b = min(n_p, a + chunk)
            c_ref = np.full((b - a, m), 0.5 * (plant.c_min + plant.c_max))
            res = simulate_batch_hw(plant, dt, road, law, params[a:b], seed=int(seed),
                                    c_ref=c_ref)[0]
            if rotation:
                body = res.body_accel
                out[0, a:b] += metrics.body_vtv(body[..., 0], body[..., 1], body[..., 2], fs,
                                                discard_s)[0]
            else:
                out[0, a:b] += metrics.weighted_rms(res.sprung_accel, fs, 'Wk', discard_s)
            out[1, a:b] += np.max(metrics.rms(res.deflection[:, n_drop:, :], axis=1), axis=1)
            out[2, a:b] += np.max(metrics.rms(res.tyre_load[:, n_drop:, :], axis=1), axis=1)
    return tuple(out / len(roads))
