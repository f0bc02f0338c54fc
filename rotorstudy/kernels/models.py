"""The nonlinear models M3 and M4 as the shooting kernels call them.

M4 is :mod:`rotorstudy.kernels.m4`, M3 :mod:`rotorstudy.kernels.m3`; this module re-exports
their entry points (one import for the rest of the package) and dispatches f, f_x, f_u by the
kernels' model code.
"""
from .jit import jit
from .m3 import (  # noqa: F401 (re-exported)
    NOISE_FLOOR, m3_fu_ws, m3_jacobians, m3_jacobians_ws, m3_rhs, m3_rotor_state, rotor_residual,
)
from .m4 import (  # noqa: F401 (re-exported)
    D_CHI, D_CT, D_FLAP_BODY_ACC, D_FROTOR, D_MROTOR, D_MU, D_POWER_MR, D_POWER_TR, D_SIZE,
    D_THRUST_TR, N3, N4, _KINEMATIC_ONLY, _kinematic_column, m4_fu, m4_implicit, m4_jacobians,
    m4_mass_matrix, m4_rhs, m4_rhs_diag, solve_or_nan,
)

#: M3's rotor warm-start workspace: rotor state (6: inflow, flap) then the rotor Jacobian of the
#: chord iteration (36, row-major; all zero: none yet)
ROTOR_WS = 42


@jit(inline='always')   # a thin level: see rotorstudy.kernels.segments
def nonlinear_jacobians(X, U, t, Pac, model, n_az, rotor):
    """f, f_x, f_u of M4 (``model`` 4) or M3 (3) at (X, U, t).

    rotor : ndarray (ROTOR_WS,)  M3's quasi-static rotor warm start and chord Jacobian,
        updated with the solution (unused for M4).
    """
    if model == 4:
        return m4_jacobians(X, U, t, Pac)
    return m3_jacobians_ws(X, U, Pac, n_az, rotor[:6], rotor[6:ROTOR_WS].reshape((6, 6)))


@jit(inline='always')   # a thin level: see rotorstudy.kernels.segments
def nonlinear_fu(X, U, t, Pac, model, n_az, rotor):
    """f_u alone of M4 or M3 at (X, U, t); see :func:`nonlinear_jacobians`."""
    if model == 4:
        return m4_fu(X, U, t, Pac)
    return m3_fu_ws(X, U, Pac, n_az, rotor[:6], rotor[6:ROTOR_WS].reshape((6, 6)))
