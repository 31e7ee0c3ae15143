"""Control laws on hand-built inputs: where eq. 10 and 20 switch, and the hard limits."""

from hypothesis import given, settings, strategies as st
import numpy as np
import pytest

from damper_control.core import laws

C_MIN, C_MAX = 500.0, 2000.0


def ev(law, p, v_d, zs_dot=0.0, zs_ddot=0.0, zu_dot=0.0):
    return float(laws.evaluate(law, np.asarray(p, float), v_d, zs_dot, zs_ddot, zu_dot,
                               c_min=C_MIN, c_max=C_MAX))


@pytest.mark.parametrize('v_d,zs_dot,expected', [
    (0.1, 0.2, C_MAX), (-0.1, -0.2, C_MAX), (0.1, -0.2, C_MIN), (-0.1, 0.2, C_MIN),
    (0.0, 0.3, C_MIN), (0.2, 0.0, C_MIN)])  # eq. 10: c_max iff v_d * z_c' > 0
def test_skyhook_switches_as_eq_10(v_d, zs_dot, expected):
    assert ev(laws.SKYHOOK, [], v_d, zs_dot=zs_dot) == expected


@pytest.mark.parametrize('v_d,zs_ddot,expected', [
    (0.1, 3.0, C_MAX), (-0.1, -3.0, C_MAX), (0.1, -3.0, C_MIN), (0.0, 3.0, C_MIN)])
def test_add_switches_as_eq_20(v_d, zs_ddot, expected):
    # The sprung velocity must not matter to ADD.
    assert ev(laws.ADD, [], v_d, zs_dot=-9.0, zs_ddot=zs_ddot) == expected


def test_groundhook_opposes_the_unsprung_velocity():
    # Damper force on the wheel is +c v_d: hard when that opposes z_u'.
    assert ev(laws.GROUNDHOOK, [], 0.1, zu_dot=-0.5) == C_MAX
    assert ev(laws.GROUNDHOOK, [], 0.1, zu_dot=0.5) == C_MIN


def test_sh_add_is_skyhook_below_and_add_above_its_crossover():
    alpha = 2 * np.pi * 2.0
    # One harmonic of angular frequency w: |z''| = w |z'|. Choose signs where SH and ADD differ.
    for w, expect_add in ((2 * np.pi * 0.5, False), (2 * np.pi * 8.0, True)):
        zs_dot, zs_ddot, v_d = 0.1, -w * 0.1, 0.05
        sh = ev(laws.SKYHOOK, [], v_d, zs_dot=zs_dot)
        add = ev(laws.ADD, [], v_d, zs_ddot=zs_ddot)
        assert sh != add
        got = ev(laws.SH_ADD, [alpha], v_d, zs_dot=zs_dot, zs_ddot=zs_ddot)
        assert got == (add if expect_add else sh)


def test_passive_is_clamped_and_nan_is_soft():
    assert ev(laws.PASSIVE, [1000.0], 0.3) == 1000.0
    assert ev(laws.PASSIVE, [1e6], 0.3) == C_MAX
    assert ev(laws.PASSIVE, [-1.0], 0.3) == C_MIN
    assert ev(laws.SKYHOOK, [], np.nan, zs_dot=1.0) == C_MIN
    assert ev(laws.PASSIVE, [np.nan], 0.3) == C_MIN


finite = st.floats(allow_nan=True, allow_infinity=True, width=64)


@settings(max_examples=300, deadline=None)
@given(law=st.sampled_from([laws.SKYHOOK, laws.ADD, laws.SH_ADD, laws.GROUNDHOOK,
                            laws.PASSIVE]),
       p=finite, v=finite, a=finite, b=finite, c=finite)
def test_every_law_stays_within_the_hard_limits(law, p, v, a, b, c):
    out = ev(law, [p], v, a, b, c)
    assert C_MIN <= out <= C_MAX


def test_vectorized_over_dampers_matches_scalar_calls():
    rng = np.random.default_rng(0)
    v, zs, za, zu = rng.normal(size=(4, 16))
    out = laws.evaluate(laws.SKYHOOK, np.zeros(1), v, zs, za, zu, c_min=C_MIN, c_max=C_MAX)
    assert out.shape == (16,)
    assert all(out[i] == ev(laws.SKYHOOK, [], v[i], zs[i]) for i in range(16))


def test_unknown_law_name_is_refused():
    assert laws.law_code('sh_add') == laws.SH_ADD
    with pytest.raises(ValueError, match='skyhook'):
        laws.law_code('fuzzy')
