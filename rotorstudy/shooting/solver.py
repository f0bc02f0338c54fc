"""Multiple shooting for the two-point boundary-value problem of a manoeuvre (docs/architecture.md §12).

The BNDSCO procedure of the paper (§III) with a modern Newton method:

- NS segments ``[t_j, t_{j+1}]`` of equal length, NI fixed RK4 steps each (step ``h = tf/(NS NI)``);
  unknowns ``Z_j = z(t_j)``, j = 0..NS, with z = [x, x_CO, lambda_x, lambda_CO] (N = 2n + 2).
  The solver owns this grid: it writes NS, NI and h into the problem array and samples the
  target change at every half step.
- Residual ``F = [r_a(Z_0); F_0; ...; F_{NS-1}; r_b(Z_NS)]`` with the jumps
  ``F_j = z(t_{j+1}; t_j, Z_j) - Z_{j+1}`` and the separated boundary conditions of
  :class:`rotorstudy.ocp.TrackingProblem` (initial rows first, terminal rows last).
- Jacobian: :mod:`rotorstudy.shooting.system` (almost block diagonal; factored block by block
  from both ends, or by SuperLU).
- Blocks ``G_j = ∂z(t_{j+1})/∂Z_j`` either from the variational equations integrated with the
  same RK4 stages (``jacobian="exact"``; for the nonlinear models with the model's second
  derivatives by differences of exact first derivatives), or from the same variational
  equations without the costate-weighted second derivatives of the model
  (``jacobian="gauss_newton"``, the nonlinear models only: the Gauss–Newton method of SQP,
  linearly convergent to the exact solution, since the residual stays exact), or with the
  model's second derivatives of each segment's first stage (``jacobian="segment_hessian"``, the
  nonlinear models: one second-derivative evaluation per segment), or by forward
  differences of the segment integration (``jacobian="fd"``, the paper's way: N extra
  integrations of every segment). All segments are computed by one numba call per Jacobian,
  in parallel over segments (:class:`rotorstudy.shooting.kernels.SegmentKernels`).
- Damped Newton: :mod:`rotorstudy.shooting.newton` (NLEQ-ERR, block reuse, Broyden updates,
  the Gauss-Newton fallback).
- Norms are scaled RMS norms with a scale per component of z (the largest magnitude of that
  component over all nodes, before and after the full Newton step, floored at
  ``REL_SCALE_FLOOR`` times the largest scale of its group — states, cost, costates — so that
  components identically zero do not measure rounding noise).

Function calls are counted as evaluations of the augmented right-hand side (nfev: state, cost,
costate and control law together; 4 per RK4 step) and of its analytic Jacobian in the
variational equations (njev, 4 per RK4 step). ``call_ratio`` = (nfev + njev) per iteration
divided by the calls of one forward simulation, NS NI 4 (paper Fig. 20).
"""
from __future__ import annotations

import logging

import numpy as np

from rotorstudy.kernels import layout
from rotorstudy.shooting.kernels import SegmentKernels
from rotorstudy.shooting.newton import DampedNewton
from rotorstudy.shooting.result import CONVERGED, STATUS, ShootingResult
from rotorstudy.shooting.system import LINEAR_SOLVERS, BlockSystem

log = logging.getLogger(__name__)

JACOBIANS = ("exact", "segment_hessian", "gauss_newton", "fd")
FALLBACKS = (None, "exact", "segment_hessian", "fd")
#: relative floor of the component scales, within their group (states, cost, costates)
REL_SCALE_FLOOR = 1e-3
#: absolute floor of the component scales
ABS_SCALE_FLOOR = 1e-12
#: relative forward-difference step for jacobian="fd" (sqrt of the machine epsilon)
FD_REL_STEP = float(np.sqrt(np.finfo(float).eps))


class MultipleShooting:
    """Multiple-shooting solver of a :class:`rotorstudy.ocp.TrackingProblem`.

    Parameters
    ----------
    problem : rotorstudy.ocp.TrackingProblem
    ns : int
        Number of shooting segments NS (nodes: NS + 1).
    ni : int
        RK4 steps per segment NI.
    jacobian : {'exact', 'segment_hessian', 'gauss_newton', 'fd'}, optional
        Segment blocks from the variational equations (default ``exact``; ``segment_hessian``
        and ``gauss_newton`` for the nonlinear models) or by forward differences.
    tol : float, optional
        Convergence tolerance on the scaled maximum norm of the Newton correction [-].
    max_iterations : int, optional
        Newton iteration limit.
    reuse : int, optional
        Iterations that may keep the blocks of the last rebuild (0: rebuild every iteration).
    broyden : bool, optional
        Update kept blocks by Broyden rank-one updates (needs reuse > 0).
    damping_initial : float, optional
        First damping factor α_0 in (0, 1] (Deuflhard: 1 for mildly, 1e-2 for highly nonlinear
        problems).
    damping_min : float, optional
        Smallest damping factor before the solve is declared diverged.
    threads : int, optional
        numba threads for the segment kernels (default: numba's default).
    permc_spec : str, optional
        SuperLU column ordering (default ``"NATURAL"``: with the almost-block-diagonal row order
        this keeps all fill inside the band; ``linear_solver="superlu"`` only).
    linear_solver : {'abd', 'superlu'}, optional
        The factorisation of the shooting matrix (:mod:`rotorstudy.shooting.system`): block by
        block on its structure (default) or by SuperLU; the same elimination with partial
        pivoting in another order.
    fallback : {None, 'exact', 'segment_hessian', 'fd'}, optional
        With ``jacobian="gauss_newton"``: the blocks to continue with when Gauss-Newton stalls
        (:class:`rotorstudy.shooting.newton.BlockSwitch`). The result's ``jacobian`` then reads
        ``"gauss_newton+exact"`` (or ``+fd``) and ``extras["switched_at"]`` gives the iteration.
    """

    def __init__(self, problem, ns, ni, jacobian="exact", tol=1e-8, max_iterations=30, reuse=0,
                 broyden=False, damping_initial=1.0, damping_min=1e-4, threads=None,
                 permc_spec="NATURAL", fallback=None, linear_solver="abd"):
        if int(ns) < 1 or int(ni) < 1:
            raise ValueError(f"ns and ni must be >= 1, got {ns}, {ni}")
        if jacobian not in JACOBIANS:
            raise ValueError(f"jacobian must be one of {JACOBIANS}, got {jacobian!r}")
        if not 0.0 < damping_min <= damping_initial <= 1.0:
            raise ValueError("need 0 < damping_min <= damping_initial <= 1")
        if tol <= 0 or max_iterations < 1 or reuse < 0:
            raise ValueError("need tol > 0, max_iterations >= 1, reuse >= 0")
        if broyden and reuse < 1:
            raise ValueError("broyden updates need reuse >= 1")
        if fallback not in FALLBACKS:
            raise ValueError(f"fallback: got {fallback!r}; allowed: {FALLBACKS}")
        if linear_solver not in LINEAR_SOLVERS:
            raise ValueError(f"linear_solver: got {linear_solver!r}; allowed: {LINEAR_SOLVERS}")
        self.problem = problem
        dyn = problem.dynamics
        self.kernels = SegmentKernels(dyn.block_modes)
        offered = self.kernels.modes + ("fd",)
        if jacobian not in offered:
            raise ValueError(f"jacobian: got {jacobian!r}; this problem offers "
                             f"{', '.join(offered)}")
        self.jacobian = jacobian
        self.newton_options = dict(tol=float(tol), max_iterations=int(max_iterations),
                                   reuse=int(reuse), broyden=bool(broyden),
                                   damping_initial=float(damping_initial),
                                   damping_min=float(damping_min), fallback=fallback)
        self.tol = float(tol)
        import numba  # only for the thread count: numba is loaded with the kernels anyway
        if threads is not None:
            numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
        #: numba threads of the segment kernels (recorded in the solution: its wall times
        #: depend on it)
        self.threads = int(numba.get_num_threads())
        self._grid(int(ns), int(ni))
        self.system = BlockSystem(self.ns, self.n, self.N, problem.initial_jacobian(),
                                  permc_spec, linear_solver, self.threads)
        self._groups = [np.arange(self.n), np.array([self.n]), np.arange(self.n + 1, 2 * self.n + 1),
                        np.array([2 * self.n + 1])]

    def _grid(self, ns, ni):
        """The grid: nodes, integration points, target samples, and the problem array."""
        p = self.problem
        self.ns, self.ni = ns, ni
        self.n, self.N = p.n, p.N
        tf = p.t_final
        self.h = tf / (ns * ni)
        self.t = np.arange(ns * ni + 1) * self.h
        self.t[-1] = tf
        self.t_nodes = self.t[::ni].copy()
        self.tgt = np.ascontiguousarray(p.delta(np.arange(2 * ns * ni + 1) * (0.5 * self.h)))
        self.P = layout.set_grid(p.kernel_params(), ns, ni, self.h)
        self.calls = ns * ni * 4                   # model calls of one forward integration

    # ------------------------------------------------------------------ the shooting system
    def residual(self, Z):
        """Residual F(Z) in the row order of M (None if an integration blew up) and the
        segment end states (NS, N)."""
        Z = np.ascontiguousarray(Z, dtype=float)
        ends = np.empty((self.ns, self.N))
        self.kernels.ends(Z, self.P, self.tgt, ends)
        if not np.all(np.isfinite(ends)):
            return None, ends
        p = self.problem
        F = np.concatenate([p.initial_residual(Z[0]), (ends - Z[1:]).ravel(),
                            p.terminal_residual(Z[-1])])
        return F, ends

    def blocks(self, Z, ends=None, method=None):
        """Segment Jacobians G_j (NS, N, N), end states, and the calls spent (nfev, njev).

        ``method`` (default: the solver's ``jacobian``): ``exact``, ``gauss_newton``,
        ``segment_hessian`` or ``fd``;
        ``ends`` (the end states at Z) are needed by ``fd`` and computed if not given.
        """
        Z = np.ascontiguousarray(Z, dtype=float)
        method = method or self.jacobian
        G = np.empty((self.ns, self.N, self.N))
        if method != "fd":
            ends = np.empty((self.ns, self.N))
            self.kernels.variational(Z, self.P, self.tgt, ends, G, method)
            return G, ends, self.calls, self.calls
        nfev = 0
        if ends is None:
            ends = np.empty((self.ns, self.N))
            self.kernels.ends(Z, self.P, self.tgt, ends)
            nfev += self.calls
        self.kernels.fd(Z, self.P, self.tgt, self.fd_steps(Z), ends, G)
        return G, ends, nfev + self.calls * self.N, 0

    def factor(self, G, Z):
        """Factors of M with the blocks G and the terminal rows at Z."""
        return self.system.factor(G, self.problem.terminal_jacobian(Z[-1]))

    def second_order_parity(self, Z):
        """``even`` or ``odd``: the parity of the number of negative directions of the second
        variation at the extremal Z, from the sign of det M (exact blocks) at Z against its
        sign at the impulsive guess, the trim, where the problem is the linear-quadratic one of
        the linearisation (index 0); ``singular`` if either determinant is zero or
        either set of blocks is not finite (measured: M3's hover turn at its trim, NS200-NI4,
        from segment 32 on; not investigated).

        Why: along a family of extremals the index of the second variation changes only where
        the linearised boundary-value problem, and so M, is singular (Morse's index theorem:
        each such point is a conjugate point), and det M changes sign there. Odd: the extremal
        is stationary but not a local minimum. Even: consistent with a minimum (index 0, or 2,
        4, ...), not a proof of one. Measured: the deceleration at 60 kt, M4, NS200-NI4, is odd
        from 0.35 to 0.8 of its amplitude and even at 1 (docs/maneuver-library.md). Costs two
        Jacobian evaluations and two sparse LU factorisations.
        """
        p = self.problem
        signs = []
        for nodes in (np.ascontiguousarray(Z, dtype=float), p.impulsive_guess(self.ns)):
            G, *_ = self.blocks(nodes, method="exact")
            if not np.all(np.isfinite(G)):
                return "singular"
            signs.append(self.system.determinant_sign(G, p.terminal_jacobian(nodes[-1])))
        if 0 in signs:
            return "singular"
        return "even" if signs[0] == signs[1] else "odd"

    def scales(self, Z, dZ=None):
        """Scale per component of z (N,), see the module docstring."""
        s = np.max(np.abs(Z), axis=0)
        if dZ is not None:
            s = np.maximum(s, np.max(np.abs(Z + dZ), axis=0))
        out = np.empty_like(s)
        for g in self._groups:
            out[g] = np.maximum(s[g], max(ABS_SCALE_FLOOR, REL_SCALE_FLOOR * s[g].max()))
        return out

    def fd_steps(self, Z):
        """Forward-difference steps sqrt(eps) max(|Z_jc|, max_j |Z_jc|, 1): relative to the
        component's size along the trajectory, with a typical magnitude of 1 (SI) where it is
        zero (an impulsive start)."""
        s = np.maximum(np.max(np.abs(Z), axis=0), 1.0)
        return FD_REL_STEP * np.maximum(np.abs(Z), s[None, :])

    def trajectory(self, Z):
        """z (NS NI + 1, N) and the control perturbations u (NS NI + 1, 4) [rad] on the
        integration grid from the node values Z."""
        Z = np.ascontiguousarray(Z, dtype=float)
        K = self.ns * self.ni
        traj = np.empty((K + 1, self.N))
        ctrl = np.empty((K + 1, 4))
        self.kernels.trajectories(Z, self.P, self.tgt, traj[:K], ctrl[:K])
        traj[K] = Z[-1]
        ctrl[K] = self.problem.controls_along(self.t[-1:], Z[-1:], self.P)[0]
        return traj, ctrl

    # ------------------------------------------------------------------ solve
    def solve(self, Z0=None):
        """Solve the BVP by damped Newton from the node values Z0 (default: impulsive start).

        Parameters
        ----------
        Z0 : array_like, shape (NS + 1, N), optional
            Initial node values (see :func:`interpolate_nodes` for a warm start).

        Returns
        -------
        ShootingResult
        """
        p = self.problem
        Z = p.impulsive_guess(self.ns) if Z0 is None else np.array(Z0, dtype=float, copy=True)
        if Z.shape != (self.ns + 1, self.N):
            raise ValueError(f"Z0 must have shape {(self.ns + 1, self.N)}, got {Z.shape}")
        self.kernels.warm_up(self.P, self.tgt, Z)
        self.system.warm_up()
        out = DampedNewton(self, self.jacobian, **self.newton_options).run(Z)
        return self._result(out)

    def _result(self, out):
        n = self.n
        Z = out.Z
        traj, ctrl = self.trajectory(Z)
        F, _ = self.residual(Z)
        if F is not None:
            r0 = n + 1
            jumps = F[r0:r0 + self.ns * self.N]
            max_jump = float(np.max(np.abs(jumps)))
            max_bc = float(max(np.max(np.abs(F[:r0])), np.max(np.abs(F[r0 + self.ns * self.N:]))))
        else:
            max_jump = max_bc = np.nan
        times = out.seconds
        nit = len(times)
        rb = out.rebuilt[1:]
        calls = out.nfev + out.njev
        cpi = calls / nit if nit else float(calls)
        switched = out.switched_at is not None
        return ShootingResult(
            success=out.status == CONVERGED, status=out.status, reason=STATUS[out.status],
            message=out.message, nit=nit, t=self.t.copy(), y=traj[:, :n + 1].copy(),
            costate=traj[:, n + 1:].copy(), u=ctrl, t_nodes=self.t_nodes.copy(), Z=Z,
            residual=out.residual, step=out.step, damping=out.damping, rebuilt=out.rebuilt,
            seconds=np.r_[np.nan, times],
            cost=float(traj[-1, n]) if np.isfinite(traj[-1, n]) else np.nan,
            seconds_per_iteration=float(times.mean()) if nit else np.nan,
            seconds_full_iteration=float(times[rb].mean()) if rb.any() else np.nan,
            seconds_reuse_iteration=float(times[~rb].mean()) if (~rb).any() else np.nan,
            nfev=int(out.nfev), njev=int(out.njev), calls_per_iteration=float(cpi),
            call_ratio=float(cpi / self.calls),
            max_jump=max_jump, max_boundary=max_bc, ns=self.ns, ni=self.ni,
            jacobian=f"gauss_newton+{out.method}" if switched else out.method,
            failed_iteration=out.failed_at,
            extras={"switched_at": out.switched_at} if switched else {})


def interpolate_nodes(t_nodes, t_src, z_src):
    """Warm start: interpolate a solution z(t) (linearly, per component) onto shooting nodes.

    Parameters
    ----------
    t_nodes : array_like, shape (NS + 1,)
        Nodes of the new grid [s].
    t_src : array_like, shape (K,)
        Times of the known solution [s], increasing; the new nodes must lie inside.
    z_src : array_like, shape (K, N)
        Augmented states of the known solution at t_src, in the new problem's layout.

    Returns
    -------
    numpy.ndarray, shape (NS + 1, N)
    """
    t_src = np.asarray(t_src, dtype=float)
    z_src = np.asarray(z_src, dtype=float)
    t_nodes = np.asarray(t_nodes, dtype=float)
    if t_nodes.min() < t_src[0] - 1e-9 or t_nodes.max() > t_src[-1] + 1e-9:
        raise ValueError("the warm-start solution does not cover the new horizon")
    return np.column_stack([np.interp(t_nodes, t_src, z_src[:, c]) for c in range(z_src.shape[1])])


def solve(problem, ns, ni, Z0=None, **options):
    """Solve ``problem`` by multiple shooting (see :class:`MultipleShooting` for the options).

    Returns
    -------
    ShootingResult
    """
    return MultipleShooting(problem, ns, ni, **options).solve(Z0)
