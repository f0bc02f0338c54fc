"""Numba kernels of the multiple-shooting solver for the nonlinear models M3 and M4.

Same augmented state and node layout as :mod:`rotorstudy.kernels.shooting` (the linear models)::

    z = [X (n), x_CO, lambda_x (n), lambda_CO]          N = 2 n + 2

and the same variables: ``x`` is the perturbation from the (moving) trim, so that boundary
conditions, warm starts and reports are shared with the linear models. The model is nonlinear
(M4: 21 states, the N/rev periodic model; M3: 12 states, quasi-static rotor), evaluated at the
full state ``X = X_trim + Xdot_trim t + x`` (Xdot_trim: the trim's kinematic rates, non-zero
for the earth positions). With ``U = U_trim + dU``::

    dU:        Newton on dH/du = f_u(X, U, t)^T lambda_x + lambda_CO R dU = 0 with the Hessian
               approximated by lambda_CO R (the paper's choice), from dU = 0, to |step| < 1e-12
    e          = d(x) - delta(t)        d: perturbation of the reduced vector (psi_dot exact)
    x'         = f(X, U, t) - Xdot_trim
    x_CO'      = 1/2 e^T Q e + 1/2 dU^T R dU
    lambda_x'  = -f_x(X, U, t)^T lambda_x - lambda_CO D(X)^T Q e       D = d xbar / dX
    lambda_CO' = 0

f_x and f_u are exact (complex step, :func:`rotorstudy.kernels.models.m4_jacobians`; M3 by the
implicit function theorem on its quasi-static rotor). ``tgt`` is the target change delta at
every half RK4 step (shape (2 NS NI + 1, 12)), as for the linear kernels.

M3's quasi-static rotor is solved at every stage from the trim rotor state (stored in ``P``):
stateless, so finite-difference columns and repeated calls are deterministic.

One flat problem array ``P`` (named offsets below) carries everything, the aircraft parameter
array included, so the segment kernels have the signatures of the linear ones. Everything runs
per segment in parallel (``prange``); each segment writes only its own rows, so results are
bit-identical from run to run. Only forward-difference segment Jacobians are offered here.
"""
import numpy as np
from numba import prange

from .jit import jit, njit
from .models import m3_jacobians, m4_jacobians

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
    return m3_jacobians(X, U, Pac, n_az, rotor)


@njit
def rhs(z, t, tg, P, out, du):
    """Augmented right-hand side at (z, t) with target change tg (12); dU written to du (4)."""
    n, model, Q, R, Ut, Xt, Xdt = _unpack(P)
    Pac = _aircraft(P)
    n_az = int(P[P_NAZ])
    orot = int(P[P_OFF_ROT])
    rotor = P[orot:orot + 6].copy()
    lco = z[2 * n + 1]
    X = np.empty(n)
    for i in range(n):
        X[i] = Xt[i] + Xdt[i] * t + z[i]
    U = np.empty(N_CONTROLS)
    for c in range(N_CONTROLS):
        du[c] = 0.0
    f = np.empty(n)
    fx = np.empty((n, n))
    fu = np.empty((n, N_CONTROLS))
    for it in range(10):
        for c in range(N_CONTROLS):
            U[c] = Ut[c] + du[c]
        f, fx, fu = _model_jac(X, U, t, Pac, model, n_az, rotor)
        big = 0.0
        for c in range(N_CONTROLS):
            hu = lco * R[c] * du[c]
            for i in range(n):
                hu += fu[i, c] * z[n + 1 + i]
            step = -hu / (lco * R[c])
            du[c] += step
            big = max(big, abs(step))
        if big < 1e-12 or not np.isfinite(big):
            break
    # reduced vector and its derivative (psi_dot = (q sin phi + r cos phi) / cos theta)
    q, r, phi, th = X[I_Q], X[I_R], X[I_PHI], X[I_TH]
    sf, cf, ct = np.sin(phi), np.cos(phi), np.cos(th)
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
    for k in range(N_REDUCED):
        if k != 5:
            out[n + 1 + k] -= lco * Q[k] * e[k]
    w5 = lco * Q[5] * e[5]
    out[n + 1 + I_Q] -= w5 * sf / ct
    out[n + 1 + I_R] -= w5 * cf / ct
    out[n + 1 + I_PHI] -= w5 * (q * cf - r * sf) / ct
    out[n + 1 + I_TH] -= w5 * psid * np.tan(th)
    out[2 * n + 1] = 0.0


@njit
def _integrate(z, first_step, ni, h, tgt, P, work, du, dus, record):
    """RK4 over ni steps from global step first_step, in place. dus (ni, 4) gets dU at step
    starts when record is True. Returns False if the state became non-finite."""
    N = z.shape[0]
    kz, zs, acc = work[0], work[1], work[2]
    for i in range(ni):
        s = first_step + i
        t0 = s * h
        rhs(z, t0, tgt[2 * s], P, kz, du)
        if record:
            for c in range(N_CONTROLS):
                dus[i, c] = du[c]
        for c in range(N):
            acc[c] = kz[c]
            zs[c] = z[c] + 0.5 * h * kz[c]
        rhs(zs, t0 + 0.5 * h, tgt[2 * s + 1], P, kz, du)
        for c in range(N):
            acc[c] += 2.0 * kz[c]
            zs[c] = z[c] + 0.5 * h * kz[c]
        rhs(zs, t0 + 0.5 * h, tgt[2 * s + 1], P, kz, du)
        for c in range(N):
            acc[c] += 2.0 * kz[c]
            zs[c] = z[c] + h * kz[c]
        rhs(zs, t0 + h, tgt[2 * s + 2], P, kz, du)
        total = 0.0
        for c in range(N):
            z[c] += (h / 6.0) * (acc[c] + kz[c])
            total += z[c]
        if not np.isfinite(total):
            return False
    return True


@jit(parallel=True)
def segment_ends(Z, P, tgt, ends):
    """End states z(t_{j+1}; t_j, Z_j) of every segment (NaN rows where integration blew up)."""
    ns = Z.shape[0] - 1
    ni = int(P[P_NI])
    N = Z.shape[1]
    for j in prange(ns):
        z = Z[j].copy()
        work = np.empty((3, N))
        du = np.empty(N_CONTROLS)
        dus = np.empty((1, N_CONTROLS))
        ok = _integrate(z, j * ni, ni, P[P_H], tgt, P, work, du, dus, False)
        if not ok:
            z[:] = np.nan
        ends[j] = z


@jit(parallel=True)
def segment_fd(Z, P, tgt, steps, base, G):
    """Segment Jacobians by forward differences of the segment integration (the paper's way):
    N integrations of every segment beyond the residual's."""
    ns = Z.shape[0] - 1
    N = Z.shape[1]
    ni = int(P[P_NI])
    for j in prange(ns):
        z = np.empty(N)
        work = np.empty((3, N))
        du = np.empty(N_CONTROLS)
        dus = np.empty((1, N_CONTROLS))
        for c in range(N):
            for a in range(N):
                z[a] = Z[j, a]
            z[c] = Z[j, c] + steps[j, c]
            dz = z[c] - Z[j, c]
            ok = _integrate(z, j * ni, ni, P[P_H], tgt, P, work, du, dus, False)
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
        work = np.empty((3, N))
        du = np.empty(N_CONTROLS)
        dus = np.empty((1, N_CONTROLS))
        for i in range(ni):
            s = j * ni + i
            traj[s] = z
            _integrate(z, s, 1, P[P_H], tgt, P, work, du, dus, True)
            ctrl[s] = dus[0]


@njit
def controls_at(z, t, tg, P):
    """dU (4) at one point from the control law (Newton on dH/du = 0)."""
    out = np.empty(z.shape[0])
    du = np.empty(N_CONTROLS)
    rhs(z, t, tg, P, out, du)
    return du
