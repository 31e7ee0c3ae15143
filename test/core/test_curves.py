"""Damping curves: shapes of the three forms, validation and the parameter file."""

import numpy as np
import pytest
import yaml

from damper_control.core import curves, laws

C_MIN, C_MAX = 500.0, 2000.0
V = curves.STANDARD_VELOCITIES
C = [1900.0, 1500.0, 1100.0, 700.0, 600.0, 900.0, 1300.0, 1700.0]


def mp():
    return curves.MultipointCurve(C_MIN, C_MAX, V, C)


def test_multipoint_passes_through_breakpoints_and_holds_ends():
    c = mp()
    assert np.array_equal(c(np.array(V)), np.array(C))
    assert c(-1.0) == 1900.0 and c(5.0) == 1700.0
    # Halfway between 0.131 and 0.262: the mean of 900 and 1300.
    assert c((0.131 + 0.262) / 2) == pytest.approx(1100.0)
    # Through zero the line joins the two inner breakpoints: 700 + (600-700)*0.5 at v=0.
    assert c(0.0) == pytest.approx(650.0)


def test_curve_is_monotone_between_breakpoints():
    v = np.linspace(-0.5, 0.5, 2001)
    y = mp()(v)
    for lo, hi in zip(V[:-1], V[1:]):
        seg = y[(v >= lo) & (v <= hi)]
        d = np.diff(seg)
        assert np.all(d >= -1e-9) or np.all(d <= 1e-9)


def test_empirical_formula_values():
    comp = [-1e4, -100.0, 1000.0, 100.0]
    reb = [2e4, 300.0, 2000.0, 500.0]
    c = curves.EmpiricalCurve(0.0, 1e5, comp, reb)
    # v = 0.2 rebound: 2e4*0.2*(300+400)/(2e4*0.04+300+400) + 100 = 2.8e6/1500 + 100
    assert c(0.2) == pytest.approx(2.8e6 / 1500 + 100)
    # v = -0.1 compression: -1e4*-0.1*(-100-100)/(-1e4*0.01-100-100) - 10 = -2e5/-300 - 10
    assert c(-0.1) == pytest.approx(2e5 / 300 - 10)
    # Small |v|: c ~ (b0 + b3) v, the formula's low-speed slope.
    assert c(1e-6) == pytest.approx((2e4 + 500) * 1e-6, rel=1e-3)


def test_polynomial_values_and_clamp():
    c = curves.PolynomialCurve(C_MIN, C_MAX, [1000.0, -2000.0, 0.0, 0.0],
                               [800.0, 1000.0, 5000.0, 1e4])
    assert c(-0.1) == pytest.approx(1200.0)
    assert c(0.2) == pytest.approx(800 + 200 + 200 + 80)
    assert c(10.0) == C_MAX and c(-10.0) == C_MAX


def test_curve_law_equals_curve_value():
    c = mp()
    v = np.linspace(-0.6, 0.6, 101)
    out = laws.evaluate(laws.CURVE, c.packed, v, c_min=C_MIN, c_max=C_MAX)
    assert np.array_equal(out, c(v))


def test_file_round_trip(tmp_path):
    path = tmp_path / 'curve.yaml'
    for curve in (mp(), curves.EmpiricalCurve(C_MIN, C_MAX, [-1e4, -100, 1000, 100],
                                              [1e4, 100, 1000, 100]),
                  curves.PolynomialCurve(C_MIN, C_MAX, [1000, 1, 2, 3], [900, 4, 5, 6])):
        curves.save_curve(path, curve, provenance={'seed': 3, 'model': 'quarter_car'})
        back, prov = curves.load_curve(path)
        assert type(back) is type(curve)
        assert back.packed.tobytes() == curve.packed.tobytes()
        assert back.identity == curve.identity
        assert prov == {'seed': 3, 'model': 'quarter_car'}
    doc = yaml.safe_load(path.read_text())
    assert list(doc) == ['controller_node']
    assert doc['controller_node']['ros__parameters']['curve']['form'] == 'polynomial'


def _write(tmp_path, body):
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump({'controller_node': {'ros__parameters': body}}))
    return path


BASE = {'c_min': C_MIN, 'c_max': C_MAX,
        'curve': {'form': 'multipoint', 'velocities': list(V), 'coefficients': C}}


@pytest.mark.parametrize('change,key', [
    (lambda b: b['curve'].pop('coefficients'), 'curve.coefficients'),
    (lambda b: b['curve'].update(coefficients=C[:7]), 'curve.coefficients'),
    (lambda b: b['curve'].update(velocities=list(V[::-1])), 'curve.velocities'),
    (lambda b: b['curve'].update(coefficients=[float('nan')] + C[1:]), 'curve.coefficients'),
    (lambda b: b['curve'].update(coefficients=[2500.0] + C[1:]), 'curve.coefficients'),
    (lambda b: b['curve'].update(form='spline'), 'curve.form'),
    (lambda b: b.pop('c_max'), 'c_max'),
    (lambda b: b.pop('curve'), 'curve'),
    (lambda b: b['curve'].update(velocities='fast'), 'curve.velocities'),
])
def test_malformed_files_are_refused_naming_the_key(tmp_path, change, key):
    body = yaml.safe_load(yaml.safe_dump(BASE))
    change(body)
    with pytest.raises(curves.CurveError, match=key.replace('.', r'\.')):
        curves.load_curve(_write(tmp_path, body))


def test_empirical_bounds_of_table_2_are_enforced():
    with pytest.raises(curves.CurveError, match=r'compression\[0\]'):
        curves.EmpiricalCurve(C_MIN, C_MAX, [5.0, -100, 1000, 100], [1e4, 100, 1000, 100])


def test_failed_save_leaves_no_file_behind(tmp_path):
    with pytest.raises(OSError):
        curves.save_curve(tmp_path / 'missing' / 'c.yaml', mp())
    # Replacing a directory fails after the temp file was written: it must be removed.
    (tmp_path / 'target.yaml').mkdir()
    with pytest.raises(OSError):
        curves.save_curve(tmp_path / 'target.yaml', mp())
    assert sorted(p.name for p in tmp_path.iterdir()) == ['target.yaml']


def test_curve_values_are_immutable():
    c = mp()
    with pytest.raises(ValueError):
        c.coefficients[0] = 1.0
    with pytest.raises(AttributeError):
        c.c_min = 1.0


def test_search_space_and_packing_round_trip():
    lo, hi = curves.search_bounds('multipoint', C_MIN, C_MAX)
    assert lo.shape == (8,) and np.all(lo == C_MIN) and np.all(hi == C_MAX)
    x = np.array([C, C[::-1]])
    packed = curves.pack_batch('multipoint', x)
    assert packed.shape == (2, 18)
    assert np.array_equal(packed[0], mp().packed)
    assert curves.from_vector('multipoint', x[0], C_MIN, C_MAX).identity == mp().identity


def test_empirical_design_vector_is_log_scaled_onto_table_2():
    lo, hi = curves.search_bounds('empirical', C_MIN, C_MAX)
    # z = log10 |beta|: Table 2 spans [0.1, 1e6] (b0) and [0.1, 1e4] (the others).
    assert np.array_equal(lo, np.full(8, -1.0))
    assert np.array_equal(hi, [6, 4, 4, 4, 6, 4, 4, 4])
    corners = curves.design_to_parameters('empirical', np.array([lo, hi]))
    table2 = np.array(curves.EMPIRICAL_BOUNDS[0] + curves.EMPIRICAL_BOUNDS[1])
    assert np.array_equal(np.sort(corners, axis=0), table2.T)
    # The centre of the box is the geometric mean of each range, with Table 2's sign.
    mid = curves.design_to_parameters('empirical', (lo + hi) / 2)[0]
    assert mid == pytest.approx(np.sign(table2[:, 0]) * np.sqrt(np.prod(np.abs(table2), 1)))
    # Every design vector in the box is a valid curve (Table 2 is checked on construction).
    z = lo + np.random.default_rng(3).random((200, 8)) * (hi - lo)
    for row in z[:20]:
        curves.from_vector('empirical', row, C_MIN, C_MAX)
    packed = curves.pack_batch('empirical', z)
    assert packed.shape == (200, 9) and np.all(np.sign(packed[:, 1:]) == np.sign(table2[:, 0]))
    # A uniform swarm visits every decade: |beta_0| < 1e2 in about 3/7 of the draws.
    share = np.mean(np.abs(packed[:, 1]) < 1e2)
    assert 0.3 < share < 0.57
