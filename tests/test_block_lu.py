"""The block LU of the shooting matrix (kernels/abd.py, issue 15): against a dense solve of the
same almost-block-diagonal matrix for every split node, with pivoting forced; against SuperLU on
a real shooting matrix; the same converged solution either way; singular matrices reported."""
import numpy as np
import pytest

from rotorstudy.kernels import abd
from rotorstudy.maneuvers import maneuver_from_config
from rotorstudy.ocp import LinearDynamics, TrackingProblem, load_linear_model
from rotorstudy.shooting import MultipleShooting
from rotorstudy.shooting.system import BlockFactors, BlockSystem, Singular
from rotorstudy.testing import synthetic_linear_dataset


def random_abd(rng, ns, n, zero_diagonal):
    """Equilibration-style inputs (Ja, G, rg, cs, Jb) and the dense matrix they stand for."""
    N, r0 = 2 * n + 2, n + 1
    Ja = rng.standard_normal((r0, N))
    Jb = rng.standard_normal((r0, N))
    G = rng.standard_normal((ns, N, N))
    if zero_diagonal:                  # no pivot on the diagonal: every column needs a swap
        Ja[:, :r0] = 0.0
        for j in range(ns):
            np.fill_diagonal(G[j], 0.0)
    rg = rng.uniform(0.5, 2.0, (ns, N))
    cs = rng.uniform(0.5, 2.0, (ns + 1, N))
    size = (ns + 1) * N
    M = np.zeros((size, size))
    M[:r0, :N] = Ja
    for j in range(ns):
        rows = slice(r0 + j * N, r0 + (j + 1) * N)
        M[rows, j * N:(j + 1) * N] = G[j] * rg[j][:, None] * cs[j][None, :]
        M[rows, (j + 1) * N:(j + 2) * N] = np.diag(-rg[j] * cs[j + 1])
    M[r0 + ns * N:, ns * N:] = Jb
    return Ja, G, rg, cs, Jb, M


def block_solve(Ja, G, rg, cs, Jb, m, b):
    ns, N = G.shape[0], G.shape[1]
    S = np.empty((ns, Ja.shape[0] + N, 2 * N))
    piv = np.empty((ns, N), dtype=np.int64)
    Fm = np.empty((N, N))
    pivm = np.empty(N, dtype=np.int64)
    abd.factor_half(Ja, G, rg, cs, m, S, piv, False)
    abd.factor_half(Jb, G, rg, cs, m, S, piv, True)
    abd.factor_middle(Ja, Jb, S, m, Fm, pivm)
    unit = BlockFactors(S, piv, Fm, pivm, m, np.ones(b.size), np.ones((ns + 1, N)), threads=1)
    return unit.solve(b), piv


@pytest.mark.parametrize("zero_diagonal", [False, True])
def test_block_lu_solves_the_dense_system_for_every_split(zero_diagonal):
    rng = np.random.default_rng(7)
    ns, n = 6, 2
    Ja, G, rg, cs, Jb, M = random_abd(rng, ns, n, zero_diagonal)
    b = rng.standard_normal(M.shape[0])
    ref = np.linalg.solve(M, b)
    for m in range(ns + 1):
        x, piv = block_solve(Ja, G, rg, cs, Jb, m, b)
        assert np.max(np.abs(x - ref)) <= 1e-11 * np.max(np.abs(ref)), m
        assert np.max(np.abs(M @ x - b)) <= 1e-11 * np.max(np.abs(b)), m
        if zero_diagonal and m > 0:
            assert np.any(piv[0] != np.arange(piv.shape[1]))   # pivoting did happen


def problem(speed, mtype, **kw):
    dyn = load_linear_model(synthetic_linear_dataset(speed=speed), "M1")
    man = maneuver_from_config(mtype, {"type": mtype, "start": "hover" if speed == 0 else "v60"})
    return TrackingProblem(dyn, man, **kw)


@pytest.mark.parametrize("threads", [1, 2])
def test_block_lu_agrees_with_superlu_on_a_shooting_matrix(threads):
    prob = problem(30.87, "slalom")
    sols = {}
    for ls in ("superlu", "abd"):
        ms = MultipleShooting(prob, 40, 4, linear_solver=ls, threads=threads)
        Z = prob.impulsive_guess(ms.ns)
        G, ends, _, _ = ms.blocks(Z)
        F, _ = ms.residual(Z)
        sols[ls] = ms.factor(G, Z).solve(F)
    ref = sols["superlu"]
    assert np.max(np.abs(sols["abd"] - ref)) <= 1e-10 * np.max(np.abs(ref))


def test_one_and_two_threads_give_the_same_factors():
    prob = problem(30.87, "turn")
    out = []
    for threads in (1, 2):
        ms = MultipleShooting(prob, 30, 4, threads=threads)
        Z = prob.impulsive_guess(ms.ns)
        G, _, _, _ = ms.blocks(Z)
        F, _ = ms.residual(Z)
        out.append(ms.factor(G, Z).solve(F))
    assert np.array_equal(out[0], out[1])


def test_both_factorisations_converge_to_the_same_solution():
    prob = problem(0.0, "bobup")
    a = MultipleShooting(prob, 60, 4, linear_solver="superlu").solve()
    b = MultipleShooting(prob, 60, 4, linear_solver="abd").solve()
    assert a.success and b.success
    assert b.cost == pytest.approx(a.cost, rel=1e-10)
    assert np.max(np.abs(b.u - a.u)) <= 1e-8 * np.max(np.abs(a.u))


@pytest.mark.parametrize("ls", ["abd", "superlu"])
def test_a_singular_matrix_is_reported_by_both(ls):
    rng = np.random.default_rng(3)
    ns, n = 5, 2
    Ja, G, rg, cs, Jb, _ = random_abd(rng, ns, n, False)
    Jb[1] = Jb[0]                                   # two equal terminal rows
    system = BlockSystem(ns, n, 2 * n + 2, Ja, linear_solver=ls)
    with pytest.raises(Singular):
        system.factor(G, Jb)


def test_no_control_authority_is_singular_with_the_block_lu():
    dyn = load_linear_model(synthetic_linear_dataset(speed=0.0), "M1")
    man = maneuver_from_config("bobup", {"type": "bobup", "start": "hover"})
    prob = TrackingProblem(LinearDynamics("M1", dyn.A, 0.0 * dyn.B, dyn.x_trim, dyn.u_trim), man)
    res = MultipleShooting(prob, 20, 2, linear_solver="abd").solve()
    assert not res.success and res.reason == "singular Jacobian"


def test_unknown_linear_solver_is_refused():
    with pytest.raises(ValueError, match="linear_solver.*allowed"):
        MultipleShooting(problem(0.0, "bobup"), 10, 2, linear_solver="dense")


@pytest.mark.parametrize("seed", range(6))
def test_the_determinant_sign_is_that_of_the_dense_matrix(seed):
    """BlockSystem.determinant_sign (SuperLU's pivots and the parity of its permutations, on the
    equilibrated matrix) against numpy's sign of det of the same matrix assembled dense."""
    rng = np.random.default_rng(seed)
    ns, n = 3, 2
    N = 2 * n + 2
    Ja, G, _, _, Jb, _ = random_abd(rng, ns, n, zero_diagonal=seed % 2 == 1)
    system = BlockSystem(ns, n, N, Ja, linear_solver="superlu")
    dense = system.assemble(G, Jb).toarray()
    assert system.determinant_sign(G, Jb) == int(np.linalg.slogdet(dense)[0])


def test_permutation_parity():
    from rotorstudy.shooting.system import _transpositions

    assert _transpositions(np.arange(5)) == 0
    assert _transpositions(np.array([1, 0, 2])) == 1                  # one swap
    assert _transpositions(np.array([1, 2, 0])) == 0                  # a 3-cycle: two swaps
    assert _transpositions(np.array([1, 0, 3, 2, 5, 6, 4])) == 0      # 1 + 1 + 2
