"""The sample guard without ROS: checks, graded fail-safe stages, watchdog, hysteresis.

Scripted sample sequences drive :class:`damper_control.core.guard.SampleGuard` directly.
The truth: a served damper's command is the curve's value at the velocity it is served
with (numpy.interp of the breakpoints, the multipoint curve's definition), that is this
sample's velocity (ok) or the last valid one (substitute); a damper in failsafe or latched
gets failsafe_c. Times are counted in samples of 1 ms.
"""

import array
import math

import numpy as np
import pytest

from damper_control.core import control_params as cp, guard as gd
from damper_control.core.dampers import body_motion_names

hypothesis = pytest.importorskip('hypothesis')
from hypothesis import given, settings, strategies as hs  # noqa: E402, I100 (skippable)

DAMPERS = ('fl', 'fr', 'rl', 'rr')
MS = 1_000_000
VEL = [-0.4, -0.2, -0.1, -0.05, 0.05, 0.1, 0.2, 0.4]
COEF = [800.0, 1000.0, 1300.0, 1600.0, 1700.0, 1400.0, 1100.0, 900.0]
FS = 1250.0
V = np.array([-0.3, -0.05, 0.1, 0.35])
# Stage parameters of these tests (not the shipped defaults, so that the sequences are short).
STAGE = {'substitute_time': 0.003, 'recovery_samples': 4, 'latch_count': 3,
         'latch_window': 1.0, 'sensor_timeout': 0.02, 'watchdog_period': 0.005}


def curve(v):
    return np.interp(v, VEL, COEF)


def values(**over):
    v = dict(cp.default_values(), dampers=list(DAMPERS), c_min=500.0, c_max=2000.0,
             failsafe_c=FS, passive_c=FS, mode='curve')
    v.update({'curve.form': 'multipoint', 'curve.velocities': VEL, 'curve.coefficients': COEF})
    v.update(STAGE)
    v.update(over)
    return v


class Run:
    """A guard and the commands it emitted: (stamp, (m,) copy)."""

    def __init__(self, dampers=DAMPERS, **over):
        vals = values(dampers=list(dampers), **over)
        self.g = gd.SampleGuard(cp.build_law(vals), cp.GuardConfig.from_values(vals),
                                self._emit)
        self.sent = []
        self.k = 0
        self.names = tuple(dampers)

    def _emit(self, stamp, out):
        self.sent.append((stamp, out.copy()))

    def take(self):
        out, self.sent = self.sent, []
        return out

    def send(self, vel=None, pos=None, names=None, stamp=None, effort=0):
        """One ride_height message; returns the commands it caused."""
        if stamp is None:
            self.k += 1
            stamp = self.k * MS
        m = len(self.names if names is None else names)
        if pos is None and vel is not None:
            pos = [0.0] * m
        self.g.ride(stamp, pos, vel, stamp, names=names, n_effort=effort)
        return self.take()

    def one(self, *args, **kwargs):
        cmds = self.send(*args, **kwargs)
        assert len(cmds) == 1, cmds
        return cmds[0][1]

    def stages(self):
        return [gd.STAGES[s] for s in self.g.stage]


def with_bad(i, value, v=V):
    out = np.array(v, dtype=float)
    out[i] = value
    return out


# ------------------------------------------------------------------- per-damper checks

@pytest.mark.parametrize('field, value, cause', [
    ('velocity', math.nan, 'nonfinite'), ('velocity', math.inf, 'nonfinite'),
    ('velocity', -math.inf, 'nonfinite'), ('velocity', 5.01, 'out_of_range'),
    ('velocity', -7.0, 'out_of_range'), ('position', math.nan, 'nonfinite'),
    ('position', 0.51, 'out_of_range'),
])
def test_without_a_substitute_stage_a_bad_damper_gets_failsafe_at_once(field, value, cause):
    r = Run(substitute_time=0.0)
    r.one(V)
    vel, pos = V.copy(), np.zeros(4)
    (vel if field == 'velocity' else pos)[1] = value
    cmd = r.one(vel, pos)
    want = curve(V)
    want[1] = FS
    np.testing.assert_allclose(cmd, want, atol=1e-9)
    assert r.g.faults[cause] == 1 and r.stages() == ['ok', 'failsafe', 'ok', 'ok']
    assert r.g.failsafe_samples.tolist() == [0, 1, 0, 0]


def test_values_at_the_plausible_limit_are_served():
    r = Run()
    v = [5.0, -5.0, 0.0, 0.2]
    np.testing.assert_allclose(r.one(v, [0.5, -0.5, 0.0, 0.0]), curve(v), atol=1e-9)
    assert r.stages() == ['ok'] * 4


def test_names_in_another_order_missing_twice_or_unknown():
    r = Run(substitute_time=0.0)
    order = ('rr', 'fl', 'rl', 'fr')
    vel = [V[DAMPERS.index(n)] for n in order]
    np.testing.assert_allclose(r.one(vel, names=order), curve(V), atol=1e-9)
    cmd = r.one(V[:3], names=DAMPERS[:3])  # rr missing
    np.testing.assert_allclose(cmd, list(curve(V[:3])) + [FS], atol=1e-9)
    r = Run(substitute_time=0.0)
    cmd = r.one([0.2] + list(V), names=('fl',) + DAMPERS)  # fl twice: which one?
    np.testing.assert_allclose(cmd, [FS] + list(curve(V[1:])), atol=1e-9)
    r = Run()
    np.testing.assert_allclose(r.one(list(V) + [9.0], names=DAMPERS + ('spare',)), curve(V),
                               atol=1e-9)
    assert r.g.faults['unknown_name'] == 1


@pytest.mark.parametrize('names, pos, vel, eff, cause', [
    (DAMPERS, [0.0] * 4, [0.1] * 3, 0, 'wrong_length'),
    (DAMPERS, [0.0] * 5, [0.1] * 4, 0, 'wrong_length'),
    (DAMPERS, [0.0] * 4, [0.1] * 4, 2, 'wrong_length'),
    (DAMPERS, [], [], 0, 'no_data'),
    ((), [], [], 0, 'no_data'),
])
def test_a_malformed_message_makes_every_damper_invalid(names, pos, vel, eff, cause):
    r = Run(substitute_time=0.0)
    r.one(V)
    cmd = r.one(vel, pos, names=names, effort=eff)
    assert np.all(cmd == FS) and r.g.faults[cause] == 1
    # With a substitute stage the same message is served from the last valid values.
    r = Run()
    r.one(V)
    np.testing.assert_allclose(r.one(vel, pos, names=names, effort=eff), curve(V), atol=1e-9)
    assert r.stages() == ['substitute'] * 4


def test_stamps_going_backwards_or_repeating_are_answered_with_failsafe_only():
    r = Run()
    r.one(V, stamp=20 * MS)
    for stamp in (15 * MS, 20 * MS):
        cmds = r.send(V, stamp=stamp)
        assert [s for s, _ in cmds] == [stamp] and np.all(cmds[0][1] == FS)
    assert r.stages() == ['ok'] * 4  # no stage changed: the sample is not in time
    np.testing.assert_allclose(r.one(V, stamp=21 * MS), curve(V), atol=1e-9)
    assert r.g.faults['stamp_not_increasing'] == 2


def test_a_restarted_sensor_clock_is_adopted_after_the_hysteresis():
    r = Run()
    for k in range(1, 6):
        r.one(V, stamp=1000 * MS + k * MS)
    answers = [r.one(V, stamp=k * MS) for k in range(1, 14)]
    served = [not np.all(c == FS) for c in answers]
    # 4 stamps behind are rejected, the 5th (> recovery_samples = 4 in a row, increasing)
    # adopts the new clock and enters failsafe: it is the first of the 4 valid samples
    # still answered with failsafe_c.
    assert served == [False] * 8 + [True] * 5
    np.testing.assert_allclose(answers[-1], curve(V), atol=1e-9)


def test_position_only_sensor_estimates_v_with_one_bad_damper_substituted():
    r = Run()
    slopes = np.array([0.2, 0.1, -0.1, -0.3])
    for k in range(1, 80):
        pos = slopes * k * 1e-3
        if k == 60:
            pos[2] = math.nan
        cmd = r.one(pos=pos.tolist())
        if k == 60:  # served from rl's last (estimated) velocity: the slope by now
            assert r.stages()[2] == 'substitute'
    np.testing.assert_allclose(cmd, curve(slopes), atol=1e-3)
    assert r.g.estimated == 79


def test_a_bad_body_value_affects_only_its_damper():
    r = Run(mode='skyhook', substitute_time=0.0)
    names = body_motion_names(DAMPERS)
    zs = [0.1, math.nan, -0.1, 0.1]
    vel = [x for z in zs for x in (z, 0.0)]
    r.g.body(3 * MS, names, vel, [0.0] * 8)
    cmd = r.one([0.2] * 4, stamp=3 * MS)
    # Skyhook (paper eq. 10): c_max when v_d zs_dot > 0, else c_min.
    np.testing.assert_array_equal(cmd, [2000.0, FS, 500.0, 2000.0])
    assert r.g.faults['body.nonfinite'] == 1


def test_body_mode_waits_for_the_pair_and_answers_a_stale_sample_once():
    r = Run(mode='skyhook')
    assert r.send([0.2] * 4, stamp=1 * MS) == []  # body not yet there
    zs = [0.1, 0.1, -0.1, -0.1]
    body = [x for z in zs for x in (z, 0.0)]
    r.g.body(1 * MS, None, body, [0.0] * 8)
    cmds = r.take()
    assert [s for s, _ in cmds] == [1 * MS]
    np.testing.assert_array_equal(cmds[0][1], [2000.0, 2000.0, 500.0, 500.0])
    assert r.send([0.2] * 4, stamp=2 * MS) == []
    cmds = r.send([-0.2] * 4, stamp=3 * MS)  # 2 ms never got its body: answered with 1 ms's
    assert [s for s, _ in cmds] == [2 * MS] and r.g.body_stale == 1


def test_a_held_sample_is_answered_with_its_own_body_data_not_the_next_ones():
    # Found by the body-mode fuzz: a held sample answered after the next body message had
    # come was served with that message's data, and its substitute stage wrote the held
    # value over the new body data, so the next sample's OK damper got a stale command.
    r = Run(mode='skyhook')
    up = [x for z in [0.1] * 4 for x in (z, 0.0)]
    down = [x for z in [-0.1] * 4 for x in (z, 0.0)]
    r.g.body(1 * MS, None, up, [0.0] * 8)
    np.testing.assert_array_equal(r.one([0.2] * 4, stamp=1 * MS), [2000.0] * 4)
    assert r.send(with_bad(2, math.nan, [0.2] * 4), stamp=2 * MS) == []  # held: no body
    r.g.body(3 * MS, None, down, [0.0] * 8)
    cmds = r.take() + r.send([0.2] * 4, stamp=3 * MS)
    assert [s for s, _ in cmds] == [2 * MS, 3 * MS]
    # 2 ms: 1 ms's body (zs > 0), rl substituted from its last valid v_d: c_max everywhere.
    np.testing.assert_array_equal(cmds[0][1], [2000.0] * 4)
    # 3 ms: every damper valid with zs < 0 < v_d: c_min everywhere (eq. 10).
    np.testing.assert_array_equal(cmds[1][1], [500.0] * 4)
    assert r.stages() == ['ok'] * 4 and r.g.body_stale == 1


# -------------------------------------------------------------------- graded stages

def test_a_short_velocity_gap_is_substituted_without_failsafe():
    r = Run()
    r.one(V)
    for _ in range(3):  # 3 ms <= substitute_time: served with fr's last valid velocity
        np.testing.assert_allclose(r.one(with_bad(1, math.nan)), curve(V), atol=1e-9)
        assert r.stages() == ['ok', 'substitute', 'ok', 'ok']
    v2 = V * 0.5
    np.testing.assert_allclose(r.one(v2), curve(v2), atol=1e-9)  # back at once
    assert r.stages() == ['ok'] * 4 and r.g.failsafe_entries == 0
    assert r.g.substituted.tolist() == [0, 3, 0, 0]


def test_a_longer_gap_goes_to_failsafe_then_recovers_after_the_hysteresis():
    r = Run()
    r.one(V)
    cmds = [r.one(with_bad(1, math.nan)) for _ in range(5)]
    assert [c[1] for c in cmds] == [curve(V[1])] * 3 + [FS] * 2
    assert r.stages()[1] == 'failsafe' and r.g.failsafe_entries == 1
    # recovery_samples = 4 valid samples still failsafe_c, the 5th is served.
    cmds = [r.one(V) for _ in range(5)]
    assert [c[1] for c in cmds] == [FS] * 4 + [curve(V[1])]
    assert r.stages() == ['ok'] * 4
    # The other dampers were served all along.
    np.testing.assert_allclose([c[0] for c in cmds], [curve(V[0])] * 5)


def test_an_invalid_sample_restarts_the_recovery_count():
    r = Run(substitute_time=0.0)
    r.one(V)
    r.one(with_bad(0, math.nan))
    fs = [r.one(V)[0] == FS for _ in range(3)]
    fs.append(r.one(with_bad(0, 9.0))[0] == FS)
    fs += [r.one(V)[0] == FS for _ in range(5)]
    assert fs == [True] * 8 + [False]


def test_repeated_faults_latch_and_the_reset_clears_the_latch():
    r = Run(substitute_time=0.0)
    r.one(V)
    for episode in range(3):
        r.one(with_bad(2, math.inf))
        for _ in range(5):
            r.one(V)
        if episode < 2:
            assert r.stages()[2] == 'ok'
    # The third entry within latch_window = 1 s: latched, whatever comes.
    assert r.stages()[2] == 'latched' and r.g.latches == 1
    cmds = [r.one(V) for _ in range(50)]
    assert all(c[2] == FS for c in cmds) and all(c[0] == curve(V[0]) for c in cmds)
    assert r.g.reset() == ('rl',)
    assert r.stages()[2] == 'failsafe'
    cmds = [r.one(V)[2] for _ in range(5)]
    assert cmds == [FS] * 4 + [curve(V[2])]
    assert r.g.reset() == ()


def test_faults_further_apart_than_the_window_do_not_latch():
    r = Run(substitute_time=0.0, latch_window=0.05)
    r.one(V)
    for _ in range(4):
        r.one(with_bad(0, math.nan))
        for _ in range(30):  # 31 ms per episode: 3 entries span 62 ms > 50 ms
            r.one(V)
    assert r.stages()[0] == 'ok' and r.g.entries[0] == 4 and r.g.latches == 0


def test_latch_count_zero_never_latches():
    r = Run(substitute_time=0.0, latch_count=0)
    for _ in range(10):
        r.one(with_bad(0, math.nan))
        r.one(V)
    assert r.stages()[0] == 'failsafe'


# ------------------------------------------------------------------------- watchdog

def test_watchdog_asks_to_be_called_at_the_timeout_and_fails_safe_there():
    r = Run()
    assert r.g.tick(0) == 5 * MS  # not armed: no command, come back in a watchdog period
    assert r.take() == []
    r.g.ride(1 * MS, [0.0] * 4, V, 7 * MS)  # received at 7 ms on the node clock
    r.take()
    assert r.g.tick(10 * MS) == 27 * MS and r.take() == []  # 7 + 20 ms
    assert r.g.tick(27 * MS - 1) == 27 * MS and r.take() == []
    assert r.g.tick(27 * MS) == 32 * MS
    cmds = r.take()
    # stamped on the sensor clock: the sample's 1 ms plus the 20 ms since it came (at 7 ms)
    assert [s for s, _ in cmds] == [21 * MS] and np.all(cmds[0][1] == FS)
    assert r.stages() == ['failsafe'] * 4 and r.g.timed_out
    assert r.g.tick(30 * MS) == 32 * MS and r.take() == []  # repeats every 5 ms
    assert r.g.tick(32 * MS) == 37 * MS and [s for s, _ in r.take()] == [26 * MS]
    assert r.g.failsafe_entries == 1
    # Samples again: recovery_samples (4) still failsafe, then control.
    held = []
    for k in range(2, 8):
        r.g.ride(k * MS, [0.0] * 4, V, 40 * MS + k * MS)
        held.append(bool(np.all(r.take()[0][1] == FS)))
    assert held == [True] * 4 + [False] * 2 and not r.g.timed_out


def test_samples_with_every_damper_invalid_do_not_feed_the_watchdog():
    r = Run()
    r.g.ride(1 * MS, [0.0] * 4, V, 1 * MS)
    for k in range(2, 30):
        r.g.ride(k * MS, [0.0] * 4, [math.nan] * 4, k * MS)
    r.take()
    r.g.tick(21 * MS)
    assert r.g.timed_out and np.all(r.take()[0][1] == FS)


def test_one_valid_damper_feeds_the_watchdog():
    r = Run()
    for k in range(1, 40):
        r.g.ride(k * MS, [0.0] * 4, with_bad(0, math.nan) if k > 1 else V, k * MS)
        r.g.tick(k * MS)
    assert not r.g.timed_out and r.stages() == ['failsafe', 'ok', 'ok', 'ok']


# ------------------------------------------------------------------- stuck sensors

def _moving(k, m=4):
    """Distinct values of sample k for m dampers (positions (m,), velocities (m,))."""
    t = k * 1e-3
    return (0.01 * np.sin(40.0 * t + np.arange(m)), 0.3 * np.cos(40.0 * t + np.arange(m)))


@pytest.mark.parametrize('fixed', [False, True])
def test_a_frozen_damper_is_stuck_after_n_samples_and_recovers_when_it_moves(fixed):
    """Truth: the definition, counted in samples; the stages as for any invalid damper."""
    n = 20
    r = Run(stuck_samples=n)
    frozen = None
    for k in range(1, 200):
        pos, vel = _moving(k)
        if 50 <= k < 120:  # rr frozen at sample 49's values: identical from sample 50 on
            frozen = (pos[3], vel[3]) if frozen is None else frozen
            pos[3], vel[3] = _moving(49)[0][3], _moving(49)[1][3]
        if fixed:
            r.g.ride_fixed(k * MS, None, None, k * MS, values=list(pos) + list(vel))
        else:
            r.g.ride(k * MS, pos, vel, k * MS, names=DAMPERS)
        st = r.stages()
        if k < 50 + n - 1:  # 19 identical samples in a row: not yet
            assert st == ['ok'] * 4, k
        elif k == 50 + n - 1:  # the 20th: rr invalid, served from its last valid values
            assert st[3] == 'substitute' and st[:3] == ['ok'] * 3
        elif 50 + n - 1 + 3 < k < 120:  # substitute_time 3 ms, then failsafe
            assert st[3] == 'failsafe', k
        elif k >= 120 + 4 + 1:  # moving again: recovery_samples 4, then served
            assert st[3] == 'ok', k
    assert r.g.faults['stuck'] == 120 - (50 + n - 1)
    cmds = r.take()
    assert cmds[100][1][3] == FS and cmds[100][1][0] != FS  # only rr gets failsafe_c
    assert cmds[-1][1][3] == pytest.approx(curve(_moving(199)[1][3]))


def test_every_damper_frozen_is_a_vehicle_at_rest_and_one_damper_is_judged_alone():
    r = Run(stuck_samples=5)
    pos, vel = [0.001] * 4, [0.0] * 4
    for k in range(1, 50):  # all four identical: parked, not a fault
        r.g.ride(k * MS, pos, vel, k * MS, names=DAMPERS)
    assert r.stages() == ['ok'] * 4 and r.g.faults['stuck'] == 0
    one = Run(dampers=('qc',), stuck_samples=5)
    for k in range(1, 12):
        one.g.ride(k * MS, [0.001], [0.05], k * MS, names=('qc',))
    # sample k repeats sample 1 for the (k - 1)-th time: stuck from k = 6
    assert one.stages() == ['failsafe'] and one.g.faults['stuck'] == 11 - 6 + 1
    off = Run(dampers=('qc',), stuck_samples=0)  # 0: the check is off
    for k in range(1, 300):
        off.g.ride(k * MS, [0.001], [0.05], k * MS, names=('qc',))
    assert off.stages() == ['ok'] and off.g.faults['stuck'] == 0


def test_a_position_only_sensor_is_judged_on_its_positions():
    r = Run(stuck_samples=10)
    for k in range(1, 60):
        pos = list(_moving(k)[0])
        if k >= 20:
            pos[1] = 0.002  # fr frozen from sample 20
        r.g.ride(k * MS, pos, None, k * MS, names=DAMPERS)
    assert r.stages()[1] == 'failsafe' and r.stages()[0] == 'ok'
    assert r.g.faults['stuck'] > 0


# ------------------------------------------------------------ replay = the node's path

def test_the_general_path_and_the_fixed_layout_give_the_same_commands():
    rng = np.random.default_rng(7)
    a, b = Run(), Run()
    for k in range(1, 400):
        v = rng.uniform(-0.6, 0.6, 4)
        if rng.random() < 0.1:
            v[rng.integers(4)] = rng.choice([math.nan, math.inf, 9.0])
        pos = rng.uniform(-0.1, 0.1, 4)
        a.g.ride_fixed(k * MS, None, None, k * MS, values=list(pos) + list(v))
        b.g.ride(k * MS, pos, v, k * MS, names=DAMPERS)
        if k % 37 == 0:
            a.g.tick(k * MS + 30 * MS)
            b.g.tick(k * MS + 30 * MS)
    sa, sb = a.take(), b.take()
    assert len(sa) == len(sb) > 399
    for (s1, c1), (s2, c2) in zip(sa, sb):
        assert s1 == s2 and np.array_equal(c1, c2)


# --------------------------------------------------------------- law and parameters

@pytest.mark.parametrize('over, words', [
    ({'curve.coefficients': [1000.0] * 7}, 'expected 8'),
    ({'curve.velocities': [-0.3, -0.2, -0.25, 0.0, 0.1, 0.2, 0.3, 0.4]}, 'increasing'),
    ({'curve.coefficients': [1000.0, math.nan] + [1000.0] * 6}, 'finite'),
    ({'curve.coefficients': [1000.0] * 7 + [2500.0]}, 'c_min, c_max'),
    ({'curve.coefficients': ['a'] * 8}, 'numbers'),
    ({'curve.coefficients': 'abc'}, 'list of numbers'),
    ({'curve.form': 'spline'}, 'curve.form'),
    ({'mode': 'magic'}, 'mode'),
    ({'dampers': []}, 'dampers'),
    ({'dampers': ['fl', 'fl']}, 'unique'),
    ({'dampers': ['a/b']}, 'invalid name'),
    ({'passive_c': 3000.0}, 'passive_c'),
    ({'c_min': 2000.0, 'c_max': 500.0}, 'c_min < c_max'),
    ({'c_max': math.inf}, 'c_min < c_max'),
])
def test_build_law_rejects_bad_parameters_with_a_reason(over, words):
    with pytest.raises(ValueError, match=words):
        cp.build_law(values(**over))


def test_build_law_takes_arrays_as_rclpy_hands_them():
    # rclpy gives DOUBLE_ARRAY parameters as array.array('d'); YAML gives int lists.
    law = cp.build_law(values(**{'curve.velocities': array.array('d', VEL),
                                 'curve.coefficients': array.array('d', COEF)}))
    np.testing.assert_array_equal(law.curve.coefficients, COEF)
    law = cp.build_law(values(**{'curve.coefficients': [int(c) for c in COEF]}))
    assert law.params.dtype == np.float64


@pytest.mark.parametrize('over, words', [
    ({'watchdog_period': 0.05}, 'watchdog_period'),
    ({'sensor_timeout': -1.0}, 'sensor_timeout'),
    ({'recovery_samples': -1}, 'recovery_samples'),
    ({'recovery_samples': 1.5}, 'recovery_samples'),
    ({'max_velocity': 0.0}, 'max_velocity'),
    ({'max_accel': math.nan}, 'max_accel'),
    ({'substitute_time': 0.02}, 'substitute_time'),
    ({'substitute_time': -0.001}, 'substitute_time'),
    ({'latch_count': True}, 'latch_count'),
    ({'latch_window': 0.0}, 'latch_window'),
    ({'stuck_samples': -1}, 'stuck_samples'),
    ({'stuck_samples': 2.5}, 'stuck_samples'),
])
def test_guard_config_rejects_bad_values_naming_them(over, words):
    with pytest.raises(ValueError, match=words):
        cp.GuardConfig.from_values(values(**over))


def test_replace_keeps_the_stages_and_refuses_other_dampers():
    r = Run(substitute_time=0.0)
    r.one(V)
    r.one(with_bad(0, math.nan))
    vals = values(mode='passive', passive_c=700.0, substitute_time=0.0)
    r.g.replace(cp.build_law(vals), cp.GuardConfig.from_values(vals))
    np.testing.assert_array_equal(r.one(V), [FS, 700.0, 700.0, 700.0])
    with pytest.raises(ValueError, match='dampers'):
        r.g.replace(cp.build_law(values(dampers=['a'])))


# ------------------------------------------------------ commands stay within the limits

_EVENT = hs.one_of(
    hs.tuples(hs.just('ok'), hs.integers(1, 30)),
    hs.tuples(hs.just('bad'), hs.integers(0, 3), hs.sampled_from(
        [math.nan, math.inf, -math.inf, 5.5, -1e300]), hs.integers(1, 12)),
    hs.tuples(hs.just('all_bad'), hs.integers(1, 8)),
    hs.tuples(hs.just('silence'), hs.integers(1, 60)),
    hs.tuples(hs.just('back'), hs.integers(1, 20)),
    hs.tuples(hs.just('reset')),
)


@settings(max_examples=300, deadline=None)
@given(events=hs.lists(_EVENT, min_size=1, max_size=25),
       mode=hs.sampled_from(['curve', 'passive', 'skyhook']),
       seed=hs.integers(0, 2 ** 32 - 1), sub=hs.sampled_from([0.0, 0.003]))
@pytest.mark.slow
def test_commands_never_leave_the_limits_in_any_stage(events, mode, seed, sub):
    rng = np.random.default_rng(seed)
    r = Run(mode=mode, substitute_time=sub, passive_c=700.0)
    t = 0  # sensor time and node clock, ns (one clock here)
    body_names = body_motion_names(DAMPERS)
    for ev in events:
        kind = ev[0]
        n = ev[-1] if kind != 'reset' else 0
        if kind == 'reset':
            r.g.reset()
            continue
        if kind == 'silence':
            for _ in range(n):
                t += MS
                r.g.tick(t)
            continue
        for _ in range(n):
            t += MS
            v = rng.uniform(-0.6, 0.6, 4)
            if kind == 'bad':
                v[ev[1]] = ev[2]
            elif kind == 'all_bad':
                v[:] = math.nan
            stamp = t - 7 * MS if kind == 'back' else t
            if mode == 'skyhook':
                r.g.body(stamp, body_names, rng.uniform(-0.5, 0.5, 8), rng.uniform(-9, 9, 8))
            r.g.ride(stamp, np.zeros(4), v, t)
            answer = [c for s, c in r.sent if s == stamp]
            if answer:  # a damper in failsafe or latched is answered with failsafe_c
                held = r.g.stage >= gd.FAILSAFE
                assert np.all(answer[-1][held] == FS)
            r.g.tick(t)
            for _, cmd in r.take():
                assert np.all(cmd >= 500.0) and np.all(cmd <= 2000.0), cmd
                if mode != 'curve':  # passive or bang-bang: nothing in between
                    assert set(cmd.tolist()) <= {500.0, 2000.0, 700.0, FS}


# ------------------------------------------------------------------ valve currents

def _map_force(mp, v, current):
    # The map's bilinear table evaluated independently: velocity within each current row,
    # then across the currents.
    col = [np.interp(v, mp.velocities, row) for row in mp.forces]
    return float(np.interp(current, mp.currents, col))


class ValveRun(Run):
    """A Run whose guard has the shipped quarter car valve; emits (stamp, out, current)."""

    def __init__(self, failsafe_current=1.1, **over):
        super().__init__(**over)
        vals = values(damper_map='dampers/quarter_car_cdc.yaml',
                      failsafe_current=failsafe_current, **over)
        self.valve = cp.build_valve(vals)
        self.g = gd.SampleGuard(cp.build_law(vals), cp.GuardConfig.from_values(vals),
                                self._emit, valve=self.valve)

    def _emit(self, stamp, out):
        self.sent.append((stamp, out.copy(), self.g.current.copy()))


def test_valve_currents_make_the_commanded_force_and_stay_in_range():
    r = ValveRun()
    mp = r.valve.map
    (stamp, c, cur), = r.send(V)
    assert np.all((cur >= mp.current_min) & (cur <= mp.current_max))
    for i, v in enumerate(V):
        # Beyond the inverse's threshold the current gives c v_d (the table is linear
        # between its currents: exact to rounding).
        if abs(v) >= mp.v_ref:
            assert _map_force(mp, v, cur[i]) == pytest.approx(c[i] * v, rel=1e-9)


def test_failsafe_stage_commands_failsafe_current_and_the_rest_stay_served():
    r = ValveRun(failsafe_current=1.2)
    r.send(V)
    sent = [r.send(with_bad(1, math.nan))[0] for _ in range(5)]
    # substitute 3 samples (served, an inverse), then failsafe: failsafe_c and 1.2 A.
    assert [s[1][1] for s in sent] == [curve(V[1])] * 3 + [FS] * 2
    assert [s[2][1] for s in sent[3:]] == [1.2, 1.2]
    assert all(s[2][1] != 1.2 for s in sent[:3])
    # The other dampers keep their inverse currents.
    served = r.valve.currents(V, curve(V), np.empty(4))
    np.testing.assert_array_equal(sent[-1][2][[0, 2, 3]], served[[0, 2, 3]])


def test_watchdog_and_bad_stamps_command_failsafe_current_on_every_damper():
    r = ValveRun(failsafe_current=0.9)
    r.g.ride(1 * MS, [0.0] * 4, V, 1 * MS)
    r.take()
    r.g.tick(21 * MS)
    (_, c, cur), = r.take()
    assert np.all(c == FS) and np.all(cur == 0.9)
    r.g.ride(1 * MS, [0.0] * 4, V, 22 * MS)  # not after the previous stamp
    (_, c, cur), = r.take()
    assert np.all(c == FS) and np.all(cur == 0.9)
    r.g.command_failsafe(30 * MS)
    assert np.all(r.take()[0][2] == 0.9)


def test_without_a_map_there_is_no_valve():
    assert cp.build_valve(values()) is None
    assert cp.build_valve(values(damper_map='')) is None


@pytest.mark.parametrize('over, words', [
    ({'failsafe_current': 1.7}, 'failsafe_current: 1.7 outside the valve range'),
    ({'failsafe_current': 0.1}, 'failsafe_current: 0.1 outside the valve range'),
    ({'damper_map': 'dampers/none.yaml'}, 'damper_map: '),
])
def test_build_valve_names_what_is_wrong(over, words):
    vals = values(**dict({'damper_map': 'dampers/quarter_car_cdc.yaml'}, **over))
    with pytest.raises(ValueError, match=words):
        cp.build_valve(vals)
