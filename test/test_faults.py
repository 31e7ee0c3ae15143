"""controller_node on bad input: per-damper failsafe, whole-message faults, watchdog, limits.

The node runs in this process with its command and diagnostics publishers replaced by lists
(its handlers are called directly, as the executor would); one test runs the watchdog on
the real node clock with an executor. The truth: a valid damper's command is the curve's
value (numpy.interp of its breakpoints), a faulty one's is ``failsafe_c`` (1250 N s/m, the
mid-range of the shipped curves' [500, 2000]).
"""

import math
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.parameter import Parameter  # noqa: E402

from damper_control.ros import controller_node as cn  # noqa: E402
from damper_control.bag.cdr import decode_joint_state, encode_joint_state  # noqa: E402

DAMPERS = ('fl', 'fr', 'rl', 'rr')
FS = 1250.0
MS = 1_000_000


class Recorder:
    """Stands in for an rclpy publisher: keeps (perf_counter, data) of what is published."""

    def __init__(self):
        self.sent = []

    def publish(self, data):
        self.sent.append((time.perf_counter(), data))

    def get_subscription_count(self):
        return 1

    def wait_for_all_acked(self, timeout=None):
        return True

    def take(self):
        out = [decode_joint_state(d) for _, d in self.sent]
        self.sent.clear()
        return out


@pytest.fixture(scope='module')
def ctx():
    c = rclpy.Context()
    rclpy.init(context=c)
    yield c
    rclpy.shutdown(context=c)


class Rig:
    """A node with list publishers and a sender clock (1 kHz stamps)."""

    def __init__(self, ctx, dampers=DAMPERS, **params):
        over = [Parameter('dampers', value=list(dampers))]
        over += [Parameter(k, value=v) for k, v in params.items()]
        self.node = cn.ControllerNode(context=ctx, parameter_overrides=over)
        self.node._cmd_pub = self.cmd = Recorder()
        self.node._diag_pub = self.diag = Recorder()
        self.dampers = tuple(dampers)
        self.k = 0

    def curve(self, v):
        c = self.node._state.law.curve
        return np.interp(v, c.velocities, c.coefficients)

    def send(self, velocity=None, position=None, names=None, stamp=None, effort=()):
        """Send one ride_height message; returns the commands it caused (decoded)."""
        if stamp is None:
            self.k += 1
            stamp = self.k * MS
        names = self.dampers if names is None else names
        vel = [] if velocity is None else list(velocity)
        pos = [0.0] * len(names) if position is None and velocity is not None else (
            [] if position is None else list(position))
        self.node._on_ride(encode_joint_state(stamp, 'base_link', names, pos, vel, effort))
        return self.cmd.take()

    def one(self, *args, **kwargs):
        cmds = self.send(*args, **kwargs)
        assert len(cmds) == 1, cmds
        assert cmds[0].names == self.dampers
        return cmds[0]

    def status(self):
        return self.node.status()

    def close(self):
        self.node.destroy_node()


@pytest.fixture
def rig(ctx):
    r = Rig(ctx)
    yield r
    r.close()


V = [-0.3, -0.05, 0.1, 0.35]


# ------------------------------------------------------------------ per-damper faults

@pytest.mark.parametrize('field, value, cause', [
    ('velocity', math.nan, 'nonfinite'),
    ('velocity', math.inf, 'nonfinite'),
    ('velocity', -math.inf, 'nonfinite'),
    ('velocity', 5.01, 'out_of_range'),     # beyond max_velocity = 5 m/s
    ('velocity', -7.0, 'out_of_range'),
    ('position', math.nan, 'nonfinite'),
    ('position', 0.51, 'out_of_range'),     # beyond max_deflection = 0.5 m
])
def test_a_bad_damper_gets_failsafe_and_the_others_are_served(rig, field, value, cause):
    vel, pos = list(V), [0.0] * 4
    (vel if field == 'velocity' else pos)[1] = value  # fr
    cmd = rig.one(vel, pos)
    want = rig.curve(V)
    want[1] = FS
    np.testing.assert_allclose(cmd.effort, want, atol=1e-9)
    st = rig.status()
    assert st[f'fault.{cause}'] == '1'
    assert st['failsafe_samples.fr'] == '1' and 'failsafe_samples.fl' not in st
    assert st['failsafe'] == 'true' and 'fr' in st['failsafe_reason']
    assert st['samples_rejected'] == '1'
    # The next clean sample: every damper controlled again.
    np.testing.assert_allclose(rig.one(V).effort, rig.curve(V), atol=1e-9)
    assert rig.status()['failsafe'] == 'false'


def test_velocities_at_the_plausible_limit_are_still_served(rig):
    cmd = rig.one([5.0, -5.0, 0.0, 0.2], [0.5, -0.5, 0.0, 0.0])
    np.testing.assert_allclose(cmd.effort, rig.curve([5.0, -5.0, 0.0, 0.2]), atol=1e-9)


def test_max_velocity_is_a_parameter(ctx):
    r = Rig(ctx, max_velocity=0.25)
    try:
        cmd = r.one(V)
        np.testing.assert_allclose(cmd.effort, [FS, r.curve(-0.05), r.curve(0.1), FS])
    finally:
        r.close()


def test_names_are_matched_missing_and_duplicate_ones_get_failsafe(rig):
    # Another order on the wire: answered by name.
    order = ('rr', 'fl', 'rl', 'fr')
    vel = [V[DAMPERS.index(n)] for n in order]
    np.testing.assert_allclose(rig.one(vel, names=order).effort, rig.curve(V), atol=1e-9)
    # rr missing: rr failsafe, the three others served.
    cmd = rig.one(V[:3], names=DAMPERS[:3])
    np.testing.assert_allclose(cmd.effort, list(rig.curve(V[:3])) + [FS], atol=1e-9)
    # fl twice: which one is fl? failsafe for fl only.
    cmd = rig.one([0.2] + V, names=('fl',) + DAMPERS)
    np.testing.assert_allclose(cmd.effort, [FS] + list(rig.curve(V[1:])), atol=1e-9)
    # An unknown extra name: counted, ignored, everything served.
    cmd = rig.one(V + [9.0], names=DAMPERS + ('spare',))
    np.testing.assert_allclose(cmd.effort, rig.curve(V), atol=1e-9)
    st = rig.status()
    assert (st['fault.missing_name'], st['fault.duplicate_name'],
            st['fault.unknown_name']) == ('1', '1', '1')
    assert st['failsafe_samples.rr'] == '1' and st['failsafe_samples.fl'] == '1'


@pytest.mark.parametrize('names, pos, vel, eff, cause', [
    (DAMPERS, [0.0] * 4, [0.1] * 3, [], 'wrong_length'),
    (DAMPERS, [0.0] * 5, [0.1] * 4, [], 'wrong_length'),
    (DAMPERS, [0.0] * 4, [0.1] * 4, [1.0] * 2, 'wrong_length'),
    (DAMPERS, [], [], [], 'no_data'),
    ((), [], [], [], 'no_data'),
    (('a', 'b', 'c', 'd'), [0.0] * 4, [0.1] * 4, [], 'missing_name'),
])
def test_a_malformed_message_puts_every_damper_in_failsafe(rig, names, pos, vel, eff, cause):
    rig.one(V)
    cmd = rig.one(vel, pos, names=names, effort=eff, stamp=7 * MS)
    assert cmd.stamp_ns == 7 * MS  # still the answer of that sample
    assert np.all(cmd.effort == FS)
    assert int(rig.status()[f'fault.{cause}']) >= 1


def test_undecodable_bytes_are_counted_and_answered_with_failsafe(rig):
    good = encode_joint_state(5 * MS, 'base_link', DAMPERS, [0.0] * 4, V)
    for data in (good[:len(good) // 2], good[:13], b'\x00\x01\x00\x00' + b'\xff' * 40):
        rig.node._on_ride(data)
    cmds = rig.cmd.take()
    assert all(np.all(c.effort == FS) for c in cmds) and len(cmds) >= 2
    rig.node._on_ride(b'')
    rig.node._on_ride(b'\x00\x01')
    assert rig.cmd.take() == []  # nothing to answer: no stamp
    assert rig.status()['fault.undecodable'] == '5'
    np.testing.assert_allclose(rig.one(V).effort, rig.curve(V), atol=1e-9)


def test_stamps_going_backwards_or_repeating_get_failsafe(rig):
    rig.one(V, stamp=20 * MS)
    cmd = rig.one(V, stamp=15 * MS)
    assert cmd.stamp_ns == 15 * MS and np.all(cmd.effort == FS)
    assert np.all(rig.one(V, stamp=20 * MS).effort == FS)  # a repeat
    np.testing.assert_allclose(rig.one(V, stamp=21 * MS).effort, rig.curve(V), atol=1e-9)
    assert rig.status()['fault.stamp_not_increasing'] == '2'


def test_a_restarted_sensor_clock_is_adopted_after_the_hysteresis(ctx):
    r = Rig(ctx, recovery_samples=3)
    try:
        for k in range(1, 6):
            r.one(V, stamp=1000 * MS + k * MS)
        answers = [r.one(V, stamp=k * MS) for k in range(1, 12)]
        served = [not np.all(c.effort == FS) for c in answers]
        first = served.index(True)
        # 3 stamps behind are rejected, the 4th (> recovery_samples in a row, increasing)
        # adopts the new clock and is the first of 3 valid samples still in failsafe.
        assert first == 3 + 3 and all(served[first:])
        np.testing.assert_allclose(answers[first].effort, r.curve(V), atol=1e-9)
        assert [c.stamp_ns for c in answers] == [k * MS for k in range(1, 12)]
    finally:
        r.close()


def test_position_only_sensor_with_one_bad_damper(rig):
    # Deflection ramps at 0.2, 0.1, -0.1, -0.3 m/s: estimated v_d converges to the slopes.
    slopes = np.array([0.2, 0.1, -0.1, -0.3])
    for k in range(1, 80):
        pos = slopes * k * 1e-3
        if k == 60:
            pos[2] = math.nan
        cmd = rig.one(position=pos.tolist())
        if k == 60:
            assert cmd.effort[2] == FS
            np.testing.assert_allclose(np.delete(cmd.effort, 2),
                                       np.delete(rig.curve(slopes), 2), atol=1e-3)
    np.testing.assert_allclose(cmd.effort, rig.curve(slopes), atol=1e-3)


def test_a_bad_body_motion_value_puts_only_that_damper_in_failsafe(ctx):
    from damper_control.ros import msgs as ros_msgs
    r = Rig(ctx, mode='skyhook')
    try:
        names = ros_msgs.body_motion_names(DAMPERS)
        zs = [0.1, math.nan, -0.1, 0.1]  # fr's sprung velocity broken
        vel = [x for z in zs for x in (z, 0.0)]
        eff = [0.0] * 8
        stamp = 3 * MS
        r.node._on_body(encode_joint_state(stamp, 'base_link', names, [], vel, eff))
        cmd = r.one([0.2] * 4, stamp=stamp)
        # Skyhook (paper eq. 10): c_max when v_d zs_dot > 0, else c_min.
        np.testing.assert_array_equal(cmd.effort, [2000.0, FS, 500.0, 2000.0])
        assert r.status()['fault.body.nonfinite'] == '1'
    finally:
        r.close()


# ---------------------------------------------------------------------------- watchdog

def test_watchdog_commands_failsafe_while_no_valid_sample_then_hysteresis(ctx):
    r = Rig(ctx, sensor_timeout=0.02, watchdog_period=0.005, recovery_samples=10)
    node = r.node
    try:
        assert node._quiet_limit == 4
        node._check_sensor()  # no sample yet: the watchdog is not armed
        assert r.cmd.take() == []
        r.one(V)
        node._check_sensor()  # saw the sample
        for _ in range(3):
            node._check_sensor()
        assert r.cmd.take() == []  # 15 ms quiet: not yet
        node._check_sensor()  # 20 ms: failsafe, and ERROR on /diagnostics at once
        cmds = r.cmd.take()
        assert len(cmds) == 1 and np.all(cmds[0].effort == FS)
        diag = r.diag.sent[-1][1]
        status = node.publish_diagnostics()
        assert status.level == status.ERROR and 'sensor timeout' in status.message
        assert diag  # published when the failsafe began
        for _ in range(5):
            node._check_sensor()
        assert len(r.cmd.take()) == 5  # again at every watchdog period
        assert r.status()['failsafe_entries'] == '1'
        # Recovery: the first 10 valid samples still failsafe (an invalid one restarts it).
        answers = [r.one(V) for _ in range(6)]
        answers.append(r.one([math.nan] * 4))
        answers += [r.one(V) for _ in range(11)]
        held = [bool(np.all(c.effort == FS)) for c in answers]
        assert held == [True] * 17 + [False]
        assert node.publish_diagnostics().level != status.ERROR
        np.testing.assert_allclose(answers[-1].effort, r.curve(V), atol=1e-9)
    finally:
        r.close()


def test_samples_whose_dampers_are_all_bad_do_not_feed_the_watchdog(ctx):
    r = Rig(ctx, sensor_timeout=0.01, watchdog_period=0.005)
    try:
        r.one(V)
        r.node._check_sensor()
        for _ in range(2):
            r.one([math.nan] * 4)  # answered with failsafe, but not a valid sample
            r.node._check_sensor()
        assert r.node._hold and r.status()['failsafe_reason'].startswith('sensor timeout')
    finally:
        r.close()


def test_watchdog_timing_on_the_node_clock(ctx):
    """1 kHz samples, 100 ms of silence, samples again: failsafe within timeout + period."""
    r = Rig(ctx, sensor_timeout=0.02, watchdog_period=0.005, recovery_samples=10)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    ex.add_node(r.node)
    try:
        def stream(seconds):
            end = time.perf_counter() + seconds
            t_next = time.perf_counter()
            while t_next < end:
                while time.perf_counter() < t_next:
                    ex.spin_once(timeout_sec=max(0.0, t_next - time.perf_counter()))
                r.k += 1
                r.node._on_ride(encode_joint_state(r.k * MS, 'base_link', DAMPERS,
                                                   [0.0] * 4, V))
                t_last = time.perf_counter()
                t_next += 0.001
            return t_last
        t_last = stream(0.1)
        r.cmd.sent.clear()
        end = t_last + 0.1
        while time.perf_counter() < end:
            ex.spin_once(timeout_sec=end - time.perf_counter())
        gap = [(t, decode_joint_state(d)) for t, d in r.cmd.sent]
        r.cmd.sent.clear()
        stream(0.03)
        after = r.cmd.take()
    finally:
        ex.shutdown()
        r.close()
    assert gap and all(np.all(c.effort == FS) for _, c in gap)
    first = gap[0][0] - t_last
    # Never before the timeout. The upper bounds depend on the machine's load (wall clock),
    # so they are generous here; bench/bench_soak.py measures the real figures.
    assert 0.02 <= first <= 0.5, first
    # Then every 5 ms: at most (100 - 20) / 5 = 16 more in the silence, and it keeps going.
    assert 2 <= len(gap) <= 18
    held = [bool(np.all(c.effort == FS)) for c in after]
    assert held[:10] == [True] * 10 and not any(held[10:]) and len(held) > 10


def test_diagnostics_go_error_warn_ok(rig):
    from diagnostic_msgs.msg import DiagnosticStatus as S
    assert rig.node.publish_diagnostics().level == S.OK
    rig.one([math.nan] + V[1:])
    s = rig.node.publish_diagnostics()
    assert s.level == s.ERROR and 'fl' in s.message and 'nan' in s.message
    rig.one(V)
    rig.one([8.0] + V[1:])
    rig.one(V)
    s = rig.node.publish_diagnostics()
    assert s.level == s.WARN and '1 input faults' in s.message
    assert {kv.key: kv.value for kv in s.values}['fault.out_of_range'] == '1'
    rig.one(V)
    assert rig.node.publish_diagnostics().level == S.OK


# ------------------------------------------------------------- parameters and limits

@pytest.mark.parametrize('params, words', [
    ([Parameter('watchdog_period', value=0.05)], 'watchdog_period'),
    ([Parameter('sensor_timeout', value=0.002)], 'watchdog_period'),
    ([Parameter('recovery_samples', value=-1)], 'range'),
    ([Parameter('max_velocity', value=0.0)], 'range'),
    ([Parameter('c_min', value=0.0)], 'read-only'),
    ([Parameter('curve.coefficients', value=[600.0] * 8),
      Parameter('watchdog_period', value=1.0)], 'watchdog_period'),
])
def test_invalid_fault_parameters_are_rejected_whole(rig, params, words):
    before = rig.node._state
    c0 = rig.one(V).effort
    res = rig.node.set_parameters_atomically(params)
    assert not res.successful and words in res.reason
    assert rig.node._state is before
    np.testing.assert_array_equal(rig.one(V).effort, c0)


def test_a_valid_limit_change_applies_at_the_next_sample(rig):
    assert rig.node.set_parameters([Parameter('max_velocity', value=0.2)])[0].successful
    cmd = rig.one(V)
    np.testing.assert_allclose(cmd.effort, [FS, rig.curve(-0.05), rig.curve(0.1), FS])


@pytest.mark.parametrize('over', [{'c_max': math.inf}, {'c_min': math.nan},
                                  {'c_min': 2000.0, 'c_max': 500.0}])
def test_hard_limits_must_be_sane_at_start(ctx, over):
    with pytest.raises(ValueError, match='c_min, c_max'):
        Rig(ctx, **over)
