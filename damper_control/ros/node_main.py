"""One ``main()`` for the three nodes: start-up, spin, exit codes and the cleanup order.

Exit codes of every node (the README states them):

=====  ===================================================================================
0      the node did its work, or was stopped by SIGINT / SIGTERM / an external shutdown
       and shut down cleanly (the recorder finalized its bag, the controller sent its
       fail-safe command)
1      a failure while running (e.g. the plant waited too long for its peers)
2      refused parameters or configuration at start-up, reported in one line
3      plant_node only: the simulated plant diverged (the run was stopped, the bag is kept)
130    a second SIGINT / SIGTERM (or Ctrl-C before the handlers were installed) cut the
       shutdown short
=====  ===================================================================================

A first SIGINT or SIGTERM sets a :class:`~damper_control.ros.msgs.StopFlag`; the node's
body sees it and returns, so cleanup always runs in the same order: the body's own finish,
the executor, ``close`` (the recorder's bag), ``destroy_node()``, ``rclpy.try_shutdown()``.
"""

import sys

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.signals import SignalHandlerOptions

from damper_control.ros import msgs as ros_msgs

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_BAD_PARAMETERS = 2
EXIT_DIVERGED = 3
EXIT_INTERRUPTED = 130


class StartupError(ValueError):
    """A node's parameters or configuration cannot be used (exit code 2)."""


def descriptor(description, *, read_only=False, lo=None, hi=None, dynamic=False,
               constraints=''):
    """Return a ``ParameterDescriptor``.

    Parameters
    ----------
    description : str
        What the parameter is, with its unit.
    read_only : bool
        True where the parameter must not change after start-up.
    lo, hi : float or int, optional
        Inclusive range: a float ``lo`` gives a floating-point range, an int an integer one.
    dynamic : bool
        Allow the type to change (``dynamic_typing``).
    constraints : str
        Free text shown by ``ros2 param describe``.
    """
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    d = ParameterDescriptor(description=description, read_only=read_only,
                            dynamic_typing=dynamic, additional_constraints=constraints)
    if isinstance(lo, float):
        d.floating_point_range = [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]
    elif lo is not None:
        d.integer_range = [IntegerRange(from_value=lo, to_value=hi, step=1)]
    return d


_TYPE_WORDS = {'BOOL': 'a boolean', 'INTEGER': 'an integer',
               'DOUBLE': 'a double (write 100.0, not 100)', 'STRING': 'a string',
               'STRING_ARRAY': 'a list of strings like [fl, fr]',
               'DOUBLE_ARRAY': 'a list of doubles like [1.0, 2.0]',
               'INTEGER_ARRAY': 'a list of integers'}


def declare_checked(node, name, default, desc):
    """Declare one parameter; a refused start-up value is one ValueError naming it.

    The message says what was given (its type and value) and what was expected: the type,
    or the descriptor's range.
    """
    from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException
    from rclpy.parameter import Parameter
    try:
        return node.declare_parameter(name, default, desc).value
    except InvalidParameterTypeException:
        want = Parameter.Type.from_parameter_value(default) if default is not None else None
        word = _TYPE_WORDS.get(getattr(want, 'name', None), want)
        raise ValueError(f'{name}: expected {word}, got {_given(node, name)}') from None
    except InvalidParameterValueException:
        rng = desc.floating_point_range or desc.integer_range
        text = f'[{rng[0].from_value}, {rng[0].to_value}]' if rng else 'its range'
        raise ValueError(f'{name}: {_given(node, name)} outside {text}') from None


def _given(node, name):
    p = node._parameter_overrides.get(name)
    if p is None:
        return 'an invalid value'
    return f'{p.type_.name.lower()} {p.value!r}'


def check_undeclared(node, parameter_list):
    """Refuse a parameter change naming undeclared parameters, naming them (and a near one).

    A node's ``_check_undeclared_parameters``: rclpy's own consumes its generator before it
    lists the names, so a ``ros2 param set`` of a mistyped name answered "Invalid access to
    undeclared parameter(s): []".
    """
    import difflib
    from rclpy.exceptions import ParameterNotDeclaredException
    names = [p.name for p in parameter_list if p.name not in node._parameters]
    if names and not node._allow_undeclared_parameters:
        near = difflib.get_close_matches(names[0], list(node._parameters), n=1)
        hint = f' (did you mean {near[0]}?)' if near else ''
        raise ParameterNotDeclaredException(f'{", ".join(names)}: not a parameter of '
                                            f'{node.get_name()}{hint}')


def parameter_values(node, names):
    """Return ``{name: value}`` of a node's parameters (None for one not set)."""
    from rclpy.parameter import Parameter
    return {p.name: None if p.type_ == Parameter.Type.NOT_SET else p.value
            for p in node.get_parameters(names)}


def log_events(logger, events):
    """Write ``[(level, text)]`` (error, warn, else info) to an rclpy logger; return ``[]``."""
    for level, text in events:  # one call site per level: rclpy insists
        if level == 'error':
            logger.error(text)
        elif level == 'warn':
            logger.warn(text)
        else:
            logger.info(text)
    return []


def _startup_errors():
    from rclpy.exceptions import (InvalidParameterTypeException,
                                  InvalidParameterValueException, ParameterException)
    return (StartupError, ValueError, FileExistsError, InvalidParameterTypeException,
            InvalidParameterValueException, ParameterException)


def run_node(argv, *, name, description, make_node, body, default_executor, close=None,
             on_startup_error=None):
    """Run one node process; return its exit code (see the module docstring).

    Parameters
    ----------
    argv : list of str or None
        ``sys.argv`` when None: ``[--executor single|events] [--ros-args ...]``.
    name : str
        The node's name, the prefix of its one-line errors.
    description : str
        The argparse description.
    make_node : callable
        ``make_node(executor_name) -> Node``; raises a ValueError (or one of rclpy's
        parameter exceptions) for refused parameters.
    body : callable
        ``body(node, executor, stop) -> int or None``: runs until done or ``stop.is_set()``;
        returns an exit code (None means 0).
    default_executor : str
        ``'single'`` or ``'events'``.
    close : callable, optional
        ``close(node)``, called once after the executor is shut down, on every path.
    on_startup_error : callable, optional
        ``on_startup_error(node or None, exc)``, after the one-line error was printed.
    """
    argv = sys.argv if argv is None else argv
    opts, ros_argv = ros_msgs.split_cli(argv, description)
    executor_name = opts.executor or default_executor
    rclpy.init(args=ros_argv, signal_handler_options=SignalHandlerOptions.NO)
    stop = ros_msgs.StopFlag()
    node = None
    executor = None
    code = EXIT_OK
    try:
        node = make_node(executor_name)
        executor = ros_msgs.make_executor(executor_name)
        executor.add_node(node)
        ros_msgs.settle_heap()
        code = body(node, executor, stop) or EXIT_OK
    except (KeyboardInterrupt, ExternalShutdownException) as exc:
        # A shut-down context is a clean stop; a KeyboardInterrupt cut the shutdown short.
        code = EXIT_INTERRUPTED if isinstance(exc, KeyboardInterrupt) else EXIT_OK
    except _startup_errors() as exc:
        print(f'{name}: {exc}', file=sys.stderr)
        if on_startup_error is not None:
            on_startup_error(node, exc)
        code = EXIT_BAD_PARAMETERS
    finally:
        ros_msgs.shutdown_executor(executor)
        if node is not None:
            if close is not None:
                close(node)
            node.destroy_node()
        rclpy.try_shutdown()
    return code
