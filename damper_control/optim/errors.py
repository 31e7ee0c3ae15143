"""The optimizer's one error type: a bad problem, executor or run setting, named in words."""


class ObjectiveError(ValueError):
    """A problem or executor setting is invalid; the message names it."""
