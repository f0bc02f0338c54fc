"""The stage of the nonlinear dynamics (M3, M4): the model at the full state, the quasi-Newton
control law, and the Gauss-Newton or exact Jacobian of the augmented right-hand side.

The other implementation of the stage interface of :mod:`rotorstudy.kernels.segments` (see
:mod:`rotorstudy.kernels.stage_linear`). With X = X_trim + Xdot_trim t + x and U = U_trim + dU::

    dU:        solves dH/du = f_u(X, U, t)^T lambda_x + lambda_CO R dU = 0
               (rotorstudy.kernels.control_law.quasi_newton)
    x'         = f(X, U, t) - Xdot_trim
    lambda_x'  = -f_x(X, U, t)^T lambda_x  (+ the tracking terms of rotorstudy.kernels.tracking)

f_x and f_u are exact (complex step; M3's through the implicit-function theorem on its
quasi-static rotor). The control law's iteration (dU and its Hessian estimate) and M3's rotor
iteration (rotor state and chord Jacobian) start at every stage from the previous stage's
solution, kept in the workspace; :func:`start` sets them at a segment's start (dU = 0, no
Hessian estimate, the trim rotor state), so a segment's integration depends on its start node
only: finite-difference columns and repeated calls are deterministic.

Jacobian modes (``mode``): 0 none; 1 Gauss-Newton, without the costate-weighted second
derivatives of the model (lambda^T f)_xx, _xu, _uu, so that the control law's sensitivity is
that of dU = -(lambda_CO R)^-1 f_u^T lambda_x with f_u held fixed (the Gauss-Newton Hessian of
SQP: linear convergence to the exact solution, since the residual stays exact; where lambda = 0
along a segment the blocks equal the exact derivative of the segment map); 2 exact, with those
second derivatives by forward differences (relative step FD2_STEP) of the exact first
derivatives at every stage, and the control law's sensitivity from the implicit-function theorem
on dH/du = 0 with H_uu = (lambda^T f)_uu + lambda_CO R. Limit of the exact mode: near hover the
model depends on the in-plane advance ratio mu = |v| (wake skew), a cone at mu = 0, so second
derivatives there are ill-defined; the blocks of the short hover bob-up are within 7e-4 of
central differences (measured), still enough for 5-6 Newton iterations. Mode 3 (segment Hessian)
is mode 2 with the model's second derivatives T = d2 f / d(X, U)2 of a segment's first stage
kept for the whole segment (weighted by each stage's own costates, W = sum_i lambda_i T_i):
one second-derivative evaluation per segment instead of one per RK4 stage. Assumption: T varies
little over a segment. M3's passage-averaged model does not depend on the blade azimuth
(measured on 40 ms segments: blocks within 0.11 % of exact, Gauss-Newton 17 %); M4's second
derivatives turn with the blades (2 % on the same segments), still close enough that Newton
converges as with exact blocks (measured: the same residual history on the NS300 bob-up).
"""
import numpy as np

from .control_law import quasi_newton
from .jit import njit
from .layout import (
    N_CONTROLS, N_REDUCED, P_LEN_AC, P_MODEL, P_N, P_NAZ, P_OFF_AC, P_OFF_Q, P_OFF_R, P_OFF_ROT,
    P_OFF_UT, P_OFF_XDT, P_OFF_XT, WS_DU, WS_TRACK, WS_TRACK_LEN,
)
from .models import (
    _KINEMATIC_ONLY, ROTOR_WS, _kinematic_column, nonlinear_fu, nonlinear_jacobians, solve_or_nan,
)
from .tracking import reduced_product, tracking_product, tracking_rhs, workspace_views

# workspace layout (after the shared dU and tracking slots, rotorstudy.kernels.layout)
WS_ROTOR = WS_TRACK + WS_TRACK_LEN   # M3's rotor warm start and chord Jacobian (ROTOR_WS)
WS_HESS = WS_ROTOR + ROTOR_WS        # the control law's Hessian estimate (4 x 4)
WS_TSET = WS_HESS + 16               # 1 once the segment's second derivatives T are set
WS_JG = WS_TSET + 1                  # Jacobian of the model part of z' (N x N), then the
#                                      segment's second derivatives T (n x (n+4) x (n+4),
#                                      mode 3), then D Phi

#: relative forward-difference step of the second derivatives in the exact blocks: truncation
#: error ~ step relative, rounding and M3's rotor-solve noise (scaled residual 1e-12) ~ 1e-12 /
#: step; either way far below what Newton's quadratic convergence needs
FD2_STEP = 1e-6


@njit
def _unpack(P):
    n = int(P[P_N])
    oq, orr, out_ = int(P[P_OFF_Q]), int(P[P_OFF_R]), int(P[P_OFF_UT])
    oxt, oxd, oac = int(P[P_OFF_XT]), int(P[P_OFF_XDT]), int(P[P_OFF_AC])
    return (n, int(P[P_MODEL]), P[oq:oq + N_REDUCED], P[orr:orr + N_CONTROLS], P[out_:out_ + 4],
            P[oxt:oxt + n], P[oxd:oxd + n], P[oac:oac + int(P[P_LEN_AC])])


@njit
def start(P, N):
    """A segment's workspace with its warm starts: dU = 0, no Hessian estimate, no rotor
    Jacobian, M3's rotor at its trim state."""
    n = (N - 2) // 2
    m = n + N_CONTROLS
    # only the slots before Jg need zeros: Jg and D Phi are written before they are read, T
    # is guarded by its flag (np.empty: no memset of M4's 105 kB of T at every segment start)
    ws = np.empty(WS_JG + N * N + n * m * m + N_REDUCED * N)
    ws[:WS_JG] = 0.0
    orot = int(P[P_OFF_ROT])
    for i in range(6):
        ws[WS_ROTOR + i] = P[orot + i]
    return ws


@njit
def _views(ws, N):
    e, g, Hs, DP = workspace_views(ws, N)
    return e, g, Hs, ws[WS_JG:WS_JG + N * N].reshape((N, N)), DP


@njit
def stage(z, t, tg, P, ws, out, mode):
    """Augmented right-hand side (out, N) and dU (ws[WS_DU:WS_DU + 4]) at (z, t); with mode 1,
    2 or 3 also the Jacobian of its model part (module docstring) for :func:`product`."""
    n, model, Q, R, Ut, Xt, Xdt, Pac = _unpack(P)
    N = 2 * n + 2
    n_az = int(P[P_NAZ])
    lco = z[2 * n + 1]
    X = np.empty(n)
    for i in range(n):
        X[i] = Xt[i] + Xdt[i] * t + z[i]
    U = np.empty(N_CONTROLS)
    du = ws[WS_DU:WS_DU + N_CONTROLS]
    rotor = ws[WS_ROTOR:WS_ROTOR + ROTOR_WS]
    hess = ws[WS_HESS:WS_HESS + 16].reshape((N_CONTROLS, N_CONTROLS))
    f, fx, fu = quasi_newton(X, t, z, n, model, R, Ut, Pac, n_az, lco, du, rotor, hess, U)
    for i in range(n):
        out[i] = f[i] - Xdt[i]
        s = 0.0
        for m in range(n):
            s += fx[m, i] * z[n + 1 + m]
        out[n + 1 + i] = -s
    e, g, Hs, Jg, DP = _views(ws, N)
    tracking_rhs(z, tg, P, n, Q, R, du, out, e, g, Hs)
    out[2 * n + 1] = 0.0
    if mode != 0:
        _model_jacobian(X, U, t, z, n, model, R, Pac, n_az, rotor, du, f, fx, fu, Jg, ws, mode)


@njit
def _model_jacobian(X, U, t, z, n, model, R, Pac, n_az, rotor, du, f, fx, fu, Jg, ws, mode):
    """Jg (N x N): the model part of dz'/dz (the tracking part is added in :func:`product`).

    Partial derivatives at fixed dU (Jd) and with respect to dU (Ju, N x 4); the control law's
    sensitivity dU_z (4 x N) from dH/du = 0:  A dU_z = -[Phi_ux, 0, f_u^T, R dU] with
    A = H_uu = Phi_uu + lco R. Then Jg = Jd + Ju dU_z. Gauss-Newton (mode 1): Phi = 0, so
    A = lco R and dU_z = -(lco R)^-1 [0, 0, f_u^T, R dU] (f_u held fixed); exact (mode 2):
    Phi = the second derivatives of lambda^T f (:func:`_second_derivatives`); segment_hessian
    (mode 3): Phi from the second derivatives T of the segment's first stage, weighted by this
    stage's costates.
    """
    N = 2 * n + 2
    lco = z[2 * n + 1]
    Jd = Jg
    for a in range(N):
        for b in range(N):
            Jd[a, b] = 0.0
    Ju = np.zeros((N, N_CONTROLS))
    A = np.zeros((N_CONTROLS, N_CONTROLS))
    rhs_u = np.zeros((N_CONTROLS, N))
    if mode >= 2:
        W = _second_derivatives(X, U, t, z, n, model, Pac, n_az, rotor, fx, fu, ws, mode)
        for i in range(n):
            for m in range(n):
                Jd[n + 1 + i, m] = -W[i, m]                  # -(lambda^T f)_xx
            for c in range(N_CONTROLS):
                Ju[n + 1 + i, c] = -W[i, n + c]              # -(lambda^T f)_xu
                rhs_u[c, i] = W[n + c, i]                    # (lambda^T f)_ux
        for a in range(N_CONTROLS):
            for b in range(N_CONTROLS):
                A[a, b] = W[n + a, n + b]
    for c in range(N_CONTROLS):
        A[c, c] += lco * R[c]
        rhs_u[c, 2 * n + 1] = R[c] * du[c]
        Ju[n, c] = R[c] * du[c]                              # d(1/2 dU^T R dU)/d dU
        for k in range(n):
            rhs_u[c, n + 1 + k] = fu[k, c]
    for i in range(n):
        for m in range(n):
            Jd[i, m] = fx[i, m]                              # dx'/dx
            Jd[n + 1 + m, n + 1 + i] = -fx[i, m]             # dlambda'/dlambda = -f_x^T
        for c in range(N_CONTROLS):
            Ju[i, c] = fu[i, c]                              # dx'/d dU
    duz = solve_or_nan(A, -rhs_u)
    Jg += Ju @ duz


@njit
def _second_derivatives(X, U, t, z, n, model, Pac, n_az, rotor, fx, fu, ws, mode):
    """W (n + 4, n + 4) = the second derivatives of lambda^T f over (X, U), sum_i lambda_i T_i,
    with the second derivatives T of f at this stage (mode 2) or at the segment's first stage
    (mode 3: computed there and kept in the workspace)."""
    m = n + N_CONTROLS
    N = 2 * n + 2
    o = WS_JG + N * N
    T = ws[o:o + n * m * m].reshape((n, m, m))
    if mode == 2 or ws[WS_TSET] == 0.0:
        _model_second_derivatives(X, U, t, n, model, Pac, n_az, rotor, fx, fu, T)
        ws[WS_TSET] = 1.0
    W = np.zeros((m, m))
    for i in range(n):
        li = z[n + 1 + i]
        if li != 0.0:
            for a in range(m):
                for b in range(m):
                    W[a, b] += li * T[i, a, b]
    return W


@njit
def product(z, P, ws, Phi, K, mode):
    """K = (dz'/dz) Phi: the model part Jg Phi plus the tracking terms."""
    n = int(P[P_N])
    N = 2 * n + 2
    oq = int(P[P_OFF_Q])
    Q = P[oq:oq + N_REDUCED]
    e, g, Hs, Jg, DP = _views(ws, N)
    K[:, :] = Jg @ Phi
    reduced_product(Phi, g, DP)
    tracking_product(z, n, Q, e, g, Hs, Phi, K, DP)


@njit
def _state_second_derivatives(X, U, t, n, model, Pac, n_az, rotor, fx, fu, T):
    """The state columns T[:, :, j] of :func:`_model_second_derivatives`."""
    K0 = np.empty((N_REDUCED, N_REDUCED))
    K1 = np.empty((N_REDUCED, N_REDUCED))
    for j in range(N_REDUCED):
        _kinematic_column(X, j, K0)
    rc = np.empty(rotor.shape[0])
    Xp = X.copy()
    for j in range(n):
        d = FD2_STEP * max(1.0, abs(X[j]))
        Xp[j] = X[j] + d
        d = Xp[j] - X[j]
        if _KINEMATIC_ONLY[j]:
            for k in range(N_REDUCED):
                _kinematic_column(Xp, k, K1)
            for i in range(6, N_REDUCED):
                for k in range(N_REDUCED):
                    T[i, k, j] = (K1[i, k] - K0[i, k]) / d
        else:
            rc[:] = rotor
            f1, fx1, fu1 = nonlinear_jacobians(Xp, U, t, Pac, model, n_az, rc)
            for i in range(n):
                for k in range(n):
                    T[i, k, j] = (fx1[i, k] - fx[i, k]) / d
                for c in range(N_CONTROLS):
                    T[i, n + c, j] = (fu1[i, c] - fu[i, c]) / d
        Xp[j] = X[j]


@njit
def _model_second_derivatives(X, U, t, n, model, Pac, n_az, rotor, fx, fu, T):
    """T (n, n + 4, n + 4): second derivatives of f over (X, U), T[i, a, b] = d2 f_i / da db.

    Forward differences (relative step FD2_STEP) of the exact (complex-step) Jacobians, one
    direction at a time: a state direction costs one f_x, f_u evaluation, a control direction
    one f_u (its state part from symmetry). The kinematics-only states (psi, x, y, h) enter
    through the kinematic rows alone, so their columns are differences of the kinematic Jacobian
    columns (nonzero for psi only). Symmetrised in (a, b). M3's rotor warm start is copied, so
    these evaluations do not change the integration's own warm starts.
    """
    m = n + N_CONTROLS
    for i in range(n):
        for a in range(m):
            for b in range(m):
                T[i, a, b] = 0.0
    _state_second_derivatives(X, U, t, n, model, Pac, n_az, rotor, fx, fu, T)
    rc = np.empty(rotor.shape[0])
    Up = U.copy()
    for c in range(N_CONTROLS):
        d = FD2_STEP * max(1.0, abs(U[c]))
        Up[c] = U[c] + d
        d = Up[c] - U[c]
        rc[:] = rotor
        fu1 = nonlinear_fu(X, Up, t, Pac, model, n_az, rc)
        for i in range(n):
            for a in range(N_CONTROLS):
                T[i, n + a, n + c] = (fu1[i, a] - fu[i, a]) / d
            for j in range(n):
                T[i, j, n + c] = T[i, n + c, j]      # f_xu = f_ux^T
        Up[c] = U[c]
    for i in range(n):
        for a in range(m):
            for b in range(a + 1, m):
                v = 0.5 * (T[i, a, b] + T[i, b, a])
                T[i, a, b] = v
                T[i, b, a] = v
