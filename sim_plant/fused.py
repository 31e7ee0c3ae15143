"""The fused figures kernel: the closed loop and its comfort and constraint figures in one pass.

:func:`sim_plant.simulate.simulate_batch` returns the whole time series of every copy; an
optimizer needs three numbers per particle. :func:`figures_batch` runs the same step
(module docstring of :mod:`sim_plant.simulate`: measure, law, lag, exact advance) and folds
every sample into running sums on the fly, so nothing of size N is ever stored:

- the body accelerations (heave; roll and pitch where the model has them) pass through the
  ISO 2631-1 weighting cascades of :func:`damper_control.core.metrics.weighting_sos`, in
  scipy's ``sosfilt`` recurrence (direct form II transposed, from rest), and their squares
  are summed from sample ``n_drop`` on;
- the damper deflections and dynamic tyre loads are squared and summed over the same
  samples.

Layout for speed. Every row of the step that is linear in the state (the exact update ``Phi
x``, v_d, the projections of x' on the body axes and on v_d, the deflections, the tyre
loads) is one stacked matrix, stored transposed so that its product with x runs down
contiguous columns (SIMD over the rows), four states at a time; ``x' = A x + ...`` itself is
never formed (the products ``C A``, ``C B`` are formed once when the model is built). The
road's share of every row is the same for all particles: it is formed once per block of
:data:`BLOCK` steps for the chunk. The general step (:func:`_chunk`) computes per step only
the rows the loop feeds back (v_d, v_d'); the figures' rows and the weighting filters run
afterwards over the block's stored states, time innermost (same terms, same order). The
chunks of particles run in parallel (``prange``), never the time steps. From
:data:`MODAL_MIN_STATES` states (the truck's 24) the state is carried in a real modal basis
``x = T y`` where Phi is 2 x 2 blocks: the exact update costs 2 n multiply-adds instead of
n^2, the outputs see ``C T``. The quarter car (4 states, 1 damper, 1 road input, Wk) has a
fast path with everything in registers, the same terms in the same order
(:func:`_chunk_1111`; test_fused holds it to the general step bit for bit); the truck's
shape has the general step compiled with its dimensions as constants.

Exactness. The arithmetic is the batch kernel's up to the order of summation (the products
above, the four-state blocks, the road input summed apart; for the truck the modal basis,
whose rounding the tyre load, a difference of large terms, shows most). The figures agree
with the batch kernel plus :mod:`damper_control.core.metrics` to about 1e-13 relative
(truck tyre load 3e-12; test_fused holds them within 1e-10). A particle's figures do not
depend on which other particles share its chunk, and ``DAMPER_CONTROL_JIT=0`` gives the
same bits as numba (no fastmath).
"""

from dataclasses import dataclass
from typing import Optional

import numpy as np

from damper_control.core import laws, metrics
from damper_control.core.jit import njit, prange
from sim_plant.models import LinearPlant
from sim_plant.simulate import _road2d, discretize, initial_state, lag_alpha

# Laws the fused kernel evaluates: those that need only the damper velocity.
FUSED_LAWS = (laws.PASSIVE, laws.CURVE)
# Comfort axes of C_body, in its row order, and their weightings.
AXES = (('z', 'Wk'), ('roll', 'We'), ('pitch', 'We'))


@dataclass(frozen=True, eq=False)
class FusedModel:
    """A plant discretised for one reference damping, in the kernel's form.

    ``axes``: the comfort axes figured (names of :data:`AXES`); mt ``(n, R)``: the transpose
    of the stacked map from the state to ``z = [Phi x; v_d; x' projections on v_d and on
    the body axes (m + b); deflection (m); tyre load (r)]`` (R = n + 3 m + b + r), with zero
    rows up to a multiple of 4 states; gft ``(m, n)``: G_force transposed;
    mf ``(m + b, m)``: the projections of ``B_force``; g0, g1 ``(n, r)``: the road's first
    order hold; mr ``(m + b, r)``: the projections of ``B_road``; sos ``(b, 4, 6)`` and
    n_sections ``(b,)``: the weightings of the axes; basis ``(n, n)``: T of a modal state
    ``x = T y`` (None: the model's states), blocks ``(n, 2)``: Phi in it (see
    :func:`_modal_basis`; zeros without).
    """

    plant: LinearPlant
    dt: float
    c_ref: np.ndarray
    axes: tuple
    mt: np.ndarray
    gft: np.ndarray
    mf: np.ndarray
    g0: np.ndarray
    g1: np.ndarray
    mr: np.ndarray
    sos: np.ndarray
    n_sections: np.ndarray
    alpha: float
    basis: Optional[np.ndarray] = None
    blocks: Optional[np.ndarray] = None

    @property
    def n_states(self):
        """Number of states n."""
        return self.plant.n_states

    @property
    def fast_path(self):
        """The specialised step that applies, or None for the general one.

        ``'1111'``: 4 states, 1 damper, 1 road input, Wk only (the quarter car, written
        out); ``'modal_24_4_6_3'``: the general step compiled for 24 modal states, 4
        dampers, 6 road inputs and 3 axes (the truck), whose loop counts are then constants.
        """
        p = self.plant
        dims = (p.n_states, p.n_dampers, p.n_road, len(self.axes))
        if dims == (4, 1, 1, 1) and int(self.n_sections[0]) == 4 and self.basis is None:
            return '1111'
        if self.basis is not None and dims + (self.mt.shape[0],) == _TRUCK_DIMS[:5]:
            return 'modal_24_4_6_3'
        return None


MODAL_MIN_STATES = 8    # below it the dense Phi is as cheap as the modal blocks
MODAL_MAX_RESIDUE = 1e-13   # off-block part of T^-1 Phi T dropped, relative to its largest
MODAL_MAX_COND = 1e6        # condition number of the modal basis accepted


def _modal_basis(phi):
    """Real modal basis of Phi: ``(n, n) -> (T (n, n), blocks (n, 2))`` or None.

    Columns of T: the real and imaginary parts of one eigenvector of each complex pair, then
    the real eigenvectors (paired), each of unit norm; ``T^-1 Phi T`` is then 2 x 2 blocks,
    row j holding ``blocks[j] = (entry j, j; entry j, j ^ 1)``. None when n is odd, the
    real eigenvalues do not pair, the basis is ill-conditioned or the blocks leave more
    than :data:`MODAL_MAX_RESIDUE` outside.
    """
    n = phi.shape[0]
    if n % 2:
        return None
    w, v = np.linalg.eig(phi)
    reals = [i for i in range(n) if w[i].imag == 0.0]
    if len(reals) % 2:
        return None
    cols = []
    for i in range(n):
        if w[i].imag > 0.0:
            cols += [v[:, i].real, v[:, i].imag]
    cols += [v[:, i].real for i in reals]
    if len(cols) != n:
        return None
    T = np.column_stack(cols)
    T = T / np.linalg.norm(T, axis=0)
    if np.linalg.cond(T) > MODAL_MAX_COND:
        return None
    py = np.linalg.solve(T, phi @ T)
    j = np.arange(n)
    blocks = np.column_stack((py[j, j], py[j, j ^ 1]))
    rest = py.copy()
    rest[j, j] = 0.0
    rest[j, j ^ 1] = 0.0
    if np.max(np.abs(rest)) > MODAL_MAX_RESIDUE * np.max(np.abs(py)):
        return None
    return T, blocks


def fused_model(plant, dt, c_ref, axes=None, basis='auto'):
    """Build the :class:`FusedModel` of a plant for reference damping ``c_ref (m,)``.

    axes: comfort axes (names of :data:`AXES`, a prefix of them); default heave only for a
    body without roll and pitch rows, else all three. basis: 'state' (the model's states,
    dense Phi), 'modal' (:func:`_modal_basis`; ValueError if it has none) or 'auto' (modal
    from :data:`MODAL_MIN_STATES` states where it exists).
    """
    c_ref = np.asarray(np.broadcast_to(np.asarray(c_ref, dtype=np.float64),
                                       (plant.n_dampers,)), dtype=np.float64).copy()
    names = [a for a, _ in AXES]
    if axes is None:
        rotates = np.any(np.asarray(plant.C_body)[1:] != 0.0)
        axes = tuple(names if rotates else names[:1])
    axes = tuple(axes)
    if axes != tuple(names[:len(axes)]) or not axes:
        raise ValueError(f'axes {axes!r}: expected a non-empty prefix of {names}')
    b = len(axes)
    d = discretize(plant, dt, c_ref[None, :])
    proj = np.vstack((plant.C_vd, np.asarray(plant.C_body)[:b]))
    phi, g0, g1, gf = d.Phi[0], d.G_road0[0], d.G_road1[0], d.G_force[0]
    outputs = np.vstack((plant.C_vd, proj @ plant.A, plant.C_defl, plant.C_tyre))
    if basis not in ('auto', 'state', 'modal'):
        raise ValueError(f"basis {basis!r}: expected 'auto', 'state' or 'modal'")
    modal = None
    if basis == 'modal' or (basis == 'auto' and plant.n_states >= MODAL_MIN_STATES):
        modal = _modal_basis(phi)
        if modal is None and basis == 'modal':
            raise ValueError('basis modal: Phi has no well-conditioned real modal basis')
    blocks = np.zeros((plant.n_states, 2))
    if modal is None:
        stacked = np.vstack((phi, outputs))
        T = None
    else:
        # x = T y: the outputs see T, the inputs T^-1; Phi's part of z is the blocks.
        T, blocks = modal
        stacked = np.vstack((np.zeros_like(phi), outputs @ T))
        g0, g1, gf = (np.linalg.solve(T, a) for a in (g0, g1, gf))

    def c(a):
        return np.ascontiguousarray(a, dtype=np.float64)
    sos = np.zeros((b, 4, 6))
    # Unused sections stay identities: y = 1 x + 0, exactly x.
    sos[:, :, 0] = 1.0
    sos[:, :, 3] = 1.0
    n_sec = np.zeros(b, dtype=np.int64)
    kinds = dict(AXES)
    for i, name in enumerate(axes):
        s = metrics.weighting_sos(kinds[name], 1.0 / dt)
        sos[i, :s.shape[0]] = s
        n_sec[i] = s.shape[0]
    mt = np.zeros((-(-plant.n_states // 4) * 4, stacked.shape[0]))
    mt[:plant.n_states] = stacked.T
    return FusedModel(plant, float(dt), c_ref, axes, mt, c(gf.T), c(proj @ plant.B_force),
                      c(g0), c(g1), c(proj @ plant.B_road), sos, n_sec,
                      lag_alpha(plant.actuator_time_constant, dt), T, c(blocks))


BLOCK = 64  # steps whose road input is formed at once and shared by a chunk's particles


@njit(parallel=True)
def _figures_kernel(mt, blocks, j0, gft, mf, ur, sos, n_sec, law, params, c_min, c_max,
                    alpha, c_ref, x0, c0, dt, n_drop, chunks, out_sq_axes, out_sq_defl,
                    out_sq_tyre):
    # Chunks are independent: one per thread, never a split of the time steps.
    dims = (x0.shape[0], c_ref.shape[0], out_sq_tyre.shape[1], sos.shape[0], mt.shape[0], j0)
    for g in prange(chunks.shape[0] - 1):
        _chunk(mt, blocks, gft, mf, ur, sos, n_sec, law, params, c_min, c_max, alpha, c_ref,
               x0, c0, dt, n_drop, chunks[g], chunks[g + 1], out_sq_axes, out_sq_defl,
               out_sq_tyre, dims)


# (n, m, r, b, n rounded up to 4, j0) of the truck in its modal basis: the general step with
# these as constants lets the compiler unroll and vectorise its short loops (a quarter off
# the step's time, the same bits: bench_optimize, test_fused).
_TRUCK_DIMS = (24, 4, 6, 3, 24, 24)


@njit(parallel=True)
def _figures_kernel_truck(mt, blocks, gft, mf, ur, sos, n_sec, law, params, c_min, c_max,
                          alpha, c_ref, x0, c0, dt, n_drop, chunks, out_sq_axes, out_sq_defl,
                          out_sq_tyre):
    for g in prange(chunks.shape[0] - 1):
        _chunk(mt, blocks, gft, mf, ur, sos, n_sec, law, params, c_min, c_max, alpha, c_ref,
               x0, c0, dt, n_drop, chunks[g], chunks[g + 1], out_sq_axes, out_sq_defl,
               out_sq_tyre, _TRUCK_DIMS)


@njit(parallel=True)
def _figures_kernel_1111(mt, gft, mf, ur, sos, law, params, c_min, c_max, alpha, c_ref, x0,
                         c0, dt, n_drop, chunks, out_sq_axes, out_sq_defl, out_sq_tyre):
    # A kernel of its own: a model compiles only the step it runs (compile time).
    for g in prange(chunks.shape[0] - 1):
        _chunk_1111(mt, gft, mf, ur, sos, law, params, c_min, c_max, alpha, c_ref, x0, c0, dt,
                    n_drop, chunks[g], chunks[g + 1], out_sq_axes, out_sq_defl, out_sq_tyre)


@njit(inline='always')
def _rows_of_z(n, m, b):
    """Where z's row groups start: ``-> (v_d, v_d', body axes, deflection, tyre load)``.

    z = [x part (n); v_d (m); x' projections: v_d' (m), then the body axes (b);
    deflection (m); tyre load (r)]; the fed-back rows (the x part if dense, v_d, v_d') are
    contiguous, so one loop covers them.
    """
    return n, n + m, n + 2 * m, n + 2 * m + b, n + 3 * m + b


@njit(parallel=True)
def _road_rows_kernel(g0, g1, mr, d_tyre, road, n, ip, it, U):
    # Steps are independent here (the road is known ahead): blocks of them per thread.
    N = road.shape[0] - 1
    r = road.shape[1]
    for kb in prange(-(-N // BLOCK)):
        for k in range(kb * BLOCK, min(N, (kb + 1) * BLOCK)):
            r0 = road[k]
            r1 = road[k + 1]
            for j in range(n):
                s = 0.0
                for q in range(r):
                    s += g0[j, q] * r0[q] + g1[j, q] * (r1[q] - r0[q])
                U[k, j] = s
            for j in range(mr.shape[0]):
                s = 0.0
                for q in range(r):
                    s += mr[j, q] * r0[q]
                U[k, ip + j] = s
            for q in range(r):
                U[k, it + q] = r0[q] * d_tyre[q]


def road_rows(model, road):
    """Return the road's share of every row of ``z``, per step: ``(N + 1, r) -> (N, R)``.

    It is the same for every particle and every call on that road, so an optimizer forms it
    once (:class:`damper_control.optim.objective.CurveEvaluator`) and passes it to
    :func:`figures_batch`. Rows of z without a road term (v_d, the deflections) are zero.
    """
    plant = model.plant
    road = _road2d(plant, road)
    n = plant.n_states
    _, ivd, _, _, it = _rows_of_z(n, plant.n_dampers, len(model.axes))
    U = np.zeros((road.shape[0] - 1, model.mt.shape[1]))
    # The road's projection rows (mr) start at v_d' (the projections' first group).
    _road_rows_kernel(model.g0, model.g1, model.mr, np.asarray(plant.D_tyre, dtype=np.float64),
                      road, n, ivd, it, U)
    return U


@njit(inline='always')
def _section(b0, b1, b2, a1, a2, y, z0, z1):
    """One biquad of scipy's sosfilt (direct form II transposed): ``-> (out, z0, z1)``."""
    yo = b0 * y + z0
    return yo, b1 * y - a1 * yo + z1, b2 * y - a2 * yo


# C901: a numba kernel. Its branches are the per-step loop nest (state update, law, weighting
# filters, sums) compiled as one; the step's order of operations is the contract (test_fused).
@njit(inline='always')
def _chunk(mt, blocks, gft, mf, ur, sos, n_sec, law, params,  # noqa: C901
           c_min, c_max, alpha, c_ref, x0, c0, dt, n_drop, p0, p1, out_sq_axes, out_sq_defl,
           out_sq_tyre, dims):
    """Run the general step for particles p0..p1-1 over the whole road; write their sums.

    Two passes per block of :data:`BLOCK` steps and particle. The step itself computes only
    the rows the loop feeds back (v_d and its derivative), and keeps the state before each
    update (``xs (nq, BLOCK)``) and the damper terms ``c v_d``; the figures' rows (body
    axes, deflections, tyre loads) and the weighting filters then run over the block with
    time innermost (contiguous, SIMD). Every row has the same terms in the same order as
    in one pass, so the figures have the same bits.

    dims = (n, m, r, b, nq, j0): states, dampers, road inputs, axes, n rounded up to a
    multiple of 4 (zero rows of mt, zero states) and j0. j0 = 0: the x part of z is in the
    stacked product (a dense Phi); j0 = n: the state is in a modal basis and Phi is 2 x 2
    blocks, ``z[j] = blocks[j, 0] x[j] + blocks[j, 1] x[j ^ 1]``. Inlined into its kernels,
    so constant dims compile to constant loop counts.
    """
    N = ur.shape[0]
    n, m, r, b, nq, j0 = dims
    rows = n + 3 * m + b + r
    n_p = p1 - p0
    iv, ivd, ib, idf, it = _rows_of_z(n, m, b)
    x = np.zeros((n_p, nq))
    c_prev = np.empty((n_p, m))
    for p in range(n_p):
        for j in range(n):
            x[p, j] = x0[j]
        for i in range(m):
            c_prev[p, i] = c0[i]
    zi = np.zeros((n_p, b, 4, 2))
    sq_a = np.zeros((n_p, b))
    sq_d = np.zeros((n_p, m))
    sq_t = np.zeros((n_p, r))
    z = np.empty(rows)
    c_app = np.empty(m)
    dc = np.empty(m)
    df = np.empty(m)
    xs = np.zeros((nq, BLOCK))      # the state of every step of the block, time innermost
    cv = np.zeros((m, BLOCK))       # c v_d of every step (the damper term of the body axes)
    w = np.empty(BLOCK)
    for k0 in range(0, N, BLOCK):
        nb = min(BLOCK, N - k0)
        U = ur[k0:k0 + nb]
        kd = max(0, n_drop - k0)    # first kept step of the block
        for p in range(n_p):
            pp = params[p0 + p]
            xp = x[p]
            cp = c_prev[p]
            for kk in range(nb):
                for q in range(nq):
                    xs[q, kk] = xp[q]
                # 1. measure the fed-back rows: v_d and v_d', four states at a time (the
                # same terms in the same order as every row of the figures below).
                for j in range(j0, ib):
                    z[j] = U[kk, j]
                for q in range(0, nq, 4):
                    xa = xp[q]
                    xb = xp[q + 1]
                    xc = xp[q + 2]
                    xd = xp[q + 3]
                    for j in range(j0, ib):
                        z[j] += ((mt[q, j] * xa + mt[q + 1, j] * xb)
                                 + (mt[q + 2, j] * xc + mt[q + 3, j] * xd))
                for j in range(j0):
                    z[j] = U[kk, j] + (blocks[j, 0] * xp[j] + blocks[j, 1] * xp[j ^ 1])
                for i in range(m):
                    cv[i, kk] = cp[i] * z[iv + i]
                for j in range(m):
                    s = 0.0
                    for i in range(m):
                        s += mf[j, i] * cv[i, kk]
                    z[ivd + j] += s
                # 2. the law and the actuator lag.
                for i in range(m):
                    c = laws.command(law, pp, z[iv + i], 0.0, 0.0, 0.0, c_min, c_max)
                    c_app[i] = cp[i] + alpha * (c - cp[i])
                    dc[i] = (c_app[i] - cp[i]) * z[iv + i]
                # 3. advance: mid-step v_d with the new force, held force, exact part.
                for i in range(m):
                    dv = z[ivd + i]
                    for q in range(m):
                        dv += mf[i, q] * dc[q]
                    df[i] = (c_app[i] - c_ref[i]) * (z[iv + i] + 0.5 * dt * dv)
                # State by state, the dampers' terms added in damper order (j outer is
                # faster; the same sums as damper by damper).
                for j in range(n):
                    s = z[j]
                    for i in range(m):
                        s += gft[i, j] * df[i]
                    xp[j] = s
                for i in range(m):
                    cp[i] = c_app[i]
            # 4. the figures of the block's samples: each row over time, then its filter.
            for j in range(ib, rows):
                for kk in range(nb):
                    w[kk] = U[kk, j]
                for q in range(0, nq, 4):
                    ma = mt[q, j]
                    mb = mt[q + 1, j]
                    mc = mt[q + 2, j]
                    md = mt[q + 3, j]
                    xa = xs[q]
                    xb = xs[q + 1]
                    xc = xs[q + 2]
                    xd = xs[q + 3]
                    for kk in range(nb):
                        w[kk] += (ma * xa[kk] + mb * xb[kk]) + (mc * xc[kk] + md * xd[kk])
                if j < idf:
                    a = j - ib
                    for kk in range(nb):
                        s = 0.0
                        for i in range(m):
                            s += mf[m + a, i] * cv[i, kk]
                        w[kk] += s
                    zs = zi[p, a]
                    for kk in range(nb):
                        y = w[kk]
                        for s_ in range(n_sec[a]):
                            y, zs[s_, 0], zs[s_, 1] = _section(
                                sos[a, s_, 0], sos[a, s_, 1], sos[a, s_, 2], sos[a, s_, 4],
                                sos[a, s_, 5], y, zs[s_, 0], zs[s_, 1])
                        w[kk] = y
                    acc = sq_a[p, a]
                    for kk in range(kd, nb):
                        acc += w[kk] * w[kk]
                    sq_a[p, a] = acc
                elif j < it:
                    acc = sq_d[p, j - idf]
                    for kk in range(kd, nb):
                        acc += w[kk] * w[kk]
                    sq_d[p, j - idf] = acc
                else:
                    acc = sq_t[p, j - it]
                    for kk in range(kd, nb):
                        acc += w[kk] * w[kk]
                    sq_t[p, j - it] = acc
    for p in range(n_p):
        for a in range(b):
            out_sq_axes[p0 + p, a] = sq_a[p, a]
        for i in range(m):
            out_sq_defl[p0 + p, i] = sq_d[p, i]
        for i in range(r):
            out_sq_tyre[p0 + p, i] = sq_t[p, i]


@njit
def _chunk_1111(mt, gft, mf, ur, sos, law, params, c_min, c_max, alpha, c_ref, x0, c0, dt,
                n_drop, p0, p1, out_sq_axes, out_sq_defl, out_sq_tyre):
    """:func:`_chunk` for 4 states, 1 damper, 1 road input, 1 axis of 4 sections.

    The quarter car's fast path: the state, the filter and the sums live in registers, the
    loops are written out. The same terms in the same order as :func:`_chunk`, so both give
    the same bits (test_fused holds them together).
    """
    N = ur.shape[0]
    # z rows: 0-3 x part, 4 v_d, 5 v_d', 6 heave accel, 7 deflection, 8 tyre load.
    m00, m01, m02, m03, m04 = mt[0, 0], mt[0, 1], mt[0, 2], mt[0, 3], mt[0, 4]
    m05, m06, m07, m08 = mt[0, 5], mt[0, 6], mt[0, 7], mt[0, 8]
    m10, m11, m12, m13, m14 = mt[1, 0], mt[1, 1], mt[1, 2], mt[1, 3], mt[1, 4]
    m15, m16, m17, m18 = mt[1, 5], mt[1, 6], mt[1, 7], mt[1, 8]
    m20, m21, m22, m23, m24 = mt[2, 0], mt[2, 1], mt[2, 2], mt[2, 3], mt[2, 4]
    m25, m26, m27, m28 = mt[2, 5], mt[2, 6], mt[2, 7], mt[2, 8]
    m30, m31, m32, m33, m34 = mt[3, 0], mt[3, 1], mt[3, 2], mt[3, 3], mt[3, 4]
    m35, m36, m37, m38 = mt[3, 5], mt[3, 6], mt[3, 7], mt[3, 8]
    f6 = mf[1, 0]   # B_force's share of the heave row (6) and of the v_d' row (5)
    f5 = mf[0, 0]
    h0, h1, h2, h3 = gft[0, 0], gft[0, 1], gft[0, 2], gft[0, 3]
    cr = c_ref[0]
    b00, b01, b02, a01, a02 = sos[0, 0, 0], sos[0, 0, 1], sos[0, 0, 2], sos[0, 0, 4], sos[0, 0, 5]
    b10, b11, b12, a11, a12 = sos[0, 1, 0], sos[0, 1, 1], sos[0, 1, 2], sos[0, 1, 4], sos[0, 1, 5]
    b20, b21, b22, a21, a22 = sos[0, 2, 0], sos[0, 2, 1], sos[0, 2, 2], sos[0, 2, 4], sos[0, 2, 5]
    b30, b31, b32, a31, a32 = sos[0, 3, 0], sos[0, 3, 1], sos[0, 3, 2], sos[0, 3, 4], sos[0, 3, 5]
    n_p = p1 - p0
    st = np.zeros((n_p, 16))
    for p in range(n_p):
        st[p, 0:4] = x0[0:4]
        st[p, 4] = c0[0]
    for k0 in range(0, N, BLOCK):
        nb = min(BLOCK, N - k0)
        U = ur[k0:k0 + nb]
        for p in range(n_p):
            pp = params[p0 + p]
            x0_, x1_, x2_, x3_, cp = st[p, 0], st[p, 1], st[p, 2], st[p, 3], st[p, 4]
            z00, z01, z10, z11 = st[p, 5], st[p, 6], st[p, 7], st[p, 8]
            z20, z21, z30, z31 = st[p, 9], st[p, 10], st[p, 11], st[p, 12]
            sa, sd, stt = st[p, 13], st[p, 14], st[p, 15]
            for kk in range(nb):
                # Same association as _chunk: U + ((m0 x0 + m1 x1) + (m2 x2 + m3 x3)).
                v = U[kk, 4] + ((m04 * x0_ + m14 * x1_) + (m24 * x2_ + m34 * x3_))
                acc = U[kk, 6] + ((m06 * x0_ + m16 * x1_) + (m26 * x2_ + m36 * x3_))
                vdot = U[kk, 5] + ((m05 * x0_ + m15 * x1_) + (m25 * x2_ + m35 * x3_))
                acc += f6 * (cp * v)
                vdot += f5 * (cp * v)
                c = laws.command(law, pp, v, 0.0, 0.0, 0.0, c_min, c_max)
                ca = cp + alpha * (c - cp)
                dc = (ca - cp) * v
                # Wk: the four sections of _section, written out.
                y, z00, z01 = _section(b00, b01, b02, a01, a02, acc, z00, z01)
                y, z10, z11 = _section(b10, b11, b12, a11, a12, y, z10, z11)
                y, z20, z21 = _section(b20, b21, b22, a21, a22, y, z20, z21)
                y, z30, z31 = _section(b30, b31, b32, a31, a32, y, z30, z31)
                if k0 + kk >= n_drop:
                    sa += y * y
                    d = U[kk, 7] + ((m07 * x0_ + m17 * x1_) + (m27 * x2_ + m37 * x3_))
                    sd += d * d
                    t = U[kk, 8] + ((m08 * x0_ + m18 * x1_) + (m28 * x2_ + m38 * x3_))
                    stt += t * t
                dv = vdot + f5 * dc
                f = (ca - cr) * (v + 0.5 * dt * dv)
                n0 = U[kk, 0] + ((m00 * x0_ + m10 * x1_) + (m20 * x2_ + m30 * x3_)) + h0 * f
                n1 = U[kk, 1] + ((m01 * x0_ + m11 * x1_) + (m21 * x2_ + m31 * x3_)) + h1 * f
                n2 = U[kk, 2] + ((m02 * x0_ + m12 * x1_) + (m22 * x2_ + m32 * x3_)) + h2 * f
                n3 = U[kk, 3] + ((m03 * x0_ + m13 * x1_) + (m23 * x2_ + m33 * x3_)) + h3 * f
                x0_, x1_, x2_, x3_, cp = n0, n1, n2, n3, ca
            st[p, 0], st[p, 1], st[p, 2], st[p, 3], st[p, 4] = x0_, x1_, x2_, x3_, cp
            st[p, 5], st[p, 6], st[p, 7], st[p, 8] = z00, z01, z10, z11
            st[p, 9], st[p, 10], st[p, 11], st[p, 12] = z20, z21, z30, z31
            st[p, 13], st[p, 14], st[p, 15] = sa, sd, stt
    for p in range(n_p):
        out_sq_axes[p0 + p, 0] = st[p, 13]
        out_sq_defl[p0 + p, 0] = st[p, 14]
        out_sq_tyre[p0 + p, 0] = st[p, 15]


@dataclass(frozen=True, eq=False)
class FusedFigures:
    """Mean squares over the kept samples, per copy.

    axes ``(P, b)``: the weighted body axes in :attr:`FusedModel.axes` order
    ((m/s^2)^2, (rad/s^2)^2); deflection ``(P, m)`` (m^2); tyre load ``(P, r)`` (N^2).
    """

    axes: np.ndarray
    deflection: np.ndarray
    tyre_load: np.ndarray


def figures_batch(model, road, law, params, n_drop, *, n_chunks=None, x0=None,
                  fast_path=None, rows=None):
    """Run P copies on one road and return their :class:`FusedFigures`.

    road ``(N + 1, r)``; law: a code of :data:`FUSED_LAWS`; params ``(P, n_params)``;
    n_drop: samples left out at the start (the filters run over them); n_chunks: particle
    chunks run in parallel (default: the JIT's thread count, at most P); x0 ``(n,)``:
    default the static equilibrium on the first road sample; fast_path: False runs the
    general step even where a specialised one exists (the test of the specialisation);
    rows ``(N, R)``: :func:`road_rows` of this model and road, formed here when None.
    """
    plant = model.plant
    if law not in FUSED_LAWS:
        raise ValueError(f'law {law}: the fused kernel runs only {FUSED_LAWS} (laws of v_d)')
    road = _road2d(plant, road)
    params = np.ascontiguousarray(np.atleast_2d(np.asarray(params, dtype=np.float64)))
    P, N = params.shape[0], road.shape[0] - 1
    if not 0 <= n_drop < N:
        raise ValueError(f'n_drop {n_drop}: expected 0 <= n_drop < {N} samples')
    if n_chunks is None:
        n_chunks = _threads()
    n_chunks = max(1, min(int(n_chunks), P))
    chunks = np.linspace(0, P, n_chunks + 1).round().astype(np.int64)
    x0 = initial_state(plant, road) if x0 is None else np.asarray(x0, dtype=np.float64)
    b, m, r = len(model.axes), plant.n_dampers, plant.n_road
    special = model.fast_path if fast_path is None or fast_path else None
    if model.basis is not None:
        x0 = np.linalg.solve(model.basis, x0)
    if rows is None:
        rows = road_rows(model, road)
    elif rows.shape != (N, model.mt.shape[1]):
        raise ValueError(f'rows: shape {rows.shape}, expected {(N, model.mt.shape[1])} '
                         f'(road_rows of this model and road)')
    c0 = np.full(m, float(plant.c_min))
    sq_a, sq_d, sq_t = np.empty((P, b)), np.empty((P, m)), np.empty((P, r))
    head = (model.gft, model.mf, np.ascontiguousarray(rows, dtype=np.float64), model.sos)
    tail = (int(law), params, float(plant.c_min), float(plant.c_max), model.alpha,
            model.c_ref, x0, c0, model.dt, int(n_drop), chunks, sq_a, sq_d, sq_t)
    if special == '1111':
        _figures_kernel_1111(model.mt, *head, *tail)
    elif special is not None:
        _figures_kernel_truck(model.mt, model.blocks, *head, model.n_sections, *tail)
    else:
        j0 = model.n_states if model.basis is not None else 0
        _figures_kernel(model.mt, model.blocks, j0, *head, model.n_sections, *tail)
    kept = N - n_drop
    return FusedFigures(sq_a / kept, sq_d / kept, sq_t / kept)


def _threads():
    from damper_control.core.jit import jit_enabled
    if not jit_enabled():
        return 1
    import numba
    return numba.get_num_threads()
