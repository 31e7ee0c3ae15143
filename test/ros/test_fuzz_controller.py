"""controller_node fuzzed: whatever arrives, it never raises and never leaves [c_min, c_max].

Hypothesis drives the node's sample handlers directly, in this process (no DDS traffic: the
command and diagnostics publishers are replaced by lists), with arbitrary JointState-like
messages: any names (known, unknown, empty, twice, missing), arrays of any length, NaN, inf,
huge and subnormal values, stamps forwards, backwards and anywhere in the Time range, cut
and random bytes, interleaved watchdog ticks. The truth for a fully valid message is the
curve itself (linear interpolation of its breakpoints, numpy.interp) for a valid damper in
the ok stage, failsafe_c for a damper in the failsafe or latched stage, and an invalid
damper is in no other stage than substitute. The longer run is bench/fuzz_controller.py.
"""

import math
import time

import numpy as np
import pytest

rclpy = pytest.importorskip('rclpy')
hypothesis = pytest.importorskip('hypothesis')

from hypothesis import HealthCheck, given, settings, strategies as hs  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402

from damper_control.core import guard as gd  # noqa: E402
from damper_control.ros import controller_node as cn  # noqa: E402
from damper_control.bag.cdr import decode_joint_state, encode_joint_state  # noqa: E402

DAMPERS = ('fl', 'fr', 'rl', 'rr')
NAME_POOL = DAMPERS + ('xx', '', 'fl/sprung', 'FL', 'a' * 40, 'ü')
STAMP_MAX = (1 << 31) * 1_000_000_000 - 1
STAMP_MIN = -(1 << 31) * 1_000_000_000


class FakePublisher:
    """Stands in for an rclpy publisher: keeps what is published."""

    def __init__(self):
        self.sent = []
        self.clock = 0  # the fuzzed sender's clock, ns

    def publish(self, data):
        self.sent.append(data)

    def get_subscription_count(self):
        return 1

    def wait_for_all_acked(self, timeout=None):
        return True


def make_node(ctx, **params):
    over = [Parameter('dampers', value=list(DAMPERS))]
    over += [Parameter(k, value=v) for k, v in params.items()]
    node = cn.ControllerNode(context=ctx, parameter_overrides=over)
    node._cmd_pub = FakePublisher()
    node._diag_pub = FakePublisher()
    return node


@pytest.fixture(scope='module')
def ctx():
    c = rclpy.Context()
    rclpy.init(context=c)
    yield c
    rclpy.shutdown(context=c)


@pytest.fixture(scope='module')
def curve_node(ctx):
    # A short hysteresis, so that the fuzz spends most samples outside the failsafe hold.
    node = make_node(ctx, recovery_samples=2)
    yield node
    node.destroy_node()


@pytest.fixture(scope='module')
def body_node(ctx):
    node = make_node(ctx, mode='skyhook', recovery_samples=2)
    yield node
    node.destroy_node()


def _curve_value(node, v):
    c = node._guard.law.curve
    return float(np.interp(v, c.velocities, c.coefficients))


def check_commands(node, sent):
    """Every command: the node's damper names, one effort each, all within the limits."""
    law = node._guard.law
    for data in sent:
        msg = decode_joint_state(data)
        assert msg.names == DAMPERS
        assert msg.effort.shape == (len(DAMPERS),)
        assert msg.position.size == 0 and msg.velocity.size == 0
        assert np.all(msg.effort >= law.c_min) and np.all(msg.effort <= law.c_max), msg.effort
    return [decode_joint_state(d) for d in sent]


# --------------------------------------------------------------------------- strategies

any_float = hs.floats(allow_nan=True, allow_infinity=True, width=64)
plausible = hs.floats(-0.6, 0.6)
# The special values a fault injects (the background is plausible, see joint_state).
value = hs.one_of(any_float, plausible, hs.sampled_from(
    [math.nan, math.inf, -math.inf, 5.0, 5.000001, -5.0, 0.5, 0.500001, 1e308, -1e-320]))


# Which arrays a message carries: n values (one per name), none, or any number.
_SIZE_KINDS = (('n', 'n', '0'),) * 6 + (
    ('n', '0', '0'), ('0', 'n', '0'), ('n', 'n', 'n'), ('0', '0', '0'), ('n', 'any', '0'),
    ('any', 'n', '0'), ('n', 'n', 'any'), ('any', 'any', 'any'))
# The sender's clock advances (95 %), a sample repeats or comes late (4 %), or one message
# carries a glitched stamp anywhere in the Time range (1 %; the clock goes on after it).
_STAMPS = hs.tuples(hs.integers(0, 99), hs.integers(1, 3_000_000),
                    hs.integers(STAMP_MIN, STAMP_MAX))


def _name_sets(valid):
    v = list(valid)
    return [v, v, v, v[::-1], v[1:] + v[:1], v[:-1], v + [v[0]], v + ['xx'], ['xx'] + v[1:],
            [], v[:1], [v[0]] * len(v)]


@hs.composite
def joint_state(draw, names_pool=NAME_POOL, valid_names=DAMPERS, kinds=_SIZE_KINDS):
    """-> (stamp spec, names, position, velocity, effort) of one message.

    Structure and the special values come from hypothesis; the plausible background values
    from a numpy generator seeded by it (few draws per example: 10 000 examples in CI).
    """
    names = draw(hs.one_of(hs.sampled_from(_name_sets(valid_names)),
                           hs.lists(hs.sampled_from(names_pool), max_size=7)))
    n = len(names)
    sizes = [n if k == 'n' else 0 if k == '0' else draw(hs.integers(0, 9))
             for k in draw(hs.sampled_from(kinds))]
    rng = np.random.default_rng(draw(hs.integers(0, (1 << 32) - 1)))
    vals = rng.uniform(-0.6, 0.6, sum(sizes))
    for idx, x in draw(hs.lists(hs.tuples(hs.integers(0, 26), value), max_size=3)):
        if vals.size:
            vals[idx % vals.size] = x
    parts = np.split(vals, np.cumsum(sizes)[:2])
    return (draw(_STAMPS), names, *(p.tolist() for p in parts))


def _stamp(node, spec):
    """Return the next message's stamp from the sender's clock (kept on the publisher)."""
    kind, delta, glitch = spec
    clock = node._cmd_pub.clock
    if kind == 0:
        return glitch
    if kind < 5:
        return max(clock - delta, 0)
    node._cmd_pub.clock = clock = min(clock + delta, STAMP_MAX)
    return clock


def _encode(node, spec, names, pos, vel, eff):
    return encode_joint_state(_stamp(node, spec), 'base_link', names, pos, vel, eff)


def _mangle(data, how, extra):
    if how == 'cut':
        return data[:extra % (len(data) + 1)]
    if how == 'flip':
        b = bytearray(data)
        if b:
            b[extra % len(b)] ^= 0xFF
        return bytes(b)
    return data


@hs.composite
def operation(draw):
    """Draw one input event.

    A ride_height message (5 % of them cut or with a byte flipped), random bytes (3 %) or
    1..6 watchdog ticks (3 %).
    """
    kind = draw(hs.integers(0, 99))
    if kind < 3:
        return ('raw', draw(hs.binary(max_size=200)))
    if kind < 6:
        return ('tick', draw(hs.integers(1, 6)))
    how = draw(hs.sampled_from(['none'] * 18 + ['cut', 'flip']))
    return ('ride', draw(joint_state()), how, draw(hs.integers(0, 1 << 16)) if how != 'none'
            else 0)


def _is_valid_fast(names, vel, pos, node):
    """Whether a message is fully valid by the documented rules (the oracle's view)."""
    cfg = node._guard.config
    if sorted(names) != sorted(DAMPERS) or len(set(names)) != len(names):
        return False
    if len(vel) != len(names) or len(pos) not in (0, len(names)):
        return False
    return (all(-cfg.max_velocity <= v <= cfg.max_velocity for v in vel)
            and all(-cfg.max_deflection <= p <= cfg.max_deflection for p in pos))


def run_operation(node, op):
    """Apply one operation to the node; return the commands it published (checked)."""
    pub = node._cmd_pub
    pub.sent.clear()
    kind = op[0]
    if kind == 'ride':
        (spec, names, pos, vel, eff), how, extra = op[1], op[2], op[3]
        stamp = _stamp(node, spec)
        before = node._guard.last_stamp
        data = _mangle(encode_joint_state(stamp, 'base_link', names, pos, vel, eff), how,
                       extra)
        node._on_ride(data)
        cmds = check_commands(node, pub.sent)
        if how == 'none' and stamp > before:
            assert len(cmds) == 1 and cmds[0].stamp_ns == stamp
            if len(eff) in (0, len(names)):
                _check_served(node, names, pos, vel, cmds[0].effort)
        elif how == 'none':
            # A stamp not after the previous one: every damper failsafe (or a new clock).
            assert len(cmds) == 1 and cmds[0].stamp_ns == stamp
            if node._guard.last_stamp == before:
                assert np.all(cmds[0].effort == node._guard.config.failsafe_c)
    elif kind == 'raw':
        node._on_ride(op[1])
        check_commands(node, pub.sent)
    else:
        for _ in range(op[1]):
            node._tick()
        check_commands(node, pub.sent)


def _check_served(node, names, pos, vel, effort):
    """Per damper: failsafe_c in failsafe/latched; a valid one in stage ok: the curve."""
    g = node._guard
    fs = g.config.failsafe_c
    vl, pl = g.config.max_velocity, g.config.max_deflection
    if len(set(names)) != len(names) or len(vel) != len(names) or \
            len(pos) not in (0, len(names)):
        return  # whole-message faults and duplicates: covered by the limits check
    index = {n: i for i, n in enumerate(names)}
    for k, d in enumerate(DAMPERS):
        stage = g.stage[k]
        if stage >= gd.FAILSAFE:
            assert effort[k] == fs, (d, effort)
            continue
        valid = d in index and -vl <= vel[index[d]] <= vl and (
            not pos or -pl <= pos[index[d]] <= pl)
        if not valid:
            assert stage == gd.SUBSTITUTE, (d, stage)  # served from its last valid value
        else:
            assert stage == gd.OK
            v = vel[index[d]]
            assert effort[k] == pytest.approx(_curve_value(node, v), abs=1e-9), (d, v)


FUZZ = settings(max_examples=10000, deadline=None, database=None, derandomize=False,
                suppress_health_check=list(HealthCheck))


@FUZZ
@given(op=operation())
def test_fuzzed_ride_height_never_raises_and_stays_within_limits(curve_node, op):
    run_operation(curve_node, op)


BODY_NAMES = tuple(f'{d}/{p}' for d in DAMPERS for p in ('sprung', 'unsprung'))
_BODY_KINDS = (('0', 'n', 'n'),) * 6 + (('0', 'n', '0'), ('n', 'n', 'n'), ('0', 'any', 'n'),
                                        ('0', '0', '0'))


@hs.composite
def body_and_ride(draw):
    """Draw a body_motion and a ride_height message of one sample, and which goes first."""
    body = draw(joint_state(names_pool=('fl/sprung', 'fl/unsprung', 'fr/sprung', 'rr/unsprung',
                                        'xx', 'fl'), valid_names=BODY_NAMES, kinds=_BODY_KINDS))
    return ('pair', body, draw(joint_state()), draw(hs.booleans()))


def _skyhook_want(node, ride, body):
    """Per damper: the skyhook command of a fully valid pair, failsafe_c for a bad damper.

    None when either message is not of the plain kind the oracle judges (the limits and the
    bang-bang set are checked for every message anyway).
    """
    g = node._guard
    fs, vl, pl, al = (g.config.failsafe_c, g.config.max_velocity, g.config.max_deflection,
                      g.config.max_accel)
    _, names, pos, vel, eff = ride
    _, bnames, _, bvel, beff = body
    if (len(set(names)) != len(names) or len(vel) != len(names) or len(pos) not in
            (0, len(names)) or len(eff) not in (0, len(names))):
        return None
    if (len(set(bnames)) != len(bnames) or len(bvel) != len(bnames) or
            len(beff) != len(bnames) or not bnames):
        return None
    ri = {n: i for i, n in enumerate(names)}
    bi = {n: i for i, n in enumerate(bnames)}
    want = []
    for d in DAMPERS:
        s_, u_ = f'{d}/sprung', f'{d}/unsprung'
        if d not in ri or s_ not in bi or u_ not in bi:
            want.append(fs)
            continue
        v = vel[ri[d]]
        p = pos[ri[d]] if pos else 0.0
        zs, zu, za = bvel[bi[s_]], bvel[bi[u_]], beff[bi[s_]]
        if not (-vl <= v <= vl and -pl <= p <= pl and -vl <= zs <= vl and -vl <= zu <= vl
                and -al <= za <= al):
            want.append(None)  # invalid: substitute or failsafe, by its stage
        else:  # paper eq. 10
            want.append(g.law.c_max if v * zs > 0.0 else g.law.c_min)
    return want


# Random again: its failures (3 seeds of 40) were a guard bug, a held sample answered with
# the next body message's data (test_guard's held-sample test), not the oracle.
@settings(max_examples=600, deadline=None, database=None, derandomize=False,
          suppress_health_check=list(HealthCheck))
@given(ops=hs.lists(hs.one_of(body_and_ride(), body_and_ride(), operation()), min_size=1,
                    max_size=4))
def test_fuzzed_body_motion_and_ride_height_in_a_body_mode(body_node, ops):
    node = body_node
    law = node._guard.law
    for op in ops:
        node._cmd_pub.sent.clear()
        if op[0] == 'ride':
            node._on_ride(_mangle(_encode(node, *op[1]), op[2], op[3]))
            cmds = check_commands(node, node._cmd_pub.sent)
        elif op[0] == 'raw':
            node._on_ride(op[1])
            cmds = check_commands(node, node._cmd_pub.sent)
        elif op[0] == 'tick':
            for _ in range(op[1]):
                node._tick()
            cmds = check_commands(node, node._cmd_pub.sent)
        else:
            _, body, ride, body_first = op
            stamp = _stamp(node, ride[0])
            before = node._guard.last_stamp
            b = encode_joint_state(stamp, 'base_link', *body[1:])
            r = encode_joint_state(stamp, 'base_link', *ride[1:])
            for data, handler in ((b, node._on_body), (r, node._on_ride))[::1 if body_first
                                                                          else -1]:
                handler(data)
            cmds = check_commands(node, node._cmd_pub.sent)
            want = _skyhook_want(node, ride, body)
            answers = [c for c in cmds if c.stamp_ns == stamp]
            if stamp > before and want is not None:
                assert len(answers) == 1, (cmds, stamp)
                g = node._guard
                for k, w in enumerate(want):
                    if g.stage[k] >= gd.FAILSAFE:
                        assert answers[-1].effort[k] == g.config.failsafe_c
                    elif g.stage[k] == gd.OK:
                        assert w is not None and answers[-1].effort[k] == w
        for msg in cmds:
            # Bang-bang laws: c_min, c_max or failsafe_c, nothing in between.
            assert set(msg.effort.tolist()) <= {law.c_min, law.c_max,
                                                node._guard.config.failsafe_c}


@settings(max_examples=400, deadline=None, database=None,
          suppress_health_check=list(HealthCheck))
@given(changes=hs.lists(hs.tuples(
    hs.sampled_from(['curve.coefficients', 'curve.velocities', 'failsafe_c', 'passive_c',
                     'max_velocity', 'recovery_samples', 'sensor_timeout', 'watchdog_period',
                     'substitute_time', 'latch_count', 'latch_window', 'mode', 'c_min',
                     'c_max']),
    hs.one_of(any_float, hs.integers(-5, 5), hs.lists(any_float, max_size=9),
              hs.lists(hs.floats(-1.0, 3000.0), min_size=8, max_size=8),
              hs.sampled_from(['curve', 'passive', 'skyhook', 'turbo']))),
    min_size=1, max_size=3), v=hs.lists(plausible, min_size=4, max_size=4))
def test_fuzzed_parameter_changes_keep_the_limits_and_are_all_or_nothing(curve_node, changes,
                                                                         v):
    node = curve_node
    g = node._guard
    before = (g.law, g.config)
    names = sorted({k for k, _ in changes})
    orig = {p.name: p.value for p in node.get_parameters(names)}
    try:
        res = node.set_parameters_atomically([Parameter(k, value=x) for k, x in changes])
    except rclpy.exceptions.InvalidParameterTypeException:
        res = None  # rclpy refuses a value of another type before asking the node
    if res is None or not res.successful:
        assert res is None or res.reason
        assert node._guard is g and (g.law, g.config) == before  # running law untouched
        assert {p.name: p.value for p in node.get_parameters(names)} == orig
    law = node._guard.law
    assert (law.c_min, law.c_max) == (before[0].c_min, before[0].c_max)
    node._cmd_pub.sent.clear()
    stamp = _stamp(node, (50, 1_000_000, 0))
    node._on_ride(encode_joint_state(stamp, 'base_link', DAMPERS, [0.0] * 4, v))
    check_commands(node, node._cmd_pub.sent)
    if res is not None and res.successful:  # back to the defaults for the next example
        assert node.set_parameters_atomically(
            [Parameter(k, value=x) for k, x in orig.items()]).successful


# ------------------------------------ issue 25: random lifecycle requests, real services

# The managed-node state machine (design.ros2.org "Managed nodes"): the truth the node's
# answers are checked against. state -> {label: (transition id, goal state)}.
LIFECYCLE = {
    'unconfigured': {'configure': (1, 'inactive'), 'shutdown': (5, 'finalized')},
    'inactive': {'cleanup': (2, 'unconfigured'), 'activate': (3, 'active'),
                 'shutdown': (6, 'finalized')},
    'active': {'deactivate': (4, 'inactive'), 'shutdown': (7, 'finalized')},
    'finalized': {},
}
LABELS = ('configure', 'cleanup', 'activate', 'deactivate', 'shutdown', 'Configure',
          'on_configure_success', 'unconfigured_shutdown', 'x', ' ')


def expected(state, tid, label):
    """Return the goal state of a request from ``state``, or None (to be refused)."""
    for name, (i, goal) in LIFECYCLE[state].items():
        if (label and label == name) or (not label and tid == i):
            return goal
    return None


def draw_request(rng):
    """Draw ``(id, label)``: ids 0..255 (mostly 0..12, the defined ones), labels or none."""
    tid = int(rng.integers(0, 13) if rng.random() < 0.8 else rng.integers(0, 256))
    label = str(rng.choice(LABELS)) if rng.random() < 0.3 else ''
    return tid, label


def lifecycle_sequence(rig, rng, steps):
    """Send ``steps`` random requests, then a shutdown; check the node after each.

    Returns the counts ``{'requests', 'refused', 'transitions', 'samples'}``. After every
    request: the answer is success iff :data:`LIFECYCLE` allows it, ``get_state`` is the
    model's state, and one sample is sent: answered (with the curve's value) iff active.
    A valid shutdown ends the sequence early only at the last step.
    """
    state = rig.state()
    counts = {'requests': 0, 'refused': 0, 'transitions': 0, 'samples': 0}
    sample_stamps_active = set()
    v = 0.2
    from damper_control.core import curves
    c = curves.load_curve(cn.default_curve_file())[0]  # the node's curve: no change made
    want_cmd = float(np.interp(v, c.velocities, c.coefficients))
    failsafe_c = rig.node.get_parameter('failsafe_c').value
    assert want_cmd != failsafe_c  # else a command could not tell an answer from a leave
    for k in range(steps + 3):
        if k >= steps:  # the end: a shutdown, then requests to the finalized node
            tid, label = (0, 'shutdown') if k == steps else draw_request(rng)
        else:
            tid, label = draw_request(rng)
            while expected(state, tid, label) == 'finalized':
                tid, label = draw_request(rng)
        goal = expected(state, tid, label)
        ok = rig.transition(tid, label)
        counts['requests'] += 1
        assert ok is (goal is not None), (state, tid, label, ok)
        if goal is None:
            counts['refused'] += 1
        else:
            counts['transitions'] += 1
            state = goal
        assert rig.state() == state
        assert rig.node.state_label == state
        assert rig.node.status()['lifecycle_refused'] == str(counts['refused'])
        # Commands only while active: a sample is answered iff the node is active.
        n = len(rig.cmds)
        stamp = rig.publish([v])
        counts['samples'] += 1
        if state == 'active':
            sent, end, again = {stamp}, time.monotonic() + 10.0, time.monotonic() + 0.5
            while not any(c['stamp_ns'] in sent for c in rig.cmds[n:]):
                assert time.monotonic() < end, 'an active node did not answer'
                rig.ex.spin_once(timeout_sec=0.02)
                if time.monotonic() > again:  # a new reader may have missed the first one
                    sent.add(rig.publish([v]))
                    counts['samples'] += 1
                    again += 0.5
            sample_stamps_active |= sent
        else:
            for _ in range(3):
                rig.ex.spin_once(timeout_sec=0.01)
    for c in rig.cmds:  # every command: an active answer, or one failsafe_c at a leave
        if c['stamp_ns'] in sample_stamps_active:
            assert c['effort'][0] == pytest.approx(want_cmd, abs=1e-9)
        else:
            assert c['effort'][0] == failsafe_c
    assert state == 'finalized'
    return counts


def test_random_lifecycle_requests_never_kill_the_node_and_commands_only_while_active():
    import test_controller_node as tcn
    seeds = (0, 1, 2, 3)
    totals = {}
    for seed in seeds:
        rig = tcn._Rig([Parameter('autostart', value=seed % 2 == 0)])
        try:
            got = lifecycle_sequence(rig, np.random.default_rng(seed), steps=30)
        finally:
            rig.close()
        for key, n in got.items():
            totals[key] = totals.get(key, 0) + n
    assert totals['refused'] > 30 and totals['transitions'] > 10, totals  # both kinds drawn


def test_the_long_fuzz_runs(tmp_path):
    """``make fuzz`` (bench/fuzz_controller.py) runs this module's tests: a short run of it."""
    import os
    from pathlib import Path
    import subprocess
    import sys
    root = Path(__file__).resolve().parents[2]
    env = dict(os.environ, HYPOTHESIS_STORAGE_DIRECTORY=str(tmp_path))
    res = subprocess.run([sys.executable, str(root / 'bench' / 'fuzz_controller.py'),
                          '--examples', '5', '--body', '5', '--params', '5', '--seed', '1'],
                         capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert res.returncode == 0, res.stderr[-2000:]
    assert res.stdout.count(': passed') == 3, res.stdout
    # the counts read as text, not as a Python dict
    counts = [ln for ln in res.stdout.splitlines() if 'faults by cause' in ln]
    assert len(counts) == 2 and not any('{' in ln for ln in counts), res.stdout
