"""Damper names: the rules every layer shares (the guard, the topic contract, the nodes).

Kept apart from :mod:`damper_control.core.guard` so that importing them loads nothing
heavy (no numba): :mod:`damper_control.bag.topics` re-exports them.
"""


def body_motion_names(dampers):
    """Return the body_motion joint names: ``(m,) -> (2m,)``, sprung then unsprung."""
    out = []
    for d in dampers:
        out += [f'{d}/sprung', f'{d}/unsprung']
    return tuple(out)


def check_damper_names(names):
    """Validate damper names (non-empty, unique, no '/'); returns them as a tuple."""
    if isinstance(names, str):
        raise ValueError('dampers: expected a list of names, got one string')
    names = tuple(names)
    if not names:
        raise ValueError('dampers: need at least one damper name')
    for n in names:
        if not isinstance(n, str) or not n or '/' in n or '\x00' in n:
            raise ValueError(f'dampers: invalid name {n!r} (non-empty, no "/")')
    if len(set(names)) != len(names):
        raise ValueError(f'dampers: names must be unique, got {list(names)}')
    return names
