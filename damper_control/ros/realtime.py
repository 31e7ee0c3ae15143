"""Real-time options of a node process: SCHED_FIFO priority, mlockall, CPU set.

Each option is applied to every thread of the process that exists at the call (the rclpy
executor thread and the DDS threads) and is inherited by threads started later. When the
OS refuses one, :func:`apply` says so in its result and the process runs on without it.

Privileges (see docs/realtime.md): SCHED_FIFO needs CAP_SYS_NICE or an RLIMIT_RTPRIO at
least the priority (``@realtime - rtprio 98`` in /etc/security/limits.conf); mlockall of
current and future pages needs CAP_IPC_LOCK or an RLIMIT_MEMLOCK above the resident size
(``@realtime - memlock unlimited``); a CPU set needs nothing but CPUs that exist and that
the process's cpuset allows.
"""

import ctypes
import errno
import os

_MCL_CURRENT = 1
_MCL_FUTURE = 2
PRIORITY_MAX = 98  # 99 is the kernel's own (watchdog, migration threads)


def parse_cpus(text):
    """Parse a CPU list like taskset's: ``'1'``, ``'0,2'``, ``'0-3'``; '' -> () (no change).

    An integer or a sequence of integers (as ROS parameters come) is taken as it is.
    """
    if isinstance(text, bool):
        raise ValueError(f'rt_cpus: expected a CPU list, got {text!r}')
    if isinstance(text, int):
        text = str(text)
    elif not isinstance(text, str):
        text = ','.join(str(int(x)) for x in text)
    text = text.strip()
    if not text:
        return ()
    cpus = set()
    for part in text.split(','):
        lo, sep, hi = part.strip().partition('-')
        try:
            a = int(lo)
            b = int(hi) if sep else a
        except ValueError:
            raise ValueError(f'rt_cpus: {text!r} is not a CPU list like 1 or 0,2 or 0-3') \
                from None
        if a < 0 or b < a:
            raise ValueError(f'rt_cpus: {text!r}: bad range {part.strip()!r}')
        cpus.update(range(a, b + 1))
    return tuple(sorted(cpus))


def _threads():
    try:
        return [int(t) for t in os.listdir('/proc/self/task')]
    except OSError:
        return [0]


def _why(exc):
    code = getattr(exc, 'errno', None)
    return f'{errno.errorcode.get(code, code)}: {os.strerror(code)}' if code else str(exc)


def apply(priority=0, lock_memory=False, cpus=()):
    """Apply the options; returns ``[(option, applied, text)]`` for those requested.

    ``priority``: SCHED_FIFO priority 1..98 (0: leave the scheduler alone);
    ``lock_memory``: mlockall(MCL_CURRENT | MCL_FUTURE); ``cpus``: CPU numbers (empty:
    leave the affinity alone). Never raises for a refusal: ``applied`` is False and
    ``text`` says why.
    """
    out = []
    if cpus:
        try:
            for tid in _threads():
                os.sched_setaffinity(tid, cpus)
            out.append(('cpus', True, f'CPU set {",".join(map(str, cpus))}'))
        except OSError as exc:
            out.append(('cpus', False, f'CPU set {list(cpus)} refused ({_why(exc)})'))
    if priority:
        if not 1 <= int(priority) <= PRIORITY_MAX:
            raise ValueError(f'rt_priority: {priority} outside 1..{PRIORITY_MAX}')
        try:
            param = os.sched_param(int(priority))
            for tid in _threads():
                os.sched_setscheduler(tid, os.SCHED_FIFO, param)
            out.append(('priority', True, f'SCHED_FIFO priority {priority}'))
        except OSError as exc:
            out.append(('priority', False, f'SCHED_FIFO priority {priority} refused '
                        f'({_why(exc)}; needs CAP_SYS_NICE or RLIMIT_RTPRIO)'))
    if lock_memory:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.mlockall(_MCL_CURRENT | _MCL_FUTURE) == 0:
            out.append(('mlockall', True, 'memory locked (current and future pages)'))
        else:
            err = ctypes.get_errno()
            out.append(('mlockall', False, f'mlockall refused ({errno.errorcode.get(err)}: '
                        f'{os.strerror(err)}; needs CAP_IPC_LOCK or RLIMIT_MEMLOCK)'))
    return out


def apply_at_start(node_name, priority=0, lock_memory=False, cpus=''):
    """Apply the options of a node at start; each refusal is one line on stderr.

    ``cpus`` as :func:`parse_cpus` takes it (ValueError for a bad list). Returns the
    results of :func:`apply` (for the node's /diagnostics).
    """
    import sys
    wanted = parse_cpus(cpus)
    n = os.cpu_count() or 1
    missing = [c for c in wanted if c >= n]
    if missing:  # a typo, not a privilege: refused like any bad value (exit 2 at start)
        raise ValueError(f'rt_cpus: CPU {",".join(map(str, missing))} does not exist (this '
                         f'machine has CPUs 0-{n - 1})')
    results = apply(priority, lock_memory, wanted)
    for _, applied, text in results:
        if not applied:  # and the node runs on without it
            print(f'{node_name}: real-time option not applied: {text}', file=sys.stderr,
                  flush=True)
    return results


def summary(results):
    """One line for a log and a diagnostics value: ``'SCHED_FIFO priority 50; ...'``."""
    return '; '.join(text for _, _, text in results) or 'off'
