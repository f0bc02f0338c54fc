"""Tests of rotorstudy.linear.stability: damping convention, sorting, Floquet exponents, root matching."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from rotorstudy.linear.stability import (
    damp,
    floquet_exponents,
    match_roots,
    monodromy,
    poles,
    sort_eigenvalues,
)

# ---------------------------------------------------------------------------------------------
# damp, poles, sorting


def test_damp_known_pair():
    wn, zeta, eigs = damp([-1 + 2j, -1 - 2j])
    np.testing.assert_allclose(wn, [np.sqrt(5.0)] * 2, rtol=1e-15)
    np.testing.assert_allclose(zeta, [1 / np.sqrt(5.0)] * 2, rtol=1e-15)
    np.testing.assert_array_equal(eigs, [-1 - 2j, -1 + 2j])


def test_damp_signs_and_zero_root():
    wn, zeta, eigs = damp([0.5, -3.0, 0.0, 0.2 + 1j], sort=False)
    np.testing.assert_allclose(wn, [0.5, 3.0, 0.0, np.hypot(0.2, 1.0)])
    assert zeta[0] == -1.0  # unstable real root
    assert zeta[1] == 1.0  # stable real root
    assert np.isnan(zeta[2])  # s = 0: undefined
    assert zeta[3] == pytest.approx(-0.2 / np.hypot(0.2, 1.0))  # unstable oscillation
    np.testing.assert_array_equal(eigs, [0.5, -3.0, 0.0, 0.2 + 1j])


def test_sort_eigenvalues_order():
    eigs = [-5.0, -1 + 2j, 0.3, -1 - 2j, 2.0, -2.0, 1j * 0.1, -1j * 0.1]
    got = sort_eigenvalues(eigs)
    want = [-0.1j, 0.1j, 0.3, -2.0, 2.0, -1 - 2j, -1 + 2j, -5.0]  # |−1 ± 2i| = √5 > 2
    np.testing.assert_array_equal(got, want)


def test_poles_companion_matrix():
    # (s + 2)(s² + 2s + 5)(s - 0.5) → roots -2, -1 ± 2i, 0.5
    coeffs = np.poly([-2.0, -1 + 2j, -1 - 2j, 0.5]).real
    A = np.diag(np.ones(3), 1)
    A[-1, :] = -coeffs[:0:-1]
    np.testing.assert_allclose(poles(A), [0.5, -2.0, -1 - 2j, -1 + 2j], atol=1e-12)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.complex_numbers(max_magnitude=1e3, allow_nan=False), min_size=1, max_size=8))
def test_sort_is_permutation_invariant_and_damp_consistent(roots):
    roots = np.array(roots + [np.conj(r) for r in roots])  # closed under conjugation
    a = sort_eigenvalues(roots)
    b = sort_eigenvalues(roots[::-1])
    np.testing.assert_array_equal(a, b)
    wn, zeta, eigs = damp(roots)
    ok = wn > 0
    np.testing.assert_allclose(wn[ok] * zeta[ok], -eigs.real[ok], rtol=1e-12, atol=1e-300)
    assert np.all(np.diff(wn) >= 0)


# ---------------------------------------------------------------------------------------------
# Floquet: constant systems

# real 4x4 with roots -0.5 ± 3i (oscillatory), +0.8 (unstable), -2 (subsidence), non-normal
_V = np.array(
    [[1.0, 0.3, 0.0, 0.5], [0.2, 1.0, 0.4, 0.0], [0.0, -0.6, 1.0, 0.3], [0.7, 0.0, 0.2, 1.0]]
)
_D = np.array(
    [[-0.5, 3.0, 0.0, 0.0], [-3.0, -0.5, 0.0, 0.0], [0.0, 0.0, 0.8, 0.0], [0.0, 0.0, 0.0, -2.0]]
)
A4 = _V @ _D @ np.linalg.inv(_V)
EIG4 = np.array([-0.5 + 3j, -0.5 - 3j, 0.8, -2.0])


def test_constant_system_principal_branch():
    """T = 0.5 s: |Im λ| T = 1.5 < π, so the principal branch is already eig(A)."""
    T = 0.5
    Phi = monodromy(lambda t: A4, T, n_steps=200)
    np.testing.assert_allclose(Phi, expm(A4 * T), rtol=0, atol=1e-10)
    eta = floquet_exponents(Phi, T)
    np.testing.assert_allclose(eta, sort_eigenvalues(EIG4), atol=1e-9)


def test_constant_system_branch_by_continuity():
    """T = 2 s: |Im λ| T = 6 > π. The principal branch is off by exactly 2π/T in Im; the
    reference roots put it back."""
    T = 2.0
    Phi = monodromy(lambda t: A4, T, n_steps=800)
    principal = floquet_exponents(Phi, T)
    pair = principal[np.abs(principal.imag) > 1e-9]
    np.testing.assert_allclose(np.sort(pair.imag), [3.0 - np.pi, np.pi - 3.0], atol=1e-8)
    # with a perturbed reference (e.g. averaged roots of a nearby model)
    ref = EIG4 + np.array([0.1 - 0.2j, 0.1 + 0.2j, -0.05, 0.1])
    eta = floquet_exponents(Phi, T, reference=ref)
    np.testing.assert_allclose(eta, EIG4, atol=1e-8)  # in the order of the reference


def test_sampled_array_equals_callable():
    T, n = 2.0, 50
    omega = 2 * np.pi / T

    def A_of_t(t):
        return A4 + 0.7 * np.array([[np.sin(omega * t), 0, 0, 0]] * 4) * np.cos(omega * t)

    samples = np.array([A_of_t(j * T / (2 * n)) for j in range(2 * n)])
    np.testing.assert_allclose(
        monodromy(samples, T), monodromy(A_of_t, T, n_steps=n), rtol=0, atol=1e-13
    )
    with pytest.raises(ValueError, match="n_steps"):
        monodromy(samples, T, n_steps=n + 1)
    with pytest.raises(ValueError, match="n_steps"):
        monodromy(A_of_t, T)


# ---------------------------------------------------------------------------------------------
# Floquet: a constant system seen through a periodic change of coordinates


def rotation(theta, n=4, i=0, j=2):
    P = np.eye(n)
    c, s = np.cos(theta), np.sin(theta)
    P[i, i], P[i, j], P[j, i], P[j, j] = c, -s, s, c
    return P


def drotation(theta, rate, n=4, i=0, j=2):
    dP = np.zeros((n, n))
    c, s = np.cos(theta), np.sin(theta)
    dP[i, i], dP[i, j], dP[j, i], dP[j, j] = -s, -c, c, -s
    return rate * dP


@pytest.mark.parametrize("turns", [1, 2])
def test_periodic_coordinates_same_exponents(turns):
    """x = P(t) z with P a rotation by Ωt in the (x0, x2) plane and P(T) = P(0) = I:
    z' = P⁻¹(A P − P') z is periodic but has the monodromy, hence the exponents, of A."""
    T = 2.0
    om = turns * 2 * np.pi / T

    def A_z(t):
        P = rotation(om * t)
        return P.T @ (A4 @ P - drotation(om * t, om))

    # it really is time-varying
    assert np.max(np.abs(A_z(0.3) - A_z(0.9))) > 1.0
    Phi = monodromy(A_z, T, n_steps=1000)
    np.testing.assert_allclose(Phi, expm(A4 * T), rtol=0, atol=1e-8)
    eta = floquet_exponents(Phi, T, reference=EIG4)
    np.testing.assert_allclose(eta, EIG4, atol=1e-8)
    # the exponents of a real system come in conjugate pairs
    np.testing.assert_allclose(sort_eigenvalues(eta), sort_eigenvalues(np.conj(eta)), atol=1e-12)


def test_reference_shorter_than_exponents():
    T = 0.5
    Phi = expm(A4 * T)
    eta = floquet_exponents(Phi, T, reference=[0.75, -2.1])
    np.testing.assert_allclose(eta[:2], [0.8, -2.0], atol=1e-12)
    np.testing.assert_allclose(eta[2:], [-0.5 - 3j, -0.5 + 3j], atol=1e-12)
    with pytest.raises(ValueError, match="reference"):
        floquet_exponents(Phi, T, reference=np.zeros(5))


# ---------------------------------------------------------------------------------------------
# Floquet: Mathieu equation x'' + (a − 2q cos 2t) x = 0, period π


def mathieu(a, q):
    return lambda t: np.array([[0.0, 1.0], [-(a - 2.0 * q * np.cos(2.0 * t)), 0.0]])


def monodromy_solve_ivp(A_of_t, T, n):
    """Independent reference: DOP853 at tight tolerance."""
    sol = solve_ivp(
        lambda t, y: (A_of_t(t) @ y.reshape(n, n)).ravel(),
        (0.0, T),
        np.eye(n).ravel(),
        method="DOP853",
        rtol=1e-13,
        atol=1e-14,
    )
    assert sol.success
    return sol.y[:, -1].reshape(n, n)


def mathieu_a_of_nu(nu, q):
    """a(ν, q) to O(q⁴) for non-integer ν (Abramowitz & Stegun 20.3.15)."""
    n2 = nu**2
    return n2 + q**2 / (2 * (n2 - 1)) + (5 * n2 + 7) * q**4 / (32 * (n2 - 1) ** 3 * (n2 - 4))


@pytest.mark.parametrize("a, q", [(0.5, 0.1), (2.5, 0.1), (0.5, 0.4)])
def test_mathieu_against_solve_ivp(a, q):
    T = np.pi
    Phi = monodromy(mathieu(a, q), T, n_steps=400)
    Phi_ref = monodromy_solve_ivp(mathieu(a, q), T, 2)
    np.testing.assert_allclose(Phi, Phi_ref, rtol=0, atol=1e-9)
    # Hamiltonian: det Φ = exp(∫ tr A) = 1; stable region: multipliers on the unit circle
    assert np.linalg.det(Phi) == pytest.approx(1.0, abs=1e-10)
    ref = [1j * np.sqrt(a), -1j * np.sqrt(a)]  # the q = 0 roots
    eta = floquet_exponents(Phi, T, reference=ref)
    eta_ref = floquet_exponents(Phi_ref, T, reference=ref)
    np.testing.assert_allclose(eta, eta_ref, atol=1e-9)
    np.testing.assert_allclose(eta.real, 0.0, atol=1e-9)
    assert eta[0].imag > 0 and eta[1] == pytest.approx(np.conj(eta[0]), abs=1e-12)
    # branch by continuity: ν within half a branch spacing (2π/T = 2) of √a, not folded
    # into the principal strip (−1, 1]
    assert abs(eta[0].imag - np.sqrt(a)) < 1.0


@pytest.mark.parametrize("a", [0.5, 2.5])
def test_mathieu_against_perturbation_theory(a):
    q = 0.1
    T = np.pi
    eta = floquet_exponents(
        monodromy(mathieu(a, q), T, n_steps=400), T, reference=[1j * np.sqrt(a), -1j * np.sqrt(a)]
    )
    nu = eta[0].imag
    # the O(q⁴) series recovers a to O(q⁶) = 1e-6; the O(q²) series alone is off by ~1e-5–1e-4
    assert abs(mathieu_a_of_nu(nu, q) - a) < 3e-6
    assert abs(nu**2 + q**2 / (2 * (nu**2 - 1)) - a) > 1e-5


def test_mathieu_transition_curve():
    """On the se1 transition curve a = 1 − q − q²/8 + q³/64 − q⁴/1536 the multipliers are a
    double −1: trace Φ(π) = −2 (period-2π solution)."""
    q = 0.1
    a = 1 - q - q**2 / 8 + q**3 / 64 - q**4 / 1536
    Phi = monodromy(mathieu(a, q), np.pi, n_steps=400)
    assert np.trace(Phi) == pytest.approx(-2.0, abs=1e-7)
    # just off the curve, trace moves by O(Δa) in opposite directions (stable / unstable side)
    tr_in = np.trace(monodromy(mathieu(a - 0.01, q), np.pi, n_steps=400))
    tr_out = np.trace(monodromy(mathieu(a + 0.01, q), np.pi, n_steps=400))
    assert (tr_in + 2.0) * (tr_out + 2.0) < 0
    assert min(abs(tr_in + 2.0), abs(tr_out + 2.0)) > 1e-3


@pytest.mark.parametrize("case", ["mathieu", "rotated"])
def test_rk4_fourth_order(case):
    if case == "mathieu":
        A_of_t, T = mathieu(0.5, 0.3), np.pi
        ref = monodromy_solve_ivp(A_of_t, T, 2)
        ns = (16, 32, 64)
    else:
        T, om = 2.0, 2 * np.pi / 2.0

        def A_of_t(t):
            P = rotation(om * t)
            return P.T @ (A4 @ P - drotation(om * t, om))

        ref = expm(A4 * T)
        ns = (40, 80, 160)
    errs = [np.linalg.norm(monodromy(A_of_t, T, n_steps=n) - ref) for n in ns]
    assert errs[-1] > 1e-10  # well above the reference's own error
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all((ratios > 13.0) & (ratios < 19.0)), (errs, ratios)


# ---------------------------------------------------------------------------------------------
# match_roots


def test_match_roots_pairs_nearest():
    a = [-1 + 2j, -1 - 2j, -5.0, 0.2]
    b = [-5.1, -0.9 - 2.1j, 0.25, -1.1 + 1.9j]
    pairs = match_roots(a, b)
    want = {(-1 - 2j): -0.9 - 2.1j, (-1 + 2j): -1.1 + 1.9j, -5.0: -5.1, 0.2: 0.25}
    assert pairs.shape == (4, 2)
    for x, y in pairs:
        assert want[x] == y
    np.testing.assert_array_equal(pairs[:, 0], sort_eigenvalues(a))


def test_match_roots_breaks_ties_the_same_way_whatever_the_rounding():
    """A complex pair against two real roots is an exact tie (|p - r| = |conj(p) - r|): the
    pairing must not depend on the order of the inputs or on rounding-level changes elsewhere
    (the hover heave-yaw row of the validation table flipped between runs before)."""
    pub = [-0.3246 + 0.005291j, -0.3246 - 0.005291j, -3.836, 0.2361 + 0.5248j, 0.2361 - 0.5248j]
    ours = [-0.3415, -0.314, -3.949, 0.2804 + 0.5698j, 0.2804 - 0.5698j]
    ref = match_roots(pub, ours)
    rng = np.random.default_rng(0)
    for _ in range(20):
        perm = rng.permutation(len(ours))
        jitter = np.array(ours)[perm] * (1.0 + 1e-15 * rng.standard_normal(len(ours)))
        got = match_roots(pub, jitter)
        np.testing.assert_allclose(got, ref, rtol=1e-13)
    # the canonical order: the partners rise with the published roots' (imag, real) order
    pair = {complex(x): complex(y) for x, y in ref}
    assert pair[-0.3246 - 0.005291j] == -0.3415 and pair[-0.3246 + 0.005291j] == -0.314


def test_match_roots_unequal_lengths():
    pairs = match_roots([-1.0, -3.0], [-2.9, -1.1, -20.0])
    assert pairs.shape == (3, 2)
    np.testing.assert_array_equal(pairs[:2], [[-1.0, -1.1], [-3.0, -2.9]])
    assert np.isnan(pairs[2, 0]) and pairs[2, 1] == -20.0
    pairs = match_roots([-1.0, -3.0, -20.0], [-2.9])
    np.testing.assert_array_equal(pairs[1], [-3.0, -2.9])
    assert np.isnan(pairs[0, 1]) and np.isnan(pairs[2, 1])
