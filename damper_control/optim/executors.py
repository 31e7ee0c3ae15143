"""Where the optimizer's work runs: the :class:`Executor` protocol and its three backends.

An executor runs ``fn(bound, item)`` for each item of a list, ``bound`` being a shared
argument sent to the workers once (:meth:`Executor.bind`). The objective
(:class:`damper_control.optim.objective.CurveObjective`) maps chunks of particles through
it; a curve set maps its cells through it (:func:`damper_control.optim.runner.run_cells`).
Modelled on the ``workers`` argument of :func:`scipy.optimize.differential_evolution`: an
integer (local processes) or any map-like callable ``mapper(func, iterable)``
(:func:`as_executor`), besides the three backends here:

* :class:`SerialExecutor`: this process (the kernel still uses every core: numba prange);
* :class:`ProcessExecutor`: ``concurrent.futures.ProcessPoolExecutor``, spawned workers that
  ignore SIGINT so that Ctrl-C reaches only the parent;
* :class:`DaskExecutor`: an existing ``dask.distributed`` cluster (optional dependency).

A new backend is one class with the members of :class:`Executor` (``n_chunks``,
``description``, ``bind``, ``map``, ``map_unordered``, ``close``, the context manager); no
caller changes. Every task is computed independently of the others, so every executor
returns the same results bit for bit (test/optim/test_objective.py,
test/optim/test_runner.py).
"""

from concurrent.futures import as_completed, ProcessPoolExecutor
import functools
import multiprocessing
import signal
import sys
from typing import (Any, Callable, Iterable, Iterator, List, Optional, Protocol,
                    runtime_checkable, Sequence, Tuple, TypeVar, Union)

from damper_control.optim.errors import ObjectiveError

R = TypeVar('R')
Mapper = Callable[[Callable[[Any], Any], Iterable[Any]], Iterable[Any]]


@runtime_checkable
class Executor(Protocol):
    """What the optimizer needs of a backend.

    n_chunks: into how many tasks one objective call splits its particles (the number of
    workers, usually). description: a short name for messages (``'processes:4'``).
    """

    n_chunks: int
    description: str

    def bind(self, obj: Any) -> Any:
        """Return the handle the tasks receive for the shared argument ``obj``."""

    def map(self, fn: Callable[[Any, Any], R], bound: Any, items: Sequence[Any]) -> List[R]:
        """Return ``[fn(bound, item) for item in items]``, computed by the backend, in order."""

    def map_unordered(self, fn: Callable[[Any, Any], R], bound: Any,
                      items: Sequence[Any]) -> Iterator[Tuple[int, R]]:
        """Yield ``(i, fn(bound, items[i]))`` as the tasks finish (all of them run at once).

        Leaving the iteration early (an exception, Ctrl-C) cancels the tasks not yet done.
        """

    def close(self) -> None:
        """Release the workers."""

    def __enter__(self) -> 'Executor':
        """Return the executor itself."""

    def __exit__(self, *exc: Any) -> None:
        """Close the executor."""


class SerialExecutor:
    """Evaluate in this process (the kernel still uses every core through numba prange)."""

    n_chunks = 1
    description = 'serial'

    def bind(self, obj):
        """Return the handle tasks receive for a shared argument (here: the object)."""
        return obj

    def map(self, fn, bound, items):
        """``[fn(bound, item) for item in items]``."""
        return [fn(bound, item) for item in items]

    def map_unordered(self, fn, bound, items):
        """Yield ``(i, fn(bound, items[i]))`` one after the other, in order."""
        for i, item in enumerate(items):
            yield i, fn(bound, item)

    def close(self):
        """Nothing to release."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class MapExecutor(SerialExecutor):
    """Any map-like callable ``mapper(func, iterable)`` (scipy's ``workers=pool.map`` model).

    ``n_chunks``: tasks per objective call; None gives one task per particle. The mapper
    gets ``functools.partial(fn, bound)``, so ``fn`` and ``bound`` must suit it (picklable
    for a process pool).
    """

    def __init__(self, mapper: Mapper, n_chunks: Optional[int] = None):
        if not callable(mapper):
            raise ObjectiveError(f'workers: expected an integer or a map-like callable, got '
                                 f'{mapper!r}')
        _check_chunks(n_chunks)
        self._mapper = mapper
        self.n_chunks = sys.maxsize if n_chunks is None else n_chunks
        self.description = f'map:{getattr(mapper, "__qualname__", type(mapper).__name__)}'

    def map(self, fn, bound, items):
        """``list(mapper(partial(fn, bound), items))``."""
        return list(self._mapper(functools.partial(fn, bound), list(items)))

    def map_unordered(self, fn, bound, items):
        """Yield ``(i, result)`` in order, as the mapper returns them."""
        yield from enumerate(self.map(fn, bound, items))


def _check_chunks(n_chunks):
    if n_chunks is not None and (isinstance(n_chunks, bool) or not isinstance(n_chunks, int)
                                 or n_chunks < 1):
        raise ObjectiveError(f'n_chunks: expected an integer >= 1, got {n_chunks!r}')


HELD = (signal.SIGINT, signal.SIGTERM)


def _worker_init():
    # Workers leave Ctrl-C to the parent, which stops the run and saves the best so far.
    # They start with the parent's held signals (see ProcessExecutor._start): SIGTERM, the
    # parent's way of stopping them, is theirs again.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.pthread_sigmask(signal.SIG_UNBLOCK, HELD)


def _noop(_):
    return None


class ProcessExecutor(SerialExecutor):
    """``workers`` spawned processes on this machine (concurrent.futures).

    Each task ships the evaluator (plant and roads, a few hundred kB) with its chunk.
    """

    def __init__(self, workers: int):
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ObjectiveError(f'workers: expected an integer >= 1, got {workers!r}')
        self.n_chunks = workers
        self.description = f'processes:{workers}'
        # spawn, not fork: numba's threading layer must not be forked once it has started.
        self._pool = ProcessPoolExecutor(max_workers=workers,
                                         mp_context=multiprocessing.get_context('spawn'),
                                         initializer=_worker_init)
        try:
            self._start()
        except BaseException:
            self.__exit__(*sys.exc_info())
            raise

    def _start(self):
        # Start every worker now, SIGINT and SIGTERM held: a signal in the middle of a spawn
        # would cut the child's start-up data short (an EOFError traceback on the terminal).
        # A held signal arrives when the spawns are done.
        old = signal.pthread_sigmask(signal.SIG_BLOCK, HELD)
        try:
            started = [self._pool.submit(_noop, i) for i in range(self.n_chunks)]
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
        for fut in started:
            fut.result()

    def map(self, fn, bound, items):
        """``fn(bound, item)`` for each item in the worker processes, results in order."""
        items = list(items)
        return list(self._pool.map(fn, [bound] * len(items), items))

    def map_unordered(self, fn, bound, items):
        """Yield ``(i, result)`` as the worker processes finish them."""
        futures = {self._pool.submit(fn, bound, item): i for i, item in enumerate(items)}
        try:
            for fut in as_completed(futures):
                yield futures[fut], fut.result()
        finally:
            for fut in futures:
                fut.cancel()

    def close(self):
        """Shut the worker processes down (pending tasks are cancelled)."""
        self._pool.shutdown(wait=True, cancel_futures=True)

    def __exit__(self, exc_type, *exc):
        if exc_type is not None:
            # Interrupted or failed: a running task (a whole cell, minutes) is not waited for.
            for proc in list(getattr(self._pool, '_processes', {}).values()):
                proc.terminate()
        self.close()


def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise ObjectiveError('--dask needs the optional dependency dask.distributed: '
                             "pip install 'dask[distributed]'") from None
    return distributed


def dask_available() -> bool:
    """Return True if dask.distributed can be imported."""
    try:
        _import_distributed()
    except ObjectiveError:
        return False
    return True


class DaskExecutor(SerialExecutor):
    """An existing dask.distributed cluster: scheduler address (``tcp://host:8786``) or client.

    The shared argument is scattered to every worker once (:meth:`bind`); each objective call
    maps one task per chunk, by default one chunk per worker thread (``n_chunks`` overrides).
    A worker lost in the middle of a task has that task re-run on another worker by the
    scheduler (``distributed.scheduler.allowed-failures`` times): with cells as tasks, only
    its cell. The workers need this package installed. Prefer one thread per worker process:
    the kernel already runs its particles in parallel threads (numba prange).
    """

    def __init__(self, scheduler: Any, timeout: float = 10.0, n_chunks: Optional[int] = None):
        distributed = _import_distributed()
        if isinstance(scheduler, distributed.Client):
            self._client, self._own = scheduler, False
        else:
            if not isinstance(scheduler, str) or not scheduler.strip():
                raise ObjectiveError(f'dask scheduler: expected an address like '
                                     f'tcp://127.0.0.1:8786, got {scheduler!r}')
            try:
                self._client = distributed.Client(scheduler, timeout=timeout)
            except (OSError, TimeoutError) as exc:
                raise ObjectiveError(f'dask scheduler {scheduler}: cannot connect ({exc})') \
                    from None
            self._own = True
        threads = sum(self._client.nthreads().values())
        if threads < 1:
            self.close()
            raise ObjectiveError(f'dask scheduler {scheduler}: has no workers')
        try:
            _check_chunks(n_chunks)
        except ObjectiveError:
            self.close()
            raise
        self.n_chunks = threads if n_chunks is None else n_chunks
        self.description = f'dask:{self._client.scheduler.address} ({threads} threads)'

    def bind(self, obj):
        """Scatter ``obj`` to all workers once; tasks receive it from worker memory."""
        return self._client.scatter(obj, broadcast=True)

    def map(self, fn, bound, items):
        """One task per item on the cluster, results in order."""
        items = list(items)
        futures = self._client.map(fn, [bound] * len(items), items, pure=False)
        try:
            return self._client.gather(futures)
        except BaseException:
            self._client.cancel(futures)
            raise

    def map_unordered(self, fn, bound, items):
        """One task per item on the cluster; yield ``(i, result)`` as they finish."""
        from distributed import as_completed as dask_completed
        items = list(items)
        futures = self._client.map(fn, [bound] * len(items), items, pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        try:
            for fut in dask_completed(futures):
                yield index[fut.key], fut.result()
        finally:
            self._client.cancel(futures)

    def close(self):
        """Close the client if this executor opened it (the cluster keeps running)."""
        if self._own:
            self._client.close()


def make_executor(workers: Optional[int] = None, dask: Optional[str] = None) -> Executor:
    """``--workers N`` / ``--dask ADDR`` to an executor (serial when both are None)."""
    if workers is not None and dask is not None:
        raise ObjectiveError('--workers and --dask: choose one')
    if dask is not None:
        return DaskExecutor(dask)
    return as_executor(workers)


def as_executor(workers: Union[None, int, Mapper, Executor] = None) -> Executor:
    """Return the executor of a ``workers`` argument, as scipy's differential_evolution reads it.

    None or 1: :class:`SerialExecutor`; an integer N > 1: :class:`ProcessExecutor` (N);
    an :class:`Executor`: itself; any other callable: a map-like, :class:`MapExecutor`.
    """
    if workers is None or (isinstance(workers, int) and not isinstance(workers, bool)
                           and workers == 1):
        return SerialExecutor()
    if isinstance(workers, int) and not isinstance(workers, bool):
        return ProcessExecutor(workers)
    if isinstance(workers, Executor):
        return workers
    if not callable(workers):
        raise ObjectiveError(f'workers: expected an integer or a map-like callable, got '
                             f'{workers!r}')
    return MapExecutor(workers)
