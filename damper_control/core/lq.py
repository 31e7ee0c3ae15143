"""The clipped-optimal LQ law on the node's own sensors: Kalman filter, LQ force, clip.

One implementation for the controller node (through
:class:`damper_control.core.guard.SampleGuard`), a replay of its bag, the in-process run
of a scenario and the limit's simulations (:mod:`damper_control.optim.limit`).

What the node has, per damper: ride height (the deflection, m, and v_d, m/s, of
``/suspension/ride_height``) and the body accelerometer (the sprung acceleration, m/s^2,
effort of ``<damper>/sprung`` on ``/suspension/body_motion``). Ride height alone gives the
relative states only: the absolute body velocity would come through the model alone,
which leaves its low-frequency part unobserved; the accelerometer pins it. A steady-state
Kalman filter estimates ``q = [z_s, z_s', z_u, z_u', z_r]`` (plant and road height) from
the three; the controller keeps the ISO 2631-1 Wk filter of the measured acceleration
itself (8 states ``w``); the LQ force is ``F = -gain_q . q - gain_w . w`` and the command
``c = clip(F / v_d, c_min, c_max)`` (:func:`damper_control.core.laws.clipped_force`).

Per sample, per damper (:func:`lq_command`, then :func:`lq_advance` with the command that
was sent, which may be the guard's failsafe_c):

1. correct the prediction with the sample (deflection, v_d, acceleration), the damper
   force in effect taken as ``c_last v_d``; a damper without a valid sample (the guard's
   substitute and failsafe stages) is not corrected: its prediction stands, and its v_d
   and acceleration are the filter's own;
2. the LQ force and its clipped command;
3. advance the Wk filter by the acceleration and predict to the next sample with the
   damper force at its mid-step value ``c (v_d + dt/2 d(v_d)/dt)``, as the simulator
   holds it (held at ``c v_d`` the estimated body velocity drifts).

The file (:func:`load_lq_file`; ``damper_limit --write-lq-law``, shipped
``config/limit/quarter_car_clipped_lq_D.yaml``) holds the gains and the discretised
filter for one model, its plant parameters and one sample period dt:
:func:`check_lq_file` refuses it for another model, other plant parameters or another
sample rate. Every array of :class:`LqState` is allocated once; the per-sample functions
are compiled and allocate nothing.
"""

from dataclasses import dataclass
import hashlib
import math
import os

import numpy as np

from damper_control.core import laws
from damper_control.core.jit import njit

N_Q = 5   # estimated plant and road states
N_W = 8   # Wk filter states
N_Y = 3   # measurements: deflection, v_d, body acceleration
SENSORS = ('deflection', 'v_d', 'body_accel')
# The plant parameters the filter is designed on (config/<model>.yaml), and their section.
PLANT_KEYS = ('sprung_mass', 'unsprung_mass', 'spring_stiffness', 'tyre_stiffness')
ROAD_KEYS = ('n0', 'n00')
MATCH_RTOL = 1e-9
# The arrays of a file and their shapes (None: the gain, 13 values).
_ARRAYS = {'kalman.phi': (N_Q, N_Q), 'kalman.gam': (N_Q,), 'kalman.H': (N_Y, N_Q),
           'kalman.h_f': (N_Y,), 'kalman.K': (N_Q, N_Y), 'kalman.P': (N_Q, N_Q),
           'kalman.vd_rate': (N_Q,), 'wk.phi': (N_W, N_W), 'wk.gam': (N_W,),
           'sensor_std': (N_Y,), 'gain': (N_Q + N_W,)}


class LqFileError(ValueError):
    """An LQ law file that cannot be used: the message names the file and the problem."""


@dataclass(frozen=True, eq=False)
class LqFile:
    """A clipped-LQ law with its Kalman filter, as read from a file (SI units).

    ``gain (13,)`` in the order ``[q (5), w (8)]``; ``phi (5, 5)``, ``gam (5,)`` the
    filter's step and the force's ZOH input, ``H (3, 5)``, ``h_f (3,)`` the measurements
    and the force's direct share of them, ``K (5, 3)`` the steady-state gain, ``P (5, 5)``
    its a-priori error covariance, ``vd_rate (5,)``, ``vd_rate_f`` d(v_d)/dt from q and
    the force; ``wk_phi (8, 8)``, ``wk_gam (8,)`` the Wk filter's step; ``sensor_std (3,)``
    the noise the filter assumes; ``dt`` (s) the sample period it is discretised for;
    ``model``, ``plant`` (name -> value of :data:`PLANT_KEYS` and :data:`ROAD_KEYS`);
    ``identity`` a short hash of the arrays and dt; ``doc`` the whole document.
    """

    path: str
    model: str
    dt: float
    plant: dict
    gain: np.ndarray
    phi: np.ndarray
    gam: np.ndarray
    H: np.ndarray
    h_f: np.ndarray
    K: np.ndarray
    P: np.ndarray
    vd_rate: np.ndarray
    vd_rate_f: float
    wk_phi: np.ndarray
    wk_gam: np.ndarray
    sensor_std: np.ndarray
    identity: str
    doc: dict


def _get(doc, key):
    node = doc
    for part in key.split('.'):
        node = node[part]
    return node


def load_lq_file(path):
    """Read a clipped-LQ law file: ``-> LqFile``; :class:`LqFileError` naming what is wrong.

    It must hold the gain and the filter (``damper_limit --write-lq-law``), a model name, a
    sample period ``dt`` > 0 and the plant parameters, every number finite.
    """
    import yaml
    path = os.fspath(path)
    try:
        with open(path, encoding='utf-8') as fh:
            doc = yaml.safe_load(fh)
    except (OSError, yaml.YAMLError) as exc:
        raise LqFileError(f'{path}: cannot read an LQ law file ({exc})') from None
    if not isinstance(doc, dict) or doc.get('law') != 'clipped_lq':
        raise LqFileError(f'{path}: not a clipped-LQ law file (law: clipped_lq expected)')
    if 'kalman' not in doc:
        raise LqFileError(f'{path}: holds gains but no Kalman filter: write one with '
                          'damper_limit --write-lq-law FILE')
    arrays = {}
    for key, shape in _ARRAYS.items():
        try:
            a = np.array(_get(doc, key), dtype=np.float64)
        except (KeyError, TypeError, ValueError) as exc:
            raise LqFileError(f'{path}: {key}: missing or not numbers ({exc})') from None
        if a.shape != shape or not np.all(np.isfinite(a)):
            raise LqFileError(f'{path}: {key}: expected {shape} finite numbers, got shape '
                              f'{a.shape}')
        arrays[key] = np.ascontiguousarray(a)
    try:
        dt = float(doc['dt'])
        vrf = float(doc['kalman']['vd_rate_f'])
        model = str(doc['model'])
        plant = {k: float(doc['plant'][k]) for k in PLANT_KEYS + ROAD_KEYS}
    except (KeyError, TypeError, ValueError) as exc:
        raise LqFileError(f'{path}: dt, model, kalman.vd_rate_f and plant.'
                          f'{"/".join(PLANT_KEYS + ROAD_KEYS)} needed ({exc})') from None
    if not (math.isfinite(dt) and dt > 0 and math.isfinite(vrf)):
        raise LqFileError(f'{path}: dt must be > 0 and vd_rate_f finite, got {dt}, {vrf}')
    if np.max(np.abs(np.linalg.eigvals(arrays['wk.phi']))) >= 1.0:
        raise LqFileError(f'{path}: wk.phi is not a stable filter step')
    closed = arrays['kalman.phi'] - arrays['kalman.phi'] @ arrays['kalman.K'] @ \
        arrays['kalman.H']
    if np.max(np.abs(np.linalg.eigvals(closed))) >= 1.0:
        raise LqFileError(f'{path}: the Kalman filter is not stable (phi (I - K H))')
    h = hashlib.sha256(np.float64(dt).tobytes())
    for key in sorted(arrays):
        h.update(arrays[key].tobytes())
    h.update(np.float64(vrf).tobytes())
    return LqFile(path, model, dt, plant, arrays['gain'], arrays['kalman.phi'],
                  arrays['kalman.gam'], arrays['kalman.H'], arrays['kalman.h_f'],
                  arrays['kalman.K'], arrays['kalman.P'], arrays['kalman.vd_rate'], vrf,
                  arrays['wk.phi'], arrays['wk.gam'], arrays['sensor_std'],
                  h.hexdigest()[:12], doc)


def check_lq_file(lq, model, dt, plant):
    """Refuse an :class:`LqFile` made for another model, plant or sample rate.

    ``model`` the vehicle's name, ``dt`` its sample period (s), ``plant`` its parameters
    (name -> value; :data:`PLANT_KEYS`, :data:`ROAD_KEYS`). :class:`LqFileError` saying
    what differs and how to make a file that fits; returns ``lq``.
    """
    fix = ("write one for it: damper_limit --write-lq-law FILE (the model's "
           f'config/{model}.yaml)')
    if lq.model != model:
        # damper_limit writes the quarter car's law only (the LQ model is a quarter car)
        why = fix if model == 'quarter_car' else ('clipped_lq is built for the quarter car '
                                                  'only')
        raise LqFileError(f'{lq.path}: made for model {lq.model!r}, not {model!r}; {why}')
    if not math.isclose(lq.dt, float(dt), rel_tol=MATCH_RTOL):
        raise LqFileError(f'{lq.path}: its filter is discretised for dt = {lq.dt:g} s '
                          f'({1 / lq.dt:g} Hz), the samples come every {float(dt):g} s '
                          f'({1 / float(dt):g} Hz); {fix}')
    for key in PLANT_KEYS + ROAD_KEYS:
        have = plant.get(key)
        if have is None or not math.isclose(lq.plant[key], float(have), rel_tol=MATCH_RTOL):
            raise LqFileError(f'{lq.path}: made for {key} = {lq.plant[key]:g}, the '
                              f'{model} has {have}; {fix}')
    return lq


def model_values(model):
    """Return ``(dt, plant values)`` of config/<model>.yaml as :func:`check_lq_file` takes them.

    ValueError naming the file when it lacks them.
    """
    from damper_control.core.curves import CurveError, read_node_params
    from damper_control.core.paths import config_path
    try:
        p = read_node_params(config_path(f'{model}.yaml'), 'plant_node')
        section, road = p[model], p.get('road', {})
        values = {k: float(section[k]) for k in PLANT_KEYS if k in section}
        values.update({k: float(road[k]) for k in ROAD_KEYS if k in road})
        return float(p.get('dt', 0.001)), values
    except (FileNotFoundError, CurveError, KeyError, TypeError, ValueError) as exc:
        raise ValueError(f'model: no plant parameters for {model!r} (config/{model}.yaml: '
                         f'{exc})') from None


class LqState:
    """The per-damper state of the clipped-LQ law for m dampers (arrays allocated once).

    ``q (m, 5)`` the filter's estimate, ``w (m, 8)`` the Wk filter, ``c_last (m,)`` the
    command in effect, ``v_last``, ``a_last (m,)`` this sample's v_d and acceleration as
    the filter took them. Starts at rest (the static equilibrium, q = 0). :meth:`command`
    then :meth:`advance` once per sample.
    """

    def __init__(self, lq, m, c_start):
        self.lq = lq
        self.m = int(m)
        self.q = np.zeros((self.m, N_Q))
        self.w = np.zeros((self.m, N_W))
        self.c_last = np.full(self.m, float(c_start))
        self.v_last = np.zeros(self.m)
        self.a_last = np.zeros(self.m)
        self.use_all = np.ones(self.m, dtype=np.bool_)
        self._tq = np.zeros(N_Q)
        self._tw = np.zeros(N_W)
        self._c_start = float(c_start)
        self.gain_q = np.ascontiguousarray(lq.gain[:N_Q])
        self.gain_w = np.ascontiguousarray(lq.gain[N_Q:])

    def reset(self):
        """Back to rest (a restarted sensor clock): estimate, Wk filter and command."""
        self.q.fill(0.0)
        self.w.fill(0.0)
        self.c_last.fill(self._c_start)
        self.v_last.fill(0.0)
        self.a_last.fill(0.0)

    def command(self, pos, v, zsa, use, c_min, c_max, out):
        """Correct, then the clipped LQ command: ``(m,) x 3, use (m,) bool -> out (m,)``."""
        lq = self.lq
        lq_command(lq.H, lq.h_f, lq.K, self.gain_q, self.gain_w, self.q, self.w, self.c_last,
                   self.v_last, self.a_last, pos, v, zsa, use, c_min, c_max, out)
        return out

    def advance(self, sent):
        """Predict to the next sample with the commands ``sent (m,)`` in effect."""
        lq = self.lq
        lq_advance(lq.phi, lq.gam, lq.vd_rate, lq.vd_rate_f, lq.wk_phi, lq.wk_gam, lq.dt,
                   self.q, self.w, self.c_last, self.v_last, self.a_last, sent, self._tq,
                   self._tw)


@njit
def lq_command(H, h_f, K, gain_q, gain_w, q, w, c_last, v_last, a_last, pos, v, zsa,
               use, c_min, c_max, out):
    """Correct each damper's estimate and command it; arrays ``(m, ...)``, out ``(m,)``.

    A damper with ``use[i]`` False keeps its prediction (its v_d and acceleration are the
    filter's own); its command is still computed (the guard may replace it).
    """
    nq = q.shape[1]
    for i in range(q.shape[0]):
        if use[i]:
            vm = v[i]
            am = zsa[i]
            f_prev = c_last[i] * vm   # the force in effect, as the controller knows it
            y0 = pos[i] - h_f[0] * f_prev
            y1 = vm - h_f[1] * f_prev
            y2 = am - h_f[2] * f_prev
            for j in range(nq):
                y0 -= H[0, j] * q[i, j]
                y1 -= H[1, j] * q[i, j]
                y2 -= H[2, j] * q[i, j]
            for j in range(nq):
                q[i, j] += K[j, 0] * y0 + K[j, 1] * y1 + K[j, 2] * y2
        else:
            vm = 0.0
            am = 0.0
            for j in range(nq):
                vm += H[1, j] * q[i, j]
                am += H[2, j] * q[i, j]
            am += h_f[2] * c_last[i] * vm
        f = 0.0
        for j in range(nq):
            f -= gain_q[j] * q[i, j]
        for j in range(w.shape[1]):
            f -= gain_w[j] * w[i, j]
        out[i] = laws.clipped_force(f, vm, c_min, c_max)
        v_last[i] = vm
        a_last[i] = am


@njit
def lq_advance(phi, gam, vd_rate, vd_rate_f, wk_phi, wk_gam, dt, q, w, c_last, v_last,
               a_last, sent, tq, tw):
    """Advance each damper's Wk filter and predict its estimate with ``sent (m,)``.

    ``tq (5,)``, ``tw (8,)``: scratch arrays.
    """
    nq = q.shape[1]
    nw = w.shape[1]
    for i in range(q.shape[0]):
        # Wk: w <- wk_phi w + wk_gam a (the acceleration held over the step).
        for j in range(nw):
            s = wk_gam[j] * a_last[i]
            for k in range(nw):
                s += wk_phi[j, k] * w[i, k]
            tw[j] = s
        for j in range(nw):
            w[i, j] = tw[j]
        c = sent[i]
        vm = v_last[i]
        rate = vd_rate_f * c * vm
        for j in range(nq):
            rate += vd_rate[j] * q[i, j]
        f_new = c * (vm + 0.5 * dt * rate)
        for j in range(nq):
            s = gam[j] * f_new
            for k in range(nq):
                s += phi[j, k] * q[i, k]
            tq[j] = s
        for j in range(nq):
            q[i, j] = tq[j]
        c_last[i] = c
