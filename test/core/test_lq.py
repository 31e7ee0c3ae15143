"""The clipped-LQ law on the node's sensors (core/lq.py): its filter, its file, the guard.

Truths: the Kalman filter's steady-state error covariance against a discrete Lyapunov
equation built here (the process noise integrated by quadrature, not by the design's Van
Loan exponential), and the steady-state gain as the minimiser of that covariance; a
guard whose body messages never come against a guard that is sent the last body message
again at every sample (the documented fallback: the held body data).
"""

import math

import numpy as np
import pytest
from scipy import integrate, linalg
import yaml

from damper_control.core import control_params as cp, lq as core_lq
from damper_control.core.curves import load_curve
from damper_control.core.guard import SampleGuard
from damper_control.core.paths import config_path

SHIPPED = config_path('limit', 'quarter_car_clipped_lq_D.yaml')
MS = 1_000_000


@pytest.fixture(scope='module')
def shipped():
    return core_lq.load_lq_file(SHIPPED)


def _model(lq):
    """Build the continuous plant and road model of the file's parameters here."""
    p = lq.plant
    ms, mu, ks, kt = (p[k] for k in core_lq.PLANT_KEYS)
    speed = lq.doc['speed_kmh'] / 3.6
    assert lq.doc['grade'] == 'D'
    gq = 1024e-6  # class D, m^3 (ISO 8608: the class's geometric mean Gd(n0)), paper eq. 4
    a = np.array([[0, 1, 0, 0, 0],
                  [-ks / ms, 0, ks / ms, 0, 0],
                  [0, 0, 0, 1, 0],
                  [ks / mu, 0, -(ks + kt) / mu, 0, kt / mu],
                  [0, 0, 0, 0, -2 * math.pi * p['n00'] * speed]])
    g = np.array([0, 0, 0, 0, 2 * math.pi * p['n0'] * math.sqrt(gq * speed)])
    return a, g


def test_the_shipped_file_is_the_models_and_its_filter_matches_its_model(shipped):
    dt, values = core_lq.model_values('quarter_car')
    assert core_lq.check_lq_file(shipped, 'quarter_car', dt, values) is shipped
    a, _ = _model(shipped)
    np.testing.assert_allclose(shipped.phi, linalg.expm(a * dt), rtol=1e-9, atol=1e-12)
    # Measurements: deflection z_s - z_u, v_d = z_s' - z_u', and the body acceleration.
    np.testing.assert_array_equal(shipped.H[0], [1, 0, -1, 0, 0])
    np.testing.assert_array_equal(shipped.H[1], [0, 1, 0, -1, 0])
    np.testing.assert_allclose(shipped.H[2], a[1], rtol=1e-12)


def test_the_filters_error_covariance_is_the_lyapunov_solution_and_its_gain_the_best(
        shipped):
    lq = shipped
    a, g = _model(lq)
    dt = lq.dt
    # Process noise of one step: int_0^dt e^{a s} g g' e^{a' s} ds / 2 (W of one-sided PSD 1).
    q = integrate.quad_vec(lambda s: np.outer(linalg.expm(a * s) @ g,
                                              linalg.expm(a * s) @ g), 0.0, dt,
                           epsabs=1e-18)[0] * 0.5
    r = np.diag(lq.sensor_std ** 2)

    def covariance(k):
        # A-priori error e+ = phi (I - K H) e + w - phi K v: a discrete Lyapunov equation.
        f = lq.phi @ (np.eye(5) - k @ lq.H)
        return linalg.solve_discrete_lyapunov(f, q + lq.phi @ k @ r @ k.T @ lq.phi.T)
    p = covariance(lq.K)
    for i, j in [(1, 1), (3, 3), (0, 0), (4, 4)]:
        assert p[i, j] == pytest.approx(lq.P[i, j], rel=1e-5)
    # The steady-state gain minimises the error: any other (stable) gain leaves more of it.
    rng = np.random.default_rng(3)
    for _ in range(5):
        other = lq.K * (1 + 0.01 * rng.standard_normal(lq.K.shape))
        f = lq.phi @ (np.eye(5) - other @ lq.H)
        assert np.max(np.abs(np.linalg.eigvals(f))) < 1.0
        assert np.trace(covariance(other)) > np.trace(p)
    # Without the accelerometer the body velocity's error is larger (with the exact model
    # only by 2 %: its value is under model error, docs/limit.md), never smaller.
    h2, r2 = lq.H[:2], r[:2, :2]
    p2 = linalg.solve_discrete_are(lq.phi.T, h2.T, q, r2)
    assert p2[1, 1] > 1.01 * lq.P[1, 1]


def _write(tmp_path, doc, name='lq.yaml'):
    path = tmp_path / name
    path.write_text(yaml.safe_dump(doc))
    return str(path)


@pytest.mark.parametrize('change, words', [
    (lambda d: d.update(model='truck'), "made for model 'truck', not 'quarter_car'"),
    (lambda d: d.update(dt=0.0005), 'dt = 0.0005 s (2000 Hz), the samples come every '
     '0.001 s (1000 Hz)'),
    (lambda d: d['plant'].update(sprung_mass=480.0), 'made for sprung_mass = 480'),
    (lambda d: d.pop('kalman'), 'holds gains but no Kalman filter'),
    (lambda d: d['kalman'].update(K=[[1.0]]), 'kalman.K: expected (5, 3)'),
    (lambda d: d['gain'].__setitem__(0, float('nan')), 'gain: expected (13,) finite'),
    (lambda d: d.update(law='curve'), 'not a clipped-LQ law file'),
])
def test_a_file_for_another_model_rate_or_plant_is_refused_by_name(tmp_path, change, words):
    doc = yaml.safe_load(SHIPPED.read_text())
    change(doc)
    path = _write(tmp_path, doc)
    values = dict(cp.default_values(), mode='clipped_lq', lq_file=path, model='quarter_car')
    with pytest.raises(ValueError, match='lq_file: ') as exc:
        cp.load_lq(values)
    assert words in str(exc.value) and path in str(exc.value)


def _values(**over):
    curve = load_curve(config_path('curves', 'quarter_car_D.yaml'))[0]
    v = dict(cp.default_values(), mode='clipped_lq', c_min=500.0, c_max=2000.0,
             dampers=['qc'], **{f'curve.{k}': x for k, x in curve.to_params().items()})
    v.update(over)
    return v


class _Guard:
    def __init__(self, **over):
        vals = _values(**over)
        law, cfg = cp.validate(vals, (500.0, 2000.0))
        self.sent = []
        self.g = SampleGuard(law, cfg, lambda s, o: self.sent.append((s, float(o[0]))))


def _signals(n, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 1e-3
    defl = 0.01 * np.sin(2 * math.pi * 1.3 * t) + 1e-4 * rng.standard_normal(n)
    v = np.gradient(defl, 1e-3)
    acc = 2.0 * np.sin(2 * math.pi * 1.1 * t + 0.4)
    return defl, v, acc


def test_without_the_body_accelerometer_each_sample_is_answered_late_with_the_held_data():
    # The guard's documented fallback for a body mode: a ride-height sample whose body
    # message never came is answered, with the body data held, when the next sample comes.
    lost = range(300, 600)
    defl, v, acc = _signals(1000)
    node, held = _Guard(), _Guard()
    last = None
    for k in range(1, 1000):
        st = k * MS
        body_v, body_a = [0.0, 0.0], [acc[k], 0.0]
        if k not in lost:
            node.g.body(st, None, body_v, body_a)
            last = body_a
        held.g.body(st, None, body_v, last)     # the last message again: the held data
        node.g.ride_fixed(st, [defl[k]], [v[k]], st)
        held.g.ride_fixed(st, [defl[k]], [v[k]], st)
    # Every sample answered once (the last one of the gap when the next sample came).
    assert [s for s, _ in node.sent] == [k * MS for k in range(1, 1000)]
    assert node.g.body_stale == len(lost)
    assert node.g.damper_stages() == [('qc', 'ok')] and node.g.failsafe_entries == 0
    # ... with the same commands as a guard that got the held body data every sample.
    assert [c for _, c in node.sent] == [c for _, c in held.sent]
    assert all(500.0 <= c <= 2000.0 for _, c in node.sent)


def test_an_invalid_sample_keeps_the_filters_prediction_and_failsafe_is_predicted_with():
    defl, v, acc = _signals(400, seed=1)
    a, b = _Guard(), _Guard()
    for k in range(1, 400):
        st = k * MS
        for r in (a, b):
            r.g.body(st, None, [0.0, 0.0], [acc[k], 0.0])
        a.g.ride_fixed(st, [defl[k]], [v[k]], st)
        b.g.ride_fixed(st, [defl[k]], [math.nan if 200 <= k < 203 else v[k]], st)
    ca, cb = np.array([c for _, c in a.sent]), np.array([c for _, c in b.sent])
    assert np.array_equal(ca[:199], cb[:199])
    # Three NaN samples (substitute, 3 ms < 5 ms): served from the prediction, no failsafe.
    assert b.g.failsafe_entries == 0 and b.g.substituted[0] == 3
    assert np.all((cb >= 500.0) & (cb <= 2000.0))
    # The estimate after the gap is close to the uninterrupted one (the filter recovers).
    assert np.max(np.abs(a.g._lq.q - b.g._lq.q)) < 1e-3
    # A long fault: failsafe_c is sent, and the filter predicts with it.
    c = _Guard(substitute_time=0.0)
    for k in range(1, 50):
        st = k * MS
        c.g.body(st, None, [0.0, 0.0], [acc[k], 0.0])
        c.g.ride_fixed(st, [defl[k]], [math.nan if k >= 40 else v[k]], st)
    assert c.sent[-1][1] == 1250.0 and c.g._lq.c_last[0] == 1250.0


def test_the_per_sample_path_keeps_no_memory():
    # Its state is allocated with the guard; 2000 samples leave nothing behind.
    import tracemalloc
    defl, v, acc = _signals(3000, seed=2)
    r = _Guard()
    pos, vel = [[x] for x in defl], [[x] for x in v]
    bodies = [[x, 0.0] for x in acc]
    zero = [0.0, 0.0]
    for k in range(1, 1000):  # warm: numba's dispatch caches, the first answers
        r.g.body(k * MS, None, zero, bodies[k])
        r.g.ride_fixed(k * MS, pos[k], vel[k], k * MS)
    r.g._emit = lambda s, o: None
    tracemalloc.start()
    start = tracemalloc.get_traced_memory()[0]
    for k in range(1000, 3000):
        r.g.body(k * MS, None, zero, bodies[k])
        r.g.ride_fixed(k * MS, pos[k], vel[k], k * MS)
    grown = tracemalloc.get_traced_memory()[0] - start
    tracemalloc.stop()
    assert grown < 2000, grown  # not a byte per sample
