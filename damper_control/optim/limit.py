"""The causal bound: the best any damper law can do on the quarter car, by LQ theory.

The quarter car (:func:`sim_plant.models.quarter_car`) on the stationary Gaussian road of
paper eq. 4, with the ISO 2631-1 Wk weighting as an analog filter, is one linear system
driven by white noise. Its augmented state is ``[x (4), z_r, x_w (8)]``: the plant, the road
height and the Wk filter (:func:`damper_control.core.metrics.weighting_ss`), driven by the
road's white noise W (one-sided PSD 1: two-sided intensity 1/2, as :mod:`sim_plant.road`
draws it) and by an active force F between the masses.

For weights ``r = (r_travel, r_tyre) >= 0`` the full-state LQ force minimises
``E[a_w^2 + r_travel travel^2 + r_tyre tyre^2 + rho F^2]`` over all causal laws, active,
semi-active or passive, linear or not (the separation of LQ control: a Gaussian linear
system with a quadratic cost). ``rho`` is a small force weight that keeps the problem
regular (a_w has no direct feedthrough from F). The optimum decreases towards the
unregularised infimum as rho falls, slowly (about halving its distance per factor 100); at
the default (:data:`RHO`) the bound is within about 0.2 % of it (dividing rho by 100
lowers a_w by 0.13 % at the c = 800 N s/m limits; a test holds it below 0.2 %).

The constrained bound users mean, ``min E[a_w^2]`` subject to ``E[travel^2] <= T^2`` and
``E[tyre^2] <= L^2``, is the maximum over the multipliers of the dual
``g(r) = J*(r) - r_travel T^2 - r_tyre L^2`` (weak duality: any causal law meeting both
limits has ``E[a_w^2] >= g(r)`` for every r >= 0, so every dual value is a valid bound).
:func:`constrained_bound` maximises g with its exact gradient (the constraint residuals).

Where it does not hold: VDV, peaks and other non-quadratic metrics; tyre lift-off (a
tyre that leaves the road is not the linear model); roads that are not eq. 4 (sweeps,
routes with changing class or speed); the truck, whose rear axles see the front road
delayed (an infinite-dimensional state) and whose left and right tracks are independent:
this module refuses any model but the quarter car.
"""

from dataclasses import dataclass
import math
from typing import Optional

import numpy as np
from scipy import linalg, optimize

from damper_control.core import laws, lq as lq_law, metrics
from damper_control.core.jit import njit
from sim_plant import road as roads, simulate

# Force weight of the regularised LQ problem, on the force scaled by m_s (F / m_s, m/s^2).
RHO = 1e-8

# Bounds of the log-multipliers of the dual search (scaled by the limits: r = e^s / lim^2).
LOG_R_BOUNDS = (-25.0, 12.0)


class LimitError(ValueError):
    """A bound that cannot be computed as asked (bad weights, an infeasible limit)."""


@dataclass(frozen=True)
class Augmented:
    """The quarter car, road and Wk filter as one system ``s' = A s + B F + G W``.

    A (n, n), B (n,), G (n,) with n = 4 + 1 + 8; ``intensity`` the two-sided intensity of W
    (1/2). Output rows (n,): ``c_aw`` (Wk-weighted body acceleration, m/s^2), ``c_travel``
    (m), ``c_tyre`` (N), ``c_vd`` (m/s), ``c_acc`` with ``d_acc`` the body acceleration
    ``c_acc s + d_acc F`` (m/s^2). ``force_scale`` = m_s: F = force_scale u for the
    scaled input u the LQ problem uses.
    """

    A: np.ndarray
    B: np.ndarray
    G: np.ndarray
    intensity: float
    c_aw: np.ndarray
    c_travel: np.ndarray
    c_tyre: np.ndarray
    c_vd: np.ndarray
    c_acc: np.ndarray
    d_acc: float
    force_scale: float
    n_plant: int

    @property
    def n(self):
        """Number of augmented states."""
        return self.A.shape[0]


def road_filter(plant, speed, grade):
    """Eq. 4 at speed (m/s) on grade: ``z_r' = -a_r z_r + b_r W`` ``-> (a_r, b_r)``.

    LimitError for a speed that is not a number > 0.
    """
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise LimitError(f'speed: expected a number > 0 m/s, got {speed!r}')
    gq = roads.gq(grade)
    rp = plant.road
    return 2.0 * math.pi * rp.n00 * speed, 2.0 * math.pi * rp.n0 * math.sqrt(gq * speed)


def augment(plant, speed, grade='D'):
    """Build the :class:`Augmented` system of a quarter car at ``speed`` (m/s) on ``grade``.

    The road parameters (n0, n00) are the plant's; LimitError for any other model.
    """
    if plant.name != 'quarter_car':
        raise LimitError(f'the causal bound is for the quarter car, not {plant.name!r}: '
                         "the truck's rear axles see the road delayed (not a finite "
                         'state), so its LQ problem is not this one')
    a_r, b_r = road_filter(plant, speed, grade)
    aw, bw, cw, dw = metrics.weighting_ss('Wk')
    n_x, n_w = plant.n_states, aw.shape[0]
    n = n_x + 1 + n_w
    acc_x = plant.C_body[0] @ plant.A          # a_s = acc_x x + acc_r z_r + acc_f F
    acc_r = float(plant.C_body[0] @ plant.B_road[:, 0])
    acc_f = float(plant.C_body[0] @ plant.B_force[:, 0])
    A = np.zeros((n, n))
    A[:n_x, :n_x] = plant.A
    A[:n_x, n_x] = plant.B_road[:, 0]
    A[n_x, n_x] = -a_r
    w = slice(n_x + 1, n)
    A[w, w] = aw
    A[w, :n_x] = np.outer(bw, acc_x)
    A[w, n_x] = bw * acc_r
    B = np.zeros(n)
    B[:n_x] = plant.B_force[:, 0]
    B[w] = bw * acc_f
    G = np.zeros(n)
    G[n_x] = b_r
    c_acc = np.zeros(n)
    c_acc[:n_x] = acc_x
    c_acc[n_x] = acc_r
    c_aw = np.zeros(n)
    c_aw[w] = cw
    c_aw += dw * c_acc
    if dw != 0.0:
        raise LimitError('the Wk realisation has a direct term: not supported')
    c_travel = np.zeros(n)
    c_travel[:n_x] = plant.C_defl[0]
    c_tyre = np.zeros(n)
    c_tyre[:n_x] = plant.C_tyre[0]
    c_tyre[n_x] = plant.D_tyre[0]
    c_vd = np.zeros(n)
    c_vd[:n_x] = plant.C_vd[0]
    return Augmented(A, B, G, 0.5, c_aw, c_travel, c_tyre, c_vd, c_acc, acc_f,
                     float(1.0 / abs(plant.B_force[1, 0])), n_x)


@dataclass(frozen=True)
class Figures:
    """Stationary RMS figures of one closed loop: a_w (m/s^2), travel (m), tyre load (N).

    ``force`` the RMS force (N), ``accel`` the unweighted body acceleration (m/s^2);
    ``gain`` (n,) the state feedback ``F = -gain s`` (None for a passive damper).
    """

    a_w: float
    travel: float
    tyre: float
    force: float
    accel: float
    gain: Optional[np.ndarray] = None


def _covariance(aug, a_cl):
    q = aug.intensity * np.outer(aug.G, aug.G)
    if np.max(np.linalg.eigvals(a_cl).real) >= 0:
        raise LimitError('the closed loop is not stable: no stationary figures')
    return linalg.solve_continuous_lyapunov(a_cl, -q)


def _figures(aug, a_cl, f_row, gain=None):
    x = _covariance(aug, a_cl)

    def rms(c):
        return math.sqrt(max(float(c @ x @ c), 0.0))
    return Figures(rms(aug.c_aw), rms(aug.c_travel), rms(aug.c_tyre), rms(f_row),
                   rms(aug.c_acc + aug.d_acc * f_row), gain)


def passive_figures(aug, c):
    """Stationary figures of a passive damper c (N s/m): ``-> Figures`` (Lyapunov)."""
    f_row = c * aug.c_vd                    # F = c v_d (the plant's sign convention)
    return _figures(aug, aug.A + np.outer(aug.B, f_row), f_row)


def check_weights(r_travel, r_tyre):
    """Refuse weights that are not finite numbers >= 0 (LimitError naming the weight)."""
    for name, val in (('r_travel', r_travel), ('r_tyre', r_tyre)):
        if isinstance(val, bool) or not isinstance(val, (int, float, np.floating)) \
                or not math.isfinite(val) or val < 0:
            raise LimitError(f'{name}: expected a finite weight >= 0, got {val!r}')


def lq(aug, r_travel, r_tyre, rho=RHO):
    """Full-state LQ force for weights (1/s^4, m^2/(s^4 N^2)): ``-> Figures``, Riccati.

    Minimises ``E[a_w^2 + r_travel travel^2 + r_tyre tyre^2 + rho (F / m_s)^2]``.
    """
    check_weights(r_travel, r_tyre)
    if not (rho > 0 and math.isfinite(rho)):
        raise LimitError(f'rho: expected a weight > 0, got {rho!r}')
    q = (np.outer(aug.c_aw, aug.c_aw) + r_travel * np.outer(aug.c_travel, aug.c_travel)
         + r_tyre * np.outer(aug.c_tyre, aug.c_tyre))
    b = (aug.B * aug.force_scale)[:, None]
    try:
        p = linalg.solve_continuous_are(aug.A, b, q, np.array([[rho]]))
    except (ValueError, np.linalg.LinAlgError) as exc:
        raise LimitError(f'LQ problem too ill-conditioned at weights r_travel = '
                         f'{r_travel:.3g}, r_tyre = {r_tyre:.3g}: {exc}') from None
    k_u = (b.T @ p / rho)[0]                 # u = -k_u s, F = force_scale u
    gain = aug.force_scale * k_u
    return _figures(aug, aug.A - np.outer(aug.B, gain), -gain, gain)


def dual_value(aug, s, limits, rho=RHO):
    """Dual function of the constrained bound at log-multipliers s (2,): ``-> (g, grad)``.

    ``limits`` (T, L) in m and N; r_i = exp(s_i) / lim_i^2. g in (m/s^2)^2; grad wrt s.
    """
    lim = np.asarray(limits, dtype=np.float64)
    r = np.exp(s) / lim ** 2
    fig = lq(aug, float(r[0]), float(r[1]), rho)
    var = np.array([fig.travel ** 2, fig.tyre ** 2])
    g = fig.a_w ** 2 + rho * (fig.force / aug.force_scale) ** 2 + float(r @ (var - lim ** 2))
    return g, r * (var - lim ** 2), fig


@dataclass(frozen=True)
class Bound:
    """The constrained causal bound at limits (T, L): ``a_w`` (m/s^2) = sqrt(max dual).

    ``r`` the multipliers (travel, tyre), ``at`` the LQ figures there (their travel and
    tyre RMS at or below the limits, up to the search tolerance).
    """

    a_w: float
    travel_limit: float
    tyre_limit: float
    r: tuple
    at: Figures


def constrained_bound(aug, travel_limit, tyre_limit, rho=RHO):
    """``min E[a_w^2]`` over causal laws with travel RMS <= T and tyre RMS <= L: ``-> Bound``.

    LimitError naming the constraint when no law can meet the limits (the dual grows
    without bound: the multiplier of that constraint runs to its search bound while the
    constraint stays violated).
    """
    for name, val in (('travel_limit', travel_limit), ('tyre_limit', tyre_limit)):
        if isinstance(val, bool) or not isinstance(val, (int, float, np.floating)) \
                or not (math.isfinite(val) and val > 0):
            raise LimitError(f'{name}: expected a limit > 0, got {val!r}')
    limits = (float(travel_limit), float(tyre_limit))
    cache = {}

    def neg(s):
        key = s.tobytes()
        if key not in cache:
            cache[key] = dual_value(aug, s, limits, rho)
        g, grad, _ = cache[key]
        return -g, -grad
    best = optimize.minimize(neg, np.zeros(2), jac=True, method='L-BFGS-B',
                             bounds=[LOG_R_BOUNDS] * 2,
                             options={'ftol': 1e-12, 'gtol': 1e-9, 'maxiter': 200})
    g, grad, fig = dual_value(aug, best.x, limits, rho)
    over = [i for i in range(2) if best.x[i] >= LOG_R_BOUNDS[1] - 1e-6
            and (fig.travel, fig.tyre)[i] > limits[i] * (1 + 1e-3)]
    if over:
        raise LimitError(_infeasible(aug, limits, fig, rho))
    r = np.exp(best.x) / np.asarray(limits) ** 2
    return Bound(math.sqrt(max(g, 0.0)), limits[0], limits[1], (float(r[0]), float(r[1])), fig)


def _infeasible(aug, limits, fig, rho):
    # Which limit no law can meet on its own (its least RMS: the LQ law with only its weight,
    # at the largest multiplier), else the pair.
    what = ('travel RMS', 'tyre-load RMS')
    units = ('m', 'N')
    alone = []
    for i in range(2):
        r = [0.0, 0.0]
        r[i] = math.exp(LOG_R_BOUNDS[1]) / limits[i] ** 2
        least = (lambda f: (f.travel, f.tyre)[i])(lq(aug, r[0], r[1], rho))
        if least > limits[i] * (1 + 1e-3):
            alone.append(f'{what[i]} <= {limits[i]:.4g} {units[i]} (the least any causal '
                         f'law reaches is about {least:.4g} {units[i]})')
    if alone:
        return 'infeasible limit: no causal law meets ' + ' nor '.join(alone)
    return (f'infeasible limits: no causal law meets travel RMS <= {limits[0]:.4g} m and '
            f'tyre-load RMS <= {limits[1]:.4g} N together (each alone can be met; at the '
            f'largest multipliers: travel {fig.travel:.4g} m, tyre load {fig.tyre:.4g} N)')


def frequency_response(aug, f, gain=None, c=None, output='acc'):
    """Road-height-to-output response of a closed loop at frequencies f (Hz): ``(k,) -> (k,)``.

    ``gain`` an LQ state feedback, or ``c`` a passive damper; output 'acc' (body
    acceleration, m/s^2 per m), 'travel' (m/m) or 'aw'. Complex values. The road state is
    driven directly (its own filter left out), so this is the transmissibility.
    """
    f_row = -gain if gain is not None else c * aug.c_vd
    a_cl = aug.A + np.outer(aug.B, f_row)
    n_x = aug.n_plant
    keep = [i for i in range(aug.n) if i != n_x]
    row = {'acc': aug.c_acc + aug.d_acc * f_row, 'travel': aug.c_travel,
           'aw': aug.c_aw}[output]
    # z_r is an input here: its column of A_cl drives the other states.
    a = a_cl[np.ix_(keep, keep)]
    b = a_cl[keep, n_x]
    out = np.empty(len(f), dtype=complex)
    for i, fi in enumerate(np.asarray(f, dtype=np.float64)):
        s = 2j * math.pi * fi
        x = np.linalg.solve(s * np.eye(len(keep)) - a, b)
        out[i] = row[keep] @ x + row[n_x]
    return out


# Force weight of the LQ law that is simulated (its closed loop stays below ~120 Hz, well
# inside the 1 kHz step); the bound itself uses RHO.
RHO_SIM = 1e-2


@njit
def _lq_loop(Phi, g_r0, g_r1, g_f, k_s, k_r, s0, road, S, F):
    n = s0.shape[0]
    s = s0.copy()
    sn = np.empty(n)
    for k in range(road.shape[0] - 1):
        f = -k_r * road[k]
        for j in range(n):
            f -= k_s[j] * s[j]
            S[k, j] = s[j]
        F[k] = f
        for j in range(n):
            acc = g_r0[j] * road[k] + g_r1[j] * (road[k + 1] - road[k]) + g_f[j] * f
            for q in range(n):
                acc += Phi[j, q] * s[q]
            sn[j] = acc
        for j in range(n):
            s[j] = sn[j]


def simulate_lq(plant, dt, road, aug, gain):
    """Run the full-state LQ force on a road (N + 1,): ``-> (accel, travel, tyre) (N,) each``.

    The plant and the controller's Wk filter are stepped exactly (the road a first-order
    hold, the force held over each step, as :mod:`sim_plant.simulate` holds its inputs);
    the body acceleration is sampled with the new force in effect. The comfort figure is
    then the ordinary one (:func:`damper_control.core.metrics.weighted_rms` of the samples).
    """
    road = np.ascontiguousarray(np.asarray(road, dtype=np.float64).reshape(-1))
    n_x = aug.n_plant
    keep = [i for i in range(aug.n) if i != n_x]
    a = aug.A[np.ix_(keep, keep)]
    b = np.stack([aug.A[keep, n_x], aug.B[keep]], axis=1)
    phi, g_zoh, g_foh = simulate.hold_integrals(a, b, dt)
    s0 = np.zeros(len(keep))
    s0[:n_x] = plant.static_state(road[:1])
    N = road.shape[0] - 1
    S, F = np.empty((N, len(keep))), np.empty(N)
    _lq_loop(phi, np.ascontiguousarray(g_zoh[:, 0]), np.ascontiguousarray(g_foh[:, 0]),
             np.ascontiguousarray(g_zoh[:, 1]), np.ascontiguousarray(gain[keep]),
             float(gain[n_x]), s0, road, S, F)
    r = road[:-1]
    acc = S @ aug.c_acc[keep] + aug.c_acc[n_x] * r + aug.d_acc * F
    return acc, S @ aug.c_travel[keep], S @ aug.c_tyre[keep] + aug.c_tyre[n_x] * r


def state_names(aug):
    """Names of the augmented states, in the order of :attr:`Augmented.A`."""
    n_w = aug.n - aug.n_plant - 1
    return ('z_s', 'z_s_dot', 'z_u', 'z_u_dot', 'z_r') + tuple(f'wk_{i}' for i in range(n_w))


def simulate_clipped_lq(plant, dt, road, gain):
    """Run the clipped-optimal LQ law with full state through the simulator's own step.

    ``road`` (N + 1,); ``gain`` (n,) in :func:`state_names` order. The controller knows
    the plant state and the road height (full state) and keeps its own Wk filter of the
    measured body acceleration (the analog filter, zero-order hold). The plant is stepped by
    :mod:`sim_plant.simulate`'s measure and advance (c_ref mid-range, as for any non-passive
    law). Returns a :class:`sim_plant.simulate.SimResult` (P = 1).
    """
    return _run_clipped(plant, dt, road, gain, None, None)[0]


def _run_clipped(plant, dt, road, gain, est, rng):
    # One loop for both: est None is full state (the true plant state and road, no noise).
    road2 = np.ascontiguousarray(np.asarray(road, dtype=np.float64).reshape(-1, 1))
    c_ref = np.full((1, 1), 0.5 * (plant.c_min + plant.c_max))
    disc = simulate.discretize(plant, dt, c_ref)
    aw, bw, _, _ = metrics.weighting_ss('Wk')
    phi_w, gam_w, _ = simulate.hold_integrals(aw, bw[:, None], dt)
    N, n = road2.shape[0] - 1, plant.n_states
    ne = n + 1
    if est is None:
        kf = (np.zeros((ne, ne)), np.zeros(ne), np.zeros((3, ne)), np.zeros(3),
              np.zeros((ne, 3)), np.zeros(ne), 0.0)
        noise = np.zeros((N, 3))
    else:
        kf = (est.Phi, est.gam, est.H, est.h_f, est.K, est.vd_rate, est.vd_rate_f)
        noise = rng.standard_normal((N, 3)) * est.std
    X, XD, CMD = np.empty((1, N, n)), np.empty((1, N, n)), np.empty((1, N, 1))
    QE = np.empty((N, ne))
    x0 = simulate.initial_state(plant, road2)
    _kf_loop(plant.A, plant.B_road, plant.B_force, plant.C_vd, plant.C_zs_vel,
             plant.C_zu_vel, plant.C_defl, disc.Phi[0], disc.G_road0[0], disc.G_road1[0],
             disc.G_force[0], disc.c_ref[0], np.ascontiguousarray(gain, dtype=np.float64),
             phi_w, np.ascontiguousarray(gam_w[:, 0]), *kf, est is not None, noise,
             float(plant.c_min), float(plant.c_max), road2, x0, float(dt), X[0], XD[0],
             CMD[0, :, 0], QE)
    t = np.arange(N) * dt
    return simulate.SimResult(plant, float(dt), t, X, XD, CMD, CMD.copy(), road2), QE


@dataclass(frozen=True)
class Estimator:
    """Steady-state Kalman filter of the plant and road states from the node's sensors.

    Estimated ``q = [z_s, z_s', z_u, z_u', z_r]`` (5); measured every step: ride height
    (deflection, m), its velocity v_d (m/s) and the body accelerometer (m/s^2), with noise
    standard deviations ``std`` (3,). ``Phi (5, 5)``, ``gam (5,)`` the force's ZOH step,
    ``H (3, 5)``, ``h_f (3,)`` (the force's direct share of each measurement), ``K (5, 3)``
    the gain, ``P (5, 5)`` the a-priori error covariance; ``vd_rate (5,)`` and
    ``vd_rate_f`` give d(v_d)/dt from the state and the force: the predictor holds the
    damper force at its mid-step value ``c (v_d + dt/2 d(v_d)/dt)``, as the simulator does.
    (Held at ``c v_d`` instead, the force's error correlates with the switching and the
    absolute body velocity drifts: 15 mm/s after 60 s.)
    """

    Phi: np.ndarray
    gam: np.ndarray
    H: np.ndarray
    h_f: np.ndarray
    K: np.ndarray
    P: np.ndarray
    std: np.ndarray
    vd_rate: np.ndarray
    vd_rate_f: float


def kalman(aug, dt, std=(1e-4, 1e-3, 0.02)):
    """Design the steady-state :class:`Estimator` for time step dt (s).

    The road's white noise enters by Van Loan's exact discretisation; ``std`` the noise of
    ride height (m), v_d (m/s) and the accelerometer (m/s^2), each > 0.
    """
    std = np.asarray(std, dtype=np.float64)
    if std.shape != (3,) or not np.all(std > 0):
        raise LimitError(f'sensor noise: expected three standard deviations > 0, got {std}')
    n5 = aug.n_plant + 1
    a = aug.A[:n5, :n5]
    b = aug.B[:n5]
    g = aug.G[:n5]
    # Van Loan: the exact discrete process noise of x' = a x + g W.
    big = np.zeros((2 * n5, 2 * n5))
    big[:n5, :n5] = -a * dt
    big[:n5, n5:] = aug.intensity * np.outer(g, g) * dt
    big[n5:, n5:] = a.T * dt
    e = linalg.expm(big)
    phi = e[n5:, n5:].T
    q = phi @ e[:n5, n5:]
    q = 0.5 * (q + q.T)
    gam = simulate.hold_integrals(a, b[:, None], dt)[1][:, 0]
    h = np.stack([aug.c_travel[:n5], aug.c_vd[:n5], aug.c_acc[:n5]])
    h_f = np.array([0.0, 0.0, aug.d_acc])
    r = np.diag(std ** 2)
    p = linalg.solve_discrete_are(phi.T, h.T, q, r)
    k = p @ h.T @ np.linalg.inv(h @ p @ h.T + r)
    return Estimator(phi, gam, h, h_f, k, p, std, aug.c_vd[:n5] @ a, float(aug.c_vd[:n5] @ b))


# C901: a numba kernel, the per-step loop of plant, Kalman filter and clipped LQ law in one.
@njit
def _kf_loop(A, B_road, B_force, C_vd, C_zs, C_zu, C_defl, Phi, G0, G1, Gf,  # noqa: C901
             c_ref, gain, phi_w, gam_w, kphi, kgam, kH, khf, kK, kvr, kvf, use_kf, noise, c_min,
             c_max, road, x0, dt, X, XD, CMD, QE):
    # With use_kf the controller is core.lq's, the node's own code (lq_command, lq_advance)
    # on noisy samples; without, full state: the true plant state and road, no noise.
    n = x0.shape[0]
    nw = phi_w.shape[0]
    ne = kphi.shape[0]
    x = x0.copy()
    xn = np.empty(n)
    xdot = np.empty(n)
    v = np.empty(1)
    zs = np.empty(1)
    zsa = np.empty(1)
    zu = np.empty(1)
    c_prev = np.full(1, c_min)
    c_app = np.empty(1)
    df = np.empty(1)
    # The controller's state, (1, ...) as core.lq keeps it per damper.
    q = np.zeros((1, ne))
    w = np.zeros((1, nw))
    wn = np.empty(nw)
    for j in range(n):
        q[0, j] = x0[j]
    q[0, n] = road[0, 0]
    c_last = np.full(1, c_min)
    v_last = np.empty(1)
    a_last = np.empty(1)
    use = np.ones(1, dtype=np.bool_)
    ym = np.empty(3)
    tq = np.empty(ne)
    gain_q = gain[:ne].copy()
    gain_w = gain[ne:].copy()
    for k in range(road.shape[0] - 1):
        simulate._measure(A, B_road, B_force, C_vd, C_zs, C_zu, x, road[k], c_prev, v, zs,
                          zsa, zu, xdot)
        if use_kf:
            defl = 0.0
            for j in range(n):
                defl += C_defl[0, j] * x[j]
            ym[0] = defl + noise[k, 0]
            ym[1] = v[0] + noise[k, 1]
            ym[2] = zsa[0] + noise[k, 2]
            lq_law.lq_command(kH, khf, kK, gain_q, gain_w, q, w, c_last, v_last, a_last,
                              ym[0:1], ym[1:2], ym[2:3], use, c_min, c_max, c_app)
        else:
            for j in range(n):
                q[0, j] = x[j]
            q[0, n] = road[k, 0]
            f = 0.0
            for j in range(ne):
                f -= gain[j] * q[0, j]
            for j in range(nw):
                f -= gain[ne + j] * w[0, j]
            c_app[0] = laws.clipped_force(f, v[0], c_min, c_max)
        for j in range(n):
            X[k, j] = x[j]
            XD[k, j] = xdot[j]
        for j in range(ne):
            QE[k, j] = q[0, j]
        CMD[k] = c_app[0]
        if use_kf:
            lq_law.lq_advance(kphi, kgam, kvr, kvf, phi_w, gam_w, dt, q, w, c_last, v_last,
                              a_last, c_app, tq, wn)
        else:
            for j in range(nw):
                s = gam_w[j] * zsa[0]
                for jj in range(nw):
                    s += phi_w[j, jj] * w[0, jj]
                wn[j] = s
            for j in range(nw):
                w[0, j] = wn[j]
        simulate._advance(Phi, G0, G1, Gf, B_force, C_vd, x, road[k], road[k + 1], c_app,
                          c_prev, c_ref, v, xdot, dt, xn, df)
        for j in range(n):
            x[j] = xn[j]
        c_prev[0] = c_app[0]


def simulate_clipped_lq_kf(plant, dt, road, gain, est, rng):
    """Run the clipped LQ law on the node's sensors through a Kalman filter (:func:`kalman`).

    As :func:`simulate_clipped_lq`, but the plant and road states are the filter's
    estimate from noisy ride height, v_d and accelerometer samples (noise drawn from
    ``rng``, a numpy Generator, with ``est.std``). Returns ``(SimResult, estimates (N, 5))``.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError('rng must be a numpy.random.Generator')
    return _run_clipped(plant, dt, road, gain, est, rng)


def lq_law_document(aug, dt, gain, est, model, plant_values, **meta):
    """Return the clipped-LQ law file of a gain and a filter: ``-> dict`` for YAML.

    What :func:`damper_control.core.lq.load_lq_file` reads: ``gain (n,)`` in
    :func:`state_names` order, ``est`` the :class:`Estimator` (:func:`kalman`) for time step
    dt, the Wk filter discretised as the controller runs it (zero-order hold), ``model``
    and ``plant_values`` (:func:`damper_control.core.lq.model_values`) the plant it is
    designed on; ``meta`` (grade, speed, weights) kept as given, first.
    """
    aw, bw, _, _ = metrics.weighting_ss('Wk')
    phi_w, gam_w, _ = simulate.hold_integrals(aw, bw[:, None], dt)

    def rows(a):
        return np.asarray(a, dtype=np.float64).tolist()
    return dict(meta, **{
        'law': 'clipped_lq', 'model': model, 'dt': float(dt),
        'plant': {k: float(plant_values[k]) for k in lq_law.PLANT_KEYS + lq_law.ROAD_KEYS},
        'sensors': list(lq_law.SENSORS), 'sensor_std': rows(est.std),
        'states': list(state_names(aug)), 'gain': rows(gain),
        'kalman': {'phi': rows(est.Phi), 'gam': rows(est.gam), 'H': rows(est.H),
                   'h_f': rows(est.h_f), 'K': rows(est.K), 'P': rows(est.P),
                   'vd_rate': rows(est.vd_rate), 'vd_rate_f': float(est.vd_rate_f)},
        'wk': {'phi': rows(phi_w), 'gam': rows(gam_w[:, 0])},
        'note': 'F = -gain . [q, w] (N), c = clip(F / v_d); q the Kalman estimate of '
                '[z_s, z_s_dot, z_u, z_u_dot, z_r] from deflection, v_d and the body '
                'accelerometer, w the Wk filter of the acceleration. Written by '
                'damper_limit --write-lq-law; read by core/lq.py.'})
