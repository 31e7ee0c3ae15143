"""Lifecycle transition requests checked before rclpy runs them: a bad one is no crash.

rclpy's ``change_state`` service hands the requested transition id to the state machine
unchecked, and a transition that is not valid from the current state (activate before
configure, a second configure, an unknown id) raises ``RCLError: Transition is not
registered`` out of the executor: the node dies (ros2/rclpy#1209). rclcpp answers such a
request with ``success: false`` and stays in its state; :func:`install` makes a
:class:`rclpy.lifecycle.LifecycleNode` do the same, whatever rclpy is installed: it looks
the request up among the transitions available from the current state first
(:func:`resolve`), and only a valid one reaches rclpy.
"""

from typing import Callable, Iterable, Optional, Sequence, Tuple

# rcl's transition descriptions: (id, label, start id, start label, goal id, goal label).
Description = Sequence


def resolve(available: Iterable[Description], transition_id: int, label: str = '',
            state: str = '') -> Tuple[Optional[int], str]:
    """Find a requested transition among those available: ``-> (id, '')`` or ``(None, why)``.

    As rclpy reads a ``ChangeState`` request: a non-empty ``label`` names the transition
    (the id is then ignored), else ``transition_id`` does. ``available``: the descriptions
    of the current state's transitions (``_state_machine.available_transitions``);
    ``state``: the current state's label, for the reason (else the transitions' start).
    """
    available = [tuple(d) for d in available]
    state = state or (available[0][3] if available else 'this state')
    valid = ', '.join(f'{d[1]} ({d[0]})' for d in available) or 'none'
    if label:
        for d in available:
            if d[1] == label:
                return int(d[0]), ''
        return None, (f'transition {label!r} is not valid from {state}; valid: {valid}')
    for d in available:
        if int(d[0]) == int(transition_id):
            return int(d[0]), ''
    return None, f'transition id {transition_id} is not valid from {state}; valid: {valid}'


class Refusals:
    """Count refused requests and log each (an ``on_refused`` for :func:`install`).

    The count and the last reason reach /diagnostics through :meth:`values`; the log line is
    written at once, the diagnostics at their 1 Hz (a flood of requests is no flood of
    reports).
    """

    def __init__(self, logger):
        self.logger, self.count, self.last = logger, 0, ''

    def __call__(self, why):
        self.count, self.last = self.count + 1, why
        self.logger.warn(f'lifecycle request refused: {why}')

    def values(self):
        """Return the diagnostics entries lifecycle_refused, lifecycle_last_refused."""
        return {'lifecycle_refused': str(self.count), 'lifecycle_last_refused': self.last}


def install(node, on_refused: Callable[[str], None]) -> None:
    """Guard ``node``'s ``change_state`` service: an invalid request answers success=false.

    ``on_refused(reason)`` is called for every refused request (log it, count it in the
    diagnostics); the node stays in its state. A node built without the communication
    interface has no service to guard.
    """
    service = getattr(node, '_service_change_state', None)
    if service is None:
        return
    handler = service.callback

    def guarded(request, response):
        machine = node._state_machine
        tid, why = resolve(machine.available_transitions, request.transition.id,
                           request.transition.label, machine.current_state[1])
        if tid is None:
            response.success = False
            on_refused(why)
            return response
        request.transition.id, request.transition.label = tid, ''
        return handler(request, response)

    service.callback = guarded
