"""Semi-active control laws: one implementation, shared by the node, the simulator and the PSO.

Every law maps a measurement of one damper to a damping coefficient c in [c_min, c_max]
(N s/m). The damper force is ``c * v_d``; ``v_d = zs_dot - zu_dot`` is the damper relative
velocity, positive in extension (rebound).

A law is identified by an integer code and a flat float64 parameter vector ``p`` so that the
JIT-compiled simulation kernel can evaluate it per step without Python objects:

========== ==== =====================================================================
law        code p
========== ==== =====================================================================
passive    0    [c]
skyhook    1    [] -- c_max when v_d * zs_dot > 0 (paper eq. 10)
add        2    [] -- c_max when v_d * zs_ddot > 0 (paper eq. 20)
sh_add     3    [alpha] -- Savaresi & Spelta 2007 mixed SH-ADD, alpha in rad/s
groundhook 4    [] -- c_max when v_d * zu_dot < 0
curve      5    packed curve (see :mod:`damper_control.core.curves`)
clipped_lq 6    [] -- stateful (a Kalman filter per damper): :mod:`damper_control.core.lq`
========== ==== =====================================================================

``clipped_lq`` keeps a state per damper, so the stateless :func:`command` does not run it
(it gives c_min there): the guard, a replay and a scenario's run call
:mod:`damper_control.core.lq` sample by sample.

``command`` is scalar (per damper) and compiled; ``commands`` loops it over dampers or
particles: ``(n,) -> (n,)``.
"""

import numpy as np

from damper_control.core.jit import njit

PASSIVE = 0
SKYHOOK = 1
ADD = 2
SH_ADD = 3
GROUNDHOOK = 4
CURVE = 5
CLIPPED_LQ = 6

LAW_CODES = {
    'passive': PASSIVE,
    'skyhook': SKYHOOK,
    'add': ADD,
    'sh_add': SH_ADD,
    'groundhook': GROUNDHOOK,
    'curve': CURVE,
    'clipped_lq': CLIPPED_LQ,
}

# Which measurements each law needs besides v_d (the node subscribes to body data only then).
NEEDS_BODY = {
    'passive': False, 'curve': False, 'skyhook': True, 'add': True, 'sh_add': True,
    'groundhook': True, 'clipped_lq': True,
}

# Curve forms, the first entry of a packed curve vector.
FORM_MULTIPOINT = 0
FORM_EMPIRICAL = 1
FORM_POLYNOMIAL = 2


@njit(inline='always')
def _clamp(c, c_min, c_max):
    # NaN compares false everywhere: map it to the safe soft end rather than propagate it.
    if not c >= c_min:
        return c_min
    if c > c_max:
        return c_max
    return c


@njit(inline='always')
def curve_raw(p, v):
    """Evaluate a packed curve at relative velocity v (m/s), before clamping; scalar.

    Packed layouts (float64 vectors):
    multipoint ``[0, n, v_1..v_n, c_1..c_n]`` with v increasing: linear interpolation,
    end values held beyond the outer breakpoints;
    empirical ``[1, b0c, b1c, b2c, b3c, b0r, b1r, b2r, b3r]`` (eq. 28, compression set for
    v < 0, rebound set for v >= 0);
    polynomial ``[2, a0c, a1c, a2c, a3c, a0r, a1r, a2r, a3r]`` (eq. 29, c = a3 v^3 + a2 v^2 +
    a1 v + a0, compression set for v < 0).
    """
    form = int(p[0])
    if form == FORM_MULTIPOINT:
        n = int(p[1])
        if v <= p[2]:
            return p[2 + n]
        if v >= p[1 + n]:
            return p[1 + 2 * n]
        # n is 8 in practice: a linear scan beats bisection at this size.
        i = 1
        while v > p[2 + i]:
            i += 1
        v0 = p[1 + i]
        v1 = p[2 + i]
        c0 = p[1 + n + i]
        c1 = p[2 + n + i]
        return c0 + (c1 - c0) * (v - v0) / (v1 - v0)
    off = 1 if v < 0.0 else 5
    if form == FORM_EMPIRICAL:
        b0 = p[off]
        b1 = p[off + 1]
        b2 = p[off + 2]
        b3 = p[off + 3]
        den = b0 * v * v + b1 + b2 * v
        if den == 0.0:
            return b3 * v
        return b0 * v * (b1 + b2 * v) / den + b3 * v
    # polynomial
    return ((p[off + 3] * v + p[off + 2]) * v + p[off + 1]) * v + p[off]


@njit(inline='always')
def command(law, p, v_d, zs_dot, zs_ddot, zu_dot, c_min, c_max):
    """Damping coefficient (N s/m) for one damper; always within [c_min, c_max].

    v_d: damper relative velocity (m/s, extension positive); zs_dot, zs_ddot: sprung mass
    absolute velocity and acceleration at the damper; zu_dot: unsprung velocity. A NaN
    measurement gives c_min (soft), never NaN.
    """
    if law == PASSIVE:
        c = p[0]
    elif law == SKYHOOK:
        c = c_max if v_d * zs_dot > 0.0 else c_min
    elif law == ADD:
        c = c_max if v_d * zs_ddot > 0.0 else c_min
    elif law == SH_ADD:
        alpha = p[0]
        # Frequency selector of Savaresi & Spelta (2007): ADD above alpha, SH below.
        if zs_ddot * zs_ddot - alpha * alpha * zs_dot * zs_dot > 0.0:
            c = c_max if v_d * zs_ddot > 0.0 else c_min
        else:
            c = c_max if v_d * zs_dot > 0.0 else c_min
    elif law == GROUNDHOOK:
        c = c_max if v_d * zu_dot < 0.0 else c_min
    elif law == CLIPPED_LQ:
        c = c_min  # stateful: core/lq.py runs it, never this function
    else:
        c = curve_raw(p, v_d)
    return _clamp(c, c_min, c_max)


@njit(inline='always')
def commands(law, p, v_d, zs_dot, zs_ddot, zu_dot, c_min, c_max, out):
    """Vectorized :func:`command` over dampers: arrays ``(n,) -> out (n,)``; returns out.

    ``p`` is one parameter vector shared by all n dampers.
    """
    for i in range(v_d.shape[0]):
        out[i] = command(law, p, v_d[i], zs_dot[i], zs_ddot[i], zu_dot[i], c_min, c_max)
    return out


def law_code(name):
    """Return the integer code of a law name; ValueError naming the choices otherwise."""
    try:
        return LAW_CODES[name]
    except KeyError:
        raise ValueError(
            f'unknown control law {name!r}; choose one of {sorted(LAW_CODES)}') from None


def evaluate(law, p, v_d, zs_dot=None, zs_ddot=None, zu_dot=None, *, c_min, c_max):
    """Evaluate a law on any-shaped arrays: ``(...) -> (...)`` commands (a new array)."""
    v = np.asarray(v_d, dtype=np.float64)
    zeros = np.zeros_like(v)

    def arr(x):
        return zeros if x is None else np.ascontiguousarray(
            np.broadcast_to(np.asarray(x, dtype=np.float64), v.shape))
    flat = [arr(x).ravel() for x in (v, zs_dot, zs_ddot, zu_dot)]
    out = np.empty(v.size)
    commands(int(law), np.ascontiguousarray(p, dtype=np.float64), flat[0], flat[1], flat[2],
             flat[3], float(c_min), float(c_max), out)
    return out.reshape(v.shape)


@njit(inline='always')
def clipped_force(force, v_d, c_min, c_max):
    """Clipped-optimal damping for a wanted force (N): ``c = clip(force / v_d)``; scalar.

    The damper gives ``F = c v_d`` only; where the wanted force has the sign of v_d it is
    met as closely as [c_min, c_max] allows, otherwise (and at v_d = 0) c_min, the
    damper's least force. NaN gives c_min.
    """
    if v_d == 0.0:
        return c_min
    return _clamp(force / v_d, c_min, c_max)


def clipped_lq(gain, state, v_d, *, c_min, c_max):
    """Clipped-optimal LQ law over copies: ``(P, n), (P, n) or (n,), (P,) -> (P,)``.

    ``gain`` (the offline LQ state feedback, force ``F = -gain . state``; see
    :func:`load_lq_gains`), ``state`` the controller's state (plant, road height, Wk filter
    states, in :func:`load_lq_gains`'s order), v_d (m/s).
    """
    f = -np.sum(np.asarray(gain, dtype=np.float64) * np.asarray(state, dtype=np.float64),
                axis=-1)
    v = np.asarray(v_d, dtype=np.float64)
    with np.errstate(divide='ignore', invalid='ignore'):
        c = np.where(v != 0.0, f / np.where(v != 0.0, v, 1.0), c_min)
    c = np.where(np.isnan(c), c_min, c)
    return np.clip(c, c_min, c_max)


def load_lq_gains(path):
    """Read an LQ gain file (``damper_limit --write-lq-gains``): ``-> (gain (n,), dict)``.

    The dict holds the state names, weights and the operating point the gains are for.
    ValueError naming the file on a bad file.
    """
    import yaml
    try:
        with open(path, encoding='utf-8') as fh:
            doc = yaml.safe_load(fh)
        gain = np.array(doc['gain'], dtype=np.float64)
        names = list(doc['states'])
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        raise ValueError(f'{path}: not an LQ gain file ({exc})') from None
    if gain.ndim != 1 or gain.size != len(names) or not np.all(np.isfinite(gain)):
        raise ValueError(f'{path}: gain must be {len(names)} finite numbers, one per state')
    return gain, doc
