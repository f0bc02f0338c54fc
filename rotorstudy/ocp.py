"""The optimal-control problem of a manoeuvre for a linear model, and its necessary conditions.

Model and variables (DESIGN §3, §6; paper §II.A and §II.C)
----------------------------------------------------------
The linear models M1 (12 rigid-body states) and M2 (21 states) are perturbation models about a
trim, ``x_dot = A x + B u`` with ``x = X - X_trim(t)`` and ``u = U - U_trim``. The trim may move:
in forward flight the earth positions (and, in a climb, the altitude) advance at the trim's
kinematic rates, ``X_trim(t) = X_trim + Xdot_trim t`` (the rates come from the rigid-body
kinematics at trim, :func:`trim_rates`); the linear model's position rows describe the deviation
from that moving point, and reports add it back.

Cost (paper Eq. 16, Table 1, Eq. 17), Mayer form (Eqs. 4-5)::

    f_CO = 1/2 (xbar - xbar_target)^T Q (xbar - xbar_target) + 1/2 u^T R u
    xbar = [u v w p q psi_dot phi theta psi x_E y_N h]   of the FULL state X = X_trim(t) + x
    psi_dot = (q sin phi + r cos phi) / cos theta

``reduced="exact"`` evaluates ``psi_dot`` on the full state: the problem is then not exactly
linear-quadratic and Newton needs several iterations (the paper's M1 behaviour).
``reduced="linear"`` uses its first-order Taylor expansion about trim instead; the problem is then
exactly linear-quadratic (used to verify the solver against an independent LQ solution). Q and R
are diagonal (as in the paper), R positive, Q non-negative.

The tracking error is written ``e = d(x) - delta(t)`` where ``d(x) = xbar(X) - xbar_trim(t)`` is
the perturbation of the reduced vector (equal to ``x`` for every entry but ``psi_dot``) and
``delta(t) = xbar_target(t) - xbar_trim(t)`` is the manoeuvre's prescribed change
(:meth:`rotorstudy.maneuvers.Maneuver.target` with the trim's rates).

Necessary conditions (Eqs. 6-9)
-------------------------------
``y = [x, x_CO]``, ``lambda = [lambda_x, lambda_CO]``, ``H = lambda^T g(y, u, t)``,
``lambda_dot = -g_y^T lambda``. ``∂H/∂u = B^T lambda_x + lambda_CO R u = 0`` is solved by Newton
with the Hessian approximated by ``lambda_CO R`` (the paper's choice); for a linear model that
Hessian is exact, so one step from ``u = 0`` gives ``u = -(lambda_CO R)^-1 B^T lambda_x``.
Optional control limits are applied by clipping (the exact minimiser of H over a box for diagonal
R and lambda_CO > 0). The kernels in :mod:`rotorstudy.kernels.shooting` evaluate all of this.

Boundary conditions (Eqs. 7 and 18) and how mu is eliminated
------------------------------------------------------------
Initial: ``x(t0) = 0`` (all states at trim) and ``x_CO(t0) = 0``: n + 1 conditions on Z_0.

Terminal: constraints ``psi_k = xbar_k(tf) - xbar_target_k(tf) = 0`` for the reduced states k in
the set C (default: those with a non-zero weight in Q; configurable), m = |C| conditions, plus
Eq. 7's transversality conditions with phi = 0::

    lambda_x(tf) = J^T mu,   J = ∂psi/∂x (m x n),   lambda_CO(tf) = 1.

mu is eliminated so that the number of conditions equals the number of unknowns (2n + 2 =
dimension of z). Each constrained reduced state has a *primary* state: state k itself, or ``r``
for ``psi_dot`` (whose derivative w.r.t. r, cos phi / cos theta, never vanishes). With P the
primary states of C and F the others, ``J = [J_P, J_F]`` and ``J_P`` (m x m) is invertible (unit
rows, and the psi_dot row is the only one with an entry in the r column). Then
``mu = J_P^-T lambda_P(tf)`` and the remaining n - m conditions are::

    lambda_F(tf) - J_F^T J_P^-T lambda_P(tf) = 0.

In the usual case (q, phi and theta constrained whenever psi_dot is) ``J_F = 0``: the costates of
the constrained states are free and those of the unconstrained ones vanish, as DESIGN §6 says; the
general form stays correct when a user's list leaves one of q, phi, theta out. With
``reduced="exact"`` J depends on x(tf) and the conditions are nonlinear; their Jacobian is taken by
complex-step differentiation (exact to rounding). In all, the boundary residual is::

    r = [x(t0) (n), x_CO(t0), psi (m), lambda_F - J_F^T J_P^-T lambda_P (n - m), lambda_CO(tf) - 1]

The conditions are *separated* (the first n + 1 involve only Z_0, the rest only Z_NS), which makes
the shooting Jacobian almost block diagonal (see :mod:`rotorstudy.shooting`).
"""
from __future__ import annotations

import numpy as np

from rotorstudy.kernels import shooting as ks
from rotorstudy.kernels.rigidbody import kinematics
from rotorstudy.maneuvers import Maneuver, default_weights, maneuver_from_config
from rotorstudy.states import (
    CONTROL_NAMES, IPHI, IQ, IR, ITHETA, N_RIGID, REDUCED_NAMES, state_names,
)

__all__ = [
    "REDUCED_MODES",
    "LINEAR_MODELS",
    "TrackingProblem",
    "load_linear_model",
    "trim_rates",
    "weights_from_config",
    "problem_from_config",
    "psidot",
]

REDUCED_MODES = ("exact", "linear")
LINEAR_MODELS = ("M1", "M2")
_N_RED = len(REDUCED_NAMES)
_I_PSIDOT = REDUCED_NAMES.index("psi_dot")
_RED_INDEX = {name: k for k, name in enumerate(REDUCED_NAMES)}


def psidot(q, r, phi, theta):
    """Heading rate from body rates and attitude, ``(q sin phi + r cos phi)/cos theta`` [rad/s].

    Works on numpy arrays and on complex numbers (complex-step differentiation).
    """
    return (q * np.sin(phi) + r * np.cos(phi)) / np.cos(theta)


def _psidot_gradient(q, r, phi, theta):
    """∂psi_dot/∂(q, r, phi, theta) (4,) [rad/s per unit]."""
    sf, cf, ct = np.sin(phi), np.cos(phi), np.cos(theta)
    val = (q * sf + r * cf) / ct
    return np.array([sf / ct, cf / ct, (q * cf - r * sf) / ct, val * np.tan(theta)])


# --------------------------------------------------------------------------------------------
# the linear model


def load_linear_model(ds, model):
    """Matrices and trim of a linear model from a linearisation dataset.

    Parameters
    ----------
    ds : xarray.Dataset
        Contents of ``results/linear/{flight}.nc`` (written by ``rotorstudy.linearize.run``), with
        coordinates ``state`` (21), ``rigid_state`` (12), ``equation`` (21), ``rigid_equation``
        (12), ``control`` (4) and variables ``A_M2 (equation, state)``, ``B_M2 (equation,
        control)``, ``A_M1 (rigid_equation, rigid_state)``, ``B_M1 (rigid_equation, control)``,
        ``x_trim (state)``, ``u_trim (control)``. Assumption: row i of A and B (the i-th
        ``equation`` label) is the time derivative of the i-th state.
    model : {'M1', 'M2'}
        Which model.

    Returns
    -------
    A : numpy.ndarray, shape (n, n)
        State matrix [1/s, SI per SI].
    B : numpy.ndarray, shape (n, 4)
        Control matrix [SI s-1 rad-1].
    x_trim : numpy.ndarray, shape (n,)
        Trim state of the model's states [SI, rad].
    u_trim : numpy.ndarray, shape (4,)
        Trim controls [rad].
    names : tuple of str
        The model's state names (:func:`rotorstudy.states.state_names`).

    Raises
    ------
    ValueError
        If the model is not linear (M1, M2), a variable is missing or the labels do not match.
    """
    if model not in LINEAR_MODELS:
        raise ValueError(f"model {model!r} is not a linear model; allowed: "
                         f"{', '.join(LINEAR_MODELS)}")
    names = state_names(model)
    if model == "M1":
        a_name, b_name, row_dim, col_dim = "A_M1", "B_M1", "rigid_equation", "rigid_state"
    else:
        a_name, b_name, row_dim, col_dim = "A_M2", "B_M2", "equation", "state"
    for var in (a_name, b_name, "x_trim", "u_trim"):
        if var not in ds.variables:
            raise ValueError(f"linear-model dataset lacks variable {var!r}")
    A = ds[a_name].transpose(row_dim, col_dim)
    B = ds[b_name].transpose(row_dim, "control")
    labels = [str(v) for v in A[col_dim].values]
    if labels != list(names):
        raise ValueError(f"{a_name}: state labels {labels} differ from {list(names)}")
    controls = [str(v) for v in B["control"].values]
    if controls != list(CONTROL_NAMES):
        raise ValueError(f"{b_name}: control labels {controls} differ from {list(CONTROL_NAMES)}")
    n = len(names)
    if A.shape != (n, n) or B.shape != (n, len(CONTROL_NAMES)):
        raise ValueError(f"{a_name}/{b_name}: shapes {A.shape}, {B.shape}; expected ({n}, {n}) "
                         f"and ({n}, 4)")
    x_trim = ds["x_trim"].sel(state=list(names)).values.astype(float)
    u_trim = ds["u_trim"].sel(control=list(CONTROL_NAMES)).values.astype(float)
    out = (np.ascontiguousarray(A.values, dtype=float), np.ascontiguousarray(B.values, dtype=float),
           x_trim, u_trim, tuple(names))
    for name, arr in zip(("A", "B", "x_trim", "u_trim"), out[:4]):
        if not np.all(np.isfinite(arr)):
            raise ValueError(f"linear model {model}: {name} is not finite")
    return out


def trim_rates(x_trim):
    """Time derivative of the reduced vector along the trim [SI s-1].

    The dynamic states (u v w p q, psi_dot) are steady in trim (rate 0, assumed). The kinematic
    ones (phi, theta, psi, x_E, y_N, h) take their rates from the rigid-body kinematics at the
    trim state: in level forward flight x_E advances at the ground speed, in a climb h rises.

    Parameters
    ----------
    x_trim : array_like, shape (>= 12,)
        Trim state, rigid-body part first [SI, rad].

    Returns
    -------
    numpy.ndarray, shape (12,)
        Rates in the order of :data:`rotorstudy.states.REDUCED_NAMES`.
    """
    x = np.asarray(x_trim, dtype=float)[:N_RIGID].copy()
    out = np.zeros(N_RIGID)
    kinematics(x, out)
    rates = np.zeros(_N_RED)
    rates[6:] = out[6:12]
    return rates


# --------------------------------------------------------------------------------------------
# the problem


class TrackingProblem:
    """Manoeuvre-tracking optimal-control problem of a linear model (see the module docstring).

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix of the perturbation model [SI].
    B : array_like, shape (n, 4)
        Control matrix [SI rad-1].
    x_trim : array_like, shape (n,)
        Trim state (first 12 entries the rigid body, DESIGN §2 order) [SI, rad].
    u_trim : array_like, shape (4,)
        Trim controls [rad].
    state_names : sequence of str
        Names of the n states (M1: the first 12 of ``STATE_NAMES``, M2: all 21).
    maneuver : rotorstudy.maneuvers.Maneuver
        Target trajectory and horizon ``[0, t_final]`` [s].
    q : array_like, shape (12,), optional
        Diagonal of Q for ``REDUCED_NAMES`` [1/(unit)²]. Default: Table 1 for the manoeuvre type.
    r : array_like, shape (4,), optional
        Diagonal of R for ``CONTROL_NAMES`` [rad-2], positive. Default: Eq. 17.
    terminal : sequence of str, optional
        Reduced states constrained at t_f (``xbar(tf) = xbar_target(tf)``). Default: every reduced
        state with a non-zero weight in q.
    reduced : {'exact', 'linear'}, optional
        psi_dot from the full state (default) or its first-order expansion about trim.
    u_min, u_max : array_like, shape (4,), optional
        Full control limits [rad]; given together, they switch on the clipped control law.
        Default: no limits.
    """

    def __init__(self, A, B, x_trim, u_trim, state_names, maneuver, q=None, r=None,
                 terminal=None, reduced="exact", u_min=None, u_max=None):
        self.A = np.ascontiguousarray(A, dtype=float)
        self.B = np.ascontiguousarray(B, dtype=float)
        n = self.A.shape[0]
        if self.A.shape != (n, n) or self.B.shape != (n, len(CONTROL_NAMES)):
            raise ValueError(f"A must be (n, n) and B (n, 4); got {self.A.shape}, {self.B.shape}")
        if n < N_RIGID:
            raise ValueError(f"the model needs the 12 rigid-body states first; n = {n}")
        self.n = n
        self.N = 2 * n + 2
        self.x_trim = np.asarray(x_trim, dtype=float).copy()
        self.u_trim = np.asarray(u_trim, dtype=float).copy()
        if self.x_trim.shape != (n,) or self.u_trim.shape != (4,):
            raise ValueError("x_trim must have n entries and u_trim 4")
        self.state_names = tuple(state_names)
        if len(self.state_names) != n:
            raise ValueError(f"{len(self.state_names)} state names for {n} states")
        if not isinstance(maneuver, Maneuver):
            raise TypeError("maneuver must be a rotorstudy.maneuvers.Maneuver")
        self.maneuver = maneuver
        self.t_final = float(maneuver.t_final)
        q0, r0 = default_weights(maneuver.type)
        self.q = np.asarray(q0 if q is None else q, dtype=float).copy()
        self.r = np.asarray(r0 if r is None else r, dtype=float).copy()
        if self.q.shape != (_N_RED,) or np.any(self.q < 0) or not np.all(np.isfinite(self.q)):
            raise ValueError("q must be 12 finite non-negative weights")
        if self.r.shape != (4,) or np.any(self.r <= 0) or not np.all(np.isfinite(self.r)):
            raise ValueError("r must be 4 finite positive weights")
        if reduced not in REDUCED_MODES:
            raise ValueError(f"reduced must be one of {REDUCED_MODES}, got {reduced!r}")
        self.reduced_mode = reduced
        if terminal is None:
            terminal = [name for name, w in zip(REDUCED_NAMES, self.q) if w != 0.0]
        unknown = [t for t in terminal if t not in _RED_INDEX]
        if unknown or len(set(terminal)) != len(terminal):
            raise ValueError(f"terminal: names must be distinct reduced states "
                             f"({', '.join(REDUCED_NAMES)}); got {list(terminal)}")
        # constrained reduced states, in REDUCED_NAMES order
        self.terminal = tuple(name for name in REDUCED_NAMES if name in terminal)
        self._c_idx = np.array([_RED_INDEX[t] for t in self.terminal], dtype=int)
        primary = [IR if k == _I_PSIDOT else k for k in self._c_idx]
        self._p_idx = np.array(primary, dtype=int)
        self._f_idx = np.array([i for i in range(n) if i not in primary], dtype=int)
        self.m = len(self.terminal)
        if (u_min is None) != (u_max is None):
            raise ValueError("give both u_min and u_max, or neither")
        self.clip = u_min is not None
        if self.clip:
            self.u_min = np.asarray(u_min, dtype=float).copy()
            self.u_max = np.asarray(u_max, dtype=float).copy()
            if np.any(self.u_min >= self.u_max):
                raise ValueError("u_min must be below u_max")
            if np.any(self.u_trim <= self.u_min) or np.any(self.u_trim >= self.u_max):
                raise ValueError("the trim controls must lie strictly inside the limits")
        else:
            self.u_min = np.full(4, -np.inf)
            self.u_max = np.full(4, np.inf)

        xt = self.x_trim
        self._trim4 = np.array([xt[IQ], xt[IR], xt[IPHI], xt[ITHETA]])
        self.psidot_trim = float(psidot(*self._trim4))
        self._grad_trim = _psidot_gradient(*self._trim4)
        self.trim_reduced = np.array([self.psidot_trim if k == _I_PSIDOT else xt[k]
                                      for k in range(_N_RED)])
        self.trim_rates = trim_rates(xt)

    # ---------------------------------------------------------------- reduced vector and target
    def delta(self, t):
        """Prescribed change of the reduced vector from the moving trim, (len(t), 12) [SI, rad]."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        full = self.maneuver.target(t, self.trim_reduced, self.trim_rates)
        return full - (self.trim_reduced[None, :] + t[:, None] * self.trim_rates[None, :])

    def target(self, t):
        """Target reduced vector xbar_target(t), full values, (len(t), 12) [SI, rad]."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return self.maneuver.target(t, self.trim_reduced, self.trim_rates)

    def reduced_perturbation(self, x):
        """d(x) = xbar(X_trim + x) - xbar_trim for perturbations x (..., n) -> (..., 12).

        Complex-safe (used for complex-step derivatives).
        """
        x = np.asarray(x)
        d = x[..., :N_RIGID].copy() if np.iscomplexobj(x) else x[..., :N_RIGID].astype(float)
        q, r, phi, th = (x[..., IQ], x[..., IR], x[..., IPHI], x[..., ITHETA])
        if self.reduced_mode == "exact":
            t4 = self._trim4
            d[..., _I_PSIDOT] = psidot(t4[0] + q, t4[1] + r, t4[2] + phi, t4[3] + th) \
                - self.psidot_trim
        else:
            g = self._grad_trim
            d[..., _I_PSIDOT] = g[0] * q + g[1] * r + g[2] * phi + g[3] * th
        return d

    def reduced(self, t, x):
        """Reduced vector xbar of the full state for perturbations x (len(t), n) [SI, rad]."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        return (self.trim_reduced[None, :] + t[:, None] * self.trim_rates[None, :]
                + self.reduced_perturbation(x))

    def full_states(self, t, x):
        """Full states X = X_trim + Xdot_trim t + x for perturbations x (len(t), n) [SI, rad]."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        rates = np.zeros(self.n)
        rates[6:N_RIGID] = self.trim_rates[6:]     # kinematic states; reduced k = state k here
        return self.x_trim[None, :] + t[:, None] * rates[None, :] + np.asarray(x)

    def _reduced_jacobian(self, x):
        """∂d/∂x (12, n) at perturbation x (complex-safe)."""
        dtype = complex if np.iscomplexobj(x) else float
        D = np.zeros((_N_RED, self.n), dtype=dtype)
        for k in range(_N_RED):
            if k != _I_PSIDOT:
                D[k, k] = 1.0
        if self.reduced_mode == "exact":
            t4 = self._trim4
            q, r, phi, th = (t4[0] + x[IQ], t4[1] + x[IR], t4[2] + x[IPHI], t4[3] + x[ITHETA])
            sf, cf, ct = np.sin(phi), np.cos(phi), np.cos(th)
            D[_I_PSIDOT, IQ] = sf / ct
            D[_I_PSIDOT, IR] = cf / ct
            D[_I_PSIDOT, IPHI] = (q * cf - r * sf) / ct
            D[_I_PSIDOT, ITHETA] = (q * sf + r * cf) / ct * np.tan(th)
        else:
            D[_I_PSIDOT, [IQ, IR, IPHI, ITHETA]] = self._grad_trim
        return D

    # ---------------------------------------------------------------- controls and Hamiltonian
    def controls(self, z):
        """Control perturbation u(z) from ∂H/∂u = 0 (clipped if limits are on), (..., 4) [rad]."""
        z = np.asarray(z, dtype=float)
        n = self.n
        lam = z[..., n + 1:2 * n + 1]
        lc = z[..., 2 * n + 1]
        u = -(lam @ self.B) / (lc[..., None] * self.r)
        if self.clip:
            u = np.clip(u, self.u_min - self.u_trim, self.u_max - self.u_trim)
        return u

    def controls_along(self, t, z, P=None):
        """Control perturbations at times t for the points z (len(t), N) -> (len(t), 4) [rad].

        The linear models' control law does not depend on time; the nonlinear problems override
        this (their f_u depends on the state and time). ``P`` (kernel parameters) is unused here.
        """
        return self.controls(np.atleast_2d(z))

    def cost_rate(self, t, x, u):
        """f_CO (len(t),) for perturbations x (len(t), n), u (len(t), 4) [1]."""
        e = self.reduced_perturbation(x) - self.delta(t)
        return 0.5 * np.sum(self.q * e * e, axis=-1) + 0.5 * np.sum(self.r * u * u, axis=-1)

    def hamiltonian_gradient(self, z, u=None):
        """∂H/∂u = B^T lambda_x + lambda_CO R u at z (..., N) -> (..., 4) [1/rad]."""
        z = np.asarray(z, dtype=float)
        n = self.n
        u = self.controls(z) if u is None else np.asarray(u, dtype=float)
        return z[..., n + 1:2 * n + 1] @ self.B + z[..., 2 * n + 1][..., None] * self.r * u

    def hamiltonian(self, t, z):
        """H = lambda^T g(y, u, t) along z (len(t), N) [1]."""
        z = np.atleast_2d(np.asarray(z, dtype=float))
        n = self.n
        x, lam, lc = z[:, :n], z[:, n + 1:2 * n + 1], z[:, 2 * n + 1]
        u = self.controls(z)
        xdot = x @ self.A.T + u @ self.B.T
        return np.sum(lam * xdot, axis=1) + lc * self.cost_rate(t, x, u)

    def rhs(self, t, Z):
        """Augmented right-hand side ż (numpy, vectorised; for reference solvers).

        Parameters
        ----------
        t : array_like, shape (m,)
            Times [s].
        Z : array_like, shape (N, m)
            Augmented states as columns (the layout of :func:`scipy.integrate.solve_bvp`).

        Returns
        -------
        numpy.ndarray, shape (N, m)
        """
        Z = np.asarray(Z, dtype=float)
        n = self.n
        zt = Z.T
        x, lam, lc = zt[:, :n], zt[:, n + 1:2 * n + 1], zt[:, 2 * n + 1]
        u = self.controls(zt)
        e = self.reduced_perturbation(x) - self.delta(t)
        out = np.zeros_like(zt)
        out[:, :n] = x @ self.A.T + u @ self.B.T
        out[:, n] = 0.5 * np.sum(self.q * e * e, axis=1) + 0.5 * np.sum(self.r * u * u, axis=1)
        w = self.q * e                                    # (m, 12)
        dtw = np.zeros((zt.shape[0], n))                  # D^T Q e
        for k in range(_N_RED):
            if k != _I_PSIDOT:
                dtw[:, k] += w[:, k]
        t4 = self._trim4
        if self.reduced_mode == "exact":
            g = np.array([_psidot_gradient(t4[0] + a, t4[1] + b, t4[2] + c, t4[3] + d)
                          for a, b, c, d in x[:, [IQ, IR, IPHI, ITHETA]]])
        else:
            g = np.broadcast_to(self._grad_trim, (zt.shape[0], 4))
        dtw[:, [IQ, IR, IPHI, ITHETA]] += w[:, [_I_PSIDOT]] * g
        out[:, n + 1:2 * n + 1] = -lam @ self.A - lc[:, None] * dtw
        return out.T

    # ---------------------------------------------------------------- boundary conditions
    def initial_residual(self, za):
        """r_a = [x(t0), x_CO(t0)] (n + 1) [SI]."""
        return np.asarray(za, dtype=float)[:self.n + 1].copy()

    def initial_jacobian(self):
        """∂r_a/∂Z_0, (n + 1, N)."""
        J = np.zeros((self.n + 1, self.N))
        J[:, :self.n + 1] = np.eye(self.n + 1)
        return J

    def terminal_residual(self, zb):
        """r_b = [psi (m), lambda_F - J_F^T J_P^-T lambda_P (n - m), lambda_CO - 1] (n + 1).

        Complex-safe (its Jacobian is taken by complex step).
        """
        zb = np.asarray(zb)
        n = self.n
        x, lam, lc = zb[:n], zb[n + 1:2 * n + 1], zb[2 * n + 1]
        d = self.reduced_perturbation(x)
        dtf = self.delta(self.t_final)[0]
        psi = d[self._c_idx] - dtf[self._c_idx]
        Jc = self._reduced_jacobian(x)[self._c_idx]
        JP, JF = Jc[:, self._p_idx], Jc[:, self._f_idx]
        mu = np.linalg.solve(JP.T, lam[self._p_idx]) if self.m else np.zeros(0)
        lam_res = lam[self._f_idx] - JF.T @ mu
        return np.concatenate([psi, lam_res, [lc - 1.0]])

    def terminal_jacobian(self, zb):
        """∂r_b/∂Z_NS, (n + 1, N), by complex step (step 1e-30: exact to rounding)."""
        zb = np.asarray(zb, dtype=float)
        h = 1e-30
        J = np.empty((self.n + 1, self.N))
        for c in range(self.N):
            zc = zb.astype(complex)
            zc[c] += 1j * h
            J[:, c] = self.terminal_residual(zc).imag / h
        return J

    # ---------------------------------------------------------------- kernel parameters
    def kernel_params(self, h, ni):
        """Flat float64 parameter array of :mod:`rotorstudy.kernels.shooting`.

        Parameters
        ----------
        h : float
            RK4 step [s].
        ni : int
            RK4 steps per shooting segment.
        """
        n = self.n
        parts = [self.A.ravel(), self.B.ravel(), self.q, self.r,
                 np.where(np.isfinite(self.u_min), self.u_min - self.u_trim, -1e300),
                 np.where(np.isfinite(self.u_max), self.u_max - self.u_trim, 1e300)]
        P = np.zeros(ks.HEADER + sum(p.size for p in parts))
        P[ks.P_N] = n
        P[ks.P_NI] = ni
        P[ks.P_H] = h
        P[ks.P_EXACT] = 1.0 if self.reduced_mode == "exact" else 0.0
        P[ks.P_CLIP] = 1.0 if self.clip else 0.0
        P[[ks.P_QT, ks.P_RT, ks.P_PHIT, ks.P_THT]] = self._trim4
        P[ks.P_PSIDOT_T] = self.psidot_trim
        P[ks.P_GRAD_T:ks.P_GRAD_T + 4] = self._grad_trim
        offset = ks.HEADER
        for slot, part in zip((ks.P_OFF_A, ks.P_OFF_B, ks.P_OFF_Q, ks.P_OFF_R, ks.P_OFF_LO,
                               ks.P_OFF_HI), parts):
            P[slot] = offset
            P[offset:offset + part.size] = part
            offset += part.size
        return P

    def impulsive_guess(self, ns):
        """Impulsive start (paper §V): every node at trim, costates 0, lambda_CO = 1, (ns+1, N)."""
        Z = np.zeros((ns + 1, self.N))
        Z[:, -1] = 1.0
        return Z


# --------------------------------------------------------------------------------------------
# from configuration


def weights_from_config(maneuver, entry):
    """Diagonals of Q and R: the paper's defaults for the type, with the config's overrides.

    Parameters
    ----------
    maneuver : rotorstudy.maneuvers.Maneuver
    entry : Mapping
        The manoeuvre's config entry; optional ``weights: {q: {name: value}, r: {name: value}}``
        with reduced-state names for q [1/(SI unit)²] and control names for r [rad-2].

    Returns
    -------
    q : numpy.ndarray, shape (12,)
    r : numpy.ndarray, shape (4,)
    """
    q, r = default_weights(maneuver.type)
    overrides = (entry or {}).get("weights") or {}
    for key, names, arr in (("q", REDUCED_NAMES, q), ("r", CONTROL_NAMES, r)):
        for name, value in (overrides.get(key) or {}).items():
            if name not in names:
                raise ValueError(f"maneuvers.{maneuver.name}.weights.{key}.{name}: unknown name; "
                                 f"allowed: {', '.join(names)}")
            arr[list(names).index(name)] = float(value)
    return q, r


def maneuver_entry(config, name):
    """The config entry of manoeuvre ``name`` without the solver-only keys (weights, terminal)."""
    try:
        entry = config["maneuvers"][name]
    except KeyError:
        raise ValueError(f"maneuvers.{name}: no such manoeuvre; configured: "
                         + ", ".join(config.get("maneuvers", {}))) from None
    return {k: v for k, v in entry.items() if k not in ("weights", "terminal")}


def problem_from_config(config, maneuver_name, A, B, x_trim, u_trim, names):
    """Build the :class:`TrackingProblem` of a configured manoeuvre for one linear model.

    Parameters
    ----------
    config : Mapping
        Configuration with the sections ``maneuvers`` and ``solve`` (and ``flights``).
    maneuver_name : str
        Key under ``maneuvers``.
    A, B, x_trim, u_trim, names
        As returned by :func:`load_linear_model`.

    Returns
    -------
    TrackingProblem
    """
    entry = config["maneuvers"][maneuver_name]
    man = maneuver_from_config(maneuver_name, maneuver_entry(config, maneuver_name),
                               known_starts=config.get("flights"))
    q, r = weights_from_config(man, entry)
    solve = config.get("solve", {})
    limits = solve.get("control_limits_deg")
    u_min = u_max = None
    if limits:
        u_min = np.full(4, -np.inf)
        u_max = np.full(4, np.inf)
        for name, (lo, hi) in limits.items():
            i = CONTROL_NAMES.index(name)
            u_min[i], u_max[i] = np.radians(lo), np.radians(hi)
        # controls without limits keep infinite bounds; the kernels treat them as unlimited
    return TrackingProblem(A, B, x_trim, u_trim, names, man, q=q, r=r,
                           terminal=entry.get("terminal"),
                           reduced=solve.get("reduced", "exact"), u_min=u_min, u_max=u_max)

