"""The semi-active limit of the vehicle configuration: the best valve current sequence.

The vehicle quarter car (``config/quarter_car_vehicle.yaml``: the CDC map, the valve's
first-order lag and command delay) on one known road. The decision variable is the
commanded valve current ``u_k`` in [I_min, I_max] at every sample; the forward model is
the vehicle kernel's own step (:mod:`sim_plant.hardware`): the command waits ``d`` samples,
the effective current follows it through the exact lag ``a_k = a_{k-1} + alpha (u_{k-d} -
a_{k-1})``, the force is the map at (v_d, a) (:func:`damper_control.core.damper_map.map_force`),
and the state is advanced exactly at ``c_ref`` with the rest of the force held over the step
at the mid-step v_d, the acceleration sampled with the previous effective current. The
sensors do not enter: the sequence is the command itself (no estimator, no inverse).

The gradient is the adjoint of that discretisation: the lag is linear, the delay a shift,
and the map piecewise bilinear, differentiated on the piece the point is in (at I_max the
piece below it, so that the box's upper face sees the map's slope). The cost, the Wk
filter's adjoint, the travel limit's augmented Lagrangian and L-BFGS-B are
:mod:`damper_control.optim.sequence`'s.

**The slew limit** (a clamp per sample: not differentiable) is left out: the limit is
computed without it. Dropping a constraint can only lower the optimum, so it is then a
bound for the slew-limited damper too; the forward pass equals the vehicle kernel exactly
only when the configuration's slew limit is off (the shipped one: ``.inf``).
"""

from dataclasses import dataclass

import numpy as np

from damper_control.core import damper_map as dmap
from damper_control.core.jit import njit
from damper_control.optim import sequence as sq


@njit(inline='always')
def _row_slope(vel, row, v):
    # The slope of the piece _interp_row uses at v (the last slope beyond the ends).
    i = dmap.row_piece(vel, v)
    return (row[i + 1] - row[i]) / (vel[i + 1] - vel[i])


@njit
def map_force_grad(vel, cur, forces, dead, v, current):
    """Return the map's force and its partials ``(F, dF/dv, dF/dI)`` at (v, current); scalar.

    The piece of :func:`damper_control.core.damper_map.map_force` the point is in; at
    current = cur[-1] exactly, the piece below (the map is continuous there).
    """
    n_i = cur.shape[0]
    f = dmap.map_force(vel, cur, forces, dead, v, current)
    if not current > 0.0:
        return f, _row_slope(vel, dead, v), 0.0
    if current < cur[0]:
        w = current / cur[0]
        s_d, s_0 = _row_slope(vel, dead, v), _row_slope(vel, forces[0], v)
        gi = (dmap._interp_row(vel, forces[0], v) - dmap._interp_row(vel, dead, v)) / cur[0]
        return f, (1.0 - w) * s_d + w * s_0, gi
    if current > cur[n_i - 1]:
        return f, _row_slope(vel, forces[n_i - 1], v), 0.0
    j = 0
    while current > cur[j + 1]:
        j += 1
    w = (current - cur[j]) / (cur[j + 1] - cur[j])
    s0, s1 = _row_slope(vel, forces[j], v), _row_slope(vel, forces[j + 1], v)
    gi = (dmap._interp_row(vel, forces[j + 1], v) - dmap._interp_row(vel, forces[j], v)) \
        / (cur[j + 1] - cur[j])
    return f, s0 + w * (s1 - s0), gi


@njit
def _forward(Phi, G0, G1, Gf, A, B_road, B_force, cvd, cdefl, cb, vel, cur, forces, dead,
             alpha, delay, i0, cref, road, u, x0, dt, X, AEFF, ACC, TR):
    # The vehicle kernel's step (sim_plant.hardware._measure_hw, valve_step, _advance_hw)
    # for one damper, without slew limit and sensors; AEFF[k] the effective current a_k.
    n = x0.shape[0]
    N = u.shape[0]
    x = x0.copy()
    xdot = np.empty(n)
    xn = np.empty(n)
    a_prev = i0
    for k in range(N):
        v = 0.0
        for j in range(n):
            v += cvd[j] * x[j]
        f_prev = dmap.map_force(vel, cur, forces, dead, v, a_prev)
        for j in range(n):
            s = 0.0
            for q in range(n):
                s += A[j, q] * x[q]
            s += B_road[j] * road[k]
            s += B_force[j] * f_prev
            xdot[j] = s
        acc = 0.0
        t = 0.0
        for j in range(n):
            acc += cb[j] * xdot[j]
            t += cdefl[j] * x[j]
            X[k, j] = x[j]
        ACC[k] = acc
        TR[k] = t
        target = u[k - delay] if k >= delay else i0
        a = target if alpha == 1.0 else a_prev + alpha * (target - a_prev)
        AEFF[k] = a
        f_new = dmap.map_force(vel, cur, forces, dead, v, a)
        dv = 0.0
        for j in range(n):
            dv += cvd[j] * (xdot[j] + B_force[j] * (f_new - f_prev))
        vm = v + 0.5 * dt * dv
        d = dmap.map_force(vel, cur, forces, dead, vm, a) - cref * vm
        for j in range(n):
            s = 0.0
            for q in range(n):
                s += Phi[j, q] * x[q]
            s += G0[j] * road[k] + G1[j] * (road[k + 1] - road[k])
            s += Gf[j] * d
            xn[j] = s
        for j in range(n):
            x[j] = xn[j]
        a_prev = a


@njit
def _adjoint(Phi, Gf, A, B_road, B_force, cvd, cdefl, cb, vel, cur, forces, dead, alpha,
             delay, i0, cref, road, dt, X, AEFF, g_acc, g_tr, grad):
    n = X.shape[1]
    N = AEFF.shape[0]
    h = np.zeros(n)                      # d(v_d)/dt = h x + e r + beta F
    for q in range(n):
        for j in range(n):
            h[q] += cvd[j] * A[j, q]
    e = 0.0
    beta = 0.0
    for j in range(n):
        e += cvd[j] * B_road[j]
        beta += cvd[j] * B_force[j]
    ca = np.zeros(n)                     # the sampled acceleration: ca x + car r + caf F
    caf = 0.0
    for j in range(n):
        caf += cb[j] * B_force[j]
        for q in range(n):
            ca[q] += cb[j] * A[j, q]
    lam = np.zeros(n)
    lam_new = np.empty(n)
    mu_a = 0.0                           # dL/da_k carried back from step k + 1
    for i in range(grad.shape[0]):
        grad[i] = 0.0
    for k in range(N - 1, -1, -1):
        v = 0.0
        hv = 0.0
        for j in range(n):
            v += cvd[j] * X[k, j]
            hv += h[j] * X[k, j]
        a = AEFF[k]
        a_prev = AEFF[k - 1] if k > 0 else i0
        fp, fp_v, fp_i = map_force_grad(vel, cur, forces, dead, v, a_prev)
        fn, fn_v, fn_i = map_force_grad(vel, cur, forces, dead, v, a)
        vm = v + 0.5 * dt * (hv + e * road[k] + beta * fn)
        _, fm_v, fm_i = map_force_grad(vel, cur, forces, dead, vm, a)
        p = 0.0
        for j in range(n):
            p += Gf[j] * lam[j]
        g_vm = p * (fm_v - cref)
        g_fn = g_vm * 0.5 * dt * beta
        g_a = mu_a + p * fm_i + g_fn * fn_i
        if k >= delay:
            grad[k - delay] = alpha * g_a
        g_fp = g_acc[k] * caf
        g_v = g_vm + g_fn * fn_v + g_fp * fp_v
        mu_a = (1.0 - alpha) * g_a + g_fp * fp_i
        for j in range(n):
            s = 0.0
            for q in range(n):
                s += Phi[q, j] * lam[q]
            s += g_v * cvd[j] + g_vm * 0.5 * dt * h[j] + g_acc[k] * ca[j] \
                + g_tr[k] * cdefl[j]
            lam_new[j] = s
        for j in range(n):
            lam[j] = lam_new[j]


@dataclass(frozen=True)
class VehicleProblem:
    """The sequence problem of the vehicle configuration on one road.

    ``base`` the :class:`~damper_control.optim.sequence.Problem` (road, kept samples, Wk
    filter, the step's matrices at ``c_ref``); the map's arrays; the valve's lag factor
    ``alpha`` and ``delay`` (samples); ``i0`` the current in effect before the first
    command (the softest, as the vehicle kernel starts); ``box`` (I_min, I_max) (A).
    """

    base: sq.Problem
    vel: np.ndarray
    cur: np.ndarray
    forces: np.ndarray
    dead: np.ndarray
    alpha: float
    delay: int
    i0: float
    box: tuple

    @property
    def n_steps(self):
        """N, the number of samples (and of commands)."""
        return self.base.n_steps


def make_vehicle_problem(plant, dt, road, discard_s, tail_s=None, c_ref=None):
    """Pose the current-sequence problem of a vehicle quarter car: ``-> VehicleProblem``.

    SequenceError for a plant without a damper map, with more than one damper, or for a
    road too short for the discards. A finite slew limit is dropped (module docstring).
    """
    hw = plant.hardware
    mp = hw.damper_map
    if plant.n_dampers != 1 or plant.n_road != 1 or mp is None \
            or plant.actuator_time_constant != 0:
        raise sq.SequenceError('the vehicle sequence limit is for the quarter car with a '
                               'damper map (one damper, the valve current as the command)')
    base = sq.pose(plant, dt, road, discard_s, tail_s, c_ref)
    vel, cur, forces, dead = (np.ascontiguousarray(a, dtype=np.float64) for a in
                              (mp.velocities, mp.currents, mp.forces, mp.deenergized))
    return VehicleProblem(base, vel, cur, forces, dead,
                          float(dmap.lag_factor(hw.valve.valve_time_constant, dt)),
                          int(hw.valve.command_delay), float(mp.softest_current),
                          (float(mp.current_min), float(mp.current_max)))


def _args(vp):
    b = vp.base
    pl = b.plant
    return (pl.A, np.ascontiguousarray(pl.B_road[:, 0]), np.ascontiguousarray(pl.B_force[:, 0]),
            np.ascontiguousarray(pl.C_vd[0]), np.ascontiguousarray(pl.C_defl[0]),
            np.ascontiguousarray(pl.C_body[0]), vp.vel, vp.cur, vp.forces, vp.dead, vp.alpha,
            vp.delay, vp.i0, b.c_ref)


def _run(vp, u):
    u = np.ascontiguousarray(u, dtype=np.float64)
    if u.shape != (vp.n_steps,):
        raise sq.SequenceError(f'sequence: shape {u.shape}, expected ({vp.n_steps},)')
    b = vp.base
    n, N = b.x0.shape[0], b.n_steps
    X, AEFF, ACC, TR = np.empty((N, n)), np.empty(N), np.empty(N), np.empty(N)
    _forward(b.Phi, b.G0, b.G1, b.Gf, *_args(vp), b.road, u, b.x0, b.dt, X, AEFF, ACC, TR)
    return X, AEFF, ACC, TR


def evaluate(vp, u):
    """Figures of the current sequence ``u (N,)`` (A) on the road: ``-> Outcome``."""
    _, _, acc, tr = _run(vp, u)
    _, a_w, t = sq.kept_figures(vp.base, acc, tr)
    return sq.Outcome(a_w, t, acc, tr)


def effective_current(vp, u):
    """Return the effective valve current a_k (A) of the commands ``u (N,)``: ``-> (N,)``."""
    return _run(vp, u)[1]


def current_loss(vp, u, travel_limit=None, lam=0.0, mu=10.0):
    """Loss (AL) and gradient of the current sequence ``u (N,)``: ``-> (loss, grad (N,), h)``.

    As :func:`damper_control.optim.sequence.semi_loss`; the last ``delay`` commands never
    take effect within the road (their gradient is 0).
    """
    X, AEFF, acc, tr = _run(vp, u)
    b = vp.base
    loss, g_acc, g_tr, hval = sq.loss_grads(b, acc, tr, travel_limit, lam, mu)
    grad = np.empty(b.n_steps)
    _adjoint(b.Phi, b.Gf, *_args(vp), b.road, b.dt, X, AEFF, g_acc, g_tr, grad)
    return loss, grad, hval


def optimize_currents(vp, starts, travel_limit=None, maxiter=300, rounds=6, n_best=None):
    """Optimise the valve current sequence from each start (``starts``: name -> ``(N,)`` A).

    The starts are clipped to [I_min, I_max]; the result is the best feasible candidate,
    the starts included (:func:`damper_control.optim.sequence.optimize_box`), so it is no
    worse on this road than any causal law whose current sequence is a start.
    """
    return sq.optimize_box(lambda u: evaluate(vp, u),
                           lambda z, T, lam, mu: current_loss(vp, z, T, lam, mu),
                           vp.box, starts, travel_limit, maxiter, rounds, n_best)


def dissipative(vp, u):
    """Return True when the force in effect opposes v_d at every sample (F v_d >= 0)."""
    X, AEFF, _, _ = _run(vp, u)
    v = X @ vp.base.plant.C_vd[0]
    in_effect = np.concatenate([[vp.i0], AEFF[:-1]])
    f = np.array([dmap.map_force(vp.vel, vp.cur, vp.forces, vp.dead, vi, ai)
                  for vi, ai in zip(v, in_effect)])
    return bool(np.all(f * v >= -1e-12 * (1.0 + np.abs(f))))
