"""Numba kernels of the multiple-shooting solver for the nonlinear models M3 and M4.

Same augmented state and node layout as :mod:`rotorstudy.kernels.shooting` (the linear models)::

    z = [X (n), x_CO, lambda_x (n), lambda_CO]          N = 2 n + 2

and the same variables: ``x`` is the perturbation from the (moving) trim, so that boundary
conditions, warm starts and reports are shared with the linear models. The model is nonlinear
(M4: 21 states, the N/rev periodic model; M3: 12 states, quasi-static rotor), evaluated at the
full state ``X = X_trim + Xdot_trim t + x`` (Xdot_trim: the trim's kinematic rates, non-zero
for the earth positions). With ``U = U_trim + dU``::

    dU:        solves dH/du = f_u(X, U, t)^T lambda_x + lambda_CO R dU = 0 (quasi-Newton,
               Hessian estimate from the paper's lambda_CO R, Broyden-updated; _control_law)
    e          = d(x) - delta(t)        d: perturbation of the reduced vector (psi_dot exact)
    x'         = f(X, U, t) - Xdot_trim
    x_CO'      = 1/2 e^T Q e + 1/2 dU^T R dU
    lambda_x'  = -f_x(X, U, t)^T lambda_x - lambda_CO D(X)^T Q e       D = d xbar / dX
    lambda_CO' = 0

f_x and f_u are exact (complex step, :func:`rotorstudy.kernels.models.m4_jacobians`; M3 by the
implicit function theorem on its quasi-static rotor). ``tgt`` is the target change delta at
every half RK4 step (shape (2 NS NI + 1, 12)), as for the linear kernels.

The control law's iteration (dU and its Hessian estimate) and M3's quasi-static rotor iteration
(rotor state and its chord Jacobian) start at every stage from the previous stage's solution (at
a segment's start: dU = 0, lambda_CO R, and the trim rotor state stored in ``P``), so a segment's
integration depends on its start node only: finite-difference columns and repeated calls are
deterministic.

Segment Jacobians: forward differences of the segment integration (``segment_fd``, the paper's
way), or RK4's variational equations (``segment_variational``) in one of two modes:

- Gauss-Newton: the Jacobian of the augmented right-hand side *without* the costate-weighted
  second derivatives of the model, (lambda^T f)_xx, (lambda^T f)_xu and (lambda^T f)_uu, so
  that the control law's sensitivity is that of dU = -(lambda_CO R)^-1 f_u^T lambda_x with f_u
  held fixed. This is the Gauss-Newton Hessian of SQP: the Newton matrix is approximate, the
  residual exact, so the iteration converges linearly (measured: residual down 5-7x per
  iteration on the bob-up, much less on the slalom) to the exact solution. Where the dropped
  terms vanish (lambda = 0 along the segment) the blocks equal the exact derivative of the
  discrete segment map (tested).
- Exact: with those second derivatives, by forward differences (relative step FD2_STEP) of the
  exact complex-step first derivatives, at every RK4 stage; the control law's sensitivity from
  the implicit-function theorem on dH/du = 0 with H_uu = (lambda^T f)_uu + lambda_CO R. The
  blocks are the derivative of the discrete segment map to the differences' error (tested
  against central differences of the segment map at 60 kt), so Newton converges quadratically.
  A stage costs one more model Jacobian per non-kinematic state and one more f_u per control
  than a Gauss-Newton stage. Limit: near hover the model depends on the in-plane advance ratio
  mu = |v| (wake skew), a cone at mu = 0, so second derivatives there are ill-defined; the
  blocks of the short hover bob-up are within 7e-4 of central differences (measured), still
  enough for 5-6 Newton iterations on the hover bob-up (Fig. 9).

One flat problem array ``P`` (named offsets below) carries everything, the aircraft parameter
array included, so the segment kernels have the signatures of the linear ones. Everything runs
per segment in parallel (``prange``); each segment writes only its own rows, so results are
bit-identical from run to run.
"""
import numpy as np
from numba import prange

from .jit import jit, njit
from .models import (
    _KINEMATIC_ONLY, _kinematic_column, m3_fu_ws, m3_jacobians_ws, m4_fu, m4_jacobians,
    solve_or_nan,
)

P_N = 0          # number of model states n (12 or 21)
P_MODEL = 1      # 3 or 4
P_NI = 2         # RK4 steps per segment
P_H = 3          # RK4 step [s]
P_NAZ = 4        # azimuth samples per blade passage (M3 rotor averages)
P_OFF_Q = 5      # offset of diag Q (12)
P_OFF_R = 6      # offset of diag R (4)
P_OFF_UT = 7     # offset of the trim controls (4)
P_OFF_XT = 8     # offset of the trim state (n)
P_OFF_XDT = 9    # offset of the trim's state rates (n)
P_PSIDOT_T = 10  # psi_dot at trim [rad/s]
P_OFF_ROT = 11   # offset of the trim rotor state (6: inflow, flap) for M3's warm start
P_OFF_AC = 12    # offset of the aircraft parameter array
P_LEN_AC = 13    # its length
HEADER = 14

N_REDUCED = 12
N_CONTROLS = 4
I_Q, I_R, I_PHI, I_TH = 4, 5, 6, 7


@njit
def _unpack(P):
    n = int(P[P_N])
    oq, orr, out_ = int(P[P_OFF_Q]), int(P[P_OFF_R]), int(P[P_OFF_UT])
    oxt, oxd = int(P[P_OFF_XT]), int(P[P_OFF_XDT])
    return (n, int(P[P_MODEL]), P[oq:oq + N_REDUCED], P[orr:orr + N_CONTROLS], P[out_:out_ + 4],
            P[oxt:oxt + n], P[oxd:oxd + n])


@njit
def _aircraft(P):
    o = int(P[P_OFF_AC])
    return P[o:o + int(P[P_LEN_AC])]


@njit
def _model_jac(X, U, t, Pac, model, n_az, rotor):
    if model == 4:
        return m4_jacobians(X, U, t, Pac)
    return m3_jacobians_ws(X, U, Pac, n_az, rotor[:6], _rotor_jacobian(rotor))


@njit
def _model_fu(X, U, t, Pac, model, n_az, rotor):
    if model == 4:
        return m4_fu(X, U, t, Pac)
    return m3_fu_ws(X, U, Pac, n_az, rotor[:6], _rotor_jacobian(rotor))


#: warm-start workspace of a segment: M3's rotor state (6) and rotor Jacobian (36, row-major),
#: up to ROTOR_WS; then the control law's Hessian estimate (16, row-major), up to WS_LEN
ROTOR_WS = 42
WS_LEN = ROTOR_WS + N_CONTROLS * N_CONTROLS


@njit
def _rotor_jacobian(rotor):
    return rotor[6:ROTOR_WS].reshape((6, 6))


@njit
def _segment_workspace(P, N):
    """Scratch arrays of one segment's integration, with the warm starts of its first stage:
    RK4 work (3, N), dU (4), recorded dU (1, 4), the rotor/Hessian workspace (WS_LEN)."""
    du = np.empty(N_CONTROLS)
    rotor = np.empty(WS_LEN)
    _fresh(P, du, rotor)
    return np.empty((3, N)), du, np.empty((1, N_CONTROLS)), rotor


@njit
def _fresh(P, du, rotor):
    """Warm starts at the start of a segment: dU = 0 and M3's rotor at its trim state."""
    orot = int(P[P_OFF_ROT])
    for c in range(N_CONTROLS):
        du[c] = 0.0
    for i in range(6):
        rotor[i] = P[orot + i]
    for i in range(6, WS_LEN):
        rotor[i] = 0.0          # no rotor Jacobian nor Hessian estimate yet


@njit
def rhs(z, t, tg, P, out, du):
    """Augmented right-hand side at (z, t) with target change tg (12); dU written to du (4).

    Standalone: the control law starts from dU = 0 and M3's rotor from its trim state."""
    work, du0, dus, rotor = _segment_workspace(P, z.shape[0])
    _stage(z, t, tg, P, out, du0, rotor, np.empty((1, 1)), 0)
    du[:] = du0


@njit
def _hu(fu, z, n, lco, R, du, out):
    """dH/du = f_u^T lambda_x + lco R du (4) into out; returns max |out|."""
    big = 0.0
    for c in range(N_CONTROLS):
        v = lco * R[c] * du[c]
        for i in range(n):
            v += fu[i, c] * z[n + 1 + i]
        out[c] = v
        big = max(big, abs(v))
    return big


@njit
def _control_law(X, t, z, n, model, R, Ut, Pac, n_az, lco, du, ws, U):
    """Solve dH/du = f_u(X, U)^T lambda_x + lco R du = 0 for du (in place, warm-started), and
    return the model's f, f_x, f_u at the solution.

    Quasi-Newton in 4 unknowns: the Hessian estimate B starts as the paper's lco R (first stage
    of a segment) or as the previous stage's B, and is Broyden-updated after every step; each
    step needs f_u alone. Once a step is below 1e-7 max(|du|, 1e-5 rad) the full Jacobians are
    evaluated, and their f_u checks the step: done when the check step is below 1e-11 of that
    size, else that step is taken and the check repeated. A singular or non-finite B falls back
    to lco R.
    """
    B = ws[ROTOR_WS:WS_LEN].reshape((N_CONTROLS, N_CONTROLS))
    if B[0, 0] == 0.0:
        for a in range(N_CONTROLS):
            for b in range(N_CONTROLS):
                B[a, b] = lco * R[a] if a == b else 0.0
    rotor = ws[:ROTOR_WS]
    hu = np.empty(N_CONTROLS)
    hu_old = np.empty(N_CONTROLS)
    step = np.zeros(N_CONTROLS)
    have_old = False
    for it in range(30):
        for c in range(N_CONTROLS):
            U[c] = Ut[c] + du[c]
        fu = _model_fu(X, U, t, Pac, model, n_az, rotor)
        _hu(fu, z, n, lco, R, du, hu)
        if have_old:
            _broyden(B, step, hu, hu_old)
        big = _quasi_newton_step(B, hu, step, lco, R)
        for c in range(N_CONTROLS):
            du[c] += step[c]
            hu_old[c] = hu[c]
        have_old = True
        if big < 1e-7 * _size(du) or not np.isfinite(big):
            break
    done = False
    for it in range(10):
        for c in range(N_CONTROLS):
            U[c] = Ut[c] + du[c]
        f, fx, fu = _model_jac(X, U, t, Pac, model, n_az, rotor)
        _hu(fu, z, n, lco, R, du, hu)
        _broyden(B, step, hu, hu_old)
        big = _quasi_newton_step(B, hu, step, lco, R)
        if big < 1e-11 * _size(du):
            done = True
            break
        if not np.isfinite(big):
            break
        for c in range(N_CONTROLS):
            du[c] += step[c]
            hu_old[c] = hu[c]
    if not done:
        # no stationary point of H in u near here (or it is not reached): the state derivative
        # becomes NaN, so the solve ends with "integration blew up" instead of going on with an
        # unconverged control law
        for i in range(f.shape[0]):
            f[i] = np.nan
    return f, fx, fu


@njit
def _size(du):
    """max |du| floored at 1e-5 rad (0.0006 deg): the control law's tolerances are relative to it,
    so that the tiny du of a finite-difference column in lambda is still resolved."""
    m = 1e-5
    for c in range(N_CONTROLS):
        m = max(m, abs(du[c]))
    return m


@njit
def _broyden(B, s, hu, hu_old):
    """Broyden's update of the Hessian estimate B with the step s and the change of dH/du."""
    ss = 0.0
    for c in range(N_CONTROLS):
        ss += s[c] * s[c]
    if not ss > 0.0:
        return
    for a in range(N_CONTROLS):
        r = hu[a] - hu_old[a]
        for b in range(N_CONTROLS):
            r -= B[a, b] * s[b]
        for b in range(N_CONTROLS):
            B[a, b] += r * s[b] / ss


@njit
def _quasi_newton_step(B, hu, step, lco, R):
    """step = -B^-1 hu (B reset to lco R if singular or the step not finite); returns max|step|."""
    if not np.isfinite(hu).all():
        for c in range(N_CONTROLS):
            step[c] = np.nan
        return np.nan
    sol = solve_or_nan(B, -hu)
    if not np.isfinite(sol).all():
        for a in range(N_CONTROLS):
            for b in range(N_CONTROLS):
                B[a, b] = lco * R[a] if a == b else 0.0
        sol = -hu / (lco * R)
    big = 0.0
    for c in range(N_CONTROLS):
        step[c] = sol[c]
        big = max(big, abs(sol[c]))
    return big


@njit
def _stage(z, t, tg, P, out, du, rotor, Jg, mode):
    """Augmented right-hand side (out, N) and dU (du, 4) at (z, t); with ``mode`` 1 also its
    Gauss-Newton Jacobian Jg (N, N) = d out / d z without the lambda-weighted second derivatives
    of the model (module docstring), with ``mode`` 2 the exact one (those second derivatives by
    forward differences of exact first derivatives, :func:`_lagrangian_hessian`).

    ``du`` and ``rotor`` (the workspace of WS_LEN: M3's rotor state and rotor Jacobian, the
    control law's Hessian estimate) enter as the warm starts of the control law and of M3's
    rotor iteration (the previous stage's values) and leave with the solution.
    """
    n, model, Q, R, Ut, Xt, Xdt = _unpack(P)
    Pac = _aircraft(P)
    n_az = int(P[P_NAZ])
    lco = z[2 * n + 1]
    X = np.empty(n)
    for i in range(n):
        X[i] = Xt[i] + Xdt[i] * t + z[i]
    U = np.empty(N_CONTROLS)
    f, fx, fu = _control_law(X, t, z, n, model, R, Ut, Pac, n_az, lco, du, rotor, U)
    # reduced vector and its derivative (psi_dot = (q sin phi + r cos phi) / cos theta)
    q, r, phi, th = X[I_Q], X[I_R], X[I_PHI], X[I_TH]
    sf, cf, ct = np.sin(phi), np.cos(phi), np.cos(th)
    tt = np.tan(th)
    psid = (q * sf + r * cf) / ct
    e = np.empty(N_REDUCED)
    for k in range(N_REDUCED):
        e[k] = (psid - P[P_PSIDOT_T] if k == 5 else z[k]) - tg[k]
    fc = 0.0
    for k in range(N_REDUCED):
        fc += Q[k] * e[k] * e[k]
    for c in range(N_CONTROLS):
        fc += R[c] * du[c] * du[c]
    for i in range(n):
        out[i] = f[i] - Xdt[i]
        s = 0.0
        for m in range(n):
            s += fx[m, i] * z[n + 1 + m]
        out[n + 1 + i] = -s
    out[n] = 0.5 * fc
    # D^T Q e: row k of D is the unit vector e_k (k != 5) or the gradient of psi_dot (k = 5)
    g5 = np.zeros(n)
    g5[I_Q] = sf / ct
    g5[I_R] = cf / ct
    g5[I_PHI] = (q * cf - r * sf) / ct
    g5[I_TH] = psid * tt
    for k in range(N_REDUCED):
        if k != 5:
            out[n + 1 + k] -= lco * Q[k] * e[k]
    w5 = lco * Q[5] * e[5]
    for i in (I_Q, I_R, I_PHI, I_TH):
        out[n + 1 + i] -= w5 * g5[i]
    out[2 * n + 1] = 0.0
    if mode == 0:
        return
    N = 2 * n + 2
    # Partial derivatives at fixed dU (Jd, N x N) and with respect to dU (Ju, N x 4); the control
    # law's sensitivity dU_z (4 x N) from dH/du = 0:  A dU_z = -[Phi_ux, 0, f_u^T, R dU] with
    # A = H_uu = Phi_uu + lco R. Then Jg = Jd + Ju dU_z. Gauss-Newton (mode 1): Phi = 0, so
    # A = lco R and dU_z = -(lco R)^-1 [0, 0, f_u^T, R dU] (f_u held fixed); exact (mode 2):
    # Phi = the second derivatives of lambda^T f (:func:`_lagrangian_hessian`).
    Jd = Jg
    for a in range(N):
        for b in range(N):
            Jd[a, b] = 0.0
    Ju = np.zeros((N, N_CONTROLS))
    A = np.zeros((N_CONTROLS, N_CONTROLS))
    rhs_u = np.zeros((N_CONTROLS, N))
    if mode == 2:
        W = _lagrangian_hessian(X, U, t, z, n, model, Pac, n_az, rotor, fx, fu)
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
    # cost row: d(1/2 e^T Q e)/dx = (D^T Q e)^T
    for k in range(N_REDUCED):
        if k != 5:
            Jd[n, k] += Q[k] * e[k]
    for i in (I_Q, I_R, I_PHI, I_TH):
        Jd[n, i] += Q[5] * e[5] * g5[i]
    # costate rows: -lco (D^T Q D + Q_5 e_5 Hess psi_dot) and -D^T Q e for lco
    for k in range(N_REDUCED):
        if k != 5:
            Jd[n + 1 + k, k] -= lco * Q[k]
            Jd[n + 1 + k, 2 * n + 1] -= Q[k] * e[k]
    idx = (I_Q, I_R, I_PHI, I_TH)
    for a in idx:
        Jd[n + 1 + a, 2 * n + 1] -= Q[5] * e[5] * g5[a]
        for b in idx:
            Jd[n + 1 + a, b] -= lco * Q[5] * g5[a] * g5[b]
    # Hessian of psi_dot over (q, r, phi, theta)
    hqp, hqt = cf / ct, sf / ct * tt
    hrp, hrt = -sf / ct, cf / ct * tt
    hpp, hpt = -psid, (q * cf - r * sf) / ct * tt
    htt = psid * (tt * tt + 1.0 / (ct * ct))
    H = np.zeros((4, 4))
    H[0, 2] = H[2, 0] = hqp
    H[0, 3] = H[3, 0] = hqt
    H[1, 2] = H[2, 1] = hrp
    H[1, 3] = H[3, 1] = hrt
    H[2, 2] = hpp
    H[2, 3] = H[3, 2] = hpt
    H[3, 3] = htt
    for a in range(4):
        for b in range(4):
            Jd[n + 1 + idx[a], idx[b]] -= w5 * H[a, b]
    Jg += Ju @ duz


#: relative forward-difference step of the second derivatives in the exact blocks: truncation
#: error ~ step relative, rounding and M3's rotor-solve noise (scaled residual 1e-12) ~ 1e-12 /
#: step; either way far below what Newton's quadratic convergence needs
FD2_STEP = 1e-6


@njit
def _phi_gradient(fx, fu, z, n, g):
    """g = [f_x^T lambda_x; f_u^T lambda_x] (n + 4), the gradient of lambda^T f."""
    for j in range(n):
        s = 0.0
        for i in range(n):
            s += fx[i, j] * z[n + 1 + i]
        g[j] = s
    for c in range(N_CONTROLS):
        s = 0.0
        for i in range(n):
            s += fu[i, c] * z[n + 1 + i]
        g[n + c] = s


@njit
def _kinematic_gradient(X, z, n, g):
    """Gradient over the 12 body states of lambda^T (kinematic rows 6-11), from the exact
    kinematic Jacobian columns (:func:`rotorstudy.kernels.models._kinematic_column`)."""
    K = np.empty((N_REDUCED, N_REDUCED))
    for j in range(N_REDUCED):
        _kinematic_column(X, j, K)
    for j in range(N_REDUCED):
        s = 0.0
        for i in range(6, N_REDUCED):
            s += K[i, j] * z[n + 1 + i]
        g[j] = s


@njit
def _lagrangian_hessian(X, U, t, z, n, model, Pac, n_az, ws, fx, fu):
    """Second derivatives W (n + 4, n + 4) of phi = lambda_x^T f(X, U) over (X, U).

    Forward differences of phi's exact (complex-step) gradient, one direction at a time: a
    state direction costs one f_x, f_u evaluation, a control direction one f_u (its f_x part
    comes from symmetry). The kinematics-only states (psi, x, y, h) enter through the
    kinematic rows alone, so their columns are differences of the kinematic gradient (nonzero
    for psi only). Symmetrised. M3's rotor warm start is copied, so these evaluations do not
    change the integration's own warm starts.
    """
    m = n + N_CONTROLS
    W = np.zeros((m, m))
    g0 = np.empty(m)
    g1 = np.empty(m)
    _phi_gradient(fx, fu, z, n, g0)
    k0 = np.empty(N_REDUCED)
    k1 = np.empty(N_REDUCED)
    _kinematic_gradient(X, z, n, k0)
    wsc = np.empty(ws.shape[0])
    Xp = X.copy()
    for j in range(n):
        d = FD2_STEP * max(1.0, abs(X[j]))
        Xp[j] = X[j] + d
        d = Xp[j] - X[j]
        if _KINEMATIC_ONLY[j]:
            _kinematic_gradient(Xp, z, n, k1)
            for i in range(N_REDUCED):
                W[i, j] = (k1[i] - k0[i]) / d
        else:
            wsc[:] = ws
            f1, fx1, fu1 = _model_jac(Xp, U, t, Pac, model, n_az, wsc)
            _phi_gradient(fx1, fu1, z, n, g1)
            for i in range(m):
                W[i, j] = (g1[i] - g0[i]) / d
        Xp[j] = X[j]
    Up = U.copy()
    for c in range(N_CONTROLS):
        d = FD2_STEP * max(1.0, abs(U[c]))
        Up[c] = U[c] + d
        d = Up[c] - U[c]
        wsc[:] = ws
        fu1 = _model_fu(X, Up, t, Pac, model, n_az, wsc)
        for a in range(N_CONTROLS):
            s = 0.0
            for i in range(n):
                s += fu1[i, a] * z[n + 1 + i]
            W[n + a, n + c] = (s - g0[n + a]) / d
        for j in range(n):
            W[j, n + c] = W[n + c, j]                # (lambda^T f)_xu = (lambda^T f)_ux^T
        Up[c] = U[c]
    for a in range(m):
        for b in range(a + 1, m):
            v = 0.5 * (W[a, b] + W[b, a])
            W[a, b] = v
            W[b, a] = v
    return W


@njit
def _integrate(z, first_step, ni, h, tgt, P, work, du, rotor, dus, record):
    """RK4 over ni steps from global step first_step, in place. dus (ni, 4) gets dU at step
    starts when record is True; du and rotor carry the warm starts from stage to stage.
    Returns False if the state became non-finite."""
    return _rk4(z, first_step, ni, h, tgt, P, work, du, rotor, dus, record, np.empty((1, 1)), 0)


@jit(parallel=True)
def segment_ends(Z, P, tgt, ends):
    """End states z(t_{j+1}; t_j, Z_j) of every segment (NaN rows where integration blew up)."""
    ns = Z.shape[0] - 1
    ni = int(P[P_NI])
    N = Z.shape[1]
    for j in prange(ns):
        z = Z[j].copy()
        work, du, dus, rotor = _segment_workspace(P, N)
        ok = _integrate(z, j * ni, ni, P[P_H], tgt, P, work, du, rotor, dus, False)
        if not ok:
            z[:] = np.nan
        ends[j] = z


@njit
def _rk4(z, first_step, ni, h, tgt, P, work, du, rotor, dus, record, Phi, mode):
    """RK4 over ni steps from global step first_step, z in place; with ``mode`` 1 or 2 also the
    variational equations of that block mode (:func:`_stage`): Phi (N, N) from the identity to
    the RK4 map's derivative (with the Gauss-Newton mode's dropped terms left out); mode 0 leaves
    Phi alone. dus (ni, 4) gets dU at step starts when record is True; du and rotor carry the
    warm starts from stage to stage. Returns False if the state became non-finite."""
    N = z.shape[0]
    kz, zs, acc = work[0], work[1], work[2]
    M = N if mode else 1                    # no matrices without variational equations
    Jg = np.empty((M, M))
    Ps = np.empty((M, M))
    Kacc = np.empty((M, M))
    if mode:
        for a in range(N):
            for b in range(N):
                Phi[a, b] = 1.0 if a == b else 0.0
    for i in range(ni):
        s = first_step + i
        t0 = s * h
        for a in range(N):
            zs[a] = z[a]
        if mode:
            Ps[:, :] = Phi
        for stage in range(4):
            if stage == 0:
                ts, k2 = t0, 2 * s
            elif stage == 3:
                ts, k2 = t0 + h, 2 * s + 2
            else:
                ts, k2 = t0 + 0.5 * h, 2 * s + 1
            _stage(zs, ts, tgt[k2], P, kz, du, rotor, Jg, mode)
            if record and stage == 0:
                for c in range(N_CONTROLS):
                    dus[i, c] = du[c]
            w = 1.0 if stage == 0 or stage == 3 else 2.0
            c = 0.5 * h if stage < 2 else h
            for a in range(N):
                if stage == 0:
                    acc[a] = kz[a]
                else:
                    acc[a] += w * kz[a]
                if stage < 3:
                    zs[a] = z[a] + c * kz[a]
            if mode:
                K = Jg @ Ps
                for a in range(N):
                    for b in range(N):
                        if stage == 0:
                            Kacc[a, b] = K[a, b]
                        else:
                            Kacc[a, b] += w * K[a, b]
                        if stage < 3:
                            Ps[a, b] = Phi[a, b] + c * K[a, b]
        total = 0.0
        for a in range(N):
            z[a] += (h / 6.0) * acc[a]
            total += z[a]
        if mode:
            for a in range(N):
                for b in range(N):
                    Phi[a, b] += (h / 6.0) * Kacc[a, b]
        if not np.isfinite(total):
            return False
    return True


#: block modes of :func:`segment_variational`
GAUSS_NEWTON, EXACT = 1, 2


@jit(parallel=True)
def segment_variational(Z, P, tgt, ends, G, mode):
    """End states and segment Jacobians G_j (NS, N, N) in one pass, by RK4's variational
    equations: ``mode`` GAUSS_NEWTON leaves out the lambda-weighted second derivatives of the
    model (and of f_u in the control law), EXACT includes them (module docstring)."""
    ns = Z.shape[0] - 1
    ni = int(P[P_NI])
    N = Z.shape[1]
    for j in prange(ns):
        z = Z[j].copy()
        work, du, dus, rotor = _segment_workspace(P, N)
        Phi = np.empty((N, N))
        ok = _rk4(z, j * ni, ni, P[P_H], tgt, P, work, du, rotor, dus, False, Phi, mode)
        if not ok:
            z[:] = np.nan
            Phi[:, :] = np.nan
        ends[j] = z
        G[j] = Phi


@jit(parallel=True)
def segment_fd(Z, P, tgt, steps, base, G):
    """Segment Jacobians by forward differences of the segment integration (the paper's way):
    N integrations of every segment beyond the residual's."""
    ns = Z.shape[0] - 1
    N = Z.shape[1]
    ni = int(P[P_NI])
    for j in prange(ns):
        z = np.empty(N)
        for c in range(N):
            for a in range(N):
                z[a] = Z[j, a]
            z[c] = Z[j, c] + steps[j, c]
            dz = z[c] - Z[j, c]
            work, du, dus, rotor = _segment_workspace(P, N)    # the same start for every column
            ok = _integrate(z, j * ni, ni, P[P_H], tgt, P, work, du, rotor, dus, False)
            for a in range(N):
                G[j, a, c] = (z[a] - base[j, a]) / dz if ok else np.nan


@jit(parallel=True)
def segment_trajectories(Z, P, tgt, traj, ctrl):
    """z and dU at every integration point but the last: rows j NI + i, i < NI, of every segment."""
    ns = Z.shape[0] - 1
    ni = int(P[P_NI])
    N = Z.shape[1]
    for j in prange(ns):
        z = Z[j].copy()
        work, du, dus, rotor = _segment_workspace(P, N)
        for i in range(ni):
            s = j * ni + i
            traj[s] = z
            _integrate(z, s, 1, P[P_H], tgt, P, work, du, rotor, dus, True)
            ctrl[s] = dus[0]


@njit
def controls_at(z, t, tg, P):
    """dU (4) at one point from the control law (Newton on dH/du = 0)."""
    out = np.empty(z.shape[0])
    du = np.empty(N_CONTROLS)
    rhs(z, t, tg, P, out, du)
    return du
