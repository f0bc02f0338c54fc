"""Multiple shooting for the two-point boundary-value problem of a manoeuvre (DESIGN §7).

The BNDSCO procedure of the paper (§III) with a modern Newton method:

- NS segments ``[t_j, t_{j+1}]`` of equal length, NI fixed RK4 steps each (step ``h = tf/(NS NI)``);
  unknowns ``Z_j = z(t_j)``, j = 0..NS, with z = [x, x_CO, lambda_x, lambda_CO] (N = 2n + 2).
- Residual ``F = [r_a(Z_0); F_0; ...; F_{NS-1}; r_b(Z_NS)]`` with the jumps
  ``F_j = z(t_{j+1}; t_j, Z_j) - Z_{j+1}`` and the separated boundary conditions of
  :class:`rotorstudy.ocp.TrackingProblem` (initial rows first, terminal rows last).
- Jacobian ``M``: rows ``[∂r_a/∂Z_0]``, ``[G_j, -I]`` at block columns (j, j+1), ``[∂r_b/∂Z_NS]``.
  With this row order M is *almost block diagonal* (a band of half-width about 1.5 N). It is
  assembled as a ``scipy.sparse`` CSC matrix on a pattern fixed once per solver and factored by
  SuperLU (:func:`scipy.sparse.linalg.splu`, partial pivoting): never dense, no condensing (the
  condensed ``G_{NS-1}...G_0`` is hopelessly ill-conditioned for an unstable system).
- Blocks ``G_j = ∂z(t_{j+1})/∂Z_j`` either exactly (``jacobian="exact"``: the variational
  equations integrated with the same RK4 stages, so G is the derivative of the discrete segment
  map; for the nonlinear models with second derivatives of the model by differences of exact
  first derivatives), or by the same variational equations without the costate-weighted second
  derivatives of the model (``jacobian="gauss_newton"``, the nonlinear models only: Newton's
  method becomes the Gauss–Newton method of SQP, linearly convergent to the exact solution,
  since the residual stays exact), or by forward differences of the segment integration
  (``jacobian="fd"``, the paper's way: N extra integrations of every segment). All segments
  are computed by one numba call per Jacobian, in parallel over segments.
- Block reuse: ``reuse=k`` keeps the blocks (and the LU factors) of the last full rebuild for up to
  k further iterations (simplified Newton); with ``broyden=True`` the kept blocks are instead
  updated per segment by Broyden's rank-one formula ``G_j += (y_j - G_j s_j) s_j^T / s_j^T s_j``
  (s_j the step of node j, y_j the change of that segment's end state) and refactored. A rebuild
  is forced whenever the monotonicity test fails on kept blocks.

Damping (documented choice): the error-oriented, affine-covariant global Newton method NLEQ-ERR of
Deuflhard (*Newton Methods for Nonlinear Problems*, 2004, §3.3; the strategy of NLEQ1 and BVPSOL):

- Newton correction ``ΔZ = -M^-1 F(Z)``; trial ``Z + α ΔZ``; simplified correction
  ``ΔZbar = -M^-1 F(Z + α ΔZ)`` with the same factors (a back-substitution only).
- *Restricted natural monotonicity test*: accept if ``Θ = ‖ΔZbar‖/‖ΔZ‖ <= 1 - α/4``; otherwise
  ``α ← min(α/2, μ')`` with the corrector estimate ``μ' = ½‖ΔZ‖α² / ‖ΔZbar - (1-α)ΔZ‖``.
  If the test passes and μ' >= 4α, α is increased to min(1, μ') and the trial repeated.
- Predictor for the next iteration ``α = min(1, μ)``,
  ``μ = ‖ΔZ_prev‖ ‖ΔZbar_prev‖ / (‖ΔZbar_prev - ΔZ‖ ‖ΔZ‖) α_prev``.
- Norms are scaled RMS norms with a scale per component of z (the largest magnitude of that
  component over all nodes, before and after the full Newton step, floored at
  ``REL_SCALE_FLOOR`` times the largest scale of its group — states, cost, costates — so that
  components identically zero do not measure rounding noise).
- Convergence: the scaled maximum norm of the correction (ΔZ at full step, or ΔZbar after an
  undamped accepted step, which is then added) is at most ``tol``.
- Failure: α below ``damping_min`` → ``"diverged"``; a non-finite integration → ``"integration
  blew up"`` (a trial step that blows up is damped like a failed test first); SuperLU reporting an
  exactly singular matrix, or (after row and column equilibration) a pivot ratio below
  ``SINGULAR_PIVOT_RATIO`` confirmed by a condition estimate above ``1/SINGULAR_RCOND`` →
  ``"singular Jacobian"``; ``max_iterations`` reached → ``"too many iterations"``. Status codes
  are in :data:`STATUS`. A result never claims ``success`` unless converged.

Function calls are counted as evaluations of the augmented right-hand side (nfev: state, cost,
costate and control law together; 4 per RK4 step) and of its analytic Jacobian in the
variational equations (njev, 4 per RK4 step). ``call_ratio`` = (nfev + njev) per iteration divided
by the calls of one forward simulation, NS NI 4 (paper Fig. 20).
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, onenormest, splu

from rotorstudy.kernels import shooting as ks

log = logging.getLogger(__name__)

__all__ = [
    "STATUS",
    "JACOBIANS",
    "MultipleShooting",
    "ShootingResult",
    "interpolate_nodes",
    "solve",
]

#: status code -> reason (BVPSOL-style)
STATUS = {
    0: "converged",
    1: "too many iterations",
    2: "diverged",
    3: "singular Jacobian",
    4: "integration blew up",
}
CONVERGED, TOO_MANY_ITERATIONS, DIVERGED, SINGULAR, BLEW_UP = range(5)
JACOBIANS = ("exact", "gauss_newton", "fd")
#: fallback: near the solution (residual below GN_STALL_RESIDUAL times the initial one) the
#: Gauss-Newton blocks count as stalled when the damping factor on fresh blocks falls below
#: GN_STALL_DAMPING, or when two iterations together reduced the residual by less than
#: GN_SLOW_FACTOR (linear convergence too slow to be worth its cheaper iterations)
GN_STALL_DAMPING = 1e-2
GN_STALL_RESIDUAL = 1e-3
GN_SLOW_FACTOR = 2.0
FALLBACKS = (None, "exact", "fd")

#: relative floor of the component scales, within their group (states, cost, costates)
REL_SCALE_FLOOR = 1e-3
#: absolute floor of the component scales
ABS_SCALE_FLOOR = 1e-12
#: min |U_ii| / max |U_ii| of the equilibrated LU factors below which M is suspected singular
SINGULAR_PIVOT_RATIO = 1e-13
#: reciprocal condition number (1-norm estimate, equilibrated M) below which M is singular
SINGULAR_RCOND = 1e-15
#: relative forward-difference step for jacobian="fd" (sqrt of the machine epsilon)
FD_REL_STEP = float(np.sqrt(np.finfo(float).eps))


class _Singular(Exception):
    pass


class _Factors:
    """LU factors of the equilibrated matrix Dr M Dc; solve(b) returns M^-1 b."""

    def __init__(self, lu, rs, cs):
        self.lu, self.rs, self.cs = lu, rs, cs

    def solve(self, b):
        return self.cs * self.lu.solve(self.rs * b)


_E2 = np.empty((0, 0))
_E3 = np.empty((0, 0, 0))


def segment_ends(Z, P, tgt, ends):
    """End states of every segment (one parallel kernel call, see
    :func:`rotorstudy.kernels.shooting.segments`)."""
    ks.segments(ks.MODE_ENDS, Z, P, tgt, _E2, _E2, ends, _E3, _E2, _E2)


def segment_variational(Z, P, tgt, ends, G, method="exact"):
    """End states and exact blocks G_j of every segment (one parallel kernel call)."""
    ks.segments(ks.MODE_VARIATIONAL, Z, P, tgt, _E2, _E2, ends, G, _E2, _E2)


def segment_fd(Z, P, tgt, steps, base, G):
    """Forward-difference blocks G_j of every segment (one parallel kernel call)."""
    ks.segments(ks.MODE_FD, Z, P, tgt, steps, base, _E2, G, _E2, _E2)


def segment_trajectories(Z, P, tgt, traj, ctrl):
    """z and u at every integration point but the last (one parallel kernel call)."""
    ks.segments(ks.MODE_TRAJECTORY, Z, P, tgt, _E2, _E2, _E2, _E3, traj, ctrl)


class LinearKernels:
    """The segment kernels of the linear models (M1, M2), as the solver calls them.

    A problem may bring its own set as a ``kernels`` attribute with the same four functions and
    ``variational``: the block modes (``"exact"``, ``"gauss_newton"``) that
    ``segment_variational(..., method)`` computes, the first the default (empty if none); the
    solver uses ``problem.kernels`` when present, this set otherwise.
    """

    variational = ("exact",)
    segment_ends = staticmethod(segment_ends)
    segment_variational = staticmethod(segment_variational)
    segment_fd = staticmethod(segment_fd)
    segment_trajectories = staticmethod(segment_trajectories)


@dataclass
class ShootingResult:
    """Record of one multiple-shooting solve (scipy / python-control vocabulary).

    Attributes
    ----------
    success : bool
        True only if converged.
    status : int
        Key of :data:`STATUS`.
    reason : str
        ``STATUS[status]``.
    message : str
        One sentence: what happened and at which iteration.
    nit : int
        Newton iterations done.
    t : numpy.ndarray, shape (NS NI + 1,)
        Integration grid [s].
    y : numpy.ndarray, shape (NS NI + 1, n + 1)
        Perturbation states and the cost state x_CO along the grid [SI].
    costate : numpy.ndarray, shape (NS NI + 1, n + 1)
        Costates lambda_x and lambda_CO along the grid.
    u : numpy.ndarray, shape (NS NI + 1, 4)
        Control perturbations along the grid [rad].
    t_nodes : numpy.ndarray, shape (NS + 1,)
        Shooting nodes [s].
    Z : numpy.ndarray, shape (NS + 1, N)
        Final node values.
    residual, step, damping : numpy.ndarray, shape (nit + 1,)
        Entry 0: before the first iteration (residual only); entry k: after iteration k. residual
        is max |F| over all jumps and boundary conditions [SI, mixed]; step the scaled RMS norm of
        the undamped Newton correction of iteration k [-]; damping the accepted factor α [-].
    rebuilt : numpy.ndarray of bool, shape (nit + 1,)
        Whether iteration k rebuilt the Jacobian blocks.
    seconds : numpy.ndarray, shape (nit + 1,)
        Wall time of iteration k after JIT warm-up (entry 0: NaN) [s].
    cost : float
        J = x_CO(tf) [s] (NaN if the final integration blew up).
    seconds_per_iteration : float
        Mean wall time of a Newton iteration after JIT warm-up [s].
    seconds_full_iteration, seconds_reuse_iteration : float
        Mean over iterations that rebuilt the blocks / that kept them (NaN if none) [s].
    nfev, njev : int
        Right-hand-side and analytic-Jacobian evaluations over the whole solve.
    calls_per_iteration : float
        (nfev + njev) / nit.
    call_ratio : float
        calls_per_iteration / (NS NI 4).
    max_jump, max_boundary : float
        max |F| over the jumps, over the boundary conditions, at the final Z.
    failed_iteration : int or None
        Iteration at which a failure was detected.
    """

    success: bool
    status: int
    reason: str
    message: str
    nit: int
    t: np.ndarray
    y: np.ndarray
    costate: np.ndarray
    u: np.ndarray
    t_nodes: np.ndarray
    Z: np.ndarray
    residual: np.ndarray
    step: np.ndarray
    damping: np.ndarray
    rebuilt: np.ndarray
    seconds: np.ndarray
    cost: float
    seconds_per_iteration: float
    seconds_full_iteration: float
    seconds_reuse_iteration: float
    nfev: int
    njev: int
    calls_per_iteration: float
    call_ratio: float
    max_jump: float
    max_boundary: float
    ns: int
    ni: int
    jacobian: str
    failed_iteration: int | None = None
    extras: dict = field(default_factory=dict)


_WARM = set()


class MultipleShooting:
    """Multiple-shooting solver of a :class:`rotorstudy.ocp.TrackingProblem`.

    Parameters
    ----------
    problem : rotorstudy.ocp.TrackingProblem
    ns : int
        Number of shooting segments NS (nodes: NS + 1).
    ni : int
        RK4 steps per segment NI.
    jacobian : {'exact', 'gauss_newton', 'fd'}, optional
        Segment blocks from the variational equations (default ``exact``; ``gauss_newton`` for
        the nonlinear models) or by forward differences.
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
        this keeps all fill inside the band).
    fallback : {None, 'exact', 'fd'}, optional
        With ``jacobian="gauss_newton"``: when Gauss-Newton stalls (near the solution, residual
        below ``GN_STALL_RESIDUAL`` times the initial one: the damping factor on fresh blocks
        falls below ``GN_STALL_DAMPING``, or two iterations reduce the residual less than
        ``GN_SLOW_FACTOR``; anywhere: the damping falls below ``damping_min``), continue with
        these blocks (Newton proper) from the current iterate. The result's ``jacobian`` then
        reads ``"gauss_newton+exact"`` (or ``+fd``) and ``extras["switched_at"]`` gives the
        iteration.
    """

    def __init__(self, problem, ns, ni, jacobian="exact", tol=1e-8, max_iterations=30, reuse=0,
                 broyden=False, damping_initial=1.0, damping_min=1e-4, threads=None,
                 permc_spec="NATURAL", fallback=None):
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
        self.fallback = fallback
        self.switched_at = None
        self.problem = problem
        self.kernels = getattr(problem, "kernels", LinearKernels)
        offered = tuple(self.kernels.variational) + ("fd",)
        if jacobian not in offered:
            raise ValueError(f"jacobian: got {jacobian!r}; this problem offers "
                             f"{', '.join(offered)}")
        self.ns, self.ni = int(ns), int(ni)
        self.jacobian = self._jacobian0 = jacobian
        self.tol = float(tol)
        self.max_iterations = int(max_iterations)
        self.reuse = int(reuse)
        self.broyden = bool(broyden)
        self.damping_initial = float(damping_initial)
        self.damping_min = float(damping_min)
        self.permc_spec = permc_spec
        if threads is not None:
            import numba
            numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
        n, N = problem.n, problem.N
        self.n, self.N = n, N
        tf = problem.t_final
        self.h = tf / (self.ns * self.ni)
        k = np.arange(self.ns * self.ni + 1)
        self.t = k * self.h
        self.t[-1] = tf
        self.t_nodes = self.t[::self.ni].copy()
        self.tgt = np.ascontiguousarray(problem.delta(np.arange(2 * self.ns * self.ni + 1)
                                                      * (0.5 * self.h)))
        self.P = problem.kernel_params(self.h, self.ni)
        self._ends = np.empty((self.ns, N))
        self._G = np.empty((self.ns, N, N))
        self._Ja = problem.initial_jacobian()
        self._build_pattern()
        self._groups = [np.arange(n), np.array([n]), np.arange(n + 1, 2 * n + 1),
                        np.array([2 * n + 1])]
        self.calls_per_integration = self.ns * self.ni * 4

    # ------------------------------------------------------------------ sparse pattern
    def _build_pattern(self):
        ns, n, N = self.ns, self.n, self.N
        r0 = n + 1
        rows, cols = [], []
        a, b = np.meshgrid(np.arange(n + 1), np.arange(N), indexing="ij")
        rows.append(a.ravel())
        cols.append(b.ravel())
        a, b = np.meshgrid(np.arange(N), np.arange(N), indexing="ij")
        j = np.arange(ns)[:, None]
        rows.append((r0 + j * N + a.ravel()[None, :]).ravel())
        cols.append((j * N + b.ravel()[None, :]).ravel())
        d = np.arange(N)
        rows.append((r0 + j * N + d[None, :]).ravel())
        cols.append(((j + 1) * N + d[None, :]).ravel())
        a, b = np.meshgrid(np.arange(n + 1), np.arange(N), indexing="ij")
        rows.append(r0 + ns * N + a.ravel())
        cols.append(ns * N + b.ravel())
        rows = np.concatenate(rows)
        cols = np.concatenate(cols)
        size = (ns + 1) * N
        ident = np.arange(rows.size, dtype=float) + 1.0   # +1: no explicit zeros dropped
        M = sp.coo_matrix((ident, (rows, cols)), shape=(size, size)).tocsc()
        if M.nnz != rows.size:
            raise RuntimeError("internal error: duplicate entries in the shooting pattern")
        self._perm = M.data.astype(np.int64) - 1
        self._indices = M.indices.copy()
        self._indptr = M.indptr.copy()
        self._size = size
        self._minus_ones = -np.ones(ns * N)

    def _assemble(self, G, Jb, Ja=None, minus=None):
        """CSC matrix M from its blocks (``minus``: the (NS, N) entries standing for -I)."""
        Ja = self._Ja if Ja is None else Ja
        minus = self._minus_ones if minus is None else minus.ravel()
        data = np.concatenate([Ja.ravel(), G.ravel(), minus, Jb.ravel()])
        return sp.csc_matrix((data[self._perm], self._indices, self._indptr),
                             shape=(self._size, self._size))

    def _factor(self, G, Jb):
        """LU factors of the equilibrated M (rows, then columns, scaled to unit maximum).

        The scaling is done on the blocks before assembly. Singular if SuperLU meets an exactly
        zero pivot, or if the pivots span more than 1/SINGULAR_PIVOT_RATIO and a 1-norm estimate
        of the condition number of the equilibrated matrix exceeds 1/SINGULAR_RCOND.
        """
        ns, N = self.ns, self.N
        Ja = self._Ja
        absG = np.abs(G)
        row_a = np.abs(Ja).max(axis=1)
        row_g = np.maximum(absG.max(axis=2), 1.0)            # the -I entry counts too
        row_b = np.abs(Jb).max(axis=1)
        rows = np.concatenate([row_a, row_g.ravel(), row_b])
        if not np.all(np.isfinite(rows)) or np.any(rows == 0.0):
            raise _Singular("a zero or non-finite row")
        ra, rg, rb = 1.0 / row_a, 1.0 / row_g, 1.0 / row_b
        col = np.zeros((ns + 1, N))
        col[:-1] = (absG * rg[:, :, None]).max(axis=1)
        col[1:] = np.maximum(col[1:], rg)                     # -I of segment j-1 in node j
        col[0] = np.maximum(col[0], (np.abs(Ja) * ra[:, None]).max(axis=0))
        col[-1] = np.maximum(col[-1], (np.abs(Jb) * rb[:, None]).max(axis=0))
        if np.any(col == 0.0):
            raise _Singular("a zero column")
        cs = 1.0 / col
        M = self._assemble(G * rg[:, :, None] * cs[:-1, None, :], Jb * rb[:, None] * cs[-1],
                           Ja * ra[:, None] * cs[0], -rg * cs[1:])
        rs = np.concatenate([ra, rg.ravel(), rb])
        cs = cs.ravel()
        try:
            lu = splu(M, permc_spec=self.permc_spec)
        except RuntimeError as exc:             # "Factor is exactly singular"
            raise _Singular(str(exc)) from None
        diag = np.abs(lu.U.diagonal())
        if not np.all(np.isfinite(diag)):
            raise _Singular("non-finite pivots")
        ratio = diag.min() / diag.max()
        if ratio <= SINGULAR_PIVOT_RATIO:
            op = LinearOperator(M.shape, matvec=lu.solve, rmatvec=lambda b: lu.solve(b, "T"),
                                dtype=float)
            cond = onenormest(op) * float(abs(M).sum(axis=0).max())
            if not cond < 1.0 / SINGULAR_RCOND:
                raise _Singular(f"condition number estimate {cond:.1e}")
        return _Factors(lu, rs, cs)

    # ------------------------------------------------------------------ residual and blocks
    def residual(self, Z):
        """Residual vector F(Z) in the row order of M, and the segment end states.

        Parameters
        ----------
        Z : numpy.ndarray, shape (NS + 1, N)

        Returns
        -------
        F : numpy.ndarray, shape ((NS + 1) N,)
        ends : numpy.ndarray, shape (NS, N)
        """
        Z = np.ascontiguousarray(Z, dtype=float)
        ends = np.empty((self.ns, self.N))
        self.kernels.segment_ends(Z, self.P, self.tgt, ends)
        return self._residual_from_ends(Z, ends), ends

    def _residual_from_ends(self, Z, ends):
        if not np.all(np.isfinite(ends)):
            return None
        p = self.problem
        return np.concatenate([p.initial_residual(Z[0]), (ends - Z[1:]).ravel(),
                               p.terminal_residual(Z[-1])])

    def blocks(self, Z, ends=None, method=None):
        """Segment Jacobians G_j (NS, N, N) and end states at Z.

        Parameters
        ----------
        Z : numpy.ndarray, shape (NS + 1, N)
        ends : numpy.ndarray, optional
            End states at Z (needed by ``fd``; computed if not given).
        method : {'exact', 'gauss_newton', 'fd'}, optional
            Default: the solver's ``jacobian``.

        Returns
        -------
        G : numpy.ndarray, shape (NS, N, N)
        ends : numpy.ndarray, shape (NS, N)
        nfev, njev : int
            Calls spent.
        """
        Z = np.ascontiguousarray(Z, dtype=float)
        method = method or self.jacobian
        G = np.empty((self.ns, self.N, self.N))
        calls = self.calls_per_integration
        if method != "fd":
            ends = np.empty((self.ns, self.N))
            self.kernels.segment_variational(Z, self.P, self.tgt, ends, G, method)
            return G, ends, calls, calls
        nfev = 0
        if ends is None:
            ends = np.empty((self.ns, self.N))
            self.kernels.segment_ends(Z, self.P, self.tgt, ends)
            nfev += calls
        steps = self._fd_steps(Z)
        self.kernels.segment_fd(Z, self.P, self.tgt, steps, ends, G)
        return G, ends, nfev + calls * self.N, 0

    def _scales(self, Z, dZ=None):
        """Scale per component of z (N,), see the module docstring."""
        s = np.max(np.abs(Z), axis=0)
        if dZ is not None:
            s = np.maximum(s, np.max(np.abs(Z + dZ), axis=0))
        out = np.empty_like(s)
        for g in self._groups:
            out[g] = np.maximum(s[g], max(ABS_SCALE_FLOOR, REL_SCALE_FLOOR * s[g].max()))
        return out

    def _fd_steps(self, Z):
        """Forward-difference steps sqrt(eps) max(|Z_jc|, max_j |Z_jc|, 1): relative to the
        component's size along the trajectory, with a typical magnitude of 1 (SI) where it is
        zero (an impulsive start)."""
        s = np.maximum(np.max(np.abs(Z), axis=0), 1.0)
        return FD_REL_STEP * np.maximum(np.abs(Z), s[None, :])

    # ------------------------------------------------------------------ warm-up
    def warm_up(self):
        """Compile (or load from cache) every kernel on a one-segment copy of the problem."""
        key = (type(self.problem).__name__, self.n)
        if key in _WARM:
            return
        k = self.kernels
        Z = self.problem.impulsive_guess(1)
        ends = np.empty((1, self.N))
        G = np.empty((1, self.N, self.N))
        tgt = np.ascontiguousarray(self.tgt[:3])
        P = self.problem.kernel_params(self.h, 1)
        k.segment_ends(Z, P, tgt, ends)
        for method in k.variational:
            k.segment_variational(Z, P, tgt, ends, G, method)
        k.segment_fd(Z, P, tgt, np.full((2, self.N), 1e-6), ends, G)
        k.segment_trajectories(Z, P, tgt, np.empty((1, self.N)), np.empty((1, 4)))
        _WARM.add(key)

    # ------------------------------------------------------------------ trajectories
    def trajectory(self, Z):
        """z and u on the integration grid from the node values Z.

        Returns
        -------
        z : numpy.ndarray, shape (NS NI + 1, N)
        u : numpy.ndarray, shape (NS NI + 1, 4)
            Control perturbations [rad].
        """
        Z = np.ascontiguousarray(Z, dtype=float)
        K = self.ns * self.ni
        traj = np.empty((K + 1, self.N))
        ctrl = np.empty((K + 1, 4))
        self.kernels.segment_trajectories(Z, self.P, self.tgt, traj[:K], ctrl[:K])
        traj[K] = Z[-1]
        ctrl[K] = self.problem.controls_along(self.t[-1:], Z[-1:], self.P)[0]
        return traj, ctrl

    # ------------------------------------------------------------------ Newton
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
        self.warm_up()
        self.jacobian, self.switched_at = self._jacobian0, None
        p = self.problem
        Z = p.impulsive_guess(self.ns) if Z0 is None else np.array(Z0, dtype=float, copy=True)
        if Z.shape != (self.ns + 1, self.N):
            raise ValueError(f"Z0 must have shape {(self.ns + 1, self.N)}, got {Z.shape}")
        hist_res, hist_step, hist_damp, hist_rebuilt, times = [], [], [], [], []
        nfev = njev = 0
        calls = self.calls_per_integration
        t_start = time.perf_counter()

        F, ends = self.residual(Z)
        nfev += calls
        status, failed_at, message = None, None, ""
        if F is None:
            status, failed_at = BLEW_UP, 0
            message = "the integration from the initial guess is not finite"
            hist_res.append(np.nan)
        else:
            hist_res.append(float(np.max(np.abs(F))))
        hist_step.append(np.nan)
        hist_damp.append(np.nan)
        hist_rebuilt.append(False)
        log.info("it %3d  residual %.3e  step %9s  damping %6s  %7.2f s", 0, hist_res[0], "-",
                 "-", time.perf_counter() - t_start)

        def finish(Z_new, norm_dz, rebuilt, t_it):
            """Accept a final correction: residual, record, converged or blown up."""
            F_new, ends_new = self.residual(Z_new)
            self._record(hist_res, hist_step, hist_damp, hist_rebuilt, times, F_new, norm_dz,
                         1.0, rebuilt, t_it, k, t_start)
            if F_new is None:
                return (Z_new, F_new, ends_new, BLEW_UP,
                        f"the integration blew up at iteration {k}", k)
            return Z_new, F_new, ends_new, CONVERGED, f"converged in {k} iterations", failed_at

        alpha = self.damping_initial
        lu = G = None
        kept = 0                       # iterations since the last rebuild
        prev = None                    # (‖ΔZ‖, ‖ΔZbar‖, ΔZbar, α) of the last iteration
        force_rebuild = True
        lu_stale = False               # kept blocks changed by Broyden since the last factoring
        k = 0
        while status is None:
            if k >= self.max_iterations:
                status = TOO_MANY_ITERATIONS
                message = f"no convergence in {k} iterations"
                break
            k += 1
            t_it = time.perf_counter()
            rebuilt = False
            try:
                if force_rebuild or lu is None or kept >= self.reuse:
                    G, ends_j, fe, je = self.blocks(Z, ends)
                    nfev += fe
                    njev += je
                    if not np.all(np.isfinite(G)):
                        status, failed_at = BLEW_UP, k
                        message = f"the variational integration blew up at iteration {k}"
                        break
                    lu = self._factor(G, p.terminal_jacobian(Z[-1]))
                    rebuilt, kept, force_rebuild, lu_stale = True, 0, False, False
                else:
                    kept += 1
                    if lu_stale:                # Broyden-updated blocks: refactor
                        lu = self._factor(G, p.terminal_jacobian(Z[-1]))
                        lu_stale = False
                dZ = -lu.solve(F).reshape(Z.shape)
            except _Singular as exc:
                status, failed_at = SINGULAR, k
                message = f"singular Jacobian at iteration {k} ({exc})"
                break
            if not np.all(np.isfinite(dZ)):
                status, failed_at = SINGULAR, k
                message = f"the Newton correction is not finite at iteration {k}"
                break
            scale = self._scales(Z, dZ)
            norm_dz = _rms(dZ, scale)
            if prev is not None and prev[1] > 0.0:
                diff = _rms(prev[2] - dZ, scale)
                mu = (prev[0] * prev[1]) / (diff * norm_dz) * prev[3] if diff * norm_dz > 0 \
                    else 1.0
                alpha = min(1.0, mu)
            if _max(dZ, scale) <= self.tol:
                alpha = 1.0
                Z, F, ends, status, message, failed_at = finish(Z + dZ, norm_dz, rebuilt, t_it)
                nfev += calls
                break
            # damping loop (restricted natural monotonicity test)
            accepted = None
            blown = False
            on_gn = self.fallback is not None and self.jacobian == "gauss_newton"
            # Gauss-Newton counts as stalled below GN_STALL_DAMPING once the residual is small
            # (near the solution, where a short step means its direction is off), else only
            # where the solve would be declared diverged
            near = hist_res[0] > 0 and np.max(np.abs(F)) < GN_STALL_RESIDUAL * hist_res[0]
            floor = max(self.damping_min, GN_STALL_DAMPING) if on_gn and near \
                else self.damping_min
            while True:
                if alpha < floor:
                    break
                Zt = Z + alpha * dZ
                Ft, ends_t = self.residual(Zt)
                nfev += calls
                if Ft is None:
                    blown = True
                    alpha *= 0.25
                    continue
                blown = False                   # reason reflects the last trial
                dZbar = -lu.solve(Ft).reshape(Z.shape)
                norm_bar = _rms(dZbar, scale)
                theta = norm_bar / norm_dz
                denom = _rms(dZbar - (1.0 - alpha) * dZ, scale)
                mu_c = 0.5 * norm_dz * alpha ** 2 / denom if denom > 0 else np.inf
                if theta > 1.0 - 0.25 * alpha:
                    if not rebuilt:
                        break               # kept blocks: rebuild before damping further
                    alpha = min(0.5 * alpha, mu_c)
                    continue
                alpha_new = min(1.0, mu_c)
                if alpha_new >= 4.0 * alpha and alpha < 1.0:
                    alpha = alpha_new
                    continue
                accepted = (Zt, Ft, ends_t, dZbar, norm_bar)
                break
            if accepted is None:
                if not rebuilt and alpha >= floor:
                    force_rebuild = True        # retry this iteration with fresh blocks
                    k -= 1
                    continue
                if on_gn and not blown:
                    # Gauss-Newton directions no longer descend: Newton proper from here
                    log.info("it %3d  Gauss-Newton blocks stalled (damping %.1e): switching to "
                             "%s blocks", k, alpha, self.fallback)
                    self._switch(k)
                    force_rebuild = True
                    alpha = 1.0
                    prev = None
                    k -= 1
                    continue
                status, failed_at = (BLEW_UP if blown else DIVERGED), k
                message = (f"the integration blew up in every trial step of iteration {k}"
                           if blown else
                           f"damping factor below {self.damping_min:g} at iteration {k} "
                           "(Newton diverges from this start)")
                self._record(hist_res, hist_step, hist_damp, hist_rebuilt, times, F, norm_dz,
                             alpha, rebuilt, t_it, k, t_start)
                break
            Zt, Ft, ends_t, dZbar, norm_bar = accepted
            if self.broyden:
                self._broyden_update(G, Zt - Z, ends_t - ends)
                lu_stale = True
            Z, F, ends = Zt, Ft, ends_t
            prev = (norm_dz, norm_bar, dZbar, alpha)
            if alpha == 1.0 and _max(dZbar, scale) <= self.tol:
                Z, F, ends, status, message, failed_at = finish(Z + dZbar, norm_dz, rebuilt, t_it)
                nfev += calls
                break
            if not rebuilt and theta > 0.5:
                force_rebuild = True            # slow contraction on kept blocks
            if on_gn and near and len(hist_res) >= 2 and \
                    np.max(np.abs(F)) * GN_SLOW_FACTOR > hist_res[-2]:
                log.info("it %3d  Gauss-Newton converges slowly (residual %.2e two iterations "
                         "ago): switching to %s blocks", k, hist_res[-2], self.fallback)
                self._switch(k + 1)
                force_rebuild = True
            self._record(hist_res, hist_step, hist_damp, hist_rebuilt, times, F, norm_dz, alpha,
                         rebuilt, t_it, k, t_start)

        nit = len(times)
        return self._result(Z, status, message, failed_at, nit, hist_res, hist_step, hist_damp,
                            hist_rebuilt, times, nfev, njev)

    def _broyden_update(self, G, S, Y):
        """Per-segment Broyden rank-one update of the blocks, in place."""
        s = S[:-1]                                      # step of node j drives segment j
        ss = np.einsum("ij,ij->i", s, s)
        ok = ss > 0
        r = Y - np.einsum("jab,jb->ja", G, s)
        G[ok] += r[ok][:, :, None] * (s[ok] / ss[ok][:, None])[:, None, :]

    @staticmethod
    def _record(res, step, damp, rebuilt_hist, times, F, norm_dz, alpha, rebuilt, t_it, k,
                t_start):
        res.append(float(np.max(np.abs(F))) if F is not None else np.nan)
        step.append(float(norm_dz))
        damp.append(float(alpha))
        rebuilt_hist.append(bool(rebuilt))
        times.append(time.perf_counter() - t_it)
        log.info("it %3d  residual %.3e  step %.3e  damping %.4f  %7.2f s%s", k, res[-1],
                 norm_dz, alpha, time.perf_counter() - t_start, "" if rebuilt else "  (reused)")

    def _result(self, Z, status, message, failed_at, nit, res, step, damp, rebuilt, times, nfev,
                njev):
        n = self.n
        traj, ctrl = self.trajectory(Z)
        F, _ = self.residual(Z)
        if F is not None:
            r0 = n + 1
            jumps = F[r0:r0 + self.ns * self.N]
            max_jump = float(np.max(np.abs(jumps)))
            max_bc = float(max(np.max(np.abs(F[:r0])), np.max(np.abs(F[r0 + self.ns * self.N:]))))
        else:
            max_jump = max_bc = np.nan
        times = np.asarray(times)
        rb = np.asarray(rebuilt[1:], dtype=bool)
        calls = nfev + njev
        cpi = calls / nit if nit else float(calls)
        return ShootingResult(
            success=status == CONVERGED, status=status, reason=STATUS[status], message=message,
            nit=nit, t=self.t.copy(), y=traj[:, :n + 1].copy(), costate=traj[:, n + 1:].copy(),
            u=ctrl, t_nodes=self.t_nodes.copy(), Z=Z,
            residual=np.asarray(res), step=np.asarray(step), damping=np.asarray(damp),
            rebuilt=np.asarray(rebuilt, dtype=bool), seconds=np.r_[np.nan, times],
            cost=float(traj[-1, n]) if np.isfinite(traj[-1, n]) else np.nan,
            seconds_per_iteration=float(times.mean()) if nit else np.nan,
            seconds_full_iteration=float(times[rb].mean()) if rb.any() else np.nan,
            seconds_reuse_iteration=float(times[~rb].mean()) if (~rb).any() else np.nan,
            nfev=int(nfev), njev=int(njev), calls_per_iteration=float(cpi),
            call_ratio=float(cpi / self.calls_per_integration),
            max_jump=max_jump, max_boundary=max_bc, ns=self.ns, ni=self.ni,
            jacobian=(f"gauss_newton+{self.jacobian}" if self.switched_at is not None
                      else self.jacobian),
            failed_iteration=failed_at,
            extras={} if self.switched_at is None else {"switched_at": self.switched_at})

    def _switch(self, k):
        """Continue with the fallback blocks from iteration k on."""
        self.jacobian = self.fallback
        self.switched_at = k


def _rms(v, scale):
    with np.errstate(over="ignore", invalid="ignore"):
        return float(np.sqrt(np.mean((v / scale[None, :]) ** 2)))


def _max(v, scale):
    with np.errstate(over="ignore", invalid="ignore"):
        return float(np.max(np.abs(v / scale[None, :])))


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
