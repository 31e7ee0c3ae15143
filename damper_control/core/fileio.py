"""Writing a file whole or not at all: the one atomic write of the project.

Every file a tool leaves for a user (curve files, histories, a bag's metadata.yaml) goes
through :func:`atomic_write_text`: the text is written to a temporary file in the target's
directory, flushed and fsynced, given the mode a plain ``open()`` would give a new file
(``0o666`` less the umask, e.g. 0644 under umask 022; ``mkstemp`` alone makes 0600, which
another user could not read), renamed over the target, and the directory is fsynced so that
the rename itself survives a power cut. A reader sees the old file or the new one, never a
part; an exception leaves no temporary file behind.

Before any of that, every writer checks its output places with :func:`check_apart`: an
output never is, contains or lies inside an input (nor another output of the same run), so
that no ``--overwrite`` can delete or change what the run reads.
"""

import os
import tempfile


def current_umask():
    """Return the process umask without changing it where the OS allows (Linux /proc)."""
    try:
        with open('/proc/self/status', encoding='ascii') as fh:
            for line in fh:
                if line.startswith('Umask:'):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    mask = os.umask(0o022)  # elsewhere: read it by setting it, then put it back
    os.umask(mask)
    return mask


def new_file_mode():
    """Return the mode ``open(path, 'w')`` gives a new file: ``0o666 & ~umask``."""
    return 0o666 & ~current_umask()


def _fsync_dir(directory):
    try:
        fd = os.open(directory, os.O_RDONLY)
    except OSError:  # a platform without directory handles: the rename is still atomic
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write_text(path, text, *, newline=None, prefix='.tmp-'):
    """Write ``text`` to ``path`` atomically (UTF-8).

    Parameters
    ----------
    path : str or os.PathLike
        The file to create or replace.
    text : str
        Its whole content.
    newline : str, optional
        As for :func:`open`: ``''`` writes line ends untranslated (CSV), None the platform's.
    prefix : str
        Name prefix of the temporary file (hidden by default).
    """
    directory = os.path.dirname(os.path.abspath(os.fspath(path)))
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix='.tmp', dir=directory)
    try:
        with os.fdopen(fd, 'w', encoding='utf-8', newline=newline) as fh:
            fh.write(text)
            fh.flush()
            os.fchmod(fh.fileno(), new_file_mode())
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    _fsync_dir(directory)


class OverlapError(ValueError):
    """An output place that is, contains or lies inside an input (or another output)."""


def _real(path):
    return os.path.realpath(os.path.abspath(os.fspath(path)))


def overlap(out, inp):
    """Return how the output place ``out`` meets the input ``inp``, or None if apart.

    ``'is'`` (the same path, symbolic links and hard links followed), ``'contains'`` (the
    input lies inside the output directory: replacing it would delete the input) or
    ``'lies inside'`` (the output would be written into the input). Neither path needs to
    exist.
    """
    o, i = _real(out), _real(inp)
    if o == i:
        return 'is'
    try:
        if os.path.exists(o) and os.path.exists(i) and os.path.samefile(o, i):
            return 'is'
    except OSError:
        pass
    if i.startswith(o.rstrip(os.sep) + os.sep):
        return 'contains'
    if o.startswith(i.rstrip(os.sep) + os.sep):
        return 'lies inside'
    return None


def check_apart(outputs, inputs, error=OverlapError):
    """Refuse, before any work, an output that is, contains or lies inside an input.

    The one check every writer runs on its output places (a bag, a curve file, a report
    folder): an output never replaces, holds or is written into anything the run reads,
    nor into another output of the same run.

    Parameters
    ----------
    outputs, inputs : iterable of (str, path)
        ``(what, path)`` pairs, ``what`` as the user would name it (an option such as
        ``'--out'``, or ``'bag'``); empty or None paths are skipped.
    error : type
        The exception raised (an OverlapError by default; a tool passes its usage error).
    """
    outputs = [(w, p) for w, p in outputs if p]
    inputs = [(w, p) for w, p in inputs if p]
    for k, (what, out) in enumerate(outputs):
        for in_what, inp, noun in ([(w, p, 'the input') for w, p in inputs]
                                   + [(w, p, 'the output') for w, p in outputs[:k]]):
            how = overlap(out, inp)
            if how is not None:
                raise error(f'{what} {out}: {how} {noun} {in_what} {inp}; an output must not '
                            'be, contain or lie inside an input or another output (nothing '
                            'was written)')
