"""The one decorator policy for every kernel: cache on, fastmath off, numpy's error model.

``error_model="numpy"``: a division by zero gives IEEE inf or nan (an integer one 0) instead of
raising ZeroDivisionError. The kernels already treat a non-finite state as a blown-up
integration, which the solve reports (``reason: integration blew up``), so nothing is hidden;
and every division loses the zero check and its branch (Python's error model), which kept LLVM
from optimising the loops around it: M1's end-state integration at NS1500-NI6 ran 10-12 % faster,
its variational one 3 %, M3's 1-3 %, with bit-identical results. Assumption: no kernel relies on
the exception. The interpreted path (below) still raises it; the tests compare the two on
inputs without one.

``NUMBA_DISABLE_JIT=1`` turns every kernel into plain Python (used by the tests to check that the
jitted and interpreted paths agree).
"""
import numba

_POLICY = dict(cache=True, fastmath=False, nogil=True, error_model="numpy")

njit = numba.njit(**_POLICY)


def jit(*args, **kwargs):
    """``numba.njit`` with the project's policy; extra keyword arguments pass through."""
    opts = dict(_POLICY)
    opts.update(kwargs)
    if args and callable(args[0]):
        return numba.njit(**opts)(args[0])
    return numba.njit(*args, **opts)
