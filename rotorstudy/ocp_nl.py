"""The optimal-control problem of a manoeuvre for the nonlinear models M3 and M4.

Same variables, cost, boundary conditions and node layout as the linear problem
(:class:`rotorstudy.ocp.TrackingProblem`, whose docstring derives them): the unknowns are the
perturbations from the moving trim, so a linear-model solution is a warm start as it stands.
Only the dynamics differ: the full state ``X = X_trim + Xdot_trim t + x`` drives the nonlinear
model, and the controls solve ``dH/du = f_u^T lambda_x + lambda_CO R du = 0`` at every stage
(quasi-Newton from the paper's Hessian ``lambda_CO R``; the kernels in
:mod:`rotorstudy.kernels.shooting_nl`, which also give the Gauss-Newton segment blocks).

The linear model (A, B) the problem is built with serves only the starts: the states M1 lacks
(inflow and flap, for a warm start of M4 from M1) are set to their quasi-static values from the
averaged model M2 (DESIGN §7).
"""
from __future__ import annotations

import numpy as np

from rotorstudy.kernels import shooting_nl as kn
from rotorstudy.ocp import TrackingProblem

NONLINEAR_MODELS = ("M3", "M4")


class _Kernels:
    """The segment kernels the shooting solver calls, for the nonlinear models."""

    variational = ("gauss_newton", "exact")

    @staticmethod
    def segment_ends(Z, P, tgt, ends):
        kn.segment_ends(Z, P, tgt, ends)

    @staticmethod
    def segment_fd(Z, P, tgt, steps, base, G):
        kn.segment_fd(Z, P, tgt, steps, base, G)

    @staticmethod
    def segment_trajectories(Z, P, tgt, traj, ctrl):
        kn.segment_trajectories(Z, P, tgt, traj, ctrl)

    @staticmethod
    def segment_variational(Z, P, tgt, ends, G, method="gauss_newton"):
        kn.segment_variational(Z, P, tgt, ends, G,
                               kn.EXACT if method == "exact" else kn.GAUSS_NEWTON)


class NonlinearTrackingProblem(TrackingProblem):
    """Manoeuvre-tracking problem of M3 (12 states) or M4 (21 states).

    Parameters
    ----------
    aircraft : rotorstudy.aircraft.Aircraft
    model : {'M3', 'M4'}
    A, B : array_like
        A linear model with the same states (M1 for M3, M2 for M4), used for starts only.
    x_trim, u_trim, state_names, maneuver, q, r, terminal
        As for :class:`TrackingProblem` (``x_trim`` the harmonic-balance trim; for M3 its first
        12 entries, with the trim rotor state passed as ``rotor_trim``).
    rotor_trim : array_like, shape (6,)
        Trim inflow and multiblade flap (lambda_0, lambda_1c, lambda_1s, beta_0, beta_1c,
        beta_1s): M3's quasi-static rotor is solved from it at every stage.
    n_azimuth : int
        Azimuth samples per blade passage of M3's averages. Default 2. Assumption: the
        passage-averaged loads of this rotor (4 blades, multiblade flap) are band-limited, so a
        few equally spaced samples integrate them. Measured against 8 samples, hover and 60 kt,
        in trim and at random perturbed states (velocities +-3 m/s, rates +-0.3 rad/s, bank up
        to 1 rad), relative to max(|reference|, 1): 3 samples agree within 1e-13 in f, f_x,
        f_u; 2 samples within 8e-10 in trim and 9e-9 (f), 5e-8 (f_x), 9e-8 (f_u) at the most
        perturbed state; 1 sample only within 6e-3 (tested, ``tests/test_models.py``). Every M3
        evaluation costs n_azimuth M4 load evaluations, so 2 costs half of 4, for a model
        difference far below the model's own accuracy and the shooting tolerance (1e-8).
    """

    kernels = _Kernels()

    def __init__(self, aircraft, model, A, B, x_trim, u_trim, state_names, maneuver, q=None,
                 r=None, terminal=None, rotor_trim=None, n_azimuth=2):
        if model not in NONLINEAR_MODELS:
            raise ValueError(f"model: got {model!r}; allowed: {', '.join(NONLINEAR_MODELS)}")
        super().__init__(A, B, x_trim, u_trim, state_names, maneuver, q=q, r=r,
                         terminal=terminal, reduced="exact")
        expect = 12 if model == "M3" else 21
        if self.n != expect:
            raise ValueError(f"{model} has {expect} states; got a problem with {self.n}")
        self.aircraft = aircraft
        self.model = model
        self.rotor_trim = (np.zeros(6) if rotor_trim is None
                           else np.asarray(rotor_trim, dtype=float).copy())
        self.n_azimuth = int(n_azimuth)

    def kernel_params(self, h, ni):
        """Flat float64 parameter array of :mod:`rotorstudy.kernels.shooting_nl`."""
        n = self.n
        rates = np.zeros(n)
        rates[6:12] = self.trim_rates[6:]
        Pac = self.aircraft.params
        parts = [self.q, self.r, self.u_trim, self.x_trim, rates, self.rotor_trim, Pac]
        slots = [kn.P_OFF_Q, kn.P_OFF_R, kn.P_OFF_UT, kn.P_OFF_XT, kn.P_OFF_XDT, kn.P_OFF_ROT,
                 kn.P_OFF_AC]
        P = np.zeros(kn.HEADER + sum(p.size for p in parts))
        P[kn.P_N] = n
        P[kn.P_MODEL] = 3 if self.model == "M3" else 4
        P[kn.P_NI] = ni
        P[kn.P_H] = h
        P[kn.P_NAZ] = self.n_azimuth
        P[kn.P_PSIDOT_T] = self.psidot_trim
        P[kn.P_LEN_AC] = Pac.size
        offset = kn.HEADER
        for slot, part in zip(slots, parts):
            P[slot] = offset
            P[offset:offset + part.size] = part
            offset += part.size
        return P

    def controls_along(self, t, z, P):
        """Control perturbations (len(t), 4) from the control law at the points z (len(t), N)."""
        tg = self.delta(t)
        return np.array([kn.controls_at(np.ascontiguousarray(zz), float(tt), tg[k], P)
                         for k, (tt, zz) in enumerate(zip(np.atleast_1d(t), np.atleast_2d(z)))])

    def hamiltonian_gradient_along(self, t, z, u):
        """dH/du = f_u(X, U, t)^T lambda_x + lambda_CO R u along (t, z, u), (len(t), 4) [1/rad].

        ``u`` are the control perturbations; f_u is exact (complex step).
        """
        from rotorstudy.kernels.models import m3_jacobians, m4_jacobians

        t = np.atleast_1d(np.asarray(t, dtype=float))
        z = np.atleast_2d(np.asarray(z, dtype=float))
        u = np.atleast_2d(np.asarray(u, dtype=float))
        n = self.n
        X = self.full_states(t, z[:, :n])
        out = np.empty((len(t), 4))
        for k in range(len(t)):
            U = self.u_trim + u[k]
            if self.model == "M4":
                _, _, fu = m4_jacobians(np.ascontiguousarray(X[k]), U, t[k], self.aircraft.params)
            else:
                _, _, fu = m3_jacobians(np.ascontiguousarray(X[k]), U, self.aircraft.params,
                                        self.n_azimuth, self.rotor_trim.copy())
            out[k] = z[k, n + 1:2 * n + 1] @ fu + z[k, 2 * n + 1] * self.r * u[k]
        return out

    def controls(self, z):
        raise NotImplementedError("the nonlinear control law depends on time: use controls_along")

    def rhs(self, t, Z):
        raise NotImplementedError("no numpy right-hand side for the nonlinear models")
