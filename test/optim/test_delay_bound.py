"""The truck's causal bound: Pade chains against the exact delays, Lyapunov against roads."""

import math

import numpy as np
import pytest

from damper_control.core import metrics
from damper_control.optim import delay_bound as db, front, limit
from sim_plant import road as roads
from sim_plant.models import load_plant

SPEED = 50 / 3.6


@pytest.fixture(scope='module')
def truck():
    plant, dt = load_plant('truck')
    return plant, dt, db.augment(plant, SPEED)


@pytest.mark.parametrize('tau', [0.094, 0.259, 0.353])
def test_pade_chain_is_the_delay_below_its_band_top(tau):
    a, b, outs = db._chain([tau], db.F_TOP, db.PADE_ORDER)
    c, d = outs[0]
    for f in (0.1, 1.0, 3.0, db.F_TOP):
        s = 2j * math.pi * f
        h = c @ np.linalg.solve(s * np.eye(a.shape[0]) - a, b) + d
        assert abs(h - np.exp(-s * tau)) < 2e-4
        assert abs(abs(h) - 1.0) < 1e-9               # all-pass: each tyre's spectrum exact
    assert db.pade_error(tau) < 2e-4


def test_quarter_car_is_limits_bound():
    # No delay, one track: the general system is limit.augment's, so both bounds agree.
    plant, _ = load_plant('quarter_car')
    sys, aug = db.augment(plant, SPEED), limit.augment(plant, SPEED)
    for c in (500.0, 2000.0):
        assert db.passive_figures(sys, c).comfort == pytest.approx(
            limit.passive_figures(aug, c).a_w, rel=1e-9)
    assert db.constrained_bound(sys, 0.025, 2400.0).comfort == pytest.approx(
        limit.constrained_bound(aug, 0.025, 2400.0).a_w, rel=1e-6)


def _exact(plant, c, f):
    # Passive truck by the frequency-domain integral with the exact delays e^{-j w d / u}:
    # E[y^2] = sum over tracks of int_0^inf |H_y(j 2 pi f)|^2 df (W of one-sided PSD 1).
    rp, gq = plant.road, roads.gq('D')
    a_r, b_r = 2 * math.pi * rp.n00 * SPEED, 2 * math.pi * rp.n0 * math.sqrt(gq * SPEED)
    a_cl = plant.closed_loop_A(c)
    n = plant.n_states
    travel = np.zeros((len(f), plant.n_dampers))
    tyre = np.zeros((len(f), plant.n_road))
    comfort = np.zeros(len(f))
    wk, we = metrics.weighting_response('Wk', f), metrics.weighting_response('We', f)
    for track in range(plant.n_tracks):
        for i, fi in enumerate(f):
            s = 2j * math.pi * fi
            z = b_r / (s + a_r)
            r = np.array([z * np.exp(-s * d / SPEED) if t == track else 0.0
                          for d, t in zip(plant.road_delays, plant.road_tracks)])
            x = np.linalg.solve(s * np.eye(n) - a_cl, plant.B_road @ r)
            acc = plant.C_body @ (s * x)
            travel[i] += np.abs(plant.C_defl @ x) ** 2
            tyre[i] += np.abs(plant.C_tyre @ x + plant.D_tyre * r) ** 2
            comfort[i] += (abs(wk[i] * acc[0]) ** 2 + (0.63 * we[i]) ** 2 * abs(acc[1]) ** 2
                           + (0.4 * we[i]) ** 2 * abs(acc[2]) ** 2)
    return (math.sqrt(np.trapezoid(comfort, f)),
            np.sqrt(np.trapezoid(travel, f, axis=0)), np.sqrt(np.trapezoid(tyre, f, axis=0)))


@pytest.mark.slow
def test_lyapunov_with_pade_is_the_exact_delay_integral(truck):
    plant, _, sys = truck
    f = np.concatenate([[0.0], np.geomspace(1e-4, 400.0, 6000)])
    for c in (plant.c_min, plant.c_max):
        comfort, travel, tyre = _exact(plant, c, f)
        fig = db.passive_figures(sys, c)
        assert fig.comfort == pytest.approx(comfort, rel=3e-3)
        np.testing.assert_allclose(fig.travel, travel, rtol=3e-3)
        np.testing.assert_allclose(fig.tyre, tyre, rtol=3e-3)


@pytest.mark.slow
def test_simulated_passive_truck_within_its_interval(truck):
    # The ordinary simulator on fresh roads against the Lyapunov figures (the delay as
    # whole samples there, as a Pade chain here).
    plant, dt, sys = truck
    setup = front.Setup('D', 50.0, 60.0, 6.0, n_seeds=6, seed0=4000, n_sweep=2)
    figs = []
    for s in range(setup.n_seeds):
        res = front.run(plant, dt, front.road_of(plant, dt, setup, s), 0,
                        np.array([[plant.c_min]]), setup.seed0 + s)
        figs.append([f[0] for f in front.law_figures(res, dt, setup.discard_s)])
    figs = np.array(figs)
    lyap = db.passive_figures(sys, plant.c_min)
    for k, want in enumerate((lyap.comfort, lyap.worst_travel)):
        m, h = front.mean_ci(figs[:, k])
        assert abs(m - want) < h, (k, m, h, want)
    # The tyre load's road height RMS spreads little over roads; held to 3 %.
    assert front.mean_ci(figs[:, 2])[0] == pytest.approx(lyap.worst_tyre, rel=0.03)


@pytest.mark.slow
def test_laws_lie_above_the_bound(truck):
    plant, dt, sys = truck
    setup = front.Setup('D', 50.0, 30.0, 6.0, n_seeds=3, seed0=4100, n_sweep=2)
    diagram = front.lines(plant, dt, setup, shipped_only=True)
    for line, pts in diagram.items():
        for p in pts:
            a, h = p.mean_ci('a_w')
            b = db.constrained_bound(sys, p.travel.mean(), p.tyre.mean() * 1.05).comfort
            assert a + h > b, (line, p.setting)
    # The bound falls as the travel limit grows.
    b1, b2 = (db.constrained_bound(sys, t, 1e6).comfort for t in (0.02, 0.03))
    assert b2 < b1


def test_infeasible_tyre_limit_names_the_constraint(truck):
    *_, sys = truck
    # The cabin forces can hold the mounts still (travel 1e-6 m is met), but cannot take
    # the road out of the tyre loads.
    with pytest.raises(limit.LimitError, match='tyre-load RMS'):
        db.constrained_bound(sys, 0.03, 1000.0)
    with pytest.raises(limit.LimitError, match='f_top'):
        db.augment(truck[0], SPEED, f_top=0.0)
