"""LU of the almost-block-diagonal multiple-shooting matrix, block by block (issue 15).

The shooting matrix (:mod:`rotorstudy.shooting.system`) has the rows

    [Ja   0  ...          ]    r0 = N/2 initial rows on node 0
    [G_0  D_0             ]    N rows per segment: G_j on node j, a diagonal D_j on node j+1
    [     G_1  D_1        ]
    [          ...        ]
    [              Jb     ]    r0 terminal rows on node NS

(here already equilibrated: ``G_j`` scaled by its row and column scales, ``D_j`` the scaled -I).
Gaussian elimination with partial pivoting restricted to this structure needs only one
(r0 + N) x 2N work block per segment:

- *From the top* (segments 0 .. m-1): the r0 rows left over from above (the "carry", on node
  j only) stacked on [G_j  D_j]; eliminating node j's N columns with row pivoting among all
  r0 + N rows leaves N pivot rows (U_j on node j, R_j on node j+1) and r0 rows on node j+1 only,
  the next carry. This is banded LU with partial pivoting (LAPACK's gbtrf) without the band's
  zero fill: its multipliers, U_j and R_j stay in the work block.
- *From the bottom* (segments NS-1 .. m): the same with the rows and the two nodes' roles
  mirrored: the carry from below (r0 rows on node j+1) stacked on [D_j  G_j], eliminating node
  j+1's columns; the carry moves up to node j.
- *In the middle*: the two carries meet on node m, r0 + r0 = N rows on N columns, one dense LU.

Eliminating from both ends is Gaussian elimination with partial pivoting of the matrix with its
unknowns in another order (nodes 0 .. m-1, NS .. m+1, then m: the "twisted" or "burn at both
ends" order; the pivot search meets every row with a non-zero in the column), stable in the
same sense; its two halves are independent, so they run on two threads. The split m = NS // 2
is fixed whatever the thread count: the factors, and so every solve, are bit-identical on one
thread and on two. Nothing is condensed (no product of blocks: the condensed G_{NS-1}...G_0 is
hopelessly ill-conditioned for an unstable system).

Cost per segment: at most sum_k (r0 + N - k - 1)(2N - k - 1) multiply-adds over the N columns
(27 000 for N = 26, 132 000 for N = 44); zero multipliers and the pivot row's zero entries are
skipped.
"""
import numpy as np

from rotorstudy.kernels.jit import njit


@njit
def segment_scales(G, rg, colg):
    """The segment rows' equilibration: ``rg[j, a]`` = 1 / max(max_b |G[j, a, b]|, 1) (the -I
    entry of the row counts too) and ``colg[j, b]`` = max_a |G[j, a, b]| rg[j, a], in one pass
    over the blocks instead of numpy's several. Returns False if an entry is not finite."""
    ns, N = G.shape[0], G.shape[1]
    for j in range(ns):
        for a in range(N):
            mx = 1.0
            for b in range(N):
                v = abs(G[j, a, b])
                if not np.isfinite(v):
                    return False
                if v > mx:
                    mx = v
            rg[j, a] = 1.0 / mx
        for b in range(N):
            colg[j, b] = 0.0
        for a in range(N):
            r = rg[j, a]
            for b in range(N):
                v = abs(G[j, a, b]) * r
                if v > colg[j, b]:
                    colg[j, b] = v
    return True


@njit
def _eliminate(A, K, piv):
    """In-place partial-pivot elimination of the first K columns of A (R x C), LAPACK's getrf
    convention: P A = L U with ``piv[k]`` the row swapped with row k at step k (whole rows),
    the unit lower L below the diagonal, U and its part right of column K in the first K rows,
    the eliminated remainder in the rows below. Returns min and max |pivot| (a zero pivot
    leaves its column as it is; the caller reports the matrix singular)."""
    R, C = A.shape
    cols = np.empty(C, dtype=np.int64)
    pmin = np.inf
    pmax = 0.0
    for k in range(K):
        p = k
        big = abs(A[k, k])
        for i in range(k + 1, R):
            a = abs(A[i, k])
            if a > big:
                big = a
                p = i
        piv[k] = p
        if big < pmin:
            pmin = big
        if big > pmax:
            pmax = big
        if big == 0.0 or not np.isfinite(big):
            continue
        if p != k:                     # whole rows, multipliers too (LAPACK's P A = L U)
            for c in range(C):
                t = A[k, c]
                A[k, c] = A[p, c]
                A[p, c] = t
        inv = 1.0 / A[k, k]
        nnz = 0                        # the pivot row's non-zeros right of column k
        for c in range(k + 1, C):
            if A[k, c] != 0.0:
                cols[nnz] = c
                nnz += 1
        for i in range(k + 1, R):
            lik = A[i, k] * inv
            A[i, k] = lik
            if lik != 0.0:
                for q in range(nnz):
                    c = cols[q]
                    A[i, c] -= lik * A[k, c]
    return pmin, pmax


@njit
def _load(A, carry, G, rg, cs_g, dm, r0, N, bottom):
    """The work block of one segment: the carry on top, then the segment's equilibrated rows,
    with the columns of the node to eliminate first (node j from the top, j+1 from the
    bottom)."""
    A[:r0, :N] = carry
    A[:r0, N:] = 0.0
    g0 = N if bottom else 0            # where G goes
    d0 = 0 if bottom else N            # where the diagonal D goes
    for a in range(N):
        r = r0 + a
        for b in range(N):
            A[r, g0 + b] = G[a, b] * rg[a] * cs_g[b]
            A[r, d0 + b] = 0.0
        A[r, d0 + a] = dm[a]


@njit
def factor_half(edge, G, rg, cs, m, S, piv, bottom):
    """Eliminate one half into S and piv: from the top (``bottom`` False: segments 0 .. m-1,
    nodes 0 .. m-1, starting from the initial rows ``edge`` = Ja) or from the bottom (True:
    segments NS-1 .. m, nodes NS .. m+1, from the terminal rows ``edge`` = Jb). ``cs``
    (NS + 1, N) column scales, ``rg`` (NS, N) row scales of the segments. Returns (min, max)
    |pivot|."""
    r0 = edge.shape[0]
    ns, N = G.shape[0], G.shape[1]
    count = ns - m if bottom else m
    step = -1 if bottom else 1
    first = ns - 1 if bottom else 0
    pmin = np.inf
    pmax = 0.0
    carry = np.empty((r0, N))
    for k in range(count):
        j = first + step * k
        if k == 0:
            carry[:] = edge
        else:
            carry[:] = S[j - step, N:, N:]      # the rows the segment before left over
        dm = -rg[j] * cs[j + 1]
        _load(S[j], carry, G[j], rg[j], cs[j], dm, r0, N, bottom)
        lo, hi = _eliminate(S[j], N, piv[j])
        pmin = min(pmin, lo)
        pmax = max(pmax, hi)
    return pmin, pmax


@njit
def factor_middle(Ja, Jb, S, m, Fm, pivm):
    """LU of the two carries on node m (top's above bottom's) into Fm, pivm; returns (min, max)
    |pivot|."""
    ns = S.shape[0]
    r0 = Ja.shape[0]
    N = Fm.shape[0]
    if m == 0:
        Fm[:r0] = Ja
    else:
        Fm[:r0] = S[m - 1, N:, N:]
    if m == ns:
        Fm[r0:] = Jb
    else:
        Fm[r0:] = S[m, N:, N:]
    return _eliminate(Fm, N, pivm)


@njit
def _forward(A, piv, s, K):
    """s = L^-1 P s for one eliminated block (P A = L U over its first K columns), in place:
    the row swaps first, then the unit lower triangle by rows."""
    R = s.shape[0]
    for k in range(K):
        p = piv[k]
        if p != k:
            t = s[k]
            s[k] = s[p]
            s[p] = t
    for i in range(1, R):
        acc = s[i]
        for k in range(min(i, K)):
            acc -= A[i, k] * s[k]
        s[i] = acc


@njit
def _backward(A, y, xnext, out, N):
    """out = U^-1 (y - R xnext) with U = A[:N, :N] (upper) and R = A[:N, N:2N]; ``xnext`` may be
    empty (the middle block: no R)."""
    for i in range(N - 1, -1, -1):
        acc = y[i]
        if xnext.shape[0] > 0:
            for c in range(N):
                acc -= A[i, N + c] * xnext[c]
        for c in range(i + 1, N):
            acc -= A[i, c] * out[c]
        out[i] = acc / A[i, i]


@njit
def forward_half(S, piv, m, b, y, carry, bottom):
    """Forward elimination of b (M's row order) through one half's blocks (as
    :func:`factor_half`): y[j] for its segments, and the right-hand side left on node m into
    ``carry`` (r0)."""
    ns, R, _ = S.shape
    r0 = carry.shape[0]
    N = R - r0
    count = ns - m if bottom else m
    step = -1 if bottom else 1
    first = ns - 1 if bottom else 0
    s = np.empty(R)
    if bottom:
        carry[:] = b[r0 + ns * N:]
    else:
        carry[:] = b[:r0]
    for k in range(count):
        j = first + step * k
        s[:r0] = carry
        s[r0:] = b[r0 + j * N:r0 + (j + 1) * N]
        _forward(S[j], piv[j], s, N)
        y[j] = s[:N]
        carry[:] = s[N:]


@njit
def solve_middle(Fm, pivm, top, bottom, xm):
    """Node m's unknowns from the two carries' right-hand sides."""
    N = Fm.shape[0]
    r0 = top.shape[0]
    sm = np.empty(N)
    sm[:r0] = top
    sm[r0:] = bottom
    _forward(Fm, pivm, sm, N)
    _backward(Fm, sm, np.empty(0), xm, N)


@njit
def back_top(S, y, m, x):
    """Back-substitution through the top blocks, from node m up to node 0."""
    N = y.shape[1]
    for j in range(m - 1, -1, -1):
        _backward(S[j], y[j], x[j + 1], x[j], N)


@njit
def back_bottom(S, y, m, x):
    """Back-substitution through the bottom blocks, from node m down to node NS."""
    ns = S.shape[0]
    N = y.shape[1]
    for j in range(m, ns):
        _backward(S[j], y[j], x[j], x[j + 1], N)
