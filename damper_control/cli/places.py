"""The output places of the command-line tools, checked before any work.

:func:`check_out` (a bag directory: creatable, or an existing bag with ``--overwrite``) and
:func:`check_apart` (no output is, contains or lies inside an input or another output: the
one check of :mod:`damper_control.core.fileio`, as a usage error). Every writer calls them
before its first simulation.
"""

import os

from damper_control.bag.writer import check_bag_dir
from damper_control.cli import errors
from damper_control.core import fileio


def check_apart(outputs, inputs):
    """:func:`damper_control.core.fileio.check_apart`, refusing with a usage error (exit 2)."""
    fileio.check_apart(outputs, inputs, error=errors.UsageError)


def check_out(path, overwrite, parents=False, option='--out'):
    """Refuse, before any work, a bag place that exists or cannot be created.

    ``parents``: the directories above may be missing (they are created), else the one
    above must exist (a mistyped path is no new tree). ``option``: the option named.
    """
    if not path:
        raise errors.UsageError(f'{option}: expected a directory name, got an empty string')
    parent = os.path.dirname(os.path.abspath(path))
    if not parents and not os.path.isdir(parent):
        raise errors.UsageError(f'{option} {path}: its directory {parent} does not exist')
    try:
        check_bag_dir(path, overwrite)
    except FileExistsError as exc:
        hint = ('' if overwrite or not os.path.isdir(path)
                else ' (use --overwrite to replace a bag)')
        raise errors.UsageError(f'{option} {path}: {exc}{hint}') from None
    except OSError as exc:
        raise errors.UsageError(f'{option} {path}: {exc}') from None
