"""An operator's client of a running controller_node, through the node's own services.

What ``ros2 lifecycle``, ``ros2 param``, ``ros2 service call`` and ``ros2 topic echo
/diagnostics`` do for a controller, for a machine without ros2cli (it is not on PyPI):
:class:`ControllerClient` calls the node's lifecycle services (``~/get_state``,
``~/change_state``), its parameter services (``~/get_parameters``, ``~/set_parameters``,
``~/list_parameters``), ``~/reset_failsafe`` (std_srvs/Trigger), and reads its
``/diagnostics``. Every call is bounded by ``timeout`` seconds. The command line is
``damper_ctl`` (:mod:`damper_control.cli.damper_ctl`).
"""

from __future__ import annotations

import time

import rclpy
from rclpy.executors import SingleThreadedExecutor

from damper_control.ros import msgs as ros_msgs


class ControllerUnreachable(ConnectionError):
    """The node's service or topic did not answer in time: the message says which."""


# Lifecycle transitions by label (lifecycle_msgs/msg/Transition ids), as ros2 lifecycle set.
TRANSITIONS = {'configure': 1, 'cleanup': 2, 'activate': 3, 'deactivate': 4,
               'shutdown': 5}


def split_node(name):
    """``'/ns/controller_node'`` -> ``('/ns/controller_node', 'controller_node')``."""
    full = '/' + name.strip('/')
    return full, full.rpartition('/')[2]


class ControllerClient:
    """A short-lived client node of one controller_node (``with`` closes it).

    ``node``: the controller's full name (``/controller_node``, ``/ns/controller_node``);
    ``timeout``: seconds each service call or the wait for /diagnostics may take.
    """

    def __init__(self, node='/controller_node', timeout=5.0):
        self.target, self.short = split_node(node)
        self.timeout = float(timeout)
        self._context = rclpy.Context()
        rclpy.init(context=self._context)
        self._node = rclpy.create_node('damper_ctl', context=self._context,
                                       start_parameter_services=False)
        self._executor = SingleThreadedExecutor(context=self._context)
        self._executor.add_node(self._node)

    def close(self):
        """Destroy the client node and its context."""
        try:
            self._executor.shutdown(timeout_sec=1.0)
            self._node.destroy_node()
        finally:
            self._context.try_shutdown()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- plumbing
    def _call(self, srv_type, name, request):
        service = f'{self.target}/{name}'
        client = self._node.create_client(srv_type, service)
        try:
            end = time.monotonic() + self.timeout
            while not client.service_is_ready():
                if time.monotonic() > end:
                    raise ControllerUnreachable(
                        f'{service}: no such service within {self.timeout:g} s (is '
                        f'{self.target} running, on this ROS_DOMAIN_ID?)')
                self._executor.spin_once(timeout_sec=0.05)
            future = client.call_async(request)
            while not future.done():
                if time.monotonic() > end:
                    raise ControllerUnreachable(f'{service}: no answer within '
                                                f'{self.timeout:g} s')
                self._executor.spin_once(timeout_sec=0.05)
            return future.result()
        finally:
            self._node.destroy_client(client)

    # -- lifecycle
    def get_state(self):
        """Return the lifecycle state label (``'active'``, ``'inactive'``, ...)."""
        from lifecycle_msgs.srv import GetState
        return self._call(GetState, 'get_state', GetState.Request()).current_state.label

    def change_state(self, transition):
        """Trigger a transition by label (:data:`TRANSITIONS`); ``-> (success, new state)``."""
        from lifecycle_msgs.srv import ChangeState
        if transition not in TRANSITIONS:
            raise ValueError(f'transition {transition!r}: expected one of '
                             f'{", ".join(TRANSITIONS)}')
        req = ChangeState.Request()
        req.transition.id = TRANSITIONS[transition]
        req.transition.label = transition
        ok = bool(self._call(ChangeState, 'change_state', req).success)
        return ok, self.get_state()

    # -- fail-safe
    def reset_failsafe(self):
        """Call ``~/reset_failsafe``: ``-> (success, message)``."""
        from std_srvs.srv import Trigger
        res = self._call(Trigger, 'reset_failsafe', Trigger.Request())
        return bool(res.success), res.message

    # -- parameters
    def list_parameters(self):
        """Return the node's parameter names, sorted."""
        from rcl_interfaces.srv import ListParameters
        return sorted(self._call(ListParameters, 'list_parameters',
                                 ListParameters.Request()).result.names)

    def get_parameters(self, names):
        """Return ``{name: python value}`` (None for a parameter the node does not have)."""
        from rcl_interfaces.srv import GetParameters
        from rclpy.parameter import parameter_value_to_python
        names = list(names)
        values = self._call(GetParameters, 'get_parameters',
                            GetParameters.Request(names=names)).values
        if len(values) != len(names):  # rclpy answers nothing when one name is undeclared
            if len(names) == 1:
                return {names[0]: None}
            out = {}
            for name in names:
                out.update(self.get_parameters([name]))
            return out
        return {name: None if value.type == 0 else parameter_value_to_python(value)
                for name, value in zip(names, values)}

    def set_parameter(self, name, value):
        """Set one parameter through ``~/set_parameters``: ``-> (successful, reason)``.

        ``value``: a Python value; an integer (or a list of them) is sent as a double where
        the parameter holds a double, so that ``1500`` sets ``failsafe_c`` as ``1500.0``.
        """
        from rcl_interfaces.srv import SetParameters
        from rclpy.parameter import Parameter
        current = self.get_parameters([name])[name]
        if current is None:
            return False, f'{name}: the node has no such parameter'
        if isinstance(current, float) and isinstance(value, int) \
                and not isinstance(value, bool):
            value = float(value)
        elif isinstance(current, (list, tuple)) and current \
                and isinstance(current[0], float) and isinstance(value, list):
            value = [float(x) if isinstance(x, int) and not isinstance(x, bool) else x
                     for x in value]
        try:
            msg = Parameter(name, value=value).to_parameter_msg()
        except (TypeError, ValueError) as exc:
            return False, f'{name}: {exc}'
        res = self._call(SetParameters, 'set_parameters',
                         SetParameters.Request(parameters=[msg])).results[0]
        return bool(res.successful), res.reason

    # -- status
    def diagnostics(self):
        """Wait for the node's next /diagnostics: ``-> [(name, level, message, {key: value})]``.

        The node publishes at 1 Hz; its statuses are named ``<node>: ...``.
        """
        from diagnostic_msgs.msg import DiagnosticArray
        got = []

        def take(msg):
            mine = [s for s in msg.status if s.name.startswith(f'{self.short}: ')]
            if mine and not got:
                got.append([(s.name[len(self.short) + 2:], int.from_bytes(s.level, 'little')
                             if isinstance(s.level, bytes) else int(s.level), s.message,
                             {kv.key: kv.value for kv in s.values}) for s in mine])
        sub = self._node.create_subscription(
            DiagnosticArray, ros_msgs.TOPIC_DIAGNOSTICS, take,
            ros_msgs.qos_profile('reliable', ros_msgs.DIAGNOSTICS_DEPTH))
        try:
            end = time.monotonic() + max(self.timeout, 2.5)  # at least two 1 Hz periods
            while not got:
                if time.monotonic() > end:
                    raise ControllerUnreachable(
                        f'{ros_msgs.TOPIC_DIAGNOSTICS}: nothing from {self.target} within '
                        f'{max(self.timeout, 2.5):g} s')
                self._executor.spin_once(timeout_sec=0.05)
        finally:
            self._node.destroy_subscription(sub)
        return got[0]
