"""Optional JIT compilation: numba's ``njit`` where available, plain Python otherwise.

One source serves both: every kernel is written in the subset of Python that numba compiles,
so the package runs (slowly) without numba, and the tests can compare the two paths.
Set ``DAMPER_CONTROL_JIT=0`` to force the pure-Python path.
"""

import os


def _numba_njit():
    if os.environ.get('DAMPER_CONTROL_JIT', '1') == '0':
        return None
    try:
        import numba
    except ImportError:  # numba is an optional extra
        return None
    return numba.njit


def njit(*args, **kwargs):
    """Compile a kernel with numba (cached) if numba is usable, else return it as is.

    Usable bare (``@njit``) or with options (``@njit(fastmath=False)``).
    """
    jit = _numba_njit()
    if args and callable(args[0]) and len(args) == 1 and not kwargs:
        return jit(cache=True)(args[0]) if jit else args[0]

    def decorate(func):
        if jit is None:
            return func
        options = {'cache': True}
        options.update(kwargs)
        return jit(**options)(func)
    return decorate


def jit_enabled():
    """Return True when kernels are compiled by numba."""
    return _numba_njit() is not None


def _prange():
    if _numba_njit() is None:
        return range
    import numba
    return numba.prange


prange = _prange()
