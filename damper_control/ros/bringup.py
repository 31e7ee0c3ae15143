"""Lifecycle nodes brought up in order by their states, not by one answer or one event.

launch_ros drives a lifecycle node with a ``ChangeState`` event: one ``~/change_state`` call
whose answer it waits for without a bound, and ``OnStateTransition`` handlers that act on
the node's ``~/transition_event``. Both are lost when the call comes before the freshly
started node has discovered the launch's endpoints: the launch sees the node's service (its
own client matched), sends, the node answers, but rmw_fastrtps waits only 100 ms for its
answer's writer to match the caller's reader and drops the answer ("client will not
receive response"), and the transition event goes to no matched reader either. Under load
(2 busy cores) that window is seconds wide: the launch then waits forever and the next node
is never configured (the car launch's lockstep test saw it: 0 samples in 240 s).

:class:`Bringup` asks each node for its state (``~/get_state``) before and after every
transition, every call bounded: a lost answer is asked again, a transition that was done but
not answered is seen done, one that was not done is sent again (only from its start state,
so never twice), a refused one ends the bring-up with the node's name. Its clients are made
once, when it is built, so that the nodes discover them while they start.
"""

import threading
import time

from lifecycle_msgs.msg import State, Transition
from lifecycle_msgs.srv import ChangeState, GetState

# transition label -> (id, start state, goal state)
TRANSITIONS = {
    'configure': (Transition.TRANSITION_CONFIGURE, State.PRIMARY_STATE_UNCONFIGURED,
                  State.PRIMARY_STATE_INACTIVE),
    'activate': (Transition.TRANSITION_ACTIVATE, State.PRIMARY_STATE_INACTIVE,
                 State.PRIMARY_STATE_ACTIVE),
}
PRIMARY = {State.PRIMARY_STATE_UNCONFIGURED: 'unconfigured',
           State.PRIMARY_STATE_INACTIVE: 'inactive', State.PRIMARY_STATE_ACTIVE: 'active',
           State.PRIMARY_STATE_FINALIZED: 'finalized'}


class BringupError(RuntimeError):
    """A node refused a transition or did not reach its state in time (names the node)."""


class Bringup:
    """Configure and activate lifecycle nodes in a given order (see the module).

    ``node``: an rclpy node spun by another thread (the launch's); ``names``: the nodes'
    fully qualified names (``/controller_node``); ``answer_timeout``: s one service answer
    may take before the state is asked again; ``step_timeout``: s one transition may take
    in all (a node's configure loads and compiles).
    """

    def __init__(self, node, names, *, answer_timeout=2.0, step_timeout=120.0):
        self.answer_timeout = float(answer_timeout)
        self.step_timeout = float(step_timeout)
        self._clients = {
            name: (node.create_client(GetState, f'{name}/get_state'),
                   node.create_client(ChangeState, f'{name}/change_state'))
            for name in names}
        self.unanswered = 0  # calls without an answer within answer_timeout (lost or late)
        self.resent = 0  # transitions sent again (the first never reached the node)

    def _answer(self, client, request, stop):
        """Call and wait at most answer_timeout: ``-> response`` or None (no answer)."""
        if not client.service_is_ready():
            # Not there yet (starting): poll at the answer's pace.
            end = time.monotonic() + self.answer_timeout
            while not client.service_is_ready():
                if stop() or time.monotonic() > end:
                    return None
                time.sleep(0.05)
        done = threading.Event()
        future = client.call_async(request)
        future.add_done_callback(lambda _: done.set())
        end = time.monotonic() + self.answer_timeout
        while not done.wait(0.05):
            if stop() or time.monotonic() > end:
                client.remove_pending_request(future)
                self.unanswered += 1
                return None
        return future.result()

    def state(self, name, stop=bool):
        """Return the node's state id (lifecycle_msgs/State), or None without an answer."""
        res = self._answer(self._clients[name][0], GetState.Request(), stop)
        return None if res is None else int(res.current_state.id)

    def step(self, name, transition, stop=bool):
        """Bring ``name`` through ``transition`` ('configure', 'activate'): bounded, checked.

        Returns once the node is in the transition's goal state; raises BringupError on a
        refusal or past ``step_timeout``; returns False at once when ``stop()`` says so.
        """
        tid, start, goal = TRANSITIONS[transition]
        end = time.monotonic() + self.step_timeout
        sent = False
        while not stop():
            if time.monotonic() > end:
                raise BringupError(f'{name}: not {transition}d within {self.step_timeout:g} s'
                                   f' ({self.unanswered} calls unanswered)')
            now = self.state(name, stop)
            if now == goal:
                return True
            if now in PRIMARY and now != start:
                raise BringupError(f'{name}: {PRIMARY[now]}, cannot {transition}')
            if now is None or now != start:
                time.sleep(0.05)  # no answer, or a transition under way: ask again
                continue
            if sent:
                self.resent += 1
            req = ChangeState.Request()
            req.transition.id = tid
            res = self._answer(self._clients[name][1], req, stop)
            sent = True
            if res is not None and not res.success and self.state(name, stop) != goal:
                raise BringupError(f'{name}: {transition} refused (see its log)')
        return False

    def run(self, steps, stop=bool, log=None):
        """Run ``[(name, transition), ...]`` in order; ``-> True`` done, False stopped.

        ``log(text)`` is told each step done.
        """
        for name, transition in steps:
            if not self.step(name, transition, stop):
                return False
            if log is not None:
                log(f'{name}: {transition}d')
        return True


def bring_up(context, steps, launch_name='bringup'):
    """Run ``steps`` of :class:`Bringup` in a thread of a launch (an ``OpaqueFunction``).

    ``OpaqueFunction(function=bring_up, args=[[('/node', 'configure'), ...], 'car.launch']``:
    the launch's own ROS node asks the states; a refusal or a node that does not come logs
    the reason and shuts the launch down. Returns no actions.
    """
    import launch.logging
    from launch.events import Shutdown
    from launch_ros.ros_adapters import get_ros_node
    logger = launch.logging.get_logger(launch_name)
    bringup = Bringup(get_ros_node(context), sorted({name for name, _ in steps}))

    def work():
        try:
            if bringup.run(steps, stop=lambda: context.is_shutdown, log=logger.info):
                logger.info(f'brought up ({bringup.unanswered} calls unanswered, '
                            f'{bringup.resent} transitions sent again)')
        except BringupError as exc:
            logger.error(str(exc))
            event = Shutdown(reason=str(exc))
            context.asyncio_loop.call_soon_threadsafe(lambda: context.emit_event_sync(event))
    context.add_completion_future(context.asyncio_loop.run_in_executor(None, work))
    return []
