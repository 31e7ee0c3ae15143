"""The causal LQ bound against closed forms, the frequency domain and simulation."""

import dataclasses
import math

import numpy as np
import pytest

from damper_control.core import metrics
from damper_control.optim import limit
from sim_plant import road as roads, scenario, simulate
from sim_plant.models import load_plant
from sim_plant.road import RoadParams

SPEED = 50 / 3.6


@pytest.fixture(scope='module')
def qc():
    plant, dt = load_plant('quarter_car')
    return plant, dt, limit.augment(plant, SPEED, 'D')


def test_wk_state_space_is_the_weighting():
    a, b, c, d = metrics.weighting_ss('Wk')
    f = np.array([0.1, 0.5, 1.0, 4.0, 8.0, 16.0, 63.0, 200.0])
    h = [c @ np.linalg.solve(2j * math.pi * fi * np.eye(a.shape[0]) - a, b) + d for fi in f]
    assert np.allclose(np.abs(h), metrics.weighting_response('Wk', f), rtol=1e-10)


def test_passive_closed_forms_on_a_white_velocity_road():
    # n00 -> 0: the road velocity is white with one-sided PSD G_v = (2 pi n0)^2 Gq u. Then
    # (Gobbi & Mastinu, J. Sound Vib. 245 (2001)): E[travel^2] = G_v (m_s + m_u) / (4 c),
    # E[a^2] = G_v / 4 (k_s^2 (m_s + m_u) / (c m_s^2) + c k_t / m_s^2).
    plant, _ = load_plant('quarter_car')
    plant = dataclasses.replace(plant, road=RoadParams(0.1, 1e-8))
    aug = limit.augment(plant, SPEED, 'D')
    g_v = (2 * math.pi * 0.1) ** 2 * roads.gq('D') * SPEED
    ms, mu, ks, kt = 400.0, 50.0, 20000.0, 250000.0
    for c in (500.0, 1100.0, 2000.0):
        fig = limit.passive_figures(aug, c)
        assert fig.travel ** 2 == pytest.approx(g_v * (ms + mu) / (4 * c), rel=1e-6)
        assert fig.accel ** 2 == pytest.approx(
            g_v / 4 * (ks ** 2 * (ms + mu) / (c * ms ** 2) + c * kt / ms ** 2), rel=1e-6)


def _spectral_aw(plant, aug, **law):
    # E[a_w^2] = int |H_acc(f)|^2 |Wk(f)|^2 G_r(f) df, G_r the eq. 4 road's one-sided PSD.
    a_r = 2 * math.pi * plant.road.n00 * SPEED
    b_r = 2 * math.pi * plant.road.n0 * math.sqrt(roads.gq('D') * SPEED)
    f = np.geomspace(1e-3, 3e3, 20001)
    g_r = b_r ** 2 / (a_r ** 2 + (2 * math.pi * f) ** 2)
    h = limit.frequency_response(aug, f, output='acc', **law)
    y = np.abs(h) ** 2 * metrics.weighting_response('Wk', f) ** 2 * g_r
    return np.trapezoid(y, f) if hasattr(np, 'trapezoid') else np.trapz(y, f)


def test_lyapunov_agrees_with_the_frequency_domain(qc):
    plant, _, aug = qc
    for c in (500.0, 2000.0):
        assert limit.passive_figures(aug, c).a_w ** 2 == pytest.approx(
            _spectral_aw(plant, aug, c=c), rel=2e-3)
    fig = limit.lq(aug, 1e3, 1e-7, limit.RHO_SIM)
    assert fig.a_w ** 2 == pytest.approx(_spectral_aw(plant, aug, gain=fig.gain), rel=2e-3)


def test_lq_law_simulated_on_long_roads_gives_its_figures(qc):
    # The simulator's road holds its white noise over a step: at 1 kHz its PSD is 3 % low at
    # 100 Hz, which the LQ law's direct road feedback passes to the body. At 4 kHz it is 0.2 %.
    plant, _, aug = qc
    dt = 0.25e-3
    fig = limit.lq(aug, 1e3, 1e-7, limit.RHO_SIM)
    vals = []
    for seed in range(12):
        road = roads.white_noise_road('D', SPEED, 80.0, dt, np.random.default_rng(300 + seed))
        acc, tr, ty = limit.simulate_lq(plant, dt, road, aug, fig.gain)
        k = int(5.0 / dt)
        vals.append((metrics.weighted_rms(acc, 1 / dt, discard_s=5.0) ** 2,
                     np.mean(tr[k:] ** 2), np.mean(ty[k:] ** 2)))
    v = np.array(vals)
    half = 2.2 * v.std(axis=0, ddof=1) / math.sqrt(len(v))     # t(0.975, 11) = 2.20
    theory = np.array([fig.a_w, fig.travel, fig.tyre]) ** 2
    assert np.all(np.abs(v.mean(axis=0) - theory) <= half), (v.mean(axis=0) / theory, half)
    # ... and the check can fail: the passive damper's figures are far outside.
    other = limit.passive_figures(aug, 1250.0)
    assert abs(v.mean(axis=0)[0] - other.a_w ** 2) > 5 * half[0]


def test_bound_converges_as_the_force_weight_falls(qc):
    _, _, aug = qc
    p = limit.passive_figures(aug, 800.0)
    b1 = limit.constrained_bound(aug, p.travel, p.tyre, rho=limit.RHO)
    b2 = limit.constrained_bound(aug, p.travel, p.tyre, rho=limit.RHO / 100)
    assert b2.a_w <= b1.a_w * (1 + 1e-6)
    assert b2.a_w == pytest.approx(b1.a_w, rel=2e-3)


def test_every_passive_point_and_law_lies_above_the_bound(qc):
    plant, dt, aug = qc
    for c in (plant.c_min, plant.c_max):
        p = limit.passive_figures(aug, c)
        b = limit.constrained_bound(aug, p.travel, p.tyre)
        assert b.a_w < p.a_w
        # The bound's own LQ law meets the limits (up to the search tolerance).
        assert b.at.travel <= p.travel * 1.002 and b.at.tyre <= p.tyre * 1.002
    # The laws on one road: above the bound at their own (T, L), by more than the road's
    # spread (a 60 s road: about 2.5 % on a_w, one standard deviation; the closest law,
    # SH-ADD, is 9 % above the bound).
    road = roads.white_noise_road('D', SPEED, 60.0, dt, np.random.default_rng(11))
    for name in ('skyhook', 'add', 'sh_add', 'groundhook', 'curve'):
        law, params, _ = scenario.strategy_law(scenario.Scenario(strategy=name), plant)
        res = simulate.simulate_batch(plant, dt, road, law, params[None, :])
        k = int(5 / dt)
        a_w = metrics.weighted_rms(res.sprung_accel[0], 1 / dt, discard_s=5.0)
        t = math.sqrt(np.mean(res.deflection[0, k:, 0] ** 2))
        ty = math.sqrt(np.mean(res.tyre_load[0, k:, 0] ** 2))
        assert a_w > 1.03 * limit.constrained_bound(aug, t, ty).a_w, name


def test_bad_input_is_refused_with_the_reason(qc):
    plant, _, aug = qc
    with pytest.raises(limit.LimitError, match='r_travel'):
        limit.lq(aug, -1.0, 0.0)
    with pytest.raises(limit.LimitError, match='tyre_limit'):
        limit.constrained_bound(aug, 0.02, 0.0)
    # No law keeps the tyre load RMS at 50 N with the travel RMS at 30 mm (class D, 50 km/h).
    with pytest.raises(limit.LimitError, match='infeasible limits.*tyre-load RMS <= 50 N '
                       'together'):
        limit.constrained_bound(aug, 0.03, 50.0)
    truck, _ = load_plant('truck')
    with pytest.raises(limit.LimitError, match='quarter car'):
        limit.augment(truck, SPEED)


@pytest.mark.parametrize('which', ['acc', 'travel'])
def test_invariant_points_hold_for_every_law(qc, which):
    """Hedrick & Butsuen's invariant points, for every law.

    No law moves body acceleration at sqrt(k_t / m_u) nor travel at sqrt(k_t / (m_s + m_u)).
    For an undamped tyre the equations give the response there without the damper force:
    k_t / m_s, and k_t / (m_u w^2 - k_t). The body acceleration is taken as j w times the
    body velocity state (exact at the samples): the kernel's acceleration sample holds the
    previous command's force at the new velocity, an O(dt) measurement error that a
    switching law makes coherent (3 % for skyhook at 11 Hz).
    """
    plant, dt, _ = qc
    ms, mu, kt = 400.0, 50.0, 250000.0
    w = math.sqrt(kt / mu) if which == 'acc' else math.sqrt(kt / (ms + mu))
    expect = kt / ms if which == 'acc' else kt / abs(mu * w * w - kt)
    period = 2 * math.pi / w
    n_per = int(round(period / dt))
    dt_w = period / n_per                  # a whole number of samples per period
    cycles = 60 if which == 'acc' else 30
    n = n_per * cycles
    amp = 0.004
    road = amp * np.sin(w * dt_w * np.arange(n + 1))
    tail = slice(n - n_per * (cycles // 3), n)
    ratios = {}
    names = ('passive_min', 'passive_max', 'skyhook', 'add', 'sh_add', 'groundhook', 'curve')
    for name in names:
        law, params, _ = scenario.strategy_law(scenario.Scenario(strategy=name), plant)
        res = simulate.simulate_batch(plant, dt_w, road, law, params[None, :])
        y = res.x[0, :, 1] * w if which == 'acc' else res.deflection[0, :, 0]
        phasor = np.exp(-1j * w * dt_w * np.arange(n))[tail]
        ratios[name] = abs(np.sum(y[tail] * phasor)) / abs(np.sum(road[:-1][tail] * phasor))
    for name, r in ratios.items():
        assert r == pytest.approx(expect, rel=0.01), (name, ratios)
    # Off the invariant point the dampers differ by far more (the test can fail).
    road2 = amp * np.sin((0.7 if which == 'acc' else 0.3) * w * dt * np.arange(n + 1))
    out = []
    for name in ('passive_min', 'passive_max'):
        law, params, _ = scenario.strategy_law(scenario.Scenario(strategy=name), plant)
        res = simulate.simulate_batch(plant, dt, road2, law, params[None, :])
        y = res.sprung_accel[0] if which == 'acc' else res.deflection[0, :, 0]
        out.append(np.std(y[n // 2:]))
    assert abs(out[0] / out[1] - 1) > 0.1


def test_infeasible_pair_says_so(qc):
    _, _, aug = qc
    p = limit.passive_figures(aug, 2000.0)
    # Stiffer than c_max in travel and softer than c_min in tyre load: each alone is
    # possible for an active force, the pair is not (the tyre at 60 % of c_max's).
    with pytest.raises(limit.LimitError, match='infeasible limits: .* together'):
        limit.constrained_bound(aug, 0.2 * p.travel, 0.6 * p.tyre)


def test_clipped_lq_law_one_implementation_and_shipped_gains(qc):
    plant, dt, aug = qc
    from damper_control.core import laws
    from damper_control.core.paths import config_path
    gain, doc = laws.load_lq_gains(config_path('limit', 'quarter_car_clipped_lq_D.yaml'))
    assert doc['states'] == list(limit.state_names(aug))
    # The shipped gains are the LQ law of their own weights (recomputed here).
    fig = limit.lq(aug, doc['r_travel'], doc['r_tyre'], doc['rho'])
    assert np.allclose(gain, fig.gain, rtol=1e-6)
    # Clipping: the wanted force where the damper can give it, else the nearest end.
    c = laws.clipped_lq(np.array([1.0]), np.array([[-1000.0], [-1000.0], [1e6], [5.0],
                                                   [np.nan]]),
                        np.array([1.0, -1.0, 1.0, 0.0, 1.0]), c_min=500.0, c_max=2000.0)
    assert c.tolist() == [1000.0, 500.0, 500.0, 500.0, 500.0]
    road = roads.white_noise_road('D', SPEED, 10.0, dt, np.random.default_rng(4))
    res = limit.simulate_clipped_lq(plant, dt, road, gain)
    cmd = res.command[0, :, 0]
    assert np.all((cmd >= plant.c_min) & (cmd <= plant.c_max))
    assert 0.05 < np.mean(cmd == plant.c_min) < 0.95     # it does switch
    # The loop's commands are the vectorized law's on the loop's own states (recomputing
    # the controller's Wk filter from the measured accelerations).
    aw, bw, _, _ = metrics.weighting_ss('Wk')
    phi, gam, _ = simulate.hold_integrals(aw, bw[:, None], dt)
    w = np.zeros((cmd.size, 8))
    for k in range(1, cmd.size):
        w[k] = phi @ w[k - 1] + gam[:, 0] * res.sprung_accel[0, k - 1]
    state = np.hstack([res.x[0], road[:-1, None], w])
    again = laws.clipped_lq(gain, state, res.v_d[0, :, 0], c_min=plant.c_min,
                            c_max=plant.c_max)
    assert np.mean(np.isclose(again, cmd, rtol=1e-6)) > 0.999


def test_kalman_filter_errors_are_its_own_covariance_and_the_law_keeps_its_comfort(qc):
    plant, dt, aug = qc
    from damper_control.core import laws
    from damper_control.core.paths import config_path
    gain, _ = laws.load_lq_gains(config_path('limit', 'quarter_car_clipped_lq_D.yaml'))
    est = limit.kalman(aug, dt)
    post = est.P - est.K @ est.H @ est.P
    tyre = np.array([0.0, 0.0, 1.0, 0.0, -1.0])          # z_u - z_r
    k = int(3 / dt)
    # A passive damper (zero gain: c_min), its force known to the filter: the estimation
    # errors are what the Riccati solution predicts (pooled over 6 roads of 100 s: the
    # errors wander slowly, one 40 s road gives half or all of it; 25 %).
    errs = []
    for seed in range(6):
        road = roads.white_noise_road('D', SPEED, 100.0, dt, np.random.default_rng(50 + seed))
        res, q = limit.simulate_clipped_lq_kf(plant, dt, road, np.zeros_like(gain), est,
                                              np.random.default_rng(seed))
        errs.append((q - np.column_stack([res.x[0], road[:-1]]))[k:])
    err = np.vstack(errs)
    for row in (np.eye(5)[1], np.eye(5)[3], tyre):     # z_s', z_u', z_u - z_r
        assert math.sqrt(np.mean((err @ row) ** 2)) == pytest.approx(
            math.sqrt(row @ post @ row), rel=0.25)
    road = roads.white_noise_road('D', SPEED, 40.0, dt, np.random.default_rng(21))
    # The clipped LQ law on the filter's estimate keeps the full-state law's comfort (2 %).
    res, _ = limit.simulate_clipped_lq_kf(plant, dt, road, gain, est, np.random.default_rng(2))
    full = limit.simulate_clipped_lq(plant, dt, road, gain)
    a_kf = metrics.weighted_rms(res.sprung_accel[0], 1 / dt, discard_s=3.0)
    a_full = metrics.weighted_rms(full.sprung_accel[0], 1 / dt, discard_s=3.0)
    assert a_kf == pytest.approx(a_full, rel=0.02)
    with pytest.raises(limit.LimitError, match='sensor noise'):
        limit.kalman(aug, dt, std=(0.0, 1e-3, 0.02))
