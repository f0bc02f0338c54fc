"""The multiple-shooting Jacobian: its sparse pattern, assembly and factorisation (docs/architecture.md §12).

Rows ``[∂r_a/∂Z_0]``, ``[G_j, -I]`` at block columns (j, j+1), ``[∂r_b/∂Z_NS]``: with this row
order M is *almost block diagonal* (a band of half-width about 1.5 N). Never dense, no
condensing (the condensed ``G_{NS-1}...G_0`` is hopelessly ill-conditioned for an unstable
system). Two factorisations, both Gaussian elimination with partial pivoting of the equilibrated
M:

- ``"abd"`` (default): block by block on the structure (:mod:`rotorstudy.kernels.abd`), from
  both ends at once (two threads when the solver has two), no sparse matrix built;
- ``"superlu"``: M assembled as a ``scipy.sparse`` CSC matrix on a pattern built once per solver
  (on the first assembly) and factored by SuperLU (:func:`scipy.sparse.linalg.splu`), the
  general sparse way.

Both report a singular M the same way (:meth:`BlockSystem.factor`); a suspiciously small pivot
is judged by a condition estimate, which uses SuperLU's factors in either case.
"""
from __future__ import annotations

import threading

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import LinearOperator, onenormest, splu

from rotorstudy.kernels import abd

#: the factorisations of M (module docstring)
LINEAR_SOLVERS = ("abd", "superlu")

#: min |U_ii| / max |U_ii| of the equilibrated LU factors below which M is suspected singular
SINGULAR_PIVOT_RATIO = 1e-13
#: reciprocal condition number (1-norm estimate, equilibrated M) below which M is singular
SINGULAR_RCOND = 1e-15


class Singular(Exception):
    """The shooting Jacobian is (numerically) singular; the message says how it was detected."""


class Factors:
    """SuperLU's factors of the equilibrated matrix Dr M Dc; solve(b) returns M^-1 b."""

    def __init__(self, lu, rs, cs):
        self.lu, self.rs, self.cs = lu, rs, cs

    def solve(self, b):
        return self.cs * self.lu.solve(self.rs * b)


def _both(top, bottom, threads):
    """Run the two halves, on two threads if ``threads`` >= 2 (the kernels release the GIL);
    returns their results."""
    if threads < 2:
        return top(), bottom()
    out = {}

    def run_bottom():
        try:
            out["result"] = bottom()
        except BaseException as exc:       # re-raised in the caller's thread
            out["error"] = exc

    worker = threading.Thread(target=run_bottom)
    worker.start()
    try:
        first = top()
    finally:
        worker.join()
    if "error" in out:
        raise out["error"]
    return first, out["result"]


class BlockFactors:
    """The block factors of the equilibrated Dr M Dc (:mod:`rotorstudy.kernels.abd`, split at
    node m); solve(b) returns M^-1 b, its two halves on two threads if ``threads`` >= 2 (the
    same numbers either way)."""

    def __init__(self, S, piv, Fm, pivm, m, rs, cs, threads):
        self.S, self.piv, self.Fm, self.pivm, self.m = S, piv, Fm, pivm, m
        self.rs, self.cs, self.threads = rs, cs, threads

    def solve(self, b):
        S, piv, m = self.S, self.piv, self.m
        b = np.ascontiguousarray(self.rs * b)
        x = np.empty_like(self.cs)
        y = np.empty((S.shape[0], self.cs.shape[1]))
        r0 = S.shape[1] - self.cs.shape[1]
        top, bottom = np.empty(r0), np.empty(r0)
        _both(lambda: abd.forward_half(S, piv, m, b, y, top, False),
              lambda: abd.forward_half(S, piv, m, b, y, bottom, True), self.threads)
        abd.solve_middle(self.Fm, self.pivm, top, bottom, x[m])
        _both(lambda: abd.back_top(S, y, m, x), lambda: abd.back_bottom(S, y, m, x),
              self.threads)
        return (self.cs * x).ravel()


def _transpositions(perm):
    """The parity of a permutation (an index array) as its count of transpositions mod 2:
    n minus the number of its cycles."""
    perm = np.asarray(perm)
    seen = np.zeros(perm.size, dtype=bool)
    cycles = 0
    for start in range(perm.size):
        if not seen[start]:
            cycles += 1
            j = start
            while not seen[j]:
                seen[j] = True
                j = perm[j]
    return (perm.size - cycles) % 2


class BlockSystem:
    """Pattern, assembly and factorisation of M for NS segments of N unknowns per node.

    Parameters
    ----------
    ns, n, N : int
        Segments, model states and unknowns per node (2 n + 2).
    Ja : ndarray, shape (n + 1, N)
        The constant initial-condition rows ∂r_a/∂Z_0.
    permc_spec : str
        SuperLU column ordering (``"NATURAL"`` keeps all fill inside the band).
    linear_solver : {'abd', 'superlu'}
        The factorisation (module docstring).
    threads : int
        Threads for the two halves of the ``abd`` factorisation (1: one after the other; the
        factors are the same either way).
    """

    def __init__(self, ns, n, N, Ja, permc_spec="NATURAL", linear_solver="abd", threads=1):
        if linear_solver not in LINEAR_SOLVERS:
            raise ValueError(f"linear_solver: got {linear_solver!r}; allowed: {LINEAR_SOLVERS}")
        self.ns, self.n, self.N = ns, n, N
        self.Ja = Ja
        self.permc_spec = permc_spec
        self.linear_solver = linear_solver
        self.threads = int(threads)
        self.size = (ns + 1) * N
        self._pattern = None           # built on the first assembly: only SuperLU needs it

    def _build_pattern(self):
        """The CSC pattern of M and where each block entry goes in it (0.2 s for M1, 0.8 s for
        M2 at NS1500: built only when a matrix is assembled, never on the default block LU's
        path unless a near-singular pivot asks for the condition estimate)."""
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
        size = self.size
        ident = np.arange(rows.size, dtype=float) + 1.0   # +1: no explicit zeros dropped
        M = sp.coo_matrix((ident, (rows, cols)), shape=(size, size)).tocsc()
        if M.nnz != rows.size:
            raise RuntimeError("internal error: duplicate entries in the shooting pattern")
        self._pattern = (M.data.astype(np.int64) - 1, M.indices.copy(), M.indptr.copy())

    def warm_up(self):
        """Load (or compile) the block LU's kernels on a two-segment system of the same sizes,
        so that the first iteration's time excludes it (as the segment kernels' warm-up does)."""
        if self.linear_solver != "abd":
            return
        n, N = self.n, self.N
        eye = np.eye(N)
        tiny = BlockSystem(2, n, N, eye[:n + 1].copy(), self.permc_spec, "abd", self.threads)
        lu = tiny.factor(np.stack([eye, eye]), eye[n + 1:].copy())
        lu.solve(np.ones(tiny.size))

    def assemble(self, G, Jb, Ja=None, minus=None):
        """CSC matrix M from its blocks (``minus``: the (NS, N) entries standing for -I)."""
        if self._pattern is None:
            self._build_pattern()
        perm, indices, indptr = self._pattern
        Ja = self.Ja if Ja is None else Ja
        minus = -np.ones(self.ns * self.N) if minus is None else minus.ravel()
        data = np.concatenate([Ja.ravel(), G.ravel(), minus, Jb.ravel()])
        return sp.csc_matrix((data[perm], indices, indptr), shape=(self.size, self.size))

    def _equilibration(self, G, Jb):
        """Row scales (of Ja, the segments, Jb) and column scales (NS + 1, N): unit maxima."""
        ns, N, Ja = self.ns, self.N, self.Ja
        row_a = np.abs(Ja).max(axis=1)
        row_b = np.abs(Jb).max(axis=1)
        edge = np.concatenate([row_a, row_b])
        if not np.all(np.isfinite(edge)) or np.any(edge == 0.0):
            raise Singular("a zero or non-finite row")
        ra, rb = 1.0 / row_a, 1.0 / row_b
        rg = np.empty((ns, N))                 # segment rows: the -I entry counts too
        col = np.zeros((ns + 1, N))
        if not abd.segment_scales(np.ascontiguousarray(G), rg, col[:-1]):
            raise Singular("a zero or non-finite row")
        col[1:] = np.maximum(col[1:], rg)                     # -I of segment j-1 in node j
        col[0] = np.maximum(col[0], (np.abs(Ja) * ra[:, None]).max(axis=0))
        col[-1] = np.maximum(col[-1], (np.abs(Jb) * rb[:, None]).max(axis=0))
        if np.any(col == 0.0):
            raise Singular("a zero column")
        return ra, rg, rb, 1.0 / col

    def factor(self, G, Jb):
        """LU factors of the equilibrated M (rows, then columns, scaled to unit maximum).

        The scaling is done on the blocks (before assembly, for SuperLU). Singular if the
        elimination meets an exactly zero or a non-finite pivot, or if the pivots span more
        than 1/SINGULAR_PIVOT_RATIO and a 1-norm estimate of the condition number of the
        equilibrated matrix exceeds 1/SINGULAR_RCOND.
        """
        ra, rg, rb, cs = self._equilibration(G, Jb)
        rs = np.concatenate([ra, rg.ravel(), rb])
        if self.linear_solver == "abd":
            return self._factor_blocks(G, Jb, ra, rg, rb, cs, rs)
        M = self._scaled_matrix(G, Jb, ra, rg, rb, cs)
        lu = self._superlu(M)
        diag = np.abs(lu.U.diagonal())
        if not np.all(np.isfinite(diag)):
            raise Singular("non-finite pivots")
        if diag.min() / diag.max() <= SINGULAR_PIVOT_RATIO:
            self._check_condition(M, lu)
        return Factors(lu, rs, cs.ravel())

    def determinant_sign(self, G, Jb):
        """The sign of det M (+1 or -1; 0 if M is singular) from SuperLU's factors of the
        equilibrated matrix (positive row and column scales: the same sign), with the parity of
        its row and column permutations."""
        ra, rg, rb, cs = self._equilibration(G, Jb)
        M = self._scaled_matrix(G, Jb, ra, rg, rb, cs)
        try:
            lu = self._superlu(M)
        except Singular:
            return 0
        d = lu.U.diagonal()
        if not np.all(np.isfinite(d)) or np.any(d == 0.0):
            return 0
        negative = int(np.count_nonzero(d < 0.0))
        odd = (negative + _transpositions(lu.perm_r) + _transpositions(lu.perm_c)) % 2
        return -1 if odd else 1

    def _scaled_matrix(self, G, Jb, ra, rg, rb, cs):
        return self.assemble(G * rg[:, :, None] * cs[:-1, None, :], Jb * rb[:, None] * cs[-1],
                             self.Ja * ra[:, None] * cs[0], -rg * cs[1:])

    def _superlu(self, M):
        try:
            return splu(M, permc_spec=self.permc_spec)
        except RuntimeError as exc:             # "Factor is exactly singular"
            raise Singular(str(exc)) from None

    @staticmethod
    def _check_condition(M, lu):
        """Singular if the condition estimate of M (SuperLU's factors ``lu``) is too large."""
        op = LinearOperator(M.shape, matvec=lu.solve, rmatvec=lambda b: lu.solve(b, "T"),
                            dtype=float)
        cond = onenormest(op) * float(abs(M).sum(axis=0).max())
        if not cond < 1.0 / SINGULAR_RCOND:
            raise Singular(f"condition number estimate {cond:.1e}")

    def _factor_blocks(self, G, Jb, ra, rg, rb, cs, rs):
        """The block factorisation from both ends (:mod:`rotorstudy.kernels.abd`)."""
        ns, N = self.ns, self.N
        G = np.ascontiguousarray(G)
        Ja_s = np.ascontiguousarray(self.Ja * ra[:, None] * cs[0])
        Jb_s = np.ascontiguousarray(Jb * rb[:, None] * cs[-1])
        m = ns // 2                             # fixed: the same factors on 1 or 2 threads
        S = np.empty((ns, Ja_s.shape[0] + N, 2 * N))
        piv = np.empty((ns, N), dtype=np.int64)
        Fm = np.empty((N, N))
        pivm = np.empty(N, dtype=np.int64)
        spans = _both(lambda: abd.factor_half(Ja_s, G, rg, cs, m, S, piv, False),
                      lambda: abd.factor_half(Jb_s, G, rg, cs, m, S, piv, True), self.threads)
        spans += (abd.factor_middle(Ja_s, Jb_s, S, m, Fm, pivm),)
        lo = min(v[0] for v in spans)
        hi = max(v[1] for v in spans)
        if not (np.isfinite(lo) and np.isfinite(hi)):
            raise Singular("non-finite pivots")
        if lo == 0.0:
            raise Singular("a zero pivot: factor is exactly singular")
        if lo / hi <= SINGULAR_PIVOT_RATIO:
            M = self._scaled_matrix(G, Jb, ra, rg, rb, cs)
            self._check_condition(M, self._superlu(M))
        return BlockFactors(S, piv, Fm, pivm, m, rs, cs, self.threads)
