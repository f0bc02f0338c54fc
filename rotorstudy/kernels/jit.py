"""The one decorator policy for every kernel: cache on, fastmath off.

``NUMBA_DISABLE_JIT=1`` turns every kernel into plain Python (used by the tests to check that the
jitted and interpreted paths agree).
"""
import numba

njit = numba.njit(cache=True, fastmath=False, nogil=True)


def jit(*args, **kwargs):
    """``numba.njit`` with the project's policy; extra keyword arguments pass through."""
    opts = dict(cache=True, fastmath=False, nogil=True)
    opts.update(kwargs)
    if args and callable(args[0]):
        return numba.njit(**opts)(args[0])
    return numba.njit(*args, **opts)
