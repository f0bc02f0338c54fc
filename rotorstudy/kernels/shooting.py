"""Numba kernels of the multiple-shooting solver for the linear models M1 and M2 (DESIGN §7).

The augmented state of the two-point boundary-value problem (paper Eq. 6, Mayer form) is::

    z = [x (n), x_CO, lambda_x (n), lambda_CO]          N = 2 n + 2 entries

with ``x`` the perturbation of the model's states from trim, ``x_CO`` the cost state and
``lambda`` the costates. Its right-hand side, with the controls eliminated by ∂H/∂u = 0::

    u         = -(lambda_CO R)^-1 B^T lambda_x          (clipped to [lo, hi] if limits are on)
    e         = d(x) - delta(t)                         reduced-state tracking error (12)
    x'        = A x + B u
    x_CO'     = 1/2 e^T Q e + 1/2 u^T R u
    lambda_x' = -A^T lambda_x - lambda_CO D(x)^T Q e     D = ∂d/∂x
    lambda_CO'= 0

``d(x)`` is the perturbation of the reduced rigid-body vector of the cost
(u v w p q psi_dot phi theta psi x_E y_N h), equal to the state perturbation except for
``psi_dot = (q sin phi + r cos phi)/cos theta`` evaluated on the full state (trim + x), or its
first-order Taylor expansion about trim (``P[P_EXACT] == 0``). ``delta(t)`` is the manoeuvre's
change of the target from the (moving) trim.

Everything is a pure function of float64 arrays. Problem data travel in one flat parameter array
``P`` built by :meth:`rotorstudy.ocp.TrackingProblem.kernel_params`, with the named offsets below;
the target change ``delta`` comes as an array ``tgt`` of shape (2 NS NI + 1, 12) sampled at every
half RK4 step, ``tgt[2 k]`` at ``t_k = k h`` and ``tgt[2 k + 1]`` at ``t_k + h/2``.

RK4 is the classical four-stage scheme with a fixed step ``h``; the controls are recomputed from
the costates at every stage (they are a function of z, so the augmented system is an ODE).
The exact segment Jacobian integrates the variational equation Φ' = (∂ż/∂z) Φ with the same RK4
stages ("internal numerical differentiation"), so it is the exact derivative of the discrete
segment map, and agrees with a finite difference of that map to the difference's own accuracy.

:func:`segments` runs all segments in parallel (``numba.prange``; the only kernel compiled with
``parallel=True``); each segment writes only its own rows of the outputs (no reductions across
threads), so results are bit-identical from run to run and for any number of threads.
"""
import numpy as np
from numba import prange

from .jit import jit, njit

# ---- header of the flat parameter array P (named offsets) ------------------------------------
P_N = 0          # number of model states n
P_NI = 1         # RK4 steps per segment
P_H = 2          # RK4 step [s]
P_EXACT = 3      # 1: psi_dot from the full state (exact); 0: first-order Taylor expansion
P_CLIP = 4       # 1: clip the controls to [lo, hi]
P_QT = 5         # trim pitch rate q [rad/s]
P_RT = 6         # trim yaw rate r [rad/s]
P_PHIT = 7       # trim roll angle phi [rad]
P_THT = 8        # trim pitch angle theta [rad]
P_PSIDOT_T = 9   # psi_dot at trim [rad/s]
P_GRAD_T = 10    # 4 entries: ∂psi_dot/∂(q, r, phi, theta) at trim
P_OFF_A = 14     # offset of A (n x n, row-major)
P_OFF_B = 15     # offset of B (n x 4, row-major)
P_OFF_Q = 16     # offset of the diagonal of Q (12)
P_OFF_R = 17     # offset of the diagonal of R (4)
P_OFF_LO = 18    # offset of the lower control limits (4, perturbation from trim) [rad]
P_OFF_HI = 19    # offset of the upper control limits (4, perturbation from trim) [rad]
HEADER = 20

N_REDUCED = 12
N_CONTROLS = 4
I_PSIDOT = 5     # index of psi_dot in the reduced vector; reduced k != 5 is state k
I_Q = 4          # state indices of q, r, phi, theta (psi_dot depends on these four, contiguous)


@njit
def _unpack(P):
    n = int(P[P_N])
    oa, ob, oq, orr = int(P[P_OFF_A]), int(P[P_OFF_B]), int(P[P_OFF_Q]), int(P[P_OFF_R])
    olo, ohi = int(P[P_OFF_LO]), int(P[P_OFF_HI])
    A = P[oa:oa + n * n].reshape((n, n))
    B = P[ob:ob + n * N_CONTROLS].reshape((n, N_CONTROLS))
    Q = P[oq:oq + N_REDUCED]
    R = P[orr:orr + N_CONTROLS]
    lo = P[olo:olo + N_CONTROLS]
    hi = P[ohi:ohi + N_CONTROLS]
    return n, A, B, Q, R, lo, hi


@njit
def _psidot_terms(z, P, g, Hs):
    """Perturbation of psi_dot, its gradient g (4) and Hessian Hs (4, 4) w.r.t. (q, r, phi, theta).

    Exact: psi_dot = (q sin phi + r cos phi)/cos theta at the full state (trim + perturbation).
    Linear: the first-order expansion about trim (gradient at trim, Hessian zero).
    """
    if P[P_EXACT] != 0.0:
        q = P[P_QT] + z[I_Q]
        r = P[P_RT] + z[I_Q + 1]
        phi = P[P_PHIT] + z[I_Q + 2]
        th = P[P_THT] + z[I_Q + 3]
        sf = np.sin(phi)
        cf = np.cos(phi)
        ct = np.cos(th)
        tt = np.tan(th)
        val = (q * sf + r * cf) / ct
        g[0] = sf / ct
        g[1] = cf / ct
        g[2] = (q * cf - r * sf) / ct
        g[3] = val * tt
        Hs[0, 0] = 0.0
        Hs[0, 1] = 0.0
        Hs[0, 2] = cf / ct
        Hs[0, 3] = sf * tt / ct
        Hs[1, 1] = 0.0
        Hs[1, 2] = -sf / ct
        Hs[1, 3] = cf * tt / ct
        Hs[2, 2] = -val
        Hs[2, 3] = g[2] * tt
        Hs[3, 3] = val * (tt * tt + 1.0 / (ct * ct))
        for a in range(4):
            for b in range(a):
                Hs[a, b] = Hs[b, a]
        return val - P[P_PSIDOT_T]
    d = 0.0
    for a in range(4):
        g[a] = P[P_GRAD_T + a]
        d += g[a] * z[I_Q + a]
        for b in range(4):
            Hs[a, b] = 0.0
    return d


@njit
def _rhs(z, tg, P, n, A, B, Q, R, lo, hi, out, u, act, e, g, Hs):
    """Augmented right-hand side ż at z for target change tg (12); fills u, act, e, g, Hs."""
    lc = z[2 * n + 1]
    clip = P[P_CLIP] != 0.0
    for c in range(N_CONTROLS):
        s = 0.0
        for i in range(n):
            s += B[i, c] * z[n + 1 + i]
        uc = -s / (lc * R[c])
        act[c] = 1.0
        if clip:
            if uc < lo[c]:
                uc = lo[c]
                act[c] = 0.0
            elif uc > hi[c]:
                uc = hi[c]
                act[c] = 0.0
        u[c] = uc
    dpsi = _psidot_terms(z, P, g, Hs)
    for k in range(N_REDUCED):
        e[k] = (dpsi if k == I_PSIDOT else z[k]) - tg[k]
    fc = 0.0
    for k in range(N_REDUCED):
        fc += Q[k] * e[k] * e[k]
    for c in range(N_CONTROLS):
        fc += R[c] * u[c] * u[c]
    out[n] = 0.5 * fc
    for i in range(n):
        s = 0.0
        for m in range(n):
            s += A[i, m] * z[m]
        for c in range(N_CONTROLS):
            s += B[i, c] * u[c]
        out[i] = s
        s = 0.0
        for m in range(n):
            s += A[m, i] * z[n + 1 + m]
        out[n + 1 + i] = -s
    for k in range(N_REDUCED):
        if k != I_PSIDOT:
            out[n + 1 + k] -= lc * Q[k] * e[k]
    w5 = Q[I_PSIDOT] * e[I_PSIDOT]
    for a in range(4):
        out[n + 1 + I_Q + a] -= lc * w5 * g[a]
    out[2 * n + 1] = 0.0


@njit
def _jac_prod(z, P, n, A, B, Q, R, u, act, e, g, Hs, Phi, K, V, DP):
    """K = (∂ż/∂z)(z) · Phi, using the quantities _rhs computed at the same z.

    Blocks of ∂ż/∂z (rows: x, x_CO, lambda_x, lambda_CO; u_l = ∂u/∂lambda_x, u_c = ∂u/∂lambda_CO,
    both zero for a clipped control; W = D^T Q D + (Q e)_psidot ∇²psi_dot)::

        [ A            0   B u_l            B u_c     ]
        [ e^T Q D      0   (R u)^T u_l      (R u)^T u_c ]
        [ -lc W        0   -A^T             -D^T Q e  ]
        [ 0            0   0                0         ]
    """
    N = 2 * n + 2
    lc = z[2 * n + 1]
    # V = u_l Phi[lambda_x] + u_c Phi[lambda_CO]  (4 x N)
    for c in range(N_CONTROLS):
        for col in range(N):
            V[c, col] = 0.0
        if act[c] != 0.0:
            f = -1.0 / (lc * R[c])
            for i in range(n):
                b = B[i, c] * f
                if b != 0.0:
                    for col in range(N):
                        V[c, col] += b * Phi[n + 1 + i, col]
            fc = -u[c] / lc
            for col in range(N):
                V[c, col] += fc * Phi[2 * n + 1, col]
    # D Phi (12 x N): rows of the reduced perturbation
    for k in range(N_REDUCED):
        if k != I_PSIDOT:
            for col in range(N):
                DP[k, col] = Phi[k, col]
    for col in range(N):
        DP[I_PSIDOT, col] = (g[0] * Phi[I_Q, col] + g[1] * Phi[I_Q + 1, col]
                             + g[2] * Phi[I_Q + 2, col] + g[3] * Phi[I_Q + 3, col])
    # state rows: A Phi[x] + B V
    for i in range(n):
        for col in range(N):
            K[i, col] = 0.0
        for m in range(n):
            a = A[i, m]
            if a != 0.0:
                for col in range(N):
                    K[i, col] += a * Phi[m, col]
        for c in range(N_CONTROLS):
            b = B[i, c]
            if b != 0.0:
                for col in range(N):
                    K[i, col] += b * V[c, col]
    # cost row: (Q e)^T D Phi[x] + (R u)^T V
    for col in range(N):
        K[n, col] = 0.0
    for k in range(N_REDUCED):
        w = Q[k] * e[k]
        if w != 0.0:
            for col in range(N):
                K[n, col] += w * DP[k, col]
    for c in range(N_CONTROLS):
        w = R[c] * u[c]
        if w != 0.0:
            for col in range(N):
                K[n, col] += w * V[c, col]
    # costate rows: -A^T Phi[lambda_x] - lc W Phi[x] - (D^T Q e) Phi[lambda_CO]
    for i in range(n):
        for col in range(N):
            K[n + 1 + i, col] = 0.0
        for m in range(n):
            a = A[m, i]
            if a != 0.0:
                for col in range(N):
                    K[n + 1 + i, col] -= a * Phi[n + 1 + m, col]
    for k in range(N_REDUCED):
        if k != I_PSIDOT:
            f = lc * Q[k]
            w = Q[k] * e[k]
            for col in range(N):
                K[n + 1 + k, col] -= f * DP[k, col] + w * Phi[2 * n + 1, col]
    w5 = Q[I_PSIDOT] * e[I_PSIDOT]
    for a in range(4):
        f = lc * Q[I_PSIDOT] * g[a]
        w = w5 * g[a]
        for col in range(N):
            K[n + 1 + I_Q + a, col] -= f * DP[I_PSIDOT, col] + w * Phi[2 * n + 1, col]
        if w5 != 0.0:
            for b in range(4):
                hab = lc * w5 * Hs[a, b]
                if hab != 0.0:
                    for col in range(N):
                        K[n + 1 + I_Q + a, col] -= hab * Phi[I_Q + b, col]
    for col in range(N):
        K[2 * n + 1, col] = 0.0


@njit
def _integrate(z, first_step, ni, h, tgt, P, n, A, B, Q, R, lo, hi, work, u, act, e, g, Hs):
    """Integrate z in place over ni RK4 steps starting at global step index first_step.

    work : (3, N) scratch. Returns False if the state became non-finite (integration stopped).
    """
    N = 2 * n + 2
    kz = work[0]
    zs = work[1]
    acc = work[2]
    for i in range(ni):
        s = first_step + i
        t0 = tgt[2 * s]
        tm = tgt[2 * s + 1]
        t1 = tgt[2 * s + 2]
        _rhs(z, t0, P, n, A, B, Q, R, lo, hi, kz, u, act, e, g, Hs)
        for c in range(N):
            acc[c] = kz[c]
            zs[c] = z[c] + 0.5 * h * kz[c]
        _rhs(zs, tm, P, n, A, B, Q, R, lo, hi, kz, u, act, e, g, Hs)
        for c in range(N):
            acc[c] += 2.0 * kz[c]
            zs[c] = z[c] + 0.5 * h * kz[c]
        _rhs(zs, tm, P, n, A, B, Q, R, lo, hi, kz, u, act, e, g, Hs)
        for c in range(N):
            acc[c] += 2.0 * kz[c]
            zs[c] = z[c] + h * kz[c]
        _rhs(zs, t1, P, n, A, B, Q, R, lo, hi, kz, u, act, e, g, Hs)
        total = 0.0
        for c in range(N):
            z[c] += (h / 6.0) * (acc[c] + kz[c])
            total += z[c]
        if not np.isfinite(total):
            return False
    return True


@njit
def _segment_end(j, Z, P, tgt, ends):
    n, A, B, Q, R, lo, hi = _unpack(P)
    ni = int(P[P_NI])
    h = P[P_H]
    N = 2 * n + 2
    work = np.empty((3, N))
    u = np.empty(N_CONTROLS)
    act = np.empty(N_CONTROLS)
    e = np.empty(N_REDUCED)
    g = np.empty(4)
    Hs = np.empty((4, 4))
    z = Z[j].copy()
    ok = _integrate(z, j * ni, ni, h, tgt, P, n, A, B, Q, R, lo, hi, work, u, act, e, g, Hs)
    if not ok:
        z[:] = np.nan
    ends[j] = z


@njit
def _segment_variational(j, Z, P, tgt, ends, G):
    n, A, B, Q, R, lo, hi = _unpack(P)
    ni = int(P[P_NI])
    h = P[P_H]
    N = 2 * n + 2
    u = np.empty(N_CONTROLS)
    act = np.empty(N_CONTROLS)
    e = np.empty(N_REDUCED)
    g = np.empty(4)
    Hs = np.empty((4, 4))
    kz = np.empty(N)
    zs = np.empty(N)
    accz = np.empty(N)
    Phi = np.zeros((N, N))
    for c in range(N):
        Phi[c, c] = 1.0
    Ps = np.empty((N, N))
    K = np.empty((N, N))
    acc = np.empty((N, N))
    V = np.empty((N_CONTROLS, N))
    DP = np.empty((N_REDUCED, N))
    z = Z[j].copy()
    blew_up = False
    for i in range(ni):
        s = j * ni + i
        for stage in range(4):
            if stage == 0:
                tg = tgt[2 * s]
                _rhs(z, tg, P, n, A, B, Q, R, lo, hi, kz, u, act, e, g, Hs)
                _jac_prod(z, P, n, A, B, Q, R, u, act, e, g, Hs, Phi, K, V, DP)
            else:
                tg = tgt[2 * s + 1] if stage < 3 else tgt[2 * s + 2]
                _rhs(zs, tg, P, n, A, B, Q, R, lo, hi, kz, u, act, e, g, Hs)
                _jac_prod(zs, P, n, A, B, Q, R, u, act, e, g, Hs, Ps, K, V, DP)
            w = 1.0 if (stage == 0 or stage == 3) else 2.0
            c_next = 0.5 * h if stage < 2 else h
            if stage == 0:
                for a in range(N):
                    accz[a] = kz[a]
                    zs[a] = z[a] + c_next * kz[a]
                    for b in range(N):
                        acc[a, b] = K[a, b]
                        Ps[a, b] = Phi[a, b] + c_next * K[a, b]
            elif stage < 3:
                for a in range(N):
                    accz[a] += w * kz[a]
                    zs[a] = z[a] + c_next * kz[a]
                    for b in range(N):
                        acc[a, b] += w * K[a, b]
                        Ps[a, b] = Phi[a, b] + c_next * K[a, b]
            else:
                total = 0.0
                for a in range(N):
                    z[a] += (h / 6.0) * (accz[a] + kz[a])
                    total += z[a]
                    for b in range(N):
                        Phi[a, b] += (h / 6.0) * (acc[a, b] + K[a, b])
                        total += Phi[a, b]
                if not np.isfinite(total):
                    blew_up = True
        if blew_up:
            break
    if blew_up:
        z[:] = np.nan
        Phi[:, :] = np.nan
    ends[j] = z
    G[j] = Phi


@njit
def _segment_fd(j, Z, P, tgt, steps, base, G):
    n, A, B, Q, R, lo, hi = _unpack(P)
    ni = int(P[P_NI])
    h = P[P_H]
    N = 2 * n + 2
    work = np.empty((3, N))
    u = np.empty(N_CONTROLS)
    act = np.empty(N_CONTROLS)
    e = np.empty(N_REDUCED)
    g = np.empty(4)
    Hs = np.empty((4, 4))
    z = np.empty(N)
    for c in range(N):
        for a in range(N):
            z[a] = Z[j, a]
        z[c] = Z[j, c] + steps[j, c]
        dz = z[c] - Z[j, c]        # the step actually taken (after rounding)
        ok = _integrate(z, j * ni, ni, h, tgt, P, n, A, B, Q, R, lo, hi, work, u, act, e, g, Hs)
        for a in range(N):
            G[j, a, c] = (z[a] - base[j, a]) / dz if ok else np.nan


@njit
def _segment_trajectory(j, Z, P, tgt, traj, ctrl):
    n, A, B, Q, R, lo, hi = _unpack(P)
    ni = int(P[P_NI])
    h = P[P_H]
    N = 2 * n + 2
    work = np.empty((3, N))
    u = np.empty(N_CONTROLS)
    act = np.empty(N_CONTROLS)
    e = np.empty(N_REDUCED)
    g = np.empty(4)
    Hs = np.empty((4, 4))
    kz = np.empty(N)
    z = Z[j].copy()
    for i in range(ni):
        s = j * ni + i
        traj[s] = z
        _rhs(z, tgt[2 * s], P, n, A, B, Q, R, lo, hi, kz, u, act, e, g, Hs)
        ctrl[s] = u
        if not _integrate(z, s, 1, h, tgt, P, n, A, B, Q, R, lo, hi, work, u, act, e, g, Hs):
            for r in range(i + 1, ni):
                traj[j * ni + r] = np.nan
                ctrl[j * ni + r] = np.nan
            break


MODE_ENDS = 0.0
MODE_VARIATIONAL = 1.0
MODE_FD = 2.0
MODE_TRAJECTORY = 3.0


@jit(parallel=True)
def segments(mode, Z, P, tgt, steps, base, ends, G, traj, ctrl):
    """Every segment at once, in parallel over segments (the one parallel kernel).

    One kernel for all four tasks so that numba compiles the parallel context once.

    Parameters
    ----------
    mode : float
        ``MODE_ENDS``: end states z(t_{j+1}; t_j, Z_j) into ``ends``.
        ``MODE_VARIATIONAL``: end states into ``ends`` and exact blocks G_j = ∂z(t_{j+1})/∂Z_j
        into ``G`` (variational equations).
        ``MODE_FD``: blocks by forward differences into ``G``; column c of G_j is
        (z(t_{j+1}; Z_j + s_jc e_c) - base_j) / s_jc (N integrations of every segment).
        ``MODE_TRAJECTORY``: z and u at every integration point t_k, k < NS NI, into ``traj``
        (NS NI, N) and ``ctrl`` (NS NI, 4).
    Z : ndarray, shape (NS + 1, N)
        Node values.
    P : ndarray
        Flat parameter array (see the module docstring).
    tgt : ndarray, shape (2 NS NI + 1, 12)
        Target change at every half step.
    steps : ndarray, shape (NS + 1, N)
        Difference steps (MODE_FD only; otherwise any 2-D array).
    base : ndarray, shape (NS, N)
        Unperturbed end states (MODE_FD only).
    ends : ndarray, shape (NS, N)
        Output end states; a segment whose integration blew up is all NaN.
    G : ndarray, shape (NS, N, N)
        Output blocks (MODE_VARIATIONAL, MODE_FD).
    traj, ctrl : ndarray
        Outputs of MODE_TRAJECTORY.
    """
    ns = Z.shape[0] - 1
    for j in prange(ns):
        if mode == MODE_ENDS:
            _segment_end(j, Z, P, tgt, ends)
        elif mode == MODE_VARIATIONAL:
            _segment_variational(j, Z, P, tgt, ends, G)
        elif mode == MODE_FD:
            _segment_fd(j, Z, P, tgt, steps, base, G)
        else:
            _segment_trajectory(j, Z, P, tgt, traj, ctrl)


@njit
def augmented_rhs(z, tg, P):
    """ż at one point (for tests and reference solvers). Returns (zdot (N,), u (4,))."""
    n, A, B, Q, R, lo, hi = _unpack(P)
    N = 2 * n + 2
    out = np.empty(N)
    u = np.empty(N_CONTROLS)
    act = np.empty(N_CONTROLS)
    e = np.empty(N_REDUCED)
    g = np.empty(4)
    Hs = np.empty((4, 4))
    _rhs(z, tg, P, n, A, B, Q, R, lo, hi, out, u, act, e, g, Hs)
    return out, u


@njit
def augmented_jacobian(z, tg, P):
    """Dense ∂ż/∂z (N, N) at one point (for tests and reference solvers)."""
    n, A, B, Q, R, lo, hi = _unpack(P)
    N = 2 * n + 2
    out = np.empty(N)
    u = np.empty(N_CONTROLS)
    act = np.empty(N_CONTROLS)
    e = np.empty(N_REDUCED)
    g = np.empty(4)
    Hs = np.empty((4, 4))
    _rhs(z, tg, P, n, A, B, Q, R, lo, hi, out, u, act, e, g, Hs)
    Phi = np.zeros((N, N))
    for c in range(N):
        Phi[c, c] = 1.0
    K = np.empty((N, N))
    V = np.empty((N_CONTROLS, N))
    DP = np.empty((N_REDUCED, N))
    _jac_prod(z, P, n, A, B, Q, R, u, act, e, g, Hs, Phi, K, V, DP)
    return K
