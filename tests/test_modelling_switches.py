"""The aircraft file's modelling switches do what config/README.md says (issue 12, item 4)."""
import numpy as np
import pytest

from rotorstudy.linear import linearize as lin
from rotorstudy.linear import validation as val
from rotorstudy.aircraft import aircraft_from_dict
from rotorstudy.errors import ConfigError
from rotorstudy.kernels import params as kp
from rotorstudy.kernels.airframe import empennage, fuselage, tail_rotor
from rotorstudy.kernels.models import m4_rhs
from rotorstudy.kernels.rigidbody import gravity_body
from rotorstudy.kernels.rotor import RO_CT, RO_F, RO_M, RO_SIZE, main_rotor
from rotorstudy.trim import find_operating_point

from conftest import HELISIM_FORMULATION, KNOT, isolated_rotor


def variant(ac, **sections):
    return aircraft_from_dict(ac.data, sections)


def rotor_loads(ac, x, u, t=0.013):
    ro = np.empty(RO_SIZE)
    main_rotor(x, u, t, ac.params, gravity_body(x[6], x[7], ac["g"], x), ro)
    return ro[RO_F:RO_M + 3].copy()


@pytest.mark.parametrize("sees", [True, False])
def test_rotor_sees_yaw_rate(bo105, sees):
    ac = variant(bo105, modelling={"rotor_sees_yaw_rate": sees})
    x = np.zeros(21)
    x[0], x[12], x[18] = 30.0, 0.03, 0.05
    u = np.array([0.2, 0.01, -0.02, 0.1])
    base = rotor_loads(ac, x, u)
    x[5] = 0.3
    turned = rotor_loads(ac, x, u)
    if sees:
        assert np.abs(turned - base).max() > 10.0      # newtons / newton metres
    else:
        np.testing.assert_array_equal(turned, base)


def test_fin_blockage_scales_the_tail_rotor_thrust(bo105):
    on = variant(bo105, tail_rotor={"fin_blockage": True})
    off = variant(bo105, tail_rotor={"fin_blockage": False})
    x = np.zeros(21)
    x[0] = 20.0
    u = np.array([0.2, 0.0, 0.0, 0.15])
    t_on, _ = tail_rotor(x, u, on.params, np.zeros(6))
    t_off, _ = tail_rotor(x, u, off.params, np.zeros(6))
    factor = 1 - 3 * on.data["fin"]["area"] / (4 * np.pi * on.data["tail_rotor"]["radius"] ** 2)
    assert t_on / t_off == pytest.approx(factor, rel=1e-12)


def test_moment_length_unit_converts_only_the_moments(bo105):
    m = variant(bo105, fuselage={"moment_length_unit": "m"})
    ft = variant(bo105, fuselage={"moment_length_unit": "ft"})
    for comp, factor in (("X", 1.0), ("Z", 1.0), ("Y", 1.0), ("M", 0.3048), ("N", 0.3048)):
        k = kp.INDEX[f"fus_{comp}1"]
        assert ft.params[k] == pytest.approx(factor * m.params[k], rel=1e-15)


def test_glauert_inflow_is_not_driven_by_the_rotor_moments(bo105):
    """In hover a lateral cyclic tilts the lift: Pitt-Peters feeds its moment into the harmonic
    inflow rates, the Glauert-type gradient does not (its harmonics follow lambda_0 alone)."""
    x = np.zeros(21)
    x[12] = 0.05
    rates = {}
    for mode in ("pitt_peters", "glauert"):
        ac = variant(bo105, modelling={"inflow_harmonics": mode})
        d = []
        for c in (0.0, 0.05):
            u = np.array([0.25, c, 0.0, 0.15])
            d.append(np.mean([m4_rhs(x, u, t, ac.params)[13:15]
                              for t in np.linspace(0, 2 * np.pi / 44.4, 8, endpoint=False)], axis=0))
        rates[mode] = d[1] - d[0]
    assert np.abs(rates["pitt_peters"]).max() > 0.05          # 1/s
    assert np.abs(rates["glauert"]).max() < 1e-12


def test_skew_gradient_switch_sets_the_trimmed_gradient(bo105):
    """Through the aircraft file: in M4's 60 kt trim with the Glauert-type gradient (no moment
    forcing) lambda_1c / lambda_0 is (15 pi / 32) tan(chi/2) or tan(chi/2), chi the trim's
    wake skew from the rotor diagnostics."""
    from rotorstudy.kernels.models import m4_rhs_diag
    from rotorstudy.kernels.m4 import D_CHI, D_SIZE
    for grad, factor in (("pitt_peters", 15 * np.pi / 32), ("coleman", 1.0)):
        ac = variant(bo105, modelling={"inflow_harmonics": "glauert", "skew_gradient": grad})
        tr = find_operating_point(ac, 60 * KNOT)
        assert tr.success
        xdot, diag = np.empty(21), np.empty(D_SIZE)
        chis = []
        for t in np.linspace(0, 2 * np.pi / 44.4 / 4, 6, endpoint=False):
            m4_rhs_diag(tr.x, tr.u, t, ac.params, xdot, diag)
            chis.append(diag[D_CHI])
        ratio = tr.x[13] / tr.x[12]
        assert ratio == pytest.approx(factor * np.tan(0.5 * np.mean(chis)), rel=1e-6)


def test_uniform_inflow_has_no_harmonics_in_trim(bo105):
    ac = variant(bo105, modelling={"inflow_harmonics": "uniform"})
    tr = find_operating_point(ac, 60 * KNOT)
    assert tr.success
    assert np.abs(tr.x[13:15]).max() < 1e-10


@pytest.mark.parametrize("with_acc", [True, False])
def test_m1_and_m3_follow_the_body_acceleration_switch_alike(bo105, with_acc):
    """M1 (residualised M2) and M3 (quasi-static rotor kernel) implement the switch in two
    places; at hover their rigid-body roots agree within 1 % either way, and the switch moves
    the roll subsidence by more than that."""
    ac = variant(bo105, modelling={"quasi_static_rotor_body_acceleration": with_acc})
    tr = find_operating_point(ac, 0.0)
    psi, M, K, C = lin.implicit_matrices(ac, tr.x, tr.u, 24)
    A1, _ = lin.reduced_model(M, K, C, with_acc)
    A3, _ = lin.m3_model(ac, tr.x, tr.u)
    e1 = np.sort_complex(np.linalg.eigvals(A1[np.ix_(lin.DYN_RIGID, lin.DYN_RIGID)]))
    e3 = np.sort_complex(np.linalg.eigvals(A3[np.ix_(lin.DYN_RIGID, lin.DYN_RIGID)]))
    np.testing.assert_allclose(e1, e3, rtol=0.01, atol=0.005)
    other, _ = lin.reduced_model(M, K, C, not with_acc)
    roll = lambda A: np.linalg.eigvals(A[np.ix_(lin.DYN_RIGID, lin.DYN_RIGID)]).real.min()
    assert abs(roll(other) / roll(A1) - 1) > 0.03


def test_unknown_skew_gradient_is_refused(bo105):
    with pytest.raises(ConfigError, match="modelling.skew_gradient: got 'drees'; allowed: "
                                          "one of: 'pitt_peters', 'coleman'"):
        variant(bo105, modelling={"skew_gradient": "drees"})


def test_unknown_modelling_value_is_refused(bo105):
    # the common message form of the schemas (rotorstudy.config.schema)
    with pytest.raises(ConfigError, match="modelling.inflow_harmonics: got 'dynamic'; allowed: "
                                          "one of: 'pitt_peters', 'glauert', 'uniform'"):
        variant(bo105, modelling={"inflow_harmonics": "dynamic"})


def test_articulated_rotor_force_follows_the_tip_path_plane(bo105):
    """Limiting case with a closed form: an articulated rotor (centre hinge, no spring) in hover
    with uniform inflow flaps so that its blades keep a uniform pitch relative to the tip-path
    plane (beta_1c = -delta_1s, beta_1s = delta_1c), so the blade-element hub force is the thrust
    along the plane's normal; what is left in the plane is O(coning x cyclic). Measured: 2 % of
    the tilt force, beta_1c = -1.022 delta_1s. With the Bo105's hub spring the 1/rev lift that
    bends the spring, tilted by the inflow angle, leaves an in-plane force of 16 % of it."""
    art = variant(bo105, main_rotor={"K_beta": 0.0})
    for ac, lo, hi in ((art, 0.0, 0.03), (bo105, 0.10, 0.25)):
        beta, ro = isolated_rotor(ac, np.array([0.25, 0.0, 0.01, 0.0]))
        F = ro[RO_F:RO_F + 3]            # body axes = hub axes here
        T = -F[2]
        tilt = np.hypot(T * beta[1], T * beta[2])
        in_plane = np.hypot(F[0] - T * beta[1], F[1] + T * beta[2])
        assert lo <= in_plane / tilt <= hi, (in_plane, tilt)
        if ac is art:
            assert beta[1] == pytest.approx(-0.01, rel=0.05)
            assert abs(beta[2]) < 1e-3 * abs(beta[1])


def test_rotor_force_switch(bo105):
    """tpp_normal: the hub force in hub axes is T (beta_1c, -beta_1s, -1) at every instant, T
    the shaft-axis thrust of blade_element (the default), which keeps an in-plane force
    relative to the tip-path plane."""
    ref = variant(bo105, modelling={"rotor_force": "blade_element"})
    ac = variant(bo105, modelling={"rotor_force": "tpp_normal"})
    x = np.zeros(21)
    x[0], x[4], x[12], x[18:21] = 25.0, 0.1, 0.03, (0.04, -0.02, 0.015)
    u = np.array([0.22, 0.01, -0.03, 0.1])
    ci, si = np.cos(ac["shaft_tilt"]), np.sin(ac["shaft_tilt"])
    hub = lambda F: np.array([ci * F[0] + si * F[2], F[1], -si * F[0] + ci * F[2]])
    fh, fh0 = hub(rotor_loads(ac, x, u)[:3]), hub(rotor_loads(ref, x, u)[:3])
    T = -fh0[2]
    assert fh[2] == pytest.approx(fh0[2], rel=1e-14)
    np.testing.assert_allclose(fh[:2], [T * x[19], -T * x[20]], rtol=1e-12)
    assert np.hypot(fh0[0] - T * x[19], fh0[1] + T * x[20]) > 10.0        # [N]


@pytest.mark.parametrize("speed", ["total", "tangential"])
def test_rotor_force_profile_drag_closed_form(bo105, speed):
    """tpp_normal_profile_drag adds to tpp_normal's hub force the blades' profile drag in the
    disc plane, the H-force of the drag. Closed form with the blades unflapped, no body rates,
    uniform inflow and constant delta (delta_2 = 0): the section drag (rho c delta / 2) U^2
    acts along -e_t, U_T = Omega r + V_x sin psi + V_y cos psi; four blades cancel harmonics 1
    to 3, so the hub force is -N rho c delta Omega (R^2 - r_0^2) / 4 (V_x, V_y) at every
    instant: a drag along the in-plane wind, C_H = sigma delta mu (1 - r_0^2 / R^2) / 4. U_P is
    the same all round the azimuth here, so the section speed's U_P^2 adds nothing to it. The
    thrust is tpp_normal's; the moments differ only by the force's moment about the CG."""
    mr = bo105.data["main_rotor"]
    loads = {}
    for force in ("tpp_normal", "tpp_normal_profile_drag"):
        P = variant(bo105, modelling={"rotor_force": force, "section_speed": speed}).params.copy()
        P[kp.P_SHAFT], P[kp.P_DELTA2], P[kp.P_ROOT] = 0.0, 0.0, 0.1
        x = np.zeros(21)
        x[0], x[1], x[2], x[12] = 32.0, -7.0, 1.5, 0.05
        ro = np.empty(RO_SIZE)
        main_rotor(x, np.array([0.21, 0.03, -0.05, 0.1]), 0.017, P, np.zeros(3), ro)
        loads[force] = ro[RO_F:RO_M + 3].copy()
    dF = loads["tpp_normal_profile_drag"][:3] - loads["tpp_normal"][:3]
    R, r0 = mr["radius"], 0.1 * mr["radius"]
    k = mr["n_blades"] * bo105["rho"] * mr["chord"] * mr["delta0"] * mr["omega"] * (R**2 - r0**2) / 4
    np.testing.assert_allclose(dF[:2], [-k * 32.0, -k * -7.0], rtol=1e-12)
    assert dF[2] == 0.0
    hub = np.array([P[kp.P_XHUB], P[kp.P_YHUB], P[kp.P_ZHUB]])
    np.testing.assert_allclose(loads["tpp_normal_profile_drag"][3:] - loads["tpp_normal"][3:],
                               np.cross(hub, dF), rtol=1e-9, atol=1e-9)


def test_unknown_rotor_force_is_refused(bo105):
    with pytest.raises(ConfigError, match="modelling.rotor_force: got 'momentum'; allowed: "
                                          "one of: 'blade_element', 'tpp_normal', "
                                          "'tpp_normal_profile_drag'"):
        variant(bo105, modelling={"rotor_force": "momentum"})


@pytest.mark.parametrize("mu", [0.0, 0.15, 0.33])
def test_section_speed_thrust_heave_sensitivity(bo105, mu):
    """Closed form: with the blades unflapped, no body rates and uniform inflow lambda, four
    blades' thrust responds to the hub's velocity down the shaft as
    dC_T/dmu_z = (sigma a / 4) (1 + delta / a - k 4 lambda (theta_0 + twist / 2)),
    k = 0 with the small-angle section speed U_T^2 (`tangential`) and k = 1 with the paper's
    U_T^2 + U_P^2 (`total`), at any advance ratio and cyclic (the U_P^2 term is the theta U_P^2
    lift, which grows with the inflow). Shaft tilt and the C_T^2 drag term are set to zero so
    that mu_z is the body w over the tip speed and delta is constant."""
    mr = bo105.data["main_rotor"]
    sigma = mr["n_blades"] * mr["chord"] / (np.pi * mr["radius"])
    a, d0, vtip = mr["lift_slope"], mr["delta0"], mr["omega"] * mr["radius"]
    u = np.array([0.21, 0.03, -0.05, 0.1])
    lam = 0.06
    for speed, k in (("tangential", 0.0), ("total", 1.0)):
        P = variant(bo105, modelling={"section_speed": speed}).params.copy()
        P[kp.P_SHAFT], P[kp.P_DELTA2] = 0.0, 0.0
        x = np.zeros(21)
        x[0], x[12] = mu * vtip, lam

        def ct(w):
            x[2] = w
            ro = np.empty(RO_SIZE)
            main_rotor(x, u, 0.011, P, np.zeros(3), ro)
            return ro[RO_CT]
        h = 1e-3
        slope = (ct(h) - ct(-h)) / (2 * h) * vtip
        expected = sigma * a / 4 * (1 + d0 / a - k * 4 * lam * (u[0] + mr["twist"] / 2))
        assert slope == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("form", ["lift", "surface_normal"])
def test_empennage_force_closed_form(bo105, form):
    """The tailplane at its incidence plus the flow angle atan(w/u), the fin at its incidence
    plus atan(v/u) (no body rates): each carries L = (rho/2) V^2 S C_L, V^2 the speed squared in
    its plane, C_L = cl_max tanh(a alpha / cl_max). `lift` puts L perpendicular to the local
    flow, (L w/V, -L u/V) in (x, z) for the tailplane and (L v/V, -L u/V) in (x, y) for the fin;
    `surface_normal` along the surfaces' normals, (0, -L). Moments about the CG from the
    surfaces' positions."""
    P = variant(bo105, modelling={"empennage_force": form}, fin={"incidence": -0.05}).params
    x = np.zeros(12)
    x[0], x[1], x[2] = 40.0, 5.0, 3.0
    out = np.zeros(6)
    empennage(x, P, out)
    rho = bo105["rho"]
    F = np.zeros(3)
    M = np.zeros(3)
    for k, vn, axis in ((kp.P_TP, x[2], 2), (kp.P_FIN, x[1], 1)):
        area, xs, zs, a, clmax, inc = (P[k + j] for j in range(6))
        V = np.hypot(x[0], vn)
        L = 0.5 * rho * V**2 * area * clmax * np.tanh(a * (np.arctan2(vn, x[0]) + inc) / clmax)
        f = np.zeros(3)
        f[0], f[axis] = (L * vn / V, -L * x[0] / V) if form == "lift" else (0.0, -L)
        F += f
        M += np.cross([xs, 0.0, zs], f)
    np.testing.assert_allclose(out[:3], F, rtol=1e-12)
    np.testing.assert_allclose(out[3:], M, rtol=1e-12, atol=1e-9)


def test_unknown_empennage_force_is_refused(bo105):
    with pytest.raises(ConfigError, match="modelling.empennage_force: got 'drag'; allowed: "
                                          "one of: 'lift', 'surface_normal'"):
        variant(bo105, modelling={"empennage_force": "drag"})


def test_unknown_section_speed_is_refused(bo105):
    with pytest.raises(ConfigError, match="modelling.section_speed: got 'exact'; allowed: "
                                          "one of: 'total', 'tangential'"):
        variant(bo105, modelling={"section_speed": "exact"})


def _rotor_zw_and_momentum_theory(ac, speed_kt):
    """M1's Z_w less the fuselage's and empennage's, and momentum theory's closed form at the
    same trim: uniform inflow lambda_0 = C_T / (2 Lambda), Lambda^2 = mu^2 + lambda^2, with the
    thrust dC_T = (sigma a / 4)(dmu_z - dlambda_0) gives
    dC_T/dmu_z = (sigma a / 4) Lambda / (Lambda + lambda_0 lambda / Lambda + sigma a / 8)."""
    pt = val.model_point(ac, speed_kt, n_azimuth=24, with_m3=False)
    x, P = pt["trim"].x, ac.params
    mr, m = ac.data["main_rotor"], ac.data["airframe"]["mass"]
    R, vtip, i = mr["radius"], mr["omega"] * mr["radius"], mr["shaft_tilt"]
    k = mr["n_blades"] * mr["chord"] / (np.pi * R) * mr["lift_slope"] / 4
    air = []
    for dw in (1e-3, -1e-3):
        xx = x.copy()
        xx[2] += dw
        out = np.zeros(6)
        fuselage(xx, 0.0, P, out)
        empennage(xx, P, out)
        air.append(out[2])
    zw_rotor = pt["A_M1"][1, 1] - (air[0] - air[1]) / 2e-3 / m
    uh, wh = np.cos(i) * x[0] + np.sin(i) * x[2], -np.sin(i) * x[0] + np.cos(i) * x[2]
    mu, lam0 = np.hypot(uh, x[1]) / vtip, x[12]
    lam = lam0 - wh / vtip
    big = np.hypot(mu, lam)
    dct = k * big / (big + lam0 * lam / big + k / 2)
    rho = ac.data["atmosphere"]["rho"]
    return zw_rotor, -rho * np.pi * R ** 2 * vtip * dct * np.cos(i) / m


@pytest.mark.parametrize("speed_kt", [60.0, 140.0])
def test_rotor_heave_damping_against_momentum_theory(bo105, speed_kt):
    """With small-angle sections the linearised rotor's Z_w is momentum theory's at the same
    trim within 1.5 % (measured 0.6 % at 60 kt, 0.2 % at 140 kt; what is left is the coning's
    and the harmonics' share); with the paper's Eq. 25 its theta U_P^2 lift makes it 3-5 %
    weaker at 140 kt (measured 4.0 %) and within 1.5 % at 60 kt (0.3 %). Quasi-steady variant
    (Helisim's formulation: Coleman gradient without moment feedback, no body accelerations,
    tip-path-plane force), the section speed as the test sets it."""
    base = HELISIM_FORMULATION["modelling"]
    small = variant(bo105, modelling={**base, "section_speed": "tangential"})
    zw, closed = _rotor_zw_and_momentum_theory(small, speed_kt)
    assert zw == pytest.approx(closed, rel=0.015)
    eq25 = variant(bo105, modelling={**base, "section_speed": "total"})
    zw, closed = _rotor_zw_and_momentum_theory(eq25, speed_kt)
    if speed_kt > 100:
        assert 0.03 < 1 - zw / closed < 0.05
    else:
        assert zw == pytest.approx(closed, rel=0.015)
