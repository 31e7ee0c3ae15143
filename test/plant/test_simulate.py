"""The quarter car and the simulation kernel against closed forms and physical properties."""

import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov

from damper_control.core import curves, laws, metrics
from sim_plant import road, simulate
from sim_plant.models import load_plant, quarter_car, QuarterCarParams

PLANT, DT = load_plant('quarter_car')
U = 50 / 3.6


def test_config_gives_table_1_with_the_masses_the_right_way_round():
    # Body mode ~1.1 Hz and wheel hop ~12 Hz only with 400 kg sprung and 50 kg unsprung.
    eig = np.linalg.eigvals(PLANT.closed_loop_A(0.0))
    freqs = sorted(set(np.round(np.abs(eig.imag) / (2 * np.pi), 6)))
    assert freqs[0] == pytest.approx(1.07, abs=0.03)
    assert freqs[1] == pytest.approx(11.7, abs=0.3)
    assert DT == 0.001


def _stationary_sprung_accel_rms(c, grade='D', u=U):
    """Exact stationary RMS of the sprung acceleration from the Lyapunov equation."""
    n0, n00 = 0.1, 0.011
    a_cl = PLANT.closed_loop_A(c)
    n = a_cl.shape[0]
    big = np.zeros((n + 1, n + 1))
    big[:n, :n] = a_cl
    big[:n, n] = PLANT.B_road[:, 0]
    big[n, n] = -2 * math.pi * n00 * u
    g = np.zeros((n + 1, 1))
    g[n, 0] = 2 * math.pi * n0 * math.sqrt(road.gq(grade) * u)
    # W has one-sided PSD 1, i.e. covariance (1/2) delta(t - s).
    cov = solve_continuous_lyapunov(big, -0.5 * g @ g.T)
    c_acc = big[1]  # sprung acceleration is the second row of x' (no direct noise term)
    return math.sqrt(c_acc @ cov @ c_acc)


@pytest.mark.parametrize('c_ref', [None, 1250.0])
@pytest.mark.slow
def test_passive_sprung_acceleration_matches_lyapunov(c_ref):
    rng = np.random.default_rng(11)
    z = road.white_noise_road('D', U, 1500.0, DT, rng)
    params = np.array([[500.0], [2000.0]])
    ref = None if c_ref is None else np.full((2, 1), c_ref)
    res = simulate.simulate_batch(PLANT, DT, z, laws.PASSIVE, params, c_ref=ref)
    acc = res.sprung_accel[:, 2000:]
    for i, c in enumerate((500.0, 2000.0)):
        assert np.sqrt(np.mean(acc[i] ** 2)) == pytest.approx(
            _stationary_sprung_accel_rms(c), rel=0.03)


def _eq9(c, f, ms=400.0, ks=20000.0):
    w = 2 * np.pi * f
    # Eq. 9 with its misprint corrected: (k_s - m_c w^2) in the denominator.
    return np.sqrt(c ** 2 * w ** 2 + ks ** 2) / np.sqrt((ks - ms * w ** 2) ** 2 + c ** 2 * w ** 2)


def test_sweep_transmissibility_matches_eq_9():
    duration = 200.0
    z = road.sine_sweep(0.005, 0.3, 25.0, duration, DT)
    res = simulate.simulate_batch(PLANT, DT, z, laws.PASSIVE, [[800.0]])
    zs = res.x[0, :, 0]
    zu = res.x[0, :, 2]
    f, h = metrics.transmissibility(zu, zs, 1 / DT, nperseg=8192)
    away = ((f > 0.4) & (f < 0.8)) | ((f > 2.0) & (f < 20.0))
    assert np.max(np.abs(h[away] / _eq9(800.0, f[away]) - 1)) < 0.05


@pytest.mark.slow
def test_batch_kernel_and_per_step_plant_agree():
    z = road.white_noise_road('D', U, 1.5, DT, np.random.default_rng(5))
    curve = curves.MultipointCurve(500.0, 2000.0, curves.STANDARD_VELOCITIES,
                                   [1900, 1500, 1100, 700, 600, 900, 1300, 1700])
    cases = [(laws.SKYHOOK, np.zeros(1)), (laws.CURVE, curve.packed),
             (laws.SH_ADD, np.array([2 * np.pi * 2.0]))]
    for law, p in cases:
        batch = simulate.simulate_batch(PLANT, DT, z, law, p[None, :])
        stepper = simulate.PlantStepper(PLANT, DT, z)
        acc = []
        while not stepper.done:
            s = stepper.sample()
            c = laws.evaluate(law, p, s.v_d, s.zs_dot, s.zs_ddot, s.zu_dot, c_min=500.0,
                              c_max=2000.0)
            acc.append(s.body_accel[0])
            stepper.step(c)
        assert np.max(np.abs(np.array(acc) - batch.sprung_accel[0])) <= 1e-12


def _energy(res, plant_params):
    ms, mu = plant_params.sprung_mass, plant_params.unsprung_mass
    ks, kt = plant_params.spring_stiffness, plant_params.tyre_stiffness
    zs, vs, zu, vu = (res.x[:, :, i] for i in range(4))
    return 0.5 * (ms * vs ** 2 + mu * vu ** 2 + ks * (zs - zu) ** 2 + kt * zu ** 2)


def test_semi_active_damper_never_adds_energy():
    # Flat road, body released from 5 cm: every law only dissipates (c >= 0).
    qp = QuarterCarParams(400.0, 50.0, 20000.0, 250000.0, 500.0, 2000.0)
    plant = quarter_car(qp)
    z = np.zeros(4001)
    x0 = np.array([0.05, 0.0, 0.0, 0.0])
    curve = curves.MultipointCurve(500.0, 2000.0, curves.STANDARD_VELOCITIES,
                                   [2000, 500, 2000, 500, 2000, 500, 2000, 500])
    for law, p in [(laws.PASSIVE, [1000.0]), (laws.SKYHOOK, [0.0]), (laws.ADD, [0.0]),
                   (laws.GROUNDHOOK, [0.0]), (laws.CURVE, curve.packed)]:
        res = simulate.simulate_batch(plant, DT, z, law, [p], x0=x0)
        e = _energy(res, qp)[0]
        assert np.all(np.diff(e) <= 1e-9 * e[0]), law
        assert e[-1] < 0.05 * e[0]


def test_actuator_lag_is_first_order():
    qp = QuarterCarParams(400.0, 50.0, 20000.0, 250000.0, 500.0, 2000.0,
                          actuator_time_constant=0.02)
    plant = quarter_car(qp)
    res = simulate.simulate_batch(plant, DT, np.zeros(201), laws.PASSIVE, [[2000.0]])
    t = res.t
    expected = 2000.0 - 1500.0 * np.exp(-(t + DT) / 0.02)
    assert np.allclose(res.applied[0, :, 0], expected, rtol=1e-9)
    assert np.all(res.command[0, :, 0] == 2000.0)


def test_commands_stay_within_limits_and_are_clamped_by_the_plant():
    z = road.white_noise_road('E', U, 5.0, DT, np.random.default_rng(2))
    res = simulate.simulate_batch(PLANT, DT, z, laws.PASSIVE, [[-5.0], [1e9], [np.nan]])
    assert np.all(res.command[0] == 500.0)
    assert np.all(res.command[1] == 2000.0)
    assert np.all(res.command[2] == 500.0)


def test_stepper_stops_a_diverging_state():
    stepper = simulate.PlantStepper(PLANT, DT, np.zeros(11), x0=[1e4, 0.0, 0.0, 0.0])
    with pytest.raises(FloatingPointError, match='diverged'):
        stepper.step([500.0])


def test_same_seed_same_series_bit_for_bit():
    def run(seed):
        z = road.white_noise_road('D', U, 2.0, DT, np.random.default_rng(seed))
        return simulate.simulate_batch(PLANT, DT, z, laws.SKYHOOK, [[0.0]]).xdot.tobytes()
    assert run(1) == run(1)
    assert run(1) != run(2)


@pytest.mark.slow
def test_a_run_continued_from_its_end_state_is_the_single_run_bit_for_bit():
    z = road.white_noise_road('D', U, 1.0, DT, np.random.default_rng(8))
    curve = curves.MultipointCurve(500.0, 2000.0, curves.STANDARD_VELOCITIES,
                                   [1900, 1500, 1100, 700, 600, 900, 1300, 1700])
    noise = np.random.default_rng(9).standard_normal((1000, 1)) * 1e-3
    one = simulate.simulate_batch(PLANT, DT, z, laws.CURVE, curve.packed[None, :],
                                  v_noise=noise)
    parts, x0, c0 = [], None, None
    for k0, k1 in ((0, 1), (1, 377), (377, 378), (378, 1000)):
        res = simulate.simulate_batch(PLANT, DT, z[k0:k1 + 1], laws.CURVE,
                                      curve.packed[None, :], v_noise=noise[k0:k1], x0=x0,
                                      c0=c0, k0=k0)
        x0, c0 = res.x_end[0], res.applied_end[0]
        parts.append(res)
    for name in ('t', 'x', 'xdot', 'command', 'applied'):
        joined = np.concatenate([getattr(r, name) for r in parts], axis=-2 if name != 't'
                                else 0)
        assert joined.tobytes() == getattr(one, name).tobytes(), name
    assert one.x_end.tobytes() == parts[-1].x_end.tobytes()
