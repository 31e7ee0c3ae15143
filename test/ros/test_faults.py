"""controller_node's own part of the fault handling: decoding, errors, diagnostics, timing.

The stage machine itself (checks, substitute, failsafe, latch, watchdog logic) is tested
without ROS in test_guard.py. Here the node runs in this process with its command and
diagnostics publishers replaced by lists (its handlers are called directly, as the executor
would); one test runs the watchdog on the real node clock with an executor. The truth: a
valid damper's command is the curve's value (numpy.interp of its breakpoints), a damper in
failsafe gets ``failsafe_c`` (1250 N s/m, the mid-range of the shipped curves' [500, 2000]).
"""

import math
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.parameter import Parameter  # noqa: E402, I202 (after the skip)

from damper_control.bag.cdr import decode_joint_state, encode_joint_state  # noqa: E402
from damper_control.ros import controller_node as cn  # noqa: E402
from damper_control.ros import watchdog  # noqa: E402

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
        c = self.node._guard.law.curve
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


# ------------------------------------------------------------------- through the node

def test_a_bad_damper_is_substituted_then_failsafe_through_the_node(rig):
    rig.one(V)
    bad = [V[0], math.nan] + V[2:]
    cmds = [rig.one(bad).effort for _ in range(7)]
    # substitute_time = 5 ms of 1 ms samples: fr served from its last velocity 5 times.
    want = rig.curve(V)
    assert all(np.allclose(c, want) for c in cmds[:5])
    assert all(c[1] == FS for c in cmds[5:]) and all(np.allclose(c[[0, 2, 3]],
                                                                 want[[0, 2, 3]])
                                                     for c in cmds[5:])
    st = rig.status()
    assert st['stage.fr'] == 'failsafe' and st['failsafe'] == 'true'
    assert st['fault.nonfinite'] == '7' and st['substituted.fr'] == '5'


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


def test_an_error_in_the_sample_callback_is_answered_with_failsafe(rig, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError('a bug')
    rig.one(V)
    monkeypatch.setattr(rig.node._guard, 'ride_fixed', broken)
    cmd = rig.one(V)
    assert np.all(cmd.effort == FS) and cmd.stamp_ns == rig.k * MS
    assert rig.status()['fault.internal_error'] == '1'


def test_a_sample_the_executor_queued_before_a_deactivate_gets_no_command(rig):
    # The executor may still hold a message of the destroyed subscription (seen with the
    # real launch): the callback runs after the deactivation and must not answer it.
    rig.one(V)
    rig.node.trigger_deactivate()
    fs = rig.cmd.take()
    assert len(fs) == 1 and np.all(fs[0].effort == FS)  # the deactivation's failsafe_c
    assert rig.send(V) == []
    rig.node._on_body(encode_joint_state(rig.k * MS, 'base_link', (), [], []))
    assert rig.cmd.take() == []
    rig.node.trigger_activate()
    np.testing.assert_allclose(rig.one(V).effort, rig.curve(V), atol=1e-9)


# ---------------------------------------------------------------------------- watchdog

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


class _PollExecutor:
    """Stands in for the executor in poll_deadline: counts spin_once, runs one action."""

    def __init__(self, action=None):
        self.calls = 0
        self.action = action

    def spin_once(self, timeout_sec=None):
        assert timeout_sec == 0.0  # the poll never blocks
        self.calls += 1
        if self.action is not None:
            action, self.action = self.action, None
            action()


def _arm_near_timeout(r, ago_ns, monkeypatch):
    """Send one sample received ``ago_ns`` ago, tick: the watchdog deadline is handed over."""
    with monkeypatch.context() as m:
        m.setattr(r.node, '_rx', lambda: time.time_ns() - ago_ns)
        r.one(V)
    r.node._tick()
    g = r.node._guard
    return g.rx_last + int(round(g.config.sensor_timeout * 1e9))


def test_the_watchdog_wakes_early_then_fails_safe_at_the_timeout_not_before(ctx, monkeypatch):
    # A 200 ms timeout and a 150 ms early wake (instead of 20 and 1) keep it deterministic.
    monkeypatch.setattr(watchdog, 'EARLY_NS', 150 * MS)
    r = Rig(ctx, sensor_timeout=0.2, watchdog_period=0.05)
    try:
        r.one(V)
        r.node._tick()
        assert r.node._deadline == 0  # 200 ms away: the timer wakes 150 ms early
        due = _arm_near_timeout(r, 100 * MS, monkeypatch)
        assert r.node._deadline == due  # within 150 ms: the spin loop takes it over
        last = r.node._guard.last_stamp  # the last sample's stamp (sensor clock)
        ex = _PollExecutor()
        r.node.poll_deadline(ex)
        cmds = r.cmd.take()
    finally:
        r.close()
    assert ex.calls >= 1 and r.node._deadline == 0
    assert len(cmds) == 1 and np.all(cmds[0].effort == FS)
    # stamped on the sensor clock: never before sensor_timeout of silence after that sample
    silence = cmds[0].stamp_ns - last
    assert silence >= 200 * MS
    assert r.node._timeout_late_ns == silence - 200 * MS


def test_a_sample_in_the_last_moment_before_the_timeout_is_served(ctx, monkeypatch):
    monkeypatch.setattr(watchdog, 'EARLY_NS', 5000 * MS)
    r = Rig(ctx, sensor_timeout=10.0, watchdog_period=1.0)
    try:
        r.one(V)
        _arm_near_timeout(r, 6000 * MS, monkeypatch)
        assert r.node._deadline
        ex = _PollExecutor(action=lambda: r.node._on_ride(encode_joint_state(
            (r.k + 1) * MS, 'base_link', DAMPERS, [0.0] * 4, V)))
        r.node.poll_deadline(ex)
        cmds = r.cmd.take()
    finally:
        r.close()
    # The poll served the sample (the law's command) and ended: no failsafe, no deadline.
    assert ex.calls == 1 and r.node._deadline == 0
    assert len(cmds) == 1 and np.allclose(cmds[0].effort, r.curve(V))
    assert r.node._guard is None or r.node._guard.failsafe_entries == 0


def _levels(rig):
    """-> (the node's status, {damper: level}) of the last published DiagnosticArray."""
    msg = rig.diag.sent[-1][1]
    return msg.status[0], {st.name.rsplit(' ', 1)[1]: st.level for st in msg.status[1:]}


def test_diagnostics_show_the_node_and_each_dampers_stage(rig):
    from diagnostic_msgs.msg import DiagnosticStatus as S
    rig.node._diag_pub = rig.diag = _MsgRecorder()
    rig.node.publish_diagnostics()
    top, per = _levels(rig)
    assert top.level == S.OK and per == dict.fromkeys(DAMPERS, S.STALE)  # no sample yet
    rig.one(V)
    rig.one([math.nan] + V[1:])
    rig.node.publish_diagnostics()
    top, per = _levels(rig)
    assert top.level == S.WARN and per == {'fl': S.WARN, 'fr': S.OK, 'rl': S.OK, 'rr': S.OK}
    for _ in range(6):  # past substitute_time: failsafe
        rig.one([math.nan] + V[1:])
    rig.node.publish_diagnostics()
    top, per = _levels(rig)
    assert top.level == S.ERROR and 'fl' in top.message and per['fl'] == S.ERROR
    for _ in range(11):  # recovery_samples = 10, then control
        rig.one(V)
    rig.node.publish_diagnostics()
    top, per = _levels(rig)
    assert top.level == S.OK and per == dict.fromkeys(DAMPERS, S.OK)
    rig.one([9.0] + V[1:])  # one fault, substituted: WARN once, then OK
    rig.one(V)
    rig.node.publish_diagnostics()
    assert _levels(rig)[0].level == S.WARN
    rig.node.publish_diagnostics()
    assert _levels(rig)[0].level == S.OK
    # Not active: STALE, whatever the stages.
    rig.node.trigger_deactivate()
    rig.node.publish_diagnostics()
    top, per = _levels(rig)
    assert top.level == S.STALE and set(per.values()) == {S.STALE}


class _MsgRecorder(Recorder):
    """Keeps the DiagnosticArray objects themselves."""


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
    g = rig.node._guard
    law, config = g.law, g.config
    c0 = rig.one(V).effort
    res = rig.node.set_parameters_atomically(params)
    assert not res.successful and words in res.reason
    assert rig.node._guard is g and (g.law, g.config) == (law, config)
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


def test_an_error_in_a_transition_commands_failsafe_and_unconfigures(ctx, monkeypatch):
    from lifecycle_msgs.msg import State
    from rclpy.lifecycle import TransitionCallbackReturn
    node = cn.ControllerNode(context=ctx, parameter_overrides=[
        Parameter('dampers', value=list(DAMPERS)), Parameter('autostart', value=False)])
    try:
        assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
        node._cmd_pub = cmd = Recorder()

        def broken():
            raise RuntimeError('a bug in activate')
        monkeypatch.setattr(node, '_start_listening', broken)
        assert node.trigger_activate() == TransitionCallbackReturn.ERROR
        sent = cmd.take()
        assert len(sent) == 1 and np.all(sent[0].effort == FS)  # failsafe, never silence
        assert node._state_machine.current_state[0] == State.PRIMARY_STATE_UNCONFIGURED
        assert node.state_label == 'unconfigured' and node._guard is None
    finally:
        node.destroy_node()
