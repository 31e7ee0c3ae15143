"""The 12-DOF truck (paper section IV.D) against energies, closed forms and symmetry.

The truth here is written independently of sim_plant.models.truck: Table 5 as printed, the
point heights ``z + alpha y - gamma x`` of eq. 37-39 (x forward, y left), and the potential
and dissipation energies of the springs and dampers, evaluated point by point.
"""

import dataclasses
import math

import numpy as np
import pytest
from scipy.linalg import solve_continuous_lyapunov
import yaml

from damper_control.bag import read_series
from damper_control.core import laws, metrics
from damper_control.core.paths import config_path
from damper_control.tools import analysis
from damper_control.tools.inproc import run_inproc
from damper_control.tools.run_bag import write_run_bag
from sim_plant import road as roads
from sim_plant import simulate
from sim_plant.models import load_plant, TruckParams
from sim_plant.road import build_road
from sim_plant.scenario import Scenario

PLANT, DT = load_plant('truck')
U = 50 / 3.6
WHEELS = ('w1l', 'w1r', 'w2l', 'w2r', 'w3l', 'w3r')
MOUNTS = ('cab_fl', 'cab_fr', 'cab_rl', 'cab_rr')


def _config():
    with open(config_path('truck.yaml'), encoding='utf-8') as fh:
        return yaml.safe_load(fh)['plant_node']['ros__parameters']['truck']


CFG = _config()


def test_config_holds_table_5_and_the_plant_its_layout():
    table5 = {'m_w': 483, 'm_f': 4455, 'm_c': 975, 'I_fyy': 35402, 'I_fxx': 2283,
              'I_cyy': 1084, 'I_cxx': 940, 'k_w': 1350000, 'k_s': 250000, 'k_c': 12000,
              'c_s': 5000, 'c_max': 3000, 'c_min': 500}
    for name, value in table5.items():
        assert CFG[name] == value, name
    assert DT == 0.001
    assert PLANT.n_states == 24 and len(set(PLANT.state_names)) == 24
    assert PLANT.damper_names == MOUNTS
    assert (PLANT.c_min, PLANT.c_max) == (500.0, 3000.0)
    # Left tyres on one track, right tyres on the other; delays = distance behind axle 1.
    assert PLANT.road_tracks == (0, 1, 0, 1, 0, 1)
    x = [CFG['x_axle_1']] * 2 + [CFG['x_axle_2']] * 2 + [CFG['x_axle_3']] * 2
    assert PLANT.road_delays == pytest.approx([x[0] - xi for xi in x], abs=1e-12)


# --- hand-written kinematics and energies ---------------------------------------------------

def _pos(name):
    return PLANT.state_names.index(name)


def _height(q, body, x, y):
    """Height of point (x, y) of body 'f' (chassis) or 'c' (cabin), eq. 37-39."""
    return q[_pos(f'z_{body}')] + q[_pos(f'alpha_{body}')] * y - q[_pos(f'gamma_{body}')] * x


def _wheel_xy(w):
    return CFG[f'x_axle_{w[1]}'], CFG['y_wheel'] if w[2] == 'l' else -CFG['y_wheel']


def _mount_xy(j):
    return (CFG['x_mount'] if j[4] == 'f' else -CFG['x_mount'],
            CFG['y_mount'] if j[5] == 'l' else -CFG['y_mount'])


def _stretches(q):
    """Tyre, chassis-suspension and cabin-mount elongations of a displacement state q."""
    tyre = [q[_pos(f'z_{w}')] for w in WHEELS]
    susp = [_height(q, 'f', *_wheel_xy(w)) - q[_pos(f'z_{w}')] for w in WHEELS]
    mount = []
    for j in MOUNTS:
        x, y = _mount_xy(j)
        mount.append(_height(q, 'c', x, y) - _height(q, 'f', x + CFG['x_cab'], y))
    return np.array(tyre), np.array(susp), np.array(mount)


def _potential(q, r=None):
    tyre, susp, mount = _stretches(q)
    if r is not None:
        tyre = tyre - r
    return 0.5 * (CFG['k_w'] * tyre @ tyre + CFG['k_s'] * susp @ susp
                  + CFG['k_c'] * mount @ mount)


def _dissipation(qd, c):
    _, susp, mount = _stretches(qd)
    return 0.5 * (CFG['c_s'] * susp @ susp + c * mount @ mount)


def _masses():
    """Kinetic energy 1/2 sum m q'^2 per state (velocity states carry the mass)."""
    m = np.zeros(PLANT.n_states)
    for w in WHEELS:
        m[_pos(f'z_{w}_dot')] = CFG['m_w']
    for dof, key in (('z_f', 'm_f'), ('alpha_f', 'I_fxx'), ('gamma_f', 'I_fyy'),
                     ('z_c', 'm_c'), ('alpha_c', 'I_cxx'), ('gamma_c', 'I_cyy')):
        m[_pos(f'{dof}_dot')] = CFG[key]
    return m


POS = [i for i, n in enumerate(PLANT.state_names) if not n.endswith('_dot')]
VEL = [_pos(PLANT.state_names[i] + '_dot') for i in POS]
MASS = _masses()[VEL]


def _hessian(f, n):
    """Matrix of a quadratic form f on R^n by polarization (exact up to rounding)."""
    eye = np.eye(n)
    h = np.empty((n, n))
    for i in range(n):
        for j in range(n):
            h[i, j] = f(eye[i] + eye[j]) - f(eye[i]) - f(eye[j])
    return h


def _on(idx, v):
    x = np.zeros(PLANT.n_states)
    x[idx] = v
    return x


def test_stiffness_and_damping_come_from_the_energies_and_are_symmetric():
    K = _hessian(lambda q: _potential(_on(POS, q)), len(POS))
    assert np.allclose(K, K.T, rtol=0, atol=1e-9 * np.max(np.abs(K)))
    # A's velocity rows hold -M^-1 K and -M^-1 C: M times them must be the energies' K, C.
    k_plant = -MASS[:, None] * PLANT.A[np.ix_(VEL, POS)]
    assert np.allclose(k_plant, K, rtol=0, atol=1e-9 * np.max(np.abs(K)))
    assert np.allclose(k_plant, k_plant.T, rtol=0, atol=1e-9 * np.max(np.abs(K)))
    for c in (0.0, 500.0, 3000.0):
        C = _hessian(lambda qd: _dissipation(_on(POS, qd), c), len(POS))
        c_plant = -MASS[:, None] * PLANT.closed_loop_A(c)[np.ix_(VEL, VEL)]
        assert np.allclose(c_plant, C, rtol=0, atol=1e-9 * np.max(np.abs(C)))
    assert np.array_equal(PLANT.A[np.ix_(POS, VEL)], np.eye(len(POS)))
    assert not PLANT.A[np.ix_(POS, POS)].any()
    # Road: the generalized force of a unit road height r_i is -dV/dq at q = 0, the cross
    # term of the quadratic V(q, r) (polarization again).
    zero = np.zeros(PLANT.n_states)
    for i in range(6):
        r = np.eye(6)[i]
        force = [_potential(zero, r) + _potential(_on(POS, e)) - _potential(_on(POS, e), r)
                 for e in np.eye(len(POS))]
        assert np.allclose(MASS * PLANT.B_road[VEL, i], force, rtol=1e-12, atol=1e-6)


def test_measurements_are_the_mount_points_and_forces_act_on_both_bodies():
    rng = np.random.default_rng(0)
    x = rng.standard_normal(PLANT.n_states)
    qd = x[VEL]
    for j, name in enumerate(MOUNTS):
        mx, my = _mount_xy(name)
        cab = _height(_on(POS, qd), 'c', mx, my)
        base = _height(_on(POS, qd), 'f', mx + CFG['x_cab'], my)
        assert PLANT.C_zs_vel[j] @ x == pytest.approx(cab, rel=1e-12)
        assert PLANT.C_zu_vel[j] @ x == pytest.approx(base, rel=1e-12)
        assert PLANT.C_vd[j] @ x == pytest.approx(cab - base, rel=1e-12)
        assert PLANT.C_defl[j] @ x == pytest.approx(
            _height(_on(POS, x[POS]), 'c', mx, my)
            - _height(_on(POS, x[POS]), 'f', mx + CFG['x_cab'], my), rel=1e-12)
        # The damper force F = c v_d does the power -F v_d: B_force is -M^-1 (dv_d/dq')^T.
        assert np.allclose(MASS * PLANT.B_force[VEL, j], -PLANT.C_vd[j, VEL], atol=1e-12)
    # C_body: cabin heave, roll, pitch acceleration; tyre load compression positive.
    for row, dof in enumerate(('z_c', 'alpha_c', 'gamma_c')):
        assert PLANT.C_body[row] @ x == x[_pos(f'{dof}_dot')]
    r = rng.standard_normal(6)
    tyre = PLANT.C_tyre @ x + PLANT.D_tyre * r
    assert np.allclose(tyre, CFG['k_w'] * (r - x[[_pos(f'z_{w}') for w in WHEELS]]))


@pytest.mark.parametrize('c', [0.0, 500.0, 3000.0])
def test_passive_closed_loop_is_stable(c):
    assert np.max(np.linalg.eigvals(PLANT.closed_loop_A(c)).real) < 0


def test_constant_road_lifts_everything_without_angles():
    x = PLANT.static_state(np.full(6, 0.1))
    for name, value in zip(PLANT.state_names, x):
        expected = 0.1 if name.startswith('z_') and not name.endswith('_dot') else 0.0
        assert value == pytest.approx(expected, abs=1e-12), name


def _undamped_hz(dofs):
    """Frequencies (Hz) of the plant's undamped K, M restricted to dofs (the rest clamped)."""
    idx = [POS.index(_pos(d)) for d in dofs]
    k = -PLANT.A[np.ix_(VEL, POS)][np.ix_(idx, idx)]
    return np.sort(np.sqrt(np.linalg.eigvals(k).real)) / (2 * np.pi)


def test_modal_frequencies_of_the_clamped_subsystems():
    # Cabin on its 4 mounts, chassis held: heave sqrt(4 k_c / m_c), roll and pitch from the
    # mount spacing (symmetric mounts decouple the three).
    kc = CFG['k_c']
    cab = _undamped_hz(('z_c', 'alpha_c', 'gamma_c'))
    expected = np.sort([math.sqrt(4 * kc / CFG['m_c']),
                        math.sqrt(4 * kc * CFG['y_mount'] ** 2 / CFG['I_cxx']),
                        math.sqrt(4 * kc * CFG['x_mount'] ** 2 / CFG['I_cyy'])]) / (2 * np.pi)
    assert np.allclose(cab, expected, rtol=1e-10)
    assert math.sqrt(4 * kc / CFG['m_c']) / (2 * np.pi) == pytest.approx(1.116, abs=1e-3)
    # Wheel hop with the chassis held: sqrt((k_w + k_s) / m_w) = 9.16 Hz.
    hop = math.sqrt((CFG['k_w'] + CFG['k_s']) / CFG['m_w']) / (2 * np.pi)
    assert np.allclose(_undamped_hz(tuple(f'z_{w}' for w in WHEELS)), hop, rtol=1e-10)
    assert hop == pytest.approx(9.16, abs=0.01)
    # The free model keeps that frequency three times: 6 wheels against 3 chassis DOFs leave
    # 3 wheel patterns that put no net force or moment on the chassis.
    free = _undamped_hz(tuple(n for n in PLANT.state_names if not n.endswith('_dot')))
    assert np.sum(np.isclose(free, hop, rtol=1e-9)) == 3
    assert free[0] > 0.5 and free[-1] < 10.0


def test_identical_tracks_give_no_roll():
    # Mirror symmetry: the same road on both sides excites no roll, whatever the law. Exactly
    # zero is not defined in floating point (expm sums left and right terms in different
    # orders), so the bound is rounding level against the heave.
    same = dataclasses.replace(PLANT, road_tracks=(0,) * 6)
    scn = Scenario(model='truck', strategy='skyhook', duration=10.0, seed=3, dt=DT)
    z = build_road(scn, same)
    assert np.array_equal(z[:, 0], z[:, 1])
    roll = [_pos(n) for n in ('alpha_f', 'alpha_f_dot', 'alpha_c', 'alpha_c_dot')]
    for law, p in ((laws.PASSIVE, [1000.0]), (laws.SKYHOOK, [0.0]), (laws.ADD, [0.0]),
                   (laws.SH_ADD, [12.0])):
        res = simulate.simulate_batch(PLANT, DT, z, law, [p])
        heave = np.max(np.abs(res.body_accel[0, :, 0]))
        assert np.max(np.abs(res.body_accel[0, :, 1])) <= 1e-12 * heave
        assert np.max(np.abs(res.x[0][:, roll])) <= 1e-12 * np.max(np.abs(res.x[0]))
        # Left and right dampers get the same commands.
        assert np.array_equal(res.command[0, :, 0], res.command[0, :, 1])
    # With the plant's own independent tracks the cabin rolls.
    res = simulate.simulate_batch(PLANT, DT, build_road(scn, PLANT), laws.PASSIVE, [[1000.0]])
    assert np.std(res.body_accel[0, :, 1]) > 0.05


# --- stationary response on white-noise roads -------------------------------------------------

def _road_filter(grade='D', u=U):
    a = 2 * math.pi * 0.011 * u
    g = 2 * math.pi * 0.1 * math.sqrt(roads.gq(grade) * u)
    return a, g


def _lyapunov_rms(c, rows):
    """Stationary RMS of rows @ x' with all tyres of a side on one undelayed track."""
    a, g = _road_filter()
    a_cl = PLANT.closed_loop_A(c)
    n = a_cl.shape[0]
    big = np.zeros((n + 2, n + 2))
    big[:n, :n] = a_cl
    big[:n, n] = PLANT.B_road[:, 0::2].sum(axis=1)      # left tyres
    big[:n, n + 1] = PLANT.B_road[:, 1::2].sum(axis=1)  # right tyres
    big[n, n] = big[n + 1, n + 1] = -a
    q = np.zeros((n + 2, n + 2))
    q[n, n] = q[n + 1, n + 1] = 0.5 * g * g           # W: one-sided PSD 1 per track
    cov = solve_continuous_lyapunov(big, -q)
    out = rows @ big[:n]
    return np.sqrt(np.einsum('ij,jk,ik->i', out, cov, out))


def _spectral_rms(c, rows, delays):
    """Stationary RMS of rows @ x' by integrating the PSD with the tyres' time delays."""
    a, g = _road_filter()
    lam, vec = np.linalg.eig(PLANT.closed_loop_A(c))
    left = rows @ PLANT.closed_loop_A(c) @ vec              # (k, n)
    right = np.linalg.solve(vec, PLANT.B_road)                # (n, 6)
    f = np.geomspace(1e-3, 500.0, 60001)
    s = 2j * np.pi * f
    h = np.einsum('kn,fn,nr->fkr', left, 1.0 / (s[:, None] - lam[None, :]), right)
    h = h + (rows @ PLANT.B_road)[None]
    h = h * np.exp(-s[:, None, None] * np.asarray(delays)[None, None, :])
    road_psd = np.abs(g / (s + a)) ** 2
    psd = (np.abs(h[:, :, 0::2].sum(axis=2)) ** 2 + np.abs(h[:, :, 1::2].sum(axis=2)) ** 2)
    return np.sqrt(np.trapezoid(psd * road_psd[:, None], f, axis=0))


def test_spectral_truth_agrees_with_lyapunov_without_delays():
    rows = PLANT.C_body
    for c in (500.0, 3000.0):
        assert np.allclose(_spectral_rms(c, rows, np.zeros(6)), _lyapunov_rms(c, rows),
                           rtol=1e-3)


def _sim_rms(plant, seed, duration=2000.0, discard=20.0):
    """Return the simulated RMS of cabin heave, roll, pitch acceleration ``-> (2, 3)``.

    Rows: c_min, c_max (passive).

    Spread of this estimate over seeds (1 sigma, 2000 s): 2 % for the roll at c_min (the
    lightly damped 0.68 Hz cabin roll mode), below 1 % for the others.
    """
    scn = Scenario(model='truck', strategy='passive_min', duration=duration, seed=seed, dt=DT)
    z = build_road(scn, plant)
    res = simulate.simulate_batch(plant, DT, z, laws.PASSIVE, [[500.0], [3000.0]])
    acc = res.body_accel[:, int(discard / DT):, :]
    return np.sqrt(np.mean(acc ** 2, axis=1))


@pytest.mark.slow
def test_cabin_accelerations_match_lyapunov_on_undelayed_tracks():
    plant = dataclasses.replace(PLANT, road_delays=(0.0,) * 6)
    sim = _sim_rms(plant, seed=11)
    for i, c in enumerate((500.0, 3000.0)):
        # Roll only exists because the two tracks are independent.
        assert sim[i] == pytest.approx(_lyapunov_rms(c, PLANT.C_body), rel=0.06)


@pytest.mark.slow
def test_cabin_accelerations_match_the_spectral_truth_with_axle_delays():
    sim = _sim_rms(PLANT, seed=12)
    delays = np.array(PLANT.road_delays) / U
    for i, c in enumerate((500.0, 3000.0)):
        assert sim[i] == pytest.approx(_spectral_rms(c, PLANT.C_body, delays), rel=0.06)


# --- energy, determinism, roads -----------------------------------------------------------

@pytest.mark.slow
def test_no_law_adds_energy_on_a_flat_road():
    x0 = np.zeros(PLANT.n_states)
    x0[[_pos('z_c'), _pos('alpha_c'), _pos('gamma_c'), _pos('z_f')]] = (0.05, 0.02, -0.02, 0.01)
    z = np.zeros((6001, 6))
    for law, p in [(laws.PASSIVE, [1000.0]), (laws.SKYHOOK, [0.0]), (laws.ADD, [0.0]),
                   (laws.SH_ADD, [12.0]), (laws.GROUNDHOOK, [0.0])]:
        res = simulate.simulate_batch(PLANT, DT, z, law, [p], x0=x0)
        x = res.x[0]
        e = 0.5 * np.sum(MASS * x[:, VEL] ** 2, axis=1) + np.array(
            [_potential(_on(POS, xi[POS])) for xi in x])
        assert np.all(np.diff(e) <= 1e-9 * e[0]), law
        assert e[-1] < 0.05 * e[0]


def test_same_seed_same_truck_run_bit_for_bit():
    def run(seed):
        scn = Scenario(model='truck', strategy='skyhook', duration=2.0, seed=seed)
        return run_inproc(scn).result.xdot.tobytes()
    assert run(1) == run(1)
    assert run(1) != run(2)


def test_truck_tracks_are_drawn_in_order_from_the_seed_and_delayed_per_axle():
    scn = Scenario(model='truck', strategy='passive_min', duration=3.0, seed=5, dt=DT)
    z = build_road(scn, PLANT)
    delays = [d / U for d in PLANT.road_delays]
    rng = np.random.default_rng(5)
    n_pre = int(round(max(delays) / DT))
    for track in (0, 1):  # left first, then right, from one generator
        expected = roads.white_noise_road('D', U, 3.0, DT, rng, pre_roll=max(delays))
        for i in range(track, 6, 2):
            shift = int(round(delays[i] / DT))
            assert np.array_equal(z[:, i], expected[n_pre - shift:][:z.shape[0]])
    assert not np.array_equal(z[:, 0], z[:, 1])


@pytest.mark.parametrize('kw', [dict(seed=1), dict(seed=7, road_grade='B', speed_kmh=20.0),
                                dict(seed=3, dt=0.002)])
def test_quarter_car_road_is_the_single_track_of_before(kw):
    # The single-track path: one white_noise_road from default_rng(seed), no pre-roll.
    scn = Scenario(strategy='passive_min', duration=10.0, **kw)
    plant, dt = load_plant('quarter_car')
    scn = scn.with_defaults(dt)
    z = build_road(scn, plant)
    old = roads.white_noise_road(scn.road_grade, scn.speed, scn.duration, scn.dt,
                                 np.random.default_rng(scn.seed), plant.road, 0.0)
    assert z.tobytes() == old[:, None].tobytes()


def test_sweep_reaches_every_track_and_the_rear_axles_later():
    scn = Scenario(model='truck', strategy='passive_min', road='sweep', duration=5.0, dt=DT)
    z = build_road(scn, PLANT)
    sweep = roads.sine_sweep(0.01, 0.5, 20.0, 5.0, DT)
    for i, d in enumerate(PLANT.road_delays):
        shift = int(round(d / U / DT))
        assert np.array_equal(z[shift:, i], sweep[:z.shape[0] - shift])
        assert not z[:shift, i].any()


# --- parameters --------------------------------------------------------------------------

def _params(**change):
    return dataclasses.replace(TruckParams(**{k: float(v) for k, v in CFG.items()}), **change)


@pytest.mark.parametrize('name,value', [('k_c', 0.0), ('m_w', -1.0), ('I_cxx', 0.0),
                                        ('c_s', -5.0), ('y_mount', 0.0), ('m_f', math.nan),
                                        ('actuator_time_constant', -0.1)])
def test_bad_truck_parameter_is_named(name, value):
    with pytest.raises(ValueError, match=f'truck.{name}'):
        _params(**{name: value})


def test_bad_truck_ranges_and_overrides_are_named():
    with pytest.raises(ValueError, match='truck.c_min'):
        _params(c_min=3000.0, c_max=500.0)
    with pytest.raises(ValueError, match='truck.x_axle_1'):
        _params(x_axle_2=2.5)
    with pytest.raises(ValueError, match='truck.I_cyy'):
        load_plant('truck', overrides={'truck.I_cyy': -1.0})
    with pytest.raises(ValueError, match='no parameter'):
        load_plant('truck', overrides={'truck.k_cab': 1.0})
    with pytest.raises(ValueError, match='road_tracks'):
        dataclasses.replace(PLANT, road_tracks=(0, 2, 0, 2, 0, 2))
    plant, _ = load_plant('truck', overrides={'truck.k_c': 15000.0})
    idx = [POS.index(_pos('z_c'))]
    k = -plant.A[np.ix_(VEL, POS)][np.ix_(idx, idx)]
    assert k[0, 0] == pytest.approx(4 * 15000.0 / 975.0)


# --- the closed loop end to end -----------------------------------------------------------

@pytest.mark.parametrize('strategy', ['passive_min', 'passive_max', 'skyhook', 'add',
                                      'sh_add', 'groundhook'])
def test_run_inproc_drives_the_truck(strategy):
    run = run_inproc(Scenario(model='truck', strategy=strategy, duration=2.0, seed=1))
    cmd = run.result.command[0]
    assert cmd.shape == (2000, 4)
    assert np.all((cmd >= 500.0) & (cmd <= 3000.0))
    assert np.all(np.isfinite(run.result.x))


@pytest.mark.slow
def test_the_shipped_truck_curve_serves_the_four_cabin_dampers():
    from damper_control.core import curves
    from damper_control.optim import objective as ob
    from damper_control.core.paths import config_path
    path = config_path('curves', 'truck_D.yaml')
    curve, prov = curves.load_curve(str(path))
    params = curves.read_node_params(str(path), 'controller_node')
    assert params['dampers'] == ['cab_fl', 'cab_fr', 'cab_rl', 'cab_rr']
    assert (curve.c_min, curve.c_max) == (500.0, 3000.0)
    assert prov['model'] == 'truck' and prov['discard_s'] == 6.0
    # On its training road it beats both passive settings, and the file holds what the
    # objective scores for it.
    assert prov['best_cost'] < min(prov['cost_c_min'], prov['cost_c_max'])
    ev = ob.build_evaluator(ob.CurveProblem(model='truck', duration=prov['duration_s'],
                                            road_seeds=tuple(prov['road_seeds'])))
    series = ev.evaluate_packed_series(curve.packed).comfort[0]
    # Both kernels on this machine: the same figure up to their order of summation.
    assert ev.evaluate_packed(curve.packed).comfort[0] == pytest.approx(series, rel=1e-12)
    # best_cost was computed on another machine, whose BLAS kernel (expm's and the series'
    # products) rounds differently: 2.7e-14 relative between OpenBLAS's Haswell and
    # SkylakeX kernels. The curve law is continuous in v_d (no switch to flip), so the
    # difference stays at rounding size; 1e-9 is five decades above it and far below the
    # 1e-3 that separates this curve from its neighbours in the optimizer's history.
    assert series == pytest.approx(prov['best_cost'], rel=1e-9)
    run = run_inproc(Scenario(model='truck', strategy='curve', duration=1.0))
    cmd = run.result.command[0]
    assert cmd.shape == (1000, 4) and np.all((cmd >= 500.0) & (cmd <= 3000.0))


def test_bag_metrics_give_the_cabin_overall_vibration_total_value(tmp_path):
    run = run_inproc(Scenario(model='truck', strategy='skyhook', duration=10.0, seed=1))
    series = read_series(write_run_bag(tmp_path / 'bag', run))
    m = analysis.series_metrics(series)
    acc = run.result.body_accel[0]
    fs = 1 / DT
    wk = metrics.weighted_rms(acc[:, 0], fs, 'Wk')
    roll = metrics.weighted_rms(acc[:, 1], fs, 'We')
    pitch = metrics.weighted_rms(acc[:, 2], fs, 'We')
    # ISO 2631-1 section 8.2.3, seated comfort: k = 0.63 roll, 0.4 pitch (m/rad).
    assert m['weighted_rms'] == pytest.approx(
        math.sqrt(wk ** 2 + (0.63 * roll) ** 2 + (0.4 * pitch) ** 2), rel=1e-9)
    assert m['we_roll_rms'] > 0 and m['we_pitch_rms'] > 0
    assert m['weighted_rms'] > m['wk_rms']
