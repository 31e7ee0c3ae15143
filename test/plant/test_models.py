"""sim_plant.models: the quarter car against Table 1 closed forms, energies and its config.

Truth, written independently of ``sim_plant.models.quarter_car``: Table 1 read straight
from config/quarter_car.yaml with yaml, the 2-DOF frequency equation
``ms mu w^4 - (ks mu + (ks + kt) ms) w^2 + ks kt = 0`` and its decoupled limits
``sqrt(ks / ms)``, ``sqrt((ks + kt) / mu)``, and the energies
``E = 1/2 ms zs'^2 + 1/2 mu zu'^2 + 1/2 ks (zs - zu)^2 + 1/2 kt zu^2`` (road at rest) with
the damper's dissipation ``c v_d^2``. The 12-DOF truck has its own file (test_truck.py);
the model-independent properties here run on both.
"""

import dataclasses
import math

import numpy as np
import pytest
import yaml

from damper_control.core.paths import config_path
from sim_plant.models import (LinearPlant, load_plant, model_config_path, MODELS,
                              quarter_car, QuarterCarParams)


def _table1():
    with open(config_path('quarter_car.yaml'), encoding='utf-8') as fh:
        return yaml.safe_load(fh)['plant_node']['ros__parameters']


CFG = _table1()
QC = CFG['quarter_car']
MS, MU, KS, KT = (QC['sprung_mass'], QC['unsprung_mass'], QC['spring_stiffness'],
                  QC['tyre_stiffness'])
PLANT, DT = load_plant('quarter_car')


def _energy_matrix():
    """P of E = 1/2 x^T P x for x = [zs, zs', zu, zu'], from the energies (road at 0)."""
    P = np.zeros((4, 4))
    P[1, 1], P[3, 3] = MS, MU
    # 1/2 ks (zs - zu)^2 + 1/2 kt zu^2
    P[np.ix_([0, 2], [0, 2])] = [[KS, -KS], [-KS, KS + KT]]
    return P


# ------------------------------------------------------------------ Table 1 and modes

def test_the_plant_is_table_1_of_the_config():
    assert (MS, MU, KS, KT) == (400.0, 50.0, 20000.0, 250000.0)  # the paper's Table 1
    assert (PLANT.c_min, PLANT.c_max) == (QC['c_min'], QC['c_max']) == (500.0, 2000.0)
    assert DT == CFG['dt'] == 0.001
    assert PLANT.n_states == 4 and PLANT.n_dampers == 1 and PLANT.n_road == 1


def test_undamped_natural_frequencies_solve_the_2dof_frequency_equation():
    a, b, c = MS * MU, -(KS * MU + (KS + KT) * MS), KS * KT
    w2 = np.sort(np.roots([a, b, c]).real)
    eig = np.linalg.eigvals(PLANT.closed_loop_A(0.0))
    assert np.max(np.abs(eig.real)) < 1e-9 * np.max(np.abs(eig))  # undamped: on the axis
    w = np.sort(np.abs(eig.imag))[::2]  # conjugate pairs
    np.testing.assert_allclose(w, np.sqrt(w2), rtol=1e-10)
    # The decoupled estimates are close (mass ratio 8, stiffness ratio 12.5).
    body, hop = w / (2 * math.pi)
    assert body == pytest.approx(math.sqrt(KS * KT / (KS + KT) / MS) / (2 * math.pi), rel=0.01)
    assert hop == pytest.approx(math.sqrt((KS + KT) / MU) / (2 * math.pi), rel=0.02)
    # What the config's comment states: body mode ~1.1 Hz, wheel hop ~12 Hz.
    assert body == pytest.approx(1.1, abs=0.05) and hop == pytest.approx(12.0, abs=0.5)


def test_on_a_rigid_tyre_the_body_is_a_damped_one_dof_oscillator():
    # kt -> infinity pins the wheel to the road: the body mode becomes the root of
    # ms s^2 + c s + ks = 0 (zeta = c / (2 sqrt(ks ms))); the coupling error is O(ks / kt).
    plant, _ = load_plant('quarter_car', overrides={'quarter_car.tyre_stiffness': 1e10},
                          allow_implausible=True)  # a rigid tyre, on purpose
    for c in (plant.c_min, plant.c_max):
        eig = np.linalg.eigvals(plant.closed_loop_A(c))
        body = eig[np.argmin(np.abs(eig))]
        want = np.roots([MS, c, KS])
        assert body == pytest.approx(want[np.argmax(want.imag)] if body.imag > 0
                                     else want[np.argmin(want.imag)], rel=1e-5)
        zeta = -body.real / abs(body)
        assert zeta == pytest.approx(c / (2 * math.sqrt(KS * MS)), rel=1e-5)


@pytest.mark.parametrize('model', MODELS)
def test_every_constant_damping_in_range_is_asymptotically_stable(model):
    plant, _ = load_plant(model)
    for c in np.linspace(plant.c_min, plant.c_max, 5):
        assert np.max(np.linalg.eigvals(plant.closed_loop_A(c)).real) < 0


# ---------------------------------------------------------- structure and energy

@pytest.mark.parametrize('model', MODELS)
def test_stiffness_and_damping_matrices_are_symmetric_and_definite(model):
    plant, _ = load_plant(model)
    n = plant.n_states
    pos, vel = np.arange(0, n, 2), np.arange(1, n, 2)
    assert all(plant.state_names[i].endswith('_dot') for i in vel)
    # x = [q, q'] interleaved: the position rows integrate the velocities exactly.
    np.testing.assert_array_equal(plant.A[np.ix_(pos, vel)], np.eye(n // 2))
    np.testing.assert_array_equal(plant.A[np.ix_(pos, pos)], 0.0)
    # M q'' = -K q - C q' - D^T F: M^-1 from the force input of a unit force at each body.
    minv_k = -plant.A[np.ix_(vel, pos)]
    minv_c = -plant.closed_loop_A(1.0)[np.ix_(vel, vel)]  # c = 1 N s/m in every damper
    # M is diagonal and positive: a diagonal scaling that symmetrizes M^-1 K must exist.
    mass = _masses(plant)
    K, C = mass[:, None] * minv_k, mass[:, None] * minv_c
    np.testing.assert_allclose(K, K.T, atol=1e-9 * np.abs(K).max())
    np.testing.assert_allclose(C, C.T, atol=1e-9 * np.abs(C).max())
    assert np.min(np.linalg.eigvalsh(K)) > 0       # every mode sprung: no rigid-body drift
    assert np.min(np.linalg.eigvalsh(C)) > -1e-9 * np.abs(C).max()  # dampers only dissipate


def _masses(plant):
    if plant.name == 'quarter_car':
        return np.array([MS, MU])
    with open(config_path('truck.yaml'), encoding='utf-8') as fh:
        t = yaml.safe_load(fh)['plant_node']['ros__parameters']['truck']
    return np.array([t['m_w']] * 6 + [t['m_f'], t['I_fxx'], t['I_fyy'], t['m_c'], t['I_cxx'],
                                      t['I_cyy']])


def test_the_energy_rate_is_minus_the_damper_dissipation():
    # dE/dt = x^T P x' = -c v_d^2 for any state: the only power flow with the road at rest.
    P = _energy_matrix()
    rng = np.random.default_rng(5)
    for c in (0.0, PLANT.c_min, 1234.5, PLANT.c_max):
        A = PLANT.closed_loop_A(c)
        for x in rng.standard_normal((20, 4)) * [0.05, 0.5, 0.01, 0.5]:
            v_d = PLANT.C_vd @ x
            assert x @ P @ (A @ x) == pytest.approx(-c * float(v_d[0]) ** 2, abs=1e-9)


def test_in_energy_coordinates_the_plant_is_passive():
    # x_e = P^1/2 x makes E = |x_e|^2 / 2; then A_e + A_e^T is 0 without damping (lossless)
    # and negative semidefinite of rank m with it.
    w, V = np.linalg.eigh(_energy_matrix())
    half = V @ np.diag(np.sqrt(w)) @ V.T
    inv_half = V @ np.diag(1 / np.sqrt(w)) @ V.T
    for c, rank in ((0.0, 0), (PLANT.c_min, 1), (PLANT.c_max, 1)):
        A_e = half @ PLANT.closed_loop_A(c) @ inv_half
        sym = np.linalg.eigvalsh(A_e + A_e.T)
        scale = np.abs(A_e).max()
        assert np.max(sym) <= 1e-9 * scale
        assert int(np.sum(sym < -1e-9 * scale)) == rank


@pytest.mark.parametrize('model', MODELS)
def test_the_damper_force_is_internal_and_acts_along_its_own_velocity(model):
    # Newton's third law: the damper pushes its two bodies with equal and opposite forces
    # (no net vertical force), and its power F v_d leaves the plant: D^T = -M B_force in the
    # velocity rows, with v_d = D q'.
    plant, _ = load_plant(model)
    vel = np.arange(1, plant.n_states, 2)
    mass = _masses(plant)
    forces = mass[:, None] * plant.B_force[vel]     # generalized force of a unit F (nq, m)
    D = plant.C_vd[:, vel]
    np.testing.assert_allclose(forces, -D.T, atol=1e-12)
    heave = [i for i, name in enumerate(plant.state_names[1::2]) if name.startswith('z_')]
    np.testing.assert_allclose(forces[heave].sum(axis=0), 0.0, atol=1e-12)


@pytest.mark.parametrize('model', MODELS)
def test_outputs_are_consistent_derivatives(model):
    # d/dt deflection = v_d exactly; the road and the damper force move no deflection
    # instantaneously; the sprung and unsprung velocities differ by v_d.
    plant, _ = load_plant(model)
    np.testing.assert_allclose(plant.C_defl @ plant.A, plant.C_vd, atol=1e-12)
    np.testing.assert_array_equal(plant.C_defl @ plant.B_road, 0.0)
    np.testing.assert_array_equal(plant.C_defl @ plant.B_force, 0.0)
    np.testing.assert_allclose(plant.C_zs_vel - plant.C_zu_vel, plant.C_vd, atol=1e-12)


@pytest.mark.parametrize('model', MODELS)
def test_a_raised_road_lifts_everything_with_no_spring_load(model):
    plant, _ = load_plant(model)
    r0 = np.full(plant.n_road, 0.07)
    x = plant.static_state(r0)
    heights = x[0::2][[i for i, n in enumerate(plant.state_names[0::2]) if n.startswith('z_')]]
    np.testing.assert_allclose(heights, 0.07, atol=1e-12)
    np.testing.assert_allclose(plant.C_tyre @ x + plant.D_tyre * r0, 0.0, atol=1e-9)
    np.testing.assert_allclose(plant.C_defl @ x, 0.0, atol=1e-12)


def test_the_tyre_load_is_kt_times_the_tyre_compression():
    x = np.array([0.0, 0.0, 0.01, 0.0])
    assert (PLANT.C_tyre @ x + PLANT.D_tyre * 0.03)[0] == pytest.approx(KT * 0.02)


def test_the_plant_is_frozen_and_its_matrices_read_only():
    with pytest.raises(ValueError):
        PLANT.A[0, 0] = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        PLANT.c_min = 0.0
    a = np.array(PLANT.A)
    plant = dataclasses.replace(PLANT, A=a)
    a[1, 0] = 0.0  # the caller's array stays the caller's: the plant copied it
    assert plant.A[1, 0] == -KS / MS


# ------------------------------------------------------------------ construction errors

def _qc(**change):
    return dict({k: float(v) for k, v in QC.items()}, **change)


@pytest.mark.parametrize('name, value, words', [
    ('sprung_mass', 0.0, 'quarter_car.sprung_mass: must be > 0'),
    ('tyre_stiffness', -1.0, 'quarter_car.tyre_stiffness: must be > 0'),
    ('unsprung_mass', math.nan, 'quarter_car.unsprung_mass: expected a finite number'),
    ('spring_stiffness', True, 'quarter_car.spring_stiffness: expected a finite number'),
    ('c_min', 2500.0, 'c_min, c_max'),
    ('c_min', -1.0, 'c_min, c_max'),
    ('velocity_noise_std', -0.1, 'quarter_car.velocity_noise_std: must be >= 0'),
    ('actuator_time_constant', math.inf, 'quarter_car.actuator_time_constant'),
])
def test_bad_quarter_car_parameters_are_named(name, value, words):
    with pytest.raises(ValueError, match=words.replace('.', r'\.')):
        QuarterCarParams(**_qc(**{name: value}))


def test_a_plant_with_wrong_shapes_or_tracks_is_refused():
    with pytest.raises(ValueError, match=r'quarter_car\.B_force: shape'):
        dataclasses.replace(PLANT, B_force=np.zeros((4, 2)))
    with pytest.raises(ValueError, match='delays'):
        dataclasses.replace(PLANT, road_delays=(0.0, 1.0))
    with pytest.raises(ValueError, match='road_delays'):
        dataclasses.replace(PLANT, road_delays=(-1.0,))
    with pytest.raises(ValueError, match='road_tracks'):
        dataclasses.replace(PLANT, road_tracks=(1,))
    with pytest.raises(ValueError, match='road_tracks'):
        dataclasses.replace(PLANT, road_tracks=(True,))
    assert isinstance(quarter_car(QuarterCarParams(**_qc())), LinearPlant)


def _write(tmp_path, doc):
    path = tmp_path / 'plant.yaml'
    path.write_text(yaml.safe_dump({'plant_node': {'ros__parameters': doc}}), encoding='utf-8')
    return path


def test_the_config_file_loads_what_it_says(tmp_path):
    doc = dict(CFG, dt=0.0005, quarter_car=_qc(sprung_mass=350.0))
    plant, dt = load_plant('quarter_car', _write(tmp_path, doc))
    assert dt == 0.0005
    assert plant.A[1, 0] == -KS / 350.0


@pytest.mark.parametrize('change, words', [
    (lambda d: d['quarter_car'].pop('tyre_stiffness'),
     r"missing parameters \['tyre_stiffness'\], unknown \[\]"),
    (lambda d: d['quarter_car'].update(tire_stiffness=1.0),
     r"missing parameters \[\], unknown \['tire_stiffness'\]"),
    (lambda d: d.pop('road'), 'section road missing'),
    (lambda d: d.pop('quarter_car'), 'section quarter_car missing'),
    (lambda d: d.update(model='truck'), "model is 'truck', expected 'quarter_car'"),
    (lambda d: d.update(dt=0.0), 'dt must be > 0'),
    (lambda d: d['quarter_car'].update(sprung_mass='heavy'), 'quarter_car: could not convert'),
])
def test_config_errors_name_the_file_and_the_parameter(tmp_path, change, words):
    doc = dict(CFG, quarter_car=_qc(), road=dict(CFG['road']))
    change(doc)
    path = _write(tmp_path, doc)
    with pytest.raises(ValueError, match=words) as err:
        load_plant('quarter_car', path)
    assert str(path) in str(err.value)


def test_optional_parameters_may_be_left_out(tmp_path):
    qc = {k: v for k, v in _qc().items() if k not in (
        'actuator_time_constant', 'velocity_noise_std', 'position_noise_std')}
    plant, _ = load_plant('quarter_car', _write(tmp_path, dict(CFG, quarter_car=qc)))
    assert plant.actuator_time_constant == plant.velocity_noise_std == 0.0


def test_overrides_reach_the_plant_and_bad_ones_are_named():
    plant, _ = load_plant('quarter_car', overrides={'quarter_car.unsprung_mass': 40.0,
                                                    'road.n00': 0.02})
    assert plant.A[3, 2] == pytest.approx(-(KS + KT) / 40.0)
    assert plant.road.n00 == 0.02
    with pytest.raises(ValueError, match='unknown parameter section'):
        load_plant('quarter_car', overrides={'suspension.sprung_mass': 1.0})
    with pytest.raises(ValueError, match="no parameter 'mass'"):
        load_plant('quarter_car', overrides={'quarter_car.mass': 1.0})
    with pytest.raises(ValueError, match='unknown parameter section'):
        load_plant('quarter_car', overrides={'sprung_mass': 1.0})
    with pytest.raises(ValueError, match=r'quarter_car\.sprung_mass: must be > 0'):
        load_plant('quarter_car', overrides={'quarter_car.sprung_mass': -400.0})


def test_an_unknown_model_is_refused_with_the_choices():
    with pytest.raises(ValueError, match=r"model 'bus': expected one of \['quarter_car', "):
        model_config_path('bus')
    with pytest.raises(ValueError, match="model 'bus'"):
        load_plant('bus')
