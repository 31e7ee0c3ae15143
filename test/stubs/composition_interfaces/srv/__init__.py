"""The three service names launch_ros imports; using one raises (no composable nodes here)."""


class _Missing:
    def __init__(self, *args, **kwargs):
        raise RuntimeError('composition_interfaces is a test stand-in: composable nodes '
                           'are not available in this environment')


class _Service:
    """A service type as launch_ros's annotations name it: ``Request`` and ``Response``."""

    Request = _Missing
    Response = _Missing


class LoadNode(_Service):
    """Stand-in for composition_interfaces/srv/LoadNode."""


class UnloadNode(_Service):
    """Stand-in for composition_interfaces/srv/UnloadNode."""


class ListNodes(_Service):
    """Stand-in for composition_interfaces/srv/ListNodes."""
