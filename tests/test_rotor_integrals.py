"""The rotor's integrals and the shortcuts their structure allows, each against its definition.

- Along the span: every integrand of rotorstudy.kernels.rotor.main_rotor is a polynomial of
  degree <= 4 in r (module docstring there), so 3 Gauss-Legendre points (exact to degree 5)
  give the integrals of 8 or 20 points to rounding, for M4's right-hand side and diagnostics at
  any state; 2 points (exact to degree 3) do not. A spanwise term that is not polynomial (tip
  loss, stall) would break the first assertion and call for more points.
- Over a blade passage: M3's rotor residual, which evaluates the azimuth-independent terms
  once, equals the average of M4's right-hand side.
- Derivatives: M3's implicit-function Jacobians (airframe terms reused along the rotor states
  and main-rotor controls, those controls' columns as unit-step differences of an affine map)
  and M4's f_u equal complex steps of the whole model.
"""
import numpy as np
import pytest

from rotorstudy.aircraft import aircraft_from_dict
from rotorstudy.kernels import params as kp
from rotorstudy.kernels.m3 import _ROTOR_IDX as ROTOR_IDX, m3_fu_ws, m3_jacobians, rotor_residual
from rotorstudy.kernels.m4 import D_FLAP_BODY_ACC, D_SIZE, m4_fu, m4_jacobians, m4_rhs, m4_rhs_diag


def with_points(ac, ng, **main_rotor):
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in ac.data.items()}
    data["main_rotor"].update(n_gauss=ng, **main_rotor)
    return aircraft_from_dict(data)


def random_states(n, seed=3):
    """States far from trim: 30 m/s of any direction, 0.5 rad/s rates, large flap and inflow."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        x = np.zeros(21)
        x[0:3] = rng.normal(0.0, 30.0, 3)
        x[3:6] = rng.normal(0.0, 0.5, 3)
        x[6:8] = rng.normal(0.0, 0.3, 2)
        x[12] = 0.05 + 0.02 * rng.normal()
        x[13:15] = rng.normal(0.0, 0.02, 2)
        x[15:18] = rng.normal(0.0, 2.0, 3)
        x[18:21] = rng.normal(0.0, 0.08, 3)
        u = rng.normal(0.0, 0.1, 4)
        u[0] += 0.2
        yield x, u, rng.uniform(0.0, 0.2)


def rhs_and_diagnostics(ac, x, u, t):
    xdot = np.empty(21)
    diag = np.empty(D_SIZE)
    m4_rhs_diag(x, u, t, ac.params, xdot, diag)
    return np.concatenate([xdot, diag])


def worst_relative_difference(a, b, x_list):
    """max |f_a - f_b| / (|f_b| + 1e-8 max |f_b|) over states and outputs."""
    worst = 0.0
    for x, u, t in x_list:
        fa = rhs_and_diagnostics(a, x, u, t)
        fb = rhs_and_diagnostics(b, x, u, t)
        worst = max(worst, np.max(np.abs(fa - fb) / (np.abs(fb) + 1e-8 * np.max(np.abs(fb)))))
    return worst


@pytest.mark.parametrize("hinge", ["centre_spring", "offset_hinge"])
def test_three_points_integrate_the_blade_loads_exactly(bo105, hinge):
    extra = {} if hinge == "centre_spring" else dict(hinge="offset_hinge",
                                                     hinge_offset_ratio=0.142, K_beta=0.0)
    states = list(random_states(60))
    ref = with_points(bo105, 20, **extra)
    for ng in (3, 8):
        assert worst_relative_difference(with_points(bo105, ng, **extra), ref, states) < 1e-10
    # two points are exact only to degree 3: the quartic moments are not integrated
    assert worst_relative_difference(two_points(bo105, extra), ref, states) > 1e-3


def two_points(ac, extra):
    """The 2-point rule, which the schema rejects, built by rewriting a 3-point parameter array."""
    a = with_points(ac, 3, **extra)
    P = a.params[:kp.size(2)].copy()
    x, w = np.polynomial.legendre.leggauss(2)
    P[kp.P_NG] = 2
    P[kp.P_GAUSS:kp.P_GAUSS + 2] = 0.5 * (x + 1.0)
    P[kp.P_GAUSS + 2:kp.P_GAUSS + 4] = 0.5 * w
    return type(a)(name=a.name, data=a.data, params=P)


def averaged_m4(ac, x, u, n_az, t0=0.0):
    """M3's rotor residual by its definition: M4's right-hand side averaged over n_az times in
    one blade passage (inflow rates, flap accelerations with the body-acceleration coupling as
    the modelling switch says, rigid-body derivatives)."""
    P = ac.params
    keep = P[kp.P_QS_ACC]
    tp = 2.0 * np.pi / (P[kp.P_NB] * P[kp.P_OMEGA])
    res = np.zeros(6)
    body = np.zeros(12)
    for j in range(n_az):
        xdot = np.empty(21)
        diag = np.empty(D_SIZE)
        m4_rhs_diag(x, u, t0 + tp * j / n_az, P, xdot, diag)
        res[:3] += xdot[12:15] / n_az
        res[3:] += (xdot[15:18] - (1.0 - keep) * diag[D_FLAP_BODY_ACC:D_FLAP_BODY_ACC + 3]) / n_az
        body += xdot[:12] / n_az
    return res, body


@pytest.mark.parametrize("with_acc", [True, False])
def test_m3_rotor_residual_is_the_passage_average_of_m4(bo105, with_acc):
    """rotor_residual evaluates the azimuth-independent terms once; the result is the average of
    M4's right-hand side, to rounding, in real and in complex arithmetic (complex-step
    derivatives)."""
    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in bo105.data.items()}
    data["modelling"]["quasi_static_rotor_body_acceleration"] = with_acc
    ac = aircraft_from_dict(data)
    for x, u, _ in random_states(30, seed=5):
        x[15:18] = 0.0                                    # M3: flap rates zero
        for n_az in (1, 2, 3):
            ref_res, ref_body = averaged_m4(ac, x, u, n_az)
            res = np.empty(6)
            body = np.empty(12)
            rotor_residual(x, u, ac.params, n_az, 0.0, res, body)
            np.testing.assert_allclose(res, ref_res, rtol=1e-11, atol=1e-11 * np.abs(ref_res).max())
            np.testing.assert_allclose(body, ref_body, rtol=1e-11,
                                       atol=1e-11 * np.abs(ref_body).max())
        # complex step through the residual: the derivative along a flap angle
        h = 1e-30
        xc = x.astype(np.complex128)
        xc[19] += 1j * h
        resc = np.empty(6, dtype=np.complex128)
        bodyc = np.empty(12, dtype=np.complex128)
        rotor_residual(xc, u.astype(np.complex128), ac.params, 2, 0.0, resc, bodyc)
        d = 1e-6
        xp, xm = x.copy(), x.copy()
        xp[19] += d
        xm[19] -= d
        rp, bp = averaged_m4(ac, xp, u, 2)
        rm, bm = averaged_m4(ac, xm, u, 2)
        fd = np.concatenate([rp - rm, bp - bm]) / (2 * d)
        cs = np.concatenate([resc.imag, bodyc.imag]) / h
        np.testing.assert_allclose(cs, fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())


def ift_by_complex_steps(x, u, P, n_az, rotor):
    """M3's f_x, f_u by the implicit-function theorem with every partial derivative a complex
    step of the whole rotor residual (the reference for the shortcuts in m3._m3_ift)."""
    h = 1e-30
    xf = np.zeros(21, dtype=np.complex128)
    xf[:12] = x
    xf[ROTOR_IDX] = rotor
    uc = u.astype(np.complex128)
    res = np.empty(6, dtype=np.complex128)
    body = np.empty(12, dtype=np.complex128)
    cols = []
    for j in list(ROTOR_IDX) + list(range(8)) + [21 + c for c in range(4)]:
        if j < 21:
            xf[j] += 1j * h
        else:
            uc[j - 21] += 1j * h
        rotor_residual(xf, uc, P, n_az, 0.0, res, body)
        xf.imag[:] = 0.0
        uc.imag[:] = 0.0
        cols.append(np.concatenate([res.imag, body.imag]) / h)
    C = np.array(cols).T
    Rr, Br = C[:6, :6], C[6:, :6]
    D = C[6:, 6:] - Br @ np.linalg.solve(Rr, C[:6, 6:])
    return D[:, :8], D[:, 8:]


@pytest.mark.parametrize("flight", ["hover", "v60"])
def test_m3_jacobians_equal_complex_steps_of_the_whole_residual(bo105, flight, trim_hover,
                                                                trim_v60):
    """m3_jacobians reuses the airframe terms along the rotor states and main-rotor controls and
    takes the main-rotor control columns as unit-step differences (the residual is affine in
    them): both exact, so f_x and f_u equal the complex-step reference to rounding. A term
    nonlinear in the blade pitch would make the unit-step column a secant and fail this."""
    tr = trim_hover if flight == "hover" else trim_v60
    P = bo105.params
    rng = np.random.default_rng(11)
    for _ in range(4):
        x = tr.x[:12].copy()
        x[0:6] += rng.normal(0.0, [3.0, 3.0, 2.0, 0.2, 0.2, 0.2])
        x[6:8] += rng.normal(0.0, 0.1, 2)
        u = tr.u + rng.normal(0.0, 0.02, 4)
        rotor = np.concatenate([tr.x[12:15], tr.x[18:21]])
        f, fx, fu = m3_jacobians(x, u, P, 2, rotor)        # rotor: now the solution at (x, u)
        fx_ref, fu_ref = ift_by_complex_steps(x, u, P, 2, rotor)
        np.testing.assert_allclose(fu, fu_ref, rtol=1e-9, atol=1e-9 * np.abs(fu_ref).max())
        np.testing.assert_allclose(fx[:, :8], fx_ref, rtol=1e-9,
                                   atol=1e-9 * np.abs(fx_ref).max())
        fu_only = m3_fu_ws(x, u, P, 2, rotor.copy(), np.zeros((6, 6)))
        np.testing.assert_allclose(fu_only, fu_ref, rtol=1e-9, atol=1e-9 * np.abs(fu_ref).max())


@pytest.mark.parametrize("flight", ["hover", "v60"])
def test_m4_control_jacobian_equals_complex_steps(bo105, flight, trim_hover, trim_v60):
    """M4's f_u (main-rotor columns by unit-step differences, the model being affine in them)
    equals the complex-step derivative to rounding, at states away from trim."""
    tr = trim_hover if flight == "hover" else trim_v60
    P = bo105.params
    rng = np.random.default_rng(12)
    h = 1e-30
    for _ in range(4):
        x = tr.x.copy()
        x[0:6] += rng.normal(0.0, [3.0, 3.0, 2.0, 0.2, 0.2, 0.2])
        x[12:21] += rng.normal(0.0, 0.01, 9)
        u = tr.u + rng.normal(0.0, 0.02, 4)
        t = rng.uniform(0.0, 0.1)
        ref = np.empty((21, 4))
        for c in range(4):
            uc = u.astype(np.complex128)
            uc[c] += 1j * h
            ref[:, c] = m4_rhs(x.astype(np.complex128), uc, t, P).imag / h
        for fu in (m4_fu(x, u, t, P), m4_jacobians(x, u, t, P)[2]):
            np.testing.assert_allclose(fu, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
