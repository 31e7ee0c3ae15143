"""The simulation kernel: one closed-loop step, batched over particles, and a per-step plant.

Discretisation (exact where the model is linear): the state matrix includes a reference
damping ``c_ref`` per damper, ``A_ref = A + B_force diag(c_ref) C_vd``, and is integrated
exactly by the matrix exponential with the road as a first-order hold (piecewise linear
between samples). The remaining damper force ``(c - c_ref) v_d`` is held over the step
(zero-order hold) with ``v_d`` predicted at mid-step from the current derivative, so a
passive damper equal to ``c_ref`` is integrated exactly and any other command to second
order. Never forward Euler.

One step k, the same in every transport (inproc loop, DDS plant node, batched kernel):

1. measure at t_k: v_d, deflection, sprung and unsprung velocity, sprung acceleration
   (with the force of the command still in effect, so the measurement is causal);
2. the law gives c_k (clamped to [c_min, c_max]); a first-order actuator lag (exact) turns
   it into the applied coefficient;
3. advance the state to t_{k+1}.

:func:`simulate_batch` runs P copies (particles, laws) on one road in one compiled loop;
:class:`PlantStepper` runs the same step for one copy, with the command supplied from
outside (a controller node). A test holds them together.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy.linalg import expm

from damper_control.core import laws
from damper_control.core.jit import njit, prange


@dataclass(frozen=True)
class Discretization:
    """Per-copy step matrices for time step dt.

    Phi (P, n, n), G_road0 / G_road1 (P, n, r), G_force (P, n, m), c_ref (P, m).
    """

    dt: float
    Phi: np.ndarray
    G_road0: np.ndarray
    G_road1: np.ndarray
    G_force: np.ndarray
    c_ref: np.ndarray


def hold_integrals(a, b, dt):
    """Exact step of ``x' = a x + b u`` over dt: ``-> (Phi (n, n), G_zoh, G_foh (n, k))``.

    ``x_{k+1} = Phi x_k + G_zoh u_k + G_foh (u_{k+1} - u_k)`` for u piecewise linear
    between samples (first-order hold); with u held (zero-order hold) the last term drops.
    """
    n, k = b.shape
    # expm of [[A dt, B dt, 0], [0, 0, I], [0, 0, 0]] gives the ZOH and FOH integrals.
    big = np.zeros((n + 2 * k, n + 2 * k))
    big[:n, :n] = a * dt
    big[:n, n:n + k] = b * dt
    big[n:n + k, n + k:] = np.eye(k)
    e = expm(big)
    return e[:n, :n], e[:n, n:n + k], e[:n, n + k:]


def discretize(plant, dt, c_ref):
    """Exact step matrices for reference dampings ``c_ref (P, m) -> Discretization``."""
    c_ref = np.atleast_2d(np.asarray(c_ref, dtype=np.float64))
    r = plant.n_road
    P = c_ref.shape[0]
    out = {k: [] for k in ('Phi', 'G0', 'G1', 'Gf')}
    cache = {}
    for p in range(P):
        key = c_ref[p].tobytes()
        if key not in cache:
            a_ref = plant.closed_loop_A(c_ref[p])
            phi, ga, gb = hold_integrals(a_ref, np.hstack((plant.B_road, plant.B_force)), dt)
            cache[key] = (phi, ga[:, :r], gb[:, :r], ga[:, r:])
        for name, val in zip(('Phi', 'G0', 'G1', 'Gf'), cache[key]):
            out[name].append(val)
    return Discretization(
        dt=float(dt), Phi=np.ascontiguousarray(out['Phi']), G_road0=np.ascontiguousarray(
            out['G0']), G_road1=np.ascontiguousarray(out['G1']),
        G_force=np.ascontiguousarray(out['Gf']), c_ref=np.ascontiguousarray(c_ref))


@njit(inline='always')
def _measure(A, B_road, B_force, C_vd, C_zs, C_zu, x, r, c_prev, v_d, zs_dot, zs_ddot,
             zu_dot, xdot):
    """Fill the measurement arrays for state x (n,) and road r (r,); returns nothing."""
    n = x.shape[0]
    m = C_vd.shape[0]
    for i in range(m):
        s = 0.0
        a = 0.0
        b = 0.0
        for j in range(n):
            s += C_vd[i, j] * x[j]
            a += C_zs[i, j] * x[j]
            b += C_zu[i, j] * x[j]
        v_d[i] = s
        zs_dot[i] = a
        zu_dot[i] = b
    for j in range(n):
        s = 0.0
        for q in range(n):
            s += A[j, q] * x[q]
        for q in range(r.shape[0]):
            s += B_road[j, q] * r[q]
        for i in range(m):
            s += B_force[j, i] * c_prev[i] * v_d[i]
        xdot[j] = s
    for i in range(m):
        s = 0.0
        for j in range(n):
            s += C_zs[i, j] * xdot[j]
        zs_ddot[i] = s


def measured(C, series):
    """Apply ``C (q, n)`` to every state of ``series (..., n)`` as the kernel does: ``(..., q)``.

    The sum runs over n in index order, one rounding per product and per addition, exactly
    as :func:`_measure` (and :func:`_rows`, one state) sum it for the law; numpy's matrix
    product groups and fuses the terms otherwise, a few ulps off where a row of C has more
    than two non-zero terms (the truck).
    """
    series = np.asarray(series, dtype=np.float64)
    out = np.empty(series.shape[:-1] + (C.shape[0],))
    for i in range(C.shape[0]):
        s = np.zeros(series.shape[:-1])
        for j in range(C.shape[1]):
            s += C[i, j] * series[..., j]
        out[..., i] = s
    return out


@njit
def _rows(C, x, out):
    """``out (q,) = C (q, n) x (n,)`` summed as :func:`_measure` sums (see :func:`measured`)."""
    for i in range(C.shape[0]):
        s = 0.0
        for j in range(x.shape[0]):
            s += C[i, j] * x[j]
        out[i] = s


@njit(inline='always')
def _advance(Phi, G0, G1, Gf, B_force, C_vd, x, r0, r1, c_app, c_prev, c_ref, v_d, xdot,
             dt, x_next, dforce):
    """One exact-linear step from x to x_next (both (n,)) with applied damping c_app (m,)."""
    n = x.shape[0]
    m = c_app.shape[0]
    for i in range(m):
        # Mid-step relative velocity: v_d + dt/2 * d(v_d)/dt with the new force in effect.
        dv = 0.0
        for j in range(n):
            xd = xdot[j]
            for q in range(m):
                xd += B_force[j, q] * (c_app[q] - c_prev[q]) * v_d[q]
            dv += C_vd[i, j] * xd
        dforce[i] = (c_app[i] - c_ref[i]) * (v_d[i] + 0.5 * dt * dv)
    exact_update(Phi, G0, G1, Gf, x, r0, r1, dforce, x_next)


@njit(inline='always')
def exact_update(Phi, G0, G1, Gf, x, r0, r1, dforce, x_next):
    """Take the exact part of a step: ``x_next = Phi x + G0 r0 + G1 (r1 - r0) + Gf dforce``.

    x, x_next ``(n,)``, road samples r0, r1 ``(r,)``, the held damper force beyond the
    reference damping dforce ``(m,)`` (N). One sum per state, in this order (the state, the
    road, the dampers): the ideal step (:func:`_advance`) and the vehicle step
    (:func:`sim_plant.hardware._advance_hw`) both end with it.
    """
    n = x.shape[0]
    for j in range(n):
        s = 0.0
        for q in range(n):
            s += Phi[j, q] * x[q]
        for q in range(r0.shape[0]):
            s += G0[j, q] * r0[q] + G1[j, q] * (r1[q] - r0[q])
        for i in range(dforce.shape[0]):
            s += Gf[j, i] * dforce[i]
        x_next[j] = s


@njit(inline='always')
def _lag(c_cmd, c_prev, lag_alpha, c_app):
    for i in range(c_cmd.shape[0]):
        c_app[i] = c_prev[i] + lag_alpha * (c_cmd[i] - c_prev[i])


@njit(parallel=True)
def _batch_kernel(A, B_road, B_force, C_vd, C_zs, C_zu, Phi, G0, G1, Gf, c_ref, law, params,
                  c_min, c_max, lag_alpha, road, v_noise, x0, c0, dt, X, XD, CMD, CAPP, XE,
                  CE):
    P = params.shape[0]
    N = road.shape[0] - 1
    n = x0.shape[1]
    m = C_vd.shape[0]
    # Copies are independent: one per thread (prange), each with its own scratch arrays.
    for p in prange(P):
        x = x0[p].copy()
        x_next = np.empty(n)
        xdot = np.empty(n)
        v_d = np.empty(m)
        v_meas = np.empty(m)
        zs_dot = np.empty(m)
        zs_ddot = np.empty(m)
        zu_dot = np.empty(m)
        c_prev = c0[p].copy()
        c_cmd = np.empty(m)
        c_app = np.empty(m)
        dforce = np.empty(m)
        pp = params[p]
        for k in range(N):
            _measure(A, B_road, B_force, C_vd, C_zs, C_zu, x, road[k], c_prev, v_d, zs_dot,
                     zs_ddot, zu_dot, xdot)
            for i in range(m):
                v_meas[i] = v_d[i] + v_noise[k, i]
            laws.commands(law, pp, v_meas, zs_dot, zs_ddot, zu_dot, c_min, c_max, c_cmd)
            _lag(c_cmd, c_prev, lag_alpha, c_app)
            for j in range(n):
                X[p, k, j] = x[j]
                XD[p, k, j] = xdot[j]
            for i in range(m):
                CMD[p, k, i] = c_cmd[i]
                CAPP[p, k, i] = c_app[i]
            _advance(Phi[p], G0[p], G1[p], Gf[p], B_force, C_vd, x, road[k], road[k + 1],
                     c_app, c_prev, c_ref[p], v_d, xdot, dt, x_next, dforce)
            for j in range(n):
                x[j] = x_next[j]
            for i in range(m):
                c_prev[i] = c_app[i]
        # Where the run ends: the start of a run that continues it (chunked long runs).
        for j in range(n):
            XE[p, j] = x[j]
        for i in range(m):
            CE[p, i] = c_prev[i]


def lag_alpha(tau, dt):
    """Exact first-order lag factor over one step: 1 - exp(-dt/tau) (1 when tau = 0)."""
    return 1.0 if tau <= 0 else 1.0 - math.exp(-dt / tau)


@dataclass(frozen=True)
class SimResult:
    """Time series of a batch: t (N,), x / xdot (P, N, n), command / applied (P, N, m).

    Sample k is the state at t_k = k dt and the command computed from it. x_end (P, n) and
    applied_end (P, m): the state at t_N and the damping then in effect, from which
    :func:`simulate_batch` (``x0``, ``c0``) continues the run bit for bit.
    """

    plant: object
    dt: float
    t: np.ndarray
    x: np.ndarray
    xdot: np.ndarray
    command: np.ndarray
    applied: np.ndarray
    road: np.ndarray
    x_end: np.ndarray = None
    applied_end: np.ndarray = None

    @property
    def body_accel(self):
        """Return body heave, roll, pitch accelerations ``(P, N, 3)`` (m/s^2, rad/s^2)."""
        return self.xdot @ self.plant.C_body.T

    @property
    def sprung_accel(self):
        """Return the heave acceleration of the sprung mass ``(P, N)`` (m/s^2)."""
        return self.xdot @ self.plant.C_body[0]

    @property
    def deflection(self):
        """Damper deflection from static ``(P, N, m)`` (m, extension positive)."""
        return measured(self.plant.C_defl, self.x)

    def measure(self, C, of='x'):
        """Apply ``C (q, n)`` to x (or ``of='xdot'``: x') of every sample: ``-> (P, N, q)``.

        Summed as the kernel and :class:`PlantStepper` sum their measurements
        (:func:`measured`).
        """
        return measured(C, self.x if of == 'x' else self.xdot)

    @property
    def v_d(self):
        """Damper relative velocity ``(P, N, m)`` (m/s, extension positive), as the law saw it.

        Summed as the kernel sums it (:func:`measured`): plus the sensor noise, the very
        value the law was given.
        """
        return measured(self.plant.C_vd, self.x)

    @property
    def tyre_load(self):
        """Dynamic tyre load ``(P, N, r)`` (N)."""
        return self.x @ self.plant.C_tyre.T + self.road[:-1] * self.plant.D_tyre


def reference_damping(plant, law, params):
    """Return the default c_ref per copy ``(P, m)``: the passive value, else mid-range."""
    params = np.atleast_2d(params)
    if law == laws.PASSIVE:
        c = np.clip(params[:, 0], plant.c_min, plant.c_max)
    else:
        c = np.full(params.shape[0], 0.5 * (plant.c_min + plant.c_max))
    return np.repeat(c[:, None], plant.n_dampers, axis=1)


def initial_state(plant, road):
    """Return the static equilibrium on the first road sample: ``(N+1, r) -> (n,)``."""
    return plant.static_state(road[0])


def simulate_batch(plant, dt, road, law, params, *, v_noise=None, c_ref=None, x0=None,
                   c0=None, k0=0):
    """Simulate P copies of the closed loop on one road realization.

    road: ``(N + 1, r)`` heights (m) at t_0..t_N (a 1-D track is taken as r = 1);
    law: integer code (:mod:`damper_control.core.laws`); params: ``(P, n_params)``, one law
    parameter vector per copy; v_noise: ``(N, m)`` added to the measured v_d; c_ref:
    ``(P, m)`` reference damping of the exact part (default :func:`reference_damping`);
    x0 ``(n,)`` or ``(P, n)``: the start (default the static equilibrium on road[0]); c0
    ``(m,)`` or ``(P, m)``: the damping in effect at the start (default c_min); k0: the index
    of sample 0 (its time is k0 dt). A run continued from ``x_end``, ``applied_end`` of the
    result of its first part gives the same bits as one run. Returns a :class:`SimResult`
    with N samples.
    """
    road = _road2d(plant, road)
    params = np.ascontiguousarray(np.atleast_2d(np.asarray(params, dtype=np.float64)))
    P, N = params.shape[0], road.shape[0] - 1
    n, m = plant.n_states, plant.n_dampers
    if c_ref is None:
        c_ref = reference_damping(plant, law, params)
    disc = discretize(plant, dt, c_ref)
    if v_noise is None:
        v_noise = np.zeros((N, m))
    v_noise = np.ascontiguousarray(v_noise, dtype=np.float64)
    if v_noise.shape != (N, m):
        raise ValueError(f'v_noise: shape {v_noise.shape}, expected {(N, m)}')
    x0 = initial_state(plant, road) if x0 is None else x0
    x0 = np.ascontiguousarray(np.broadcast_to(np.asarray(x0, dtype=np.float64), (P, n)))
    c0 = np.ascontiguousarray(np.broadcast_to(np.asarray(
        plant.c_min if c0 is None else c0, dtype=np.float64), (P, m)))
    X = np.empty((P, N, n))
    XD = np.empty((P, N, n))
    CMD = np.empty((P, N, m))
    CAPP = np.empty((P, N, m))
    XE = np.empty((P, n))
    CE = np.empty((P, m))
    _batch_kernel(plant.A, plant.B_road, plant.B_force, plant.C_vd, plant.C_zs_vel,
                  plant.C_zu_vel, disc.Phi, disc.G_road0, disc.G_road1, disc.G_force,
                  disc.c_ref, int(law), params, float(plant.c_min), float(plant.c_max),
                  lag_alpha(plant.actuator_time_constant, dt), road, v_noise, x0, c0,
                  float(dt), X, XD, CMD, CAPP, XE, CE)
    t = (np.arange(N) + int(k0)) * dt
    return SimResult(plant, float(dt), t, X, XD, CMD, CAPP, road, XE, CE)


def _road2d(plant, road):
    road = np.asarray(road, dtype=np.float64)
    if road.ndim == 1:
        road = road[:, None]
    if road.ndim != 2 or road.shape[1] != plant.n_road or road.shape[0] < 2:
        raise ValueError(f'road: shape {road.shape}, expected (N + 1, {plant.n_road})')
    if not np.all(np.isfinite(road)):
        raise ValueError('road: contains NaN or inf')
    return np.ascontiguousarray(road)


@dataclass(frozen=True)
class Sample:
    """One sensor sample of all dampers at t (s); arrays (m,), body_accel (3,)."""

    k: int
    t: float
    deflection: np.ndarray
    v_d: np.ndarray
    zs_dot: np.ndarray
    zs_ddot: np.ndarray
    zu_dot: np.ndarray
    body_accel: np.ndarray
    zu_ddot: np.ndarray = None


class PlantStepper:
    """The closed-loop step for one copy with the command supplied from outside.

    ``sample()`` measures at the current t_k; ``step(c)`` applies command c (m,) and
    advances to t_{k+1}. The arithmetic is the batch kernel's, so the same commands give
    the same series. Sensor noise arrays (N, m) are added to the measured v_d / deflection.
    """

    def __init__(self, plant, dt, road, *, c_ref=None, v_noise=None, p_noise=None, x0=None):
        self.plant = plant
        self.dt = float(dt)
        self._road = _road2d(plant, road)
        self.n_steps = self._road.shape[0] - 1
        m = plant.n_dampers
        if c_ref is None:
            c_ref = np.full((1, m), 0.5 * (plant.c_min + plant.c_max))
        self._disc = discretize(plant, dt, np.broadcast_to(c_ref, (1, m)))
        zeros = np.zeros((self.n_steps, m))
        self._v_noise = zeros if v_noise is None else np.asarray(v_noise, dtype=np.float64)
        self._p_noise = zeros if p_noise is None else np.asarray(p_noise, dtype=np.float64)
        self._alpha = lag_alpha(plant.actuator_time_constant, dt)
        self.k = 0
        self.x = (initial_state(plant, self._road) if x0 is None
                  else np.array(x0, dtype=np.float64))
        self._xn = np.empty_like(self.x)
        self._xdot = np.empty_like(self.x)
        self._v = np.empty(m)
        self._zs = np.empty(m)
        self._zsa = np.empty(m)
        self._zu = np.empty(m)
        self._c_prev = np.full(m, float(plant.c_min))
        self._c_cmd = np.empty(m)
        self._c_app = np.empty(m)
        self._df = np.empty(m)
        self._measured = False

    @property
    def xdot(self):
        """State derivative ``(n,)`` at the last :meth:`sample` (reused: copy to keep it)."""
        return self._xdot

    @property
    def done(self):
        """True once all N steps have been taken."""
        return self.k >= self.n_steps

    def sample(self):
        """Measure at t_k: ``-> Sample`` (fresh arrays the caller may keep)."""
        pl = self.plant
        _measure(pl.A, pl.B_road, pl.B_force, pl.C_vd, pl.C_zs_vel, pl.C_zu_vel, self.x,
                 self._road[self.k], self._c_prev, self._v, self._zs, self._zsa, self._zu,
                 self._xdot)
        self._measured = True
        k = self.k
        defl, zu_ddot = np.empty(pl.n_dampers), np.empty(pl.n_dampers)
        _rows(pl.C_defl, self.x, defl)
        _rows(pl.C_zu_vel, self._xdot, zu_ddot)
        return Sample(k, k * self.dt, defl + self._p_noise[k],
                      self._v + self._v_noise[k], self._zs.copy(), self._zsa.copy(),
                      self._zu.copy(), pl.C_body @ self._xdot, zu_ddot)

    def step(self, command):
        """Apply ``command`` (m,) N s/m (clamped) and advance to the next sample."""
        if self.done:
            raise RuntimeError('plant: simulation already at its end')
        if not self._measured:
            self.sample()
        pl = self.plant
        c = np.asarray(command, dtype=np.float64)
        for i in range(pl.n_dampers):
            ci = c[i]
            self._c_cmd[i] = pl.c_min if not ci >= pl.c_min else min(ci, pl.c_max)
        _lag(self._c_cmd, self._c_prev, self._alpha, self._c_app)
        d = self._disc
        _advance(d.Phi[0], d.G_road0[0], d.G_road1[0], d.G_force[0], pl.B_force, pl.C_vd,
                 self.x, self._road[self.k], self._road[self.k + 1], self._c_app,
                 self._c_prev, d.c_ref[0], self._v, self._xdot, self.dt, self._xn, self._df)
        self.x, self._xn = self._xn, self.x
        self._c_prev[:] = self._c_app
        self.k += 1
        self._measured = False
        if not np.all(np.isfinite(self.x)) or np.max(np.abs(self.x)) > 1e3:
            raise FloatingPointError(f'plant diverged at t = {self.k * self.dt:.6f} s '
                                     f'(state {self.x.tolist()})')
