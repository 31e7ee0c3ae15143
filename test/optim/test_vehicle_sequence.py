"""The vehicle configuration's sequence limit: the valve current through map, delay and valve.

The forward pass against the vehicle kernel (:func:`sim_plant.hardware.simulate_batch_hw`),
the adjoint against finite differences, the map's partials against finite differences of
the map, and the optimised sequence against every causal law's run on a 20 s road.
"""

import dataclasses
import math

import numpy as np
import pytest

from damper_control.core import damper_map as dmap
from damper_control.core.paths import config_path
from damper_control.optim import sequence as sq, vehicle_sequence as vs
from sim_plant import hardware, road as roads, scenario
from sim_plant.models import load_plant

VEHICLE = str(config_path('quarter_car_vehicle.yaml'))
LAWS = ('passive_min', 'passive_max', 'skyhook', 'add', 'sh_add', 'groundhook', 'curve')


def _runs(plant, dt, road, c_ref, seed, names=LAWS):
    out = {}
    for name in names:
        law, params, _ = scenario.strategy_law(scenario.Scenario(strategy=name), plant)
        out[name] = hardware.simulate_batch_hw(plant, dt, road, law, params[None, :],
                                               seed=seed, c_ref=np.full((1, 1), c_ref))
    return out


@pytest.fixture(scope='module')
def short():
    plant, dt = load_plant('quarter_car', VEHICLE)
    road = roads.white_noise_road('D', 50 / 3.6, 4.0, dt, np.random.default_rng(5))
    vp = vs.make_vehicle_problem(plant, dt, road, 1.0, 0.5)
    return plant, dt, road, vp, _runs(plant, dt, road, vp.base.c_ref, 5)


def test_forward_is_the_vehicle_simulator(short):
    # The law's current (before the valve) replayed as the sequence gives the kernel's run:
    # effective current, acceleration samples, travel (the sensors only shape the command).
    _, _, _, vp, runs = short
    for name, (res, cur) in runs.items():
        u = cur[0, :, 0]
        out = vs.evaluate(vp, u)
        scale = np.max(np.abs(res.sprung_accel[0]))
        assert np.max(np.abs(out.accel - res.sprung_accel[0])) <= 1e-12 * scale, name
        assert np.max(np.abs(out.travel - res.deflection[0, :, 0])) <= 1e-15, name
        assert np.max(np.abs(vs.effective_current(vp, u) - res.applied[0, :, 0])) <= 1e-14


def test_map_partials_are_the_maps_slopes(short):
    plant = short[0]
    mp = plant.hardware.damper_map
    vel, cur, forces, dead = mp.velocities, mp.currents, mp.forces, mp.deenergized
    rng = np.random.default_rng(3)
    pts = [(v, i) for v, i in zip(rng.uniform(-2.0, 2.0, 40), rng.uniform(0.01, 1.9, 40))]
    pts += [(0.1, mp.current_max), (-0.3, mp.current_min), (0.02, 0.15)]
    h = 1e-7
    for v, i in pts:
        f, f_v, f_i = vs.map_force_grad(vel, cur, forces, dead, v, i)
        assert f == dmap.map_force(vel, cur, forces, dead, v, i)
        fd_v = (dmap.map_force(vel, cur, forces, dead, v + h, i)
                - dmap.map_force(vel, cur, forces, dead, v - h, i)) / (2 * h)
        if i == mp.current_min:             # the box's inside: from above
            fd_i = (dmap.map_force(vel, cur, forces, dead, v, i + h) - f) / h
        elif i < mp.current_max:
            fd_i = (dmap.map_force(vel, cur, forces, dead, v, i + h)
                    - dmap.map_force(vel, cur, forces, dead, v, i - h)) / (2 * h)
        else:                               # at I_max, the box's inside: from below
            fd_i = (f - dmap.map_force(vel, cur, forces, dead, v, i - h)) / h
        assert f_v == pytest.approx(fd_v, rel=1e-5, abs=1e-6), (v, i)
        assert f_i == pytest.approx(fd_i, rel=1e-5, abs=1e-6), (v, i)
    # ... and the check can fail: above the table the current has no effect.
    assert vs.map_force_grad(vel, cur, forces, dead, 0.1, mp.current_max + 0.1)[2] == 0.0
    assert vs.map_force_grad(vel, cur, forces, dead, 0.1, mp.current_max)[2] > 0.0


def test_adjoint_gradient_matches_finite_differences(short):
    _, _, _, vp, runs = short
    u = runs['sh_add'][1][0, :, 0]
    args = (0.02, 0.3, 10.0)                # the travel limit's AL term active
    _, g, _ = vs.current_loss(vp, u, *args)
    eps = 1e-5
    for k in (900, 1500, 2400, 3300):
        e = np.zeros_like(u)
        e[k] = eps
        fd = (vs.current_loss(vp, u + e, *args)[0] - vs.current_loss(vp, u - e, *args)[0]) \
            / (2 * eps)
        assert g[k] == pytest.approx(fd, rel=1e-5), k
    # A command acts `delay` samples later, on the force of the sample after that: the
    # commands from the last kept sample - delay - 1 on never reach a kept sample.
    stop = vp.base.keep.stop
    assert vp.delay == 2 and np.all(g[stop - vp.delay - 1:] == 0.0)
    assert abs(g[stop - vp.delay - 2]) > 0.0
    d = np.random.default_rng(1).normal(size=u.size) * 1e-5
    fd = (vs.current_loss(vp, u + d, *args)[0] - vs.current_loss(vp, u - d, *args)[0]) / 2
    assert g @ d == pytest.approx(fd, rel=1e-6)


@pytest.mark.slow
def test_current_limit_beats_every_causal_law_on_its_road():
    """On a 20 s road (the run's time in docs/limit.md): no law better, within the box."""
    plant, dt = load_plant('quarter_car', VEHICLE)
    road = roads.white_noise_road('D', 50 / 3.6, 20.0, dt, np.random.default_rng(7))
    vp = vs.make_vehicle_problem(plant, dt, road, 3.0, 1.0)
    runs = _runs(plant, dt, road, vp.base.c_ref, 7)
    starts = {name: cur[0, :, 0] for name, (_, cur) in runs.items()}
    figs = {name: sq.kept_figures(vp.base, res.sprung_accel[0], res.deflection[0, :, 0])[1:]
            for name, (res, _) in runs.items()}
    limit_t = figs['sh_add'][1]              # SH-ADD's own travel RMS
    best = vs.optimize_currents(vp, starts, travel_limit=limit_t, maxiter=150, rounds=3,
                                n_best=2)
    assert best.outcome.travel_rms <= limit_t * 1.001
    for name, (a_w, t) in figs.items():
        if t <= limit_t * 1.001:
            assert best.outcome.a_w <= a_w, name
    assert best.outcome.a_w < 0.9 * figs['sh_add'][0]
    lo, hi = vp.box
    assert np.all(best.x >= lo) and np.all(best.x <= hi)
    assert vs.dissipative(vp, best.x)
    # Re-run by the vehicle kernel's own step (HardwareStepper), the figures are the same.
    st = hardware.HardwareStepper(plant, dt, road, c_ref=np.full(1, vp.base.c_ref))
    acc, defl = np.empty(vp.n_steps), np.empty(vp.n_steps)
    for k in range(vp.n_steps):
        st.sample()
        acc[k] = (st.xdot @ plant.C_body[0])
        defl[k] = plant.C_defl[0] @ st.x
        st.step(best.x[k:k + 1])
    _, a_w, t = sq.kept_figures(vp.base, acc, defl)
    assert a_w == pytest.approx(best.outcome.a_w, rel=1e-9)
    assert t == pytest.approx(best.outcome.travel_rms, rel=1e-9)
    # Its own bound: the free force on the same road (the non-causal active optimum).
    active = sq.active_optimum(vp.base, travel_limit=limit_t, maxiter=600, rounds=4)
    assert active.feasible and active.outcome.a_w < best.outcome.a_w


def test_bad_input(short):
    plant, dt, road, vp, _ = short
    with pytest.raises(sq.SequenceError, match='too short for the discard'):
        vs.make_vehicle_problem(plant, dt, road[:1001], 1.0)
    ideal, _ = load_plant('quarter_car')
    with pytest.raises(sq.SequenceError, match='damper map'):
        vs.make_vehicle_problem(ideal, dt, road, 1.0)
    with pytest.raises(sq.SequenceError, match='shape'):
        vs.evaluate(vp, np.zeros(10))
    # A finite slew limit is dropped (the limit is then a bound for that damper too).
    hw = dataclasses.replace(plant.hardware, valve=dataclasses.replace(
        plant.hardware.valve, slew_limit=50.0))
    slewed = vs.make_vehicle_problem(dataclasses.replace(plant, hardware=hw), dt, road, 1.0)
    assert slewed.alpha == vp.alpha and math.isfinite(hw.valve.slew_limit)
