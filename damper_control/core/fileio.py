"""Writing a file whole or not at all: the one atomic write of the project.

Every file a tool leaves for a user (curve files, histories, a bag's metadata.yaml) goes
through :func:`atomic_write_text`: the text is written to a temporary file in the target's
directory, flushed and fsynced, given the mode a plain ``open()`` would give a new file
(``0o666`` less the umask, e.g. 0644 under umask 022; ``mkstemp`` alone makes 0600, which
another user could not read), renamed over the target, and the directory is fsynced so that
the rename itself survives a power cut. A reader sees the old file or the new one, never a
part; an exception leaves no temporary file behind.
"""

import contextlib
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


@contextlib.contextmanager
def atomic_output(path, *, prefix='.tmp-'):
    """Yield a temporary path beside ``path``; on success it replaces ``path`` atomically.

    For a file that a library writes by name (a CAN log through python-can's writers, whose
    format follows the suffix: the temporary name keeps it). On an exception the temporary
    file is removed and ``path`` is left as it was. The mode and the fsyncs are those of
    :func:`atomic_write_text`.
    """
    target = os.path.abspath(os.fspath(path))
    directory = os.path.dirname(target)
    suffix = ''.join(os.path.basename(target).partition('.')[1:]) or '.tmp'
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix='.' + suffix.lstrip('.'), dir=directory)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, new_file_mode())
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, target)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    _fsync_dir(directory)
