"""damper_control.ros.bringup: lifecycle nodes brought up in order, lost answers survived.

Real lifecycle services (rclpy's LifecycleNode) in this process; a lost answer or a lost
request is made by dropping it on the caller's side, as the middleware drops the answer to
a caller it has not yet discovered (the car launch's lockstep failure).
"""

import threading

import pytest

rclpy = pytest.importorskip('rclpy')

from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn  # noqa: E402,I202

from damper_control.ros.bringup import Bringup, BringupError  # noqa: E402


class Probe(LifecycleNode):
    """A lifecycle node that writes its transitions to a shared list."""

    def __init__(self, name, log, context, refuse=()):
        super().__init__(name, context=context)
        self.log, self.refuse = log, refuse

    def on_configure(self, state):
        self.log.append((self.get_name(), 'configure'))
        return (TransitionCallbackReturn.FAILURE if 'configure' in self.refuse
                else TransitionCallbackReturn.SUCCESS)

    def on_activate(self, state):
        self.log.append((self.get_name(), 'activate'))
        return TransitionCallbackReturn.SUCCESS


class Dropping(Bringup):
    """A Bringup whose first ``drop`` change_state calls lose their answer or request."""

    def __init__(self, *args, drop=0, lose='answer', **kwargs):
        super().__init__(*args, **kwargs)
        self.drop, self.lose = drop, lose

    def _answer(self, client, request, stop):
        if self.drop and client.srv_name.endswith('/change_state'):
            self.drop -= 1
            if self.lose == 'request':
                return None  # never sent: the node stays where it is
            super()._answer(client, request, stop)
            return None  # done by the node, the answer lost on the way
        return super()._answer(client, request, stop)


STEPS = [('/probe_a', 'configure'), ('/probe_b', 'configure'), ('/probe_a', 'activate'),
         ('/probe_b', 'activate')]


@pytest.fixture
def ros():
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex = rclpy.executors.SingleThreadedExecutor(context=ctx)
    stop = threading.Event()
    made = []

    def spin():
        while not stop.is_set():
            ex.spin_once(timeout_sec=0.05)
    thread = threading.Thread(target=spin, daemon=True)

    def make(cls, *args, **kwargs):
        node = cls(*args, context=ctx, **kwargs)
        ex.add_node(node)
        made.append(node)
        return node
    thread.start()
    yield make
    stop.set()
    thread.join(timeout=5)
    for node in made:
        node.destroy_node()
    rclpy.shutdown(context=ctx)


def _bringup(ros, cls=Bringup, **kwargs):
    client = ros(rclpy.node.Node, 'bringup_test_client')
    return cls(client, ['/probe_a', '/probe_b'], answer_timeout=0.5, step_timeout=20,
               **kwargs)


def test_the_nodes_come_up_in_the_given_order(ros):
    log = []
    ros(Probe, 'probe_a', log)
    ros(Probe, 'probe_b', log)
    b = _bringup(ros)
    assert b.run(STEPS)
    assert log == [(n.strip('/'), t) for n, t in STEPS]
    assert b.unanswered == 0 and b.resent == 0


@pytest.mark.parametrize('lose', ['answer', 'request'])
def test_a_lost_answer_or_request_is_asked_again_and_no_transition_runs_twice(ros, lose):
    log = []
    ros(Probe, 'probe_a', log)
    ros(Probe, 'probe_b', log)
    # launch_ros would wait forever here: its one call's answer never comes
    b = _bringup(ros, Dropping, drop=2, lose=lose)
    assert b.run(STEPS)
    assert log == [(n.strip('/'), t) for n, t in STEPS]  # each transition exactly once
    assert b.resent == (2 if lose == 'request' else 0)


def test_a_refused_transition_names_the_node_and_stops(ros):
    log = []
    ros(Probe, 'probe_a', log)
    ros(Probe, 'probe_b', log, refuse=('configure',))
    b = _bringup(ros)
    with pytest.raises(BringupError, match='/probe_b: configure refused'):
        b.run(STEPS)
    assert log == [('probe_a', 'configure'), ('probe_b', 'configure')]


def test_a_node_that_never_comes_is_a_bounded_wait(ros):
    ros(Probe, 'probe_a', [])
    client = ros(rclpy.node.Node, 'bringup_test_client')
    b = Bringup(client, ['/probe_a', '/probe_b'], answer_timeout=0.2, step_timeout=1.0)
    with pytest.raises(BringupError, match='/probe_b: not configured within 1 s'):
        b.run(STEPS)
    stopped = Bringup(client, ['/probe_b'], answer_timeout=0.2, step_timeout=60.0)
    assert stopped.run([('/probe_b', 'configure')], stop=lambda: True) is False
