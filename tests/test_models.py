"""Physics of the M4 and M3 right-hand sides: limiting cases with closed forms, symmetry, JIT."""
import os
import subprocess
import sys

import numpy as np
import pytest

from rotorstudy.kernels.models import m3_rhs, m4_implicit, m4_mass_matrix, m4_rhs
from rotorstudy.kernels.rigidbody import gravity_body
from rotorstudy.kernels.rotor import RO_FLAP, RO_SIZE, main_rotor
from rotorstudy.states import STATE_NAMES

IB0, IB0D = STATE_NAMES.index("beta_0"), STATE_NAMES.index("beta_0_dot")

from conftest import ROOT, passage_times


def clamped_flap_matrix(ac, x, u, n_az=8):
    """Passage-averaged Jacobian of the MBC flap accelerations w.r.t. the six flap states,
    with the body and the inflow frozen and the hub clamped (body accelerations zero)."""
    P = ac.params
    ib = ac["I_beta"]
    gb = gravity_body(x[6], x[7], ac["g"], x)
    A = np.zeros((6, 6))
    ro_p = np.empty(RO_SIZE)
    ro_m = np.empty(RO_SIZE)
    for t in passage_times(ac, n_az):
        for jj, j in enumerate(range(IB0D, IB0D + 6)):
            h = 1e-6
            xp, xm = x.copy(), x.copy()
            xp[j] += h
            xm[j] -= h
            main_rotor(xp, u, t, P, gb, ro_p)
            main_rotor(xm, u, t, P, gb, ro_m)
            # rows: d(beta_dot)/dt from the flap forces, d(beta)/dt = beta_dot
            A[0:3, jj] += (ro_p[RO_FLAP:RO_FLAP + 3] - ro_m[RO_FLAP:RO_FLAP + 3]) / (2 * h) / ib / n_az
    A[3:6, 0:3] = np.eye(3)
    return A


def closed_form_flap_roots(ac):
    g, om = ac.lock_number, ac["Omega"]
    nu = np.sqrt(ac.flap_frequency_ratio_sq - (g / 16) ** 2)
    sig = -g * om / 16
    return {"coning": sig + 1j * nu * om, "regressing": sig + 1j * (nu - 1) * om,
            "advancing": sig + 1j * (nu + 1) * om}


def test_hover_flap_roots_match_closed_form_without_collective(bo105):
    """Clamped hub, no collective, twist, inflow, drag or gravity: the closed form's own
    assumptions. Coning -g O/16 +- i nu O; regressing/advancing -g O/16 +- i (nu -+ 1) O."""
    from rotorstudy.aircraft import aircraft_from_dict

    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in bo105.data.items()}
    data["main_rotor"].update(twist=0.0, delta0=0.0, delta2=0.0)
    data["airframe"]["g"] = 1e-9
    ac = aircraft_from_dict(data)
    A = clamped_flap_matrix(ac, np.zeros(21), np.zeros(4))
    ev = np.linalg.eigvals(A)
    ev = ev[ev.imag > 0]
    for name, s in closed_form_flap_roots(ac).items():
        got = ev[np.argmin(abs(ev - s))]
        assert abs(got - s) / abs(s) < 0.02, (name, got, s)
        assert abs(got.real - s.real) / abs(s.real) < 0.02, (name, got, s)


def test_hover_flap_roots_at_trim_near_closed_form(bo105, trim_hover):
    """At the hover trim (body and inflow frozen, hub clamped) the roots stay within 2 % of the
    closed form in modulus; the damping drops by the quasi-linear 2 theta U_P term of Eq. 25
    (a few per cent), never changes sign, and the frequencies keep their (nu -+ 1) Omega order."""
    A = clamped_flap_matrix(bo105, trim_hover.x, trim_hover.u)
    ev = np.linalg.eigvals(A)
    ev = ev[ev.imag > 0]
    for name, s in closed_form_flap_roots(bo105).items():
        got = ev[np.argmin(abs(ev - s))]
        assert abs(got - s) / abs(s) < 0.05, (name, got, s)
        assert abs(abs(got) - abs(s)) / abs(s) < 0.02, (name, got, s)
        assert 0.9 < got.real / s.real < 1.02, (name, got, s)


def test_hover_flap_roots_are_flap_not_body(bo105):
    """Advancing - regressing frequency gap equals 2 Omega exactly (the MBC transformation)."""
    A = clamped_flap_matrix(bo105, np.zeros(21), np.zeros(4))
    ev = np.sort(np.linalg.eigvals(A)[np.linalg.eigvals(A).imag > 0].imag)
    assert ev[2] - ev[0] == pytest.approx(2 * bo105["Omega"], rel=1e-6)


def test_lateral_symmetry_of_airframe_without_rotor_torque(bo105):
    """Mirror symmetry y -> -y of the non-rotating airframe parts: with the main rotor far from
    symmetric (it turns one way), check the fuselage and empennage alone. Sideslip +b and -b give
    opposite side force and yawing moment and equal longitudinal loads. Padfield's side-force
    polynomial has small even terms (-6.9 N, -1.7 beta^2 N) and the fin is set at an incidence
    (it pushes the tail to the right): they are the data's asymmetry, so they are zeroed here."""
    from rotorstudy.kernels import params as kp
    from rotorstudy.kernels.airframe import empennage, fuselage

    P = bo105.params.copy()
    P[kp.P_FY] = P[kp.P_FY + 2] = 0.0
    assert P[kp.P_FIN + 5] != 0.0
    P[kp.P_FIN + 5] = 0.0

    x = np.zeros(21)
    x[0], x[2] = 40.0, 2.0
    out = {}
    for sgn in (1, -1):
        xs = x.copy()
        xs[1] = sgn * 5.0
        xs[3], xs[5] = sgn * 0.1, sgn * 0.2  # roll and yaw rates flip, pitch rate does not
        xs[4] = 0.05
        loads = np.zeros(6)
        fuselage(xs, 0.0, P, loads)
        empennage(xs, P, loads)
        out[sgn] = loads
    np.testing.assert_allclose(out[1][[0, 2, 4]], out[-1][[0, 2, 4]], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(out[1][[1, 3, 5]], -out[-1][[1, 3, 5]], rtol=1e-12, atol=1e-9)
    assert abs(out[1][1]) > 10.0  # the side force is not trivially zero


def test_rotor_symmetry_in_hover_rotation_of_the_disc(bo105, trim_hover):
    """A hovering rotor is axisymmetric: rotating the cyclic flap and inflow and the cyclic
    pitch by 90 deg of azimuth rotates the thrust-moment coefficients (Cs, Cc) by 90 deg."""
    from rotorstudy.kernels.rotor import RO_CC, RO_CS, RO_CT

    P = bo105.params.copy()
    from rotorstudy.kernels import params as kp

    P[kp.P_SHAFT] = 0.0
    x = np.zeros(21)
    x[12] = 0.05
    x[18], x[19], x[20] = 0.03, 0.01, 0.0
    u = np.array([0.25, 0.0, 0.02, 0.0])
    xr = x.copy()
    xr[19], xr[20] = 0.0, 0.01  # beta_1c -> beta_1s
    ur = u.copy()
    ur[1], ur[2] = -0.02, 0.0  # theta_1s -> -theta_1c
    gb = np.zeros(3)
    res = []
    for xx, uu in ((x, u), (xr, ur)):
        acc = np.zeros(RO_SIZE)
        ro = np.empty(RO_SIZE)
        for t in passage_times(bo105, 8):
            main_rotor(xx, uu, t, P, gb, ro)
            acc += ro / 8
        res.append(acc)
    a, b = res
    assert b[RO_CT] == pytest.approx(a[RO_CT], rel=1e-10)
    # lift moment rotated by +90 deg: (Cs, Cc) -> (-Cc... ) check the modulus and the rotation
    assert np.hypot(b[RO_CS], b[RO_CC]) == pytest.approx(np.hypot(a[RO_CS], a[RO_CC]), rel=1e-8)
    assert b[RO_CS] == pytest.approx(a[RO_CC], rel=1e-8, abs=1e-12)
    assert b[RO_CC] == pytest.approx(-a[RO_CS], rel=1e-8, abs=1e-12)


def test_gravity_only_free_fall(bo105):
    """No air (rho -> 0): the body falls at g whatever its attitude; the pitch and roll
    accelerations vanish at rest."""
    from rotorstudy.aircraft import aircraft_from_dict

    data = {k: (dict(v) if isinstance(v, dict) else v) for k, v in bo105.data.items()}
    data["atmosphere"]["rho"] = 1e-12
    ac = aircraft_from_dict(data)
    x = np.zeros(21)
    x[6], x[7] = 0.3, -0.2
    xd = m4_rhs(x, np.zeros(4), 0.0, ac.params)
    g = ac["g"]
    np.testing.assert_allclose(xd[0:3], [-g * np.sin(-0.2), g * np.sin(0.3) * np.cos(-0.2),
                                         g * np.cos(0.3) * np.cos(-0.2)], rtol=1e-6)
    np.testing.assert_allclose(xd[3:6], 0.0, atol=1e-6)


def test_kinematics_euler_rates_and_earth_velocity(bo105):
    x = np.zeros(21)
    x[0], x[1], x[2] = 30.0, 2.0, -1.0
    x[3], x[4], x[5] = 0.1, 0.2, 0.3
    x[6], x[7], x[8] = 0.2, 0.1, 0.5
    xd = m4_rhs(x, np.zeros(4), 0.0, bo105.params)
    phi, th = 0.2, 0.1
    assert xd[8] == pytest.approx((0.2 * np.sin(phi) + 0.3 * np.cos(phi)) / np.cos(th))
    assert xd[7] == pytest.approx(0.2 * np.cos(phi) - 0.3 * np.sin(phi))
    # speed is preserved by the rotation to earth axes
    assert np.hypot(np.hypot(xd[9], xd[10]), xd[11]) == pytest.approx(np.linalg.norm(x[0:3]))


def test_implicit_form_vanishes_on_explicit_derivative(bo105, trim_v60):
    x = trim_v60.x.copy()
    x[IB0D] = 0.1
    u = trim_v60.u
    xd = m4_rhs(x, u, 0.013, bo105.params)
    r = m4_implicit(xd, x, u, 0.013, bo105.params)
    assert np.max(abs(r)) < 1e-9
    M = m4_mass_matrix(x, u, 0.013, bo105.params)
    assert M[IB0D, IB0D] == pytest.approx(bo105["I_beta"])
    assert np.any(M[IB0D:IB0D + 3, 0:6] != 0)  # flap rows couple to body accelerations


def test_m3_matches_m4_at_trim(bo105, trim_v60):
    """At trim the quasi-static rotor of M3 is the M4 harmonic-balance rotor and M3's
    accelerations vanish."""
    rotor = np.array([0.05, 0, 0, 0.04, 0, 0])
    body = m3_rhs(trim_v60.x[:12], trim_v60.u, bo105.params, 8, rotor)
    assert np.max(abs(body[0:6])) < 1e-8
    np.testing.assert_allclose(rotor[0:3], trim_v60.x[12:15], atol=1e-8)
    np.testing.assert_allclose(rotor[3:6], trim_v60.x[IB0:IB0 + 3], atol=1e-8)



@pytest.mark.parametrize("flight", ["hover", "v60"])
def test_m3_passage_average_with_few_azimuths(bo105, flight, trim_hover, trim_v60):
    """M3's blade-passage averages (the default of the problem: 2 azimuths) against 8 azimuths,
    at trim and at perturbed states (body rates, large bank), relative to max(|reference|, 1).
    3 azimuths integrate this rotor's loads to rounding; 2 within 1e-9 in trim and 1e-7 when
    perturbed (measured up to 9e-8); 1 is a visibly different model (the comparison can fail)."""
    from rotorstudy.kernels.models import m3_jacobians
    from rotorstudy.ocp.dynamics import NonlinearDynamics
    import inspect

    default = inspect.signature(NonlinearDynamics).parameters["n_azimuth"].default
    tr = trim_hover if flight == "hover" else trim_v60
    P = bo105.params
    rng = np.random.default_rng(3)
    rot0 = np.concatenate([tr.x[12:15], tr.x[18:21]])
    for case in range(3):
        x, u = tr.x[:12].copy(), tr.u.copy()
        if case:
            x[:6] += rng.normal(0.0, [3.0, 3.0, 3.0, 0.3, 0.3, 0.3])
            x[6] += 0.5 * case
            u += rng.normal(0.0, 0.03, 4)
        ref = m3_jacobians(x, u, P, 8, rot0.copy())

        def err(n_az):
            got = m3_jacobians(x, u, P, n_az, rot0.copy())
            return max(np.max(abs(a - b)) / max(np.max(abs(b)), 1.0) for a, b in zip(got, ref))

        assert err(3) < 1e-12
        assert err(default) < (1e-8 if case == 0 else 1e-6)
        assert err(1) > 1e-5

def test_jit_and_python_paths_agree(bo105, tmp_path):
    """The kernels give the same numbers jitted and as plain Python (NUMBA_DISABLE_JIT=1)."""
    code = (
        "import numpy as np, sys\n"
        "from rotorstudy.aircraft import load_aircraft\n"
        "from rotorstudy.kernels.models import m4_rhs, m3_rhs\n"
        f"ac = load_aircraft({str(ROOT / 'config/aircraft/bo105.yaml')!r})\n"
        "x = np.linspace(-0.3, 0.3, 21); x[0] = 20.0; x[12] = 0.03\n"
        "u = np.array([0.22, 0.01, -0.02, 0.1])\n"
        "r = np.array([0.03, 0.0, 0.0, 0.03, 0.0, 0.0])\n"
        "np.save(sys.argv[1], np.concatenate([m4_rhs(x, u, 0.01, ac.params),"
        " m3_rhs(x[:12], u, ac.params, 4, r)]))\n"
    )
    outs = []
    for flag in ("0", "1"):
        env = dict(os.environ, NUMBA_DISABLE_JIT=flag, PYTHONPATH=str(ROOT))
        f = tmp_path / f"out{flag}.npy"
        subprocess.run([sys.executable, "-c", code, str(f)], check=True, env=env, cwd=ROOT)
        outs.append(np.load(f))
    np.testing.assert_allclose(outs[0], outs[1], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("flight", ["hover", "v60"])
def test_complex_step_jacobians_match_central_differences(bo105, flight, trim_hover, trim_v60):
    """Exact (complex-step) f_x, f_u of M4 and M3 agree with central differences to their
    truncation error, and are finite in hover (every kernel runs on complex numbers)."""
    from rotorstudy.linear import core as lc
    from rotorstudy.kernels.models import m3_jacobians, m4_jacobians
    from rotorstudy.linear.linearize import SCALES

    tr = trim_hover if flight == "hover" else trim_v60
    P = bo105.params
    x = tr.x.copy()
    x[16] += 0.01
    u = tr.u
    f, fx, fu = m4_jacobians(x, u, 0.003, P)
    np.testing.assert_array_equal(f, m4_rhs(x, u, 0.003, P))
    A, B = lc.explicit_jacobians(lambda xx, uu, t: m4_rhs(xx, uu, t, P), x, u, 0.003,
                                 steps_x=lc.default_steps(x, SCALES))
    assert np.all(np.isfinite(fx)) and np.all(np.isfinite(fu))
    assert np.max(abs(fx - A) / np.maximum(1.0, abs(A))) < 1e-6
    assert np.max(abs(fu - B) / np.maximum(1.0, abs(B))) < 1e-6
    rot = np.concatenate([x[12:15], x[18:21]])
    f3, fx3, fu3 = m3_jacobians(x[:12], u, P, 8, rot.copy())
    A3, B3 = lc.explicit_jacobians(lambda xx, uu, t: m3_rhs(xx, uu, P, 8, rot.copy()), x[:12],
                                   u, 0.0, steps_x=lc.default_steps(x[:12], SCALES[:12]))
    assert np.max(abs(fx3 - A3) / np.maximum(1.0, abs(A3))) < 1e-5
    assert np.max(abs(fu3 - B3) / np.maximum(1.0, abs(B3))) < 1e-5
