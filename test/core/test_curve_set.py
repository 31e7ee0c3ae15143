"""Curve sets: grid, file format, linear blending in speed, vectorized evaluation."""

import numpy as np
import pytest
import yaml

from damper_control.core import curve_set as cs_mod
from damper_control.core import curves
from damper_control.core.curve_set import CurveSet

C_MIN, C_MAX = 500.0, 2000.0
V = curves.STANDARD_VELOCITIES
GRADES = ('B', 'C', 'D', 'E')
SPEEDS = (30.0, 50.0, 70.0, 90.0)


def grid(seed=0):
    rng = np.random.default_rng(seed)
    rows = tuple(tuple(curves.MultipointCurve(C_MIN, C_MAX, V,
                                              rng.uniform(C_MIN, C_MAX, len(V)))
                       for _ in SPEEDS) for _ in GRADES)
    return CurveSet(GRADES, SPEEDS, rows, default_grade='D')


def test_blend_at_a_grid_speed_is_that_curve_exactly():
    cs = grid()
    v = np.linspace(-0.6, 0.6, 241)
    for g in range(len(GRADES)):
        for s, speed in enumerate(SPEEDS):
            w = cs.target_weights(g, speed)
            assert w[cs.cell_index(g, s)] == 1.0 and w.sum() == 1.0
            assert np.array_equal(cs_mod.commands(cs, w, v), cs.cells[g][s](v))
            assert np.array_equal(cs.evaluate(w, v), cs.cells[g][s](v))


def test_blend_at_midpoint_is_the_mean_of_the_two_curves():
    cs = grid(1)
    v = np.linspace(-0.6, 0.6, 241)
    for g in range(len(GRADES)):
        for s in range(len(SPEEDS) - 1):
            mid = 0.5 * (SPEEDS[s] + SPEEDS[s + 1])
            w = cs.target_weights(g, mid)
            mean = 0.5 * (cs.cells[g][s](v) + cs.cells[g][s + 1](v))
            np.testing.assert_allclose(cs_mod.commands(cs, w, v), mean, rtol=0, atol=1e-9)
            # A quarter of the way: 3/4 of the lower curve, 1/4 of the upper one.
            q = SPEEDS[s] + 0.25 * (SPEEDS[s + 1] - SPEEDS[s])
            want = 0.75 * cs.cells[g][s](v) + 0.25 * cs.cells[g][s + 1](v)
            np.testing.assert_allclose(cs_mod.commands(cs, cs.target_weights(g, q), v),
                                       want, atol=1e-9)


def test_blended_coefficients_form_a_multipoint_curve_of_the_mean_coefficients():
    cs = grid(2)
    w = cs.target_weights(2, 60.0)
    packed = cs.blended_packed(w)
    want = 0.5 * (cs.cells[2][1].coefficients + cs.cells[2][2].coefficients)
    ref = curves.MultipointCurve(C_MIN, C_MAX, V, want)
    np.testing.assert_allclose(packed, ref.packed, atol=1e-9)


def test_speed_beyond_the_grid_holds_the_end_curves():
    cs = grid(3)
    v = np.linspace(-0.5, 0.5, 11)
    assert np.array_equal(cs_mod.commands(cs, cs.target_weights(1, 5.0), v),
                          cs.cells[1][0](v))
    assert np.array_equal(cs_mod.commands(cs, cs.target_weights(1, 200.0), v),
                          cs.cells[1][-1](v))


def test_polynomial_sets_blend_clamped_outputs():
    # A curve stuck at c_max and one at c_min: the midpoint is the mean of the clamped
    # values (1250), not the clamp of the mean raw polynomial.
    hard = curves.PolynomialCurve(C_MIN, C_MAX, [5000.0, 0, 0, 0], [5000.0, 0, 0, 0])
    soft = curves.PolynomialCurve(C_MIN, C_MAX, [0.0, 0, 0, 0], [0.0, 0, 0, 0])
    cs = CurveSet(('D',), (30.0, 90.0), ((hard, soft),), default_grade='D')
    assert not cs.coefficient_blend
    out = cs_mod.commands(cs, cs.target_weights(0, 60.0), np.array([-0.2, 0.0, 0.3]))
    np.testing.assert_allclose(out, 0.5 * (C_MIN + C_MAX))
    with pytest.raises(ValueError):
        cs.blended_packed(cs.target_weights(0, 60.0))


def test_different_breakpoints_blend_outputs():
    a = curves.MultipointCurve(C_MIN, C_MAX, [-0.1, 0.1], [600.0, 1800.0])
    b = curves.MultipointCurve(C_MIN, C_MAX, [-0.2, 0.0, 0.2], [1000.0, 700.0, 1000.0])
    cs = CurveSet(('C', 'D'), (50.0,), ((a,), (b,)), default_grade='C')
    assert not cs.coefficient_blend
    w = np.array([0.3, 0.7])
    v = np.linspace(-0.3, 0.3, 13)
    np.testing.assert_allclose(cs_mod.commands(cs, w, v), 0.3 * a(v) + 0.7 * b(v))


def test_vectorized_over_many_dampers_equals_one_by_one():
    cs = grid(4)
    w = cs.target_weights(3, 42.0)
    v = np.random.default_rng(5).normal(0, 0.3, 1000)
    many = cs_mod.commands(cs, w, v)
    one = np.array([cs_mod.commands(cs, w, np.array([x]))[0] for x in v[:50]])
    assert np.array_equal(many[:50], one)
    assert np.all((many >= C_MIN) & (many <= C_MAX))


def test_spread_bounds_every_blend():
    cs = grid(6)
    v = np.linspace(-0.5, 0.5, 51)
    rng = np.random.default_rng(7)
    sp = cs.spread(v)
    lo = np.min([c(v) for row in cs.cells for c in row], axis=0)
    for _ in range(20):
        w = rng.dirichlet(np.ones(cs.n_cells))
        out = cs.evaluate(w, v)
        assert np.all(out >= lo - 1e-9) and np.all(out <= lo + sp + 1e-9)


def test_file_round_trip_and_single_curve_loads_as_a_set(tmp_path):
    cs = grid(8)
    cs = CurveSet(cs.grades, cs.speeds_kmh, cs.cells, 'D', 50.0, {'max_travel_rms': 0.03},
                  {'generator': 'test'}, {'B_30': {'best_cost': 1.0}})
    path = tmp_path / 'set.yaml'
    cs_mod.save_curve_set(str(path), cs, header='a test set', dampers=['qc'])
    doc = yaml.safe_load(path.read_text())
    body = doc['controller_node']['ros__parameters']
    assert body['curve_set']['cells']['B_30']['form'] == 'multipoint'
    back = cs_mod.load_curve_set(str(path))
    assert back.identity == cs.identity and back.constraint == {'max_travel_rms': 0.03}
    assert back.cell_provenance['B_30']['best_cost'] == 1.0
    assert cs_mod.is_curve_set_file(str(path))
    single = tmp_path / 'one.yaml'
    curves.save_curve(str(single), cs.cells[0][0], {'road_grade': 'B', 'speed_kmh': 30.0})
    one = cs_mod.load_curve_set(str(single))
    assert one.grades == ('B',) and one.speeds_kmh.tolist() == [30.0]
    assert not cs_mod.is_curve_set_file(str(single))
    v = np.linspace(-0.4, 0.4, 9)
    assert np.array_equal(cs_mod.commands(one, one.target_weights(0, 77.0), v),
                          cs.cells[0][0](v))


def test_bad_sets_are_refused_naming_the_key(tmp_path):
    cs = grid(9)
    doc = cs_mod.curve_set_document(cs)
    body = doc['controller_node']['ros__parameters']
    del body['curve_set']['cells']['C_70']
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(curves.CurveError, match='C_70: missing'):
        cs_mod.load_curve_set(str(path))
    body['curve_set']['cells']['C_70'] = {'form': 'multipoint', 'velocities': list(V),
                                          'coefficients': [3000.0] * 8}
    path.write_text(yaml.safe_dump(doc))
    with pytest.raises(curves.CurveError, match='C_70.*c_min, c_max'):
        cs_mod.load_curve_set(str(path))
    with pytest.raises(curves.CurveError, match='grades'):
        CurveSet(('D', 'B'), (50.0,), ((cs.cells[0][0],), (cs.cells[0][0],)))
    with pytest.raises(curves.CurveError, match='speeds_kmh'):
        CurveSet(('D',), (50.0, 30.0), ((cs.cells[0][0], cs.cells[0][1]),))
    with pytest.raises(curves.CurveError, match='default_grade'):
        CurveSet(('D',), (50.0,), ((cs.cells[0][0],),), default_grade='E')
