"""Nonlinear models in the solver: M4 warm-started from M2 converges and is optimal.

A short, gentle bob-up (1 m over 1 s, 1.2 s horizon) keeps the grid small (NS 30 x NI 8, an RK4
step of 5 ms, inside RK4's stability region for the 92 rad/s advancing flap mode) so the test
runs in the suite. M4's segment blocks are the Gauss-Newton variational equations (the default);
one test checks them against finite differences where the terms they drop vanish, and that the
paper's finite-difference blocks converge to the same solution.
"""
import copy
from pathlib import Path

import numpy as np
import pytest

from rotorstudy import solve
from rotorstudy.kernels.models import m4_rhs

from conftest import problem_of, raw_config, solve_planned

ROOT = Path(__file__).resolve().parents[1]
CI = raw_config("ci.yaml")
NS, NI = 30, 8


@pytest.fixture(scope="module")
def cfg():
    c = copy.deepcopy(CI)
    c["aircraft"] = str(ROOT / c["aircraft"])
    c["maneuvers"]["short_bobup"] = {"type": "bobup", "amplitude": 1.0, "t_entry": 0.1,
                                     "t_finish": 1.1, "t_final": 1.2, "start": "hover"}
    c["solve"]["max_iterations"] = 25
    return c


@pytest.fixture(scope="module")
def hover_linear(cfg):
    from rotorstudy import trim
    from rotorstudy.linear import linearize
    from rotorstudy.config import trim_slice

    tds = trim.run(trim_slice(cfg, "hover"), "hover")
    lin = dict(cfg, linearize={"n_azimuth": 16, "floquet_steps": 32})
    return linearize.run(lin, "hover", tds)


@pytest.fixture(scope="module")
def m2(cfg, hover_linear):
    ds = solve_planned(cfg, "short_bobup", "M2", NS, NI, hover_linear)
    assert ds.attrs["converged"] == 1
    return ds


@pytest.fixture(scope="module")
def m4(cfg, hover_linear, m2):
    return solve_planned(cfg, "short_bobup", "M4", NS, NI, hover_linear, warm=m2)


def test_m4_from_m2_converges_and_is_optimal(m4, m2, hover_linear):
    a = m4.attrs
    assert a["converged"] == 1, a["message"]
    assert a["model"] == "M4" and a["jacobian"] == "segment_hessian"     # config/ci.yaml
    assert a["start"].startswith("warm:")
    # segment_hessian blocks: Newton's quadratic convergence; measured 5 iterations (Gauss-Newton
    # took 13, the residual falling ~5x per iteration)
    assert a["iterations"] <= 8
    # necessary conditions on the integration grid, jumps and boundary conditions
    assert float(np.abs(m4.hamiltonian_gradient).max()) < 1e-6
    assert a["max_jump"] < 1e-7 and a["max_boundary"] < 1e-7
    # the bob-up ends on its target, and the cost is close to the linear model's
    assert float(m4.x.sel(state="h").isel(time=-1)) == pytest.approx(
        float(m4.target.sel(tracked="h").isel(time=-1)), abs=1e-6)
    assert a["cost"] == pytest.approx(m2.attrs["cost"], rel=0.05)


def test_m4_trajectory_obeys_the_nonlinear_model(m4, cfg):
    """Between two integration points the states follow M4 itself (RK4 consistency)."""
    from rotorstudy.aircraft import load_aircraft

    ac = load_aircraft(cfg["aircraft"])
    t = m4.time.values
    X = m4.x.values[:, :21]
    U = m4.u.values
    k = len(t) // 2
    h = t[k + 1] - t[k]
    # central difference of the trajectory vs the model's derivative at the midpoint estimate
    mid = 0.5 * (X[k] + X[k + 1])
    f = m4_rhs(mid, 0.5 * (U[k] + U[k + 1]), t[k] + 0.5 * h, ac.params)
    scale = np.maximum(np.abs(f), 1.0)
    assert np.max(np.abs((X[k + 1] - X[k]) / h - f) / scale) < 0.05


def test_m4_start_that_cannot_converge_is_flagged(cfg, hover_linear):
    c = copy.deepcopy(cfg)
    c["solve"]["max_iterations"] = 1
    ds = solve_planned(c, "short_bobup", "M4", 10, 4, hover_linear)
    a = ds.attrs
    assert a["converged"] == 0
    assert a["reason"] in ("too many iterations", "diverged", "integration blew up")
    # the retry ran (default solve.continuation.retry) and failed too: the file keeps the full
    # manoeuvre's attempt, says where the retry stopped and what to try next
    assert a["path"] == "impulsive"
    # (the step control halved the first step four times, the default solve.continuation.halvings)
    assert a["retry"].startswith("impulsive + continuation 0.25 0.5 0.75 1 (exact blocks): "
                                 "continuation stopped at amplitude fraction 0.015625 (last "
                                 "converged none, the step halved 4 times)")
    assert "try a finer grid (e.g. NS20-NI4), more continuation steps" in a["message"]
    assert "another start" in a["message"]
    np.testing.assert_allclose(ds.target.sel(tracked="h").values.max(), 1.0, rtol=1e-9)


def test_retry_turns_a_failed_warm_start_into_a_converged_solve(cfg, hover_linear, m2, m4):
    """With 4 iterations allowed, M4 from M2 fails (it needs 5 at once: too many iterations);
    the retry from the same start through 0.25, 0.5, 0.75, 1 of the amplitude (exact blocks, the
    default retry_jacobian) converges, each step within the limit, to the solution of the
    direct solve; without the retry the same solve stays failed."""
    c = copy.deepcopy(cfg)
    c["solve"]["max_iterations"] = 4
    assert int(m4.attrs["iterations"]) > 4                     # the direct solve needs more
    no_retry = copy.deepcopy(c)
    no_retry["solve"]["continuation"] = {"retry": []}
    off = solve_planned(no_retry, "short_bobup", "M4", NS, NI, hover_linear, warm=m2)
    assert off.attrs["converged"] == 0 and off.attrs["reason"] == "too many iterations"
    assert off.attrs["path"] == "warm:M2-NS30-NI8" and "retry" not in off.attrs
    ds = solve_planned(c, "short_bobup", "M4", NS, NI, hover_linear, warm=m2)
    a = ds.attrs
    assert a["converged"] == 1, a["message"]
    assert a["path"] == "warm:M2-NS30-NI8 + continuation 0.25 0.5 0.75 1 (exact blocks)"
    assert a["jacobian"] == "exact"
    assert a["first_attempt"] == "warm:M2-NS30-NI8: too many iterations after 4 iterations"
    assert a["second_order"] == "even"                 # checked on the last step
    steps = [int(i) for i in a["continuation_iterations"].split()]
    assert len(steps) == 4 and max(steps) <= 4
    assert a["iterations_total"] == sum(steps) + 4
    # the same optimum as the direct solve (tolerance 1e-8 on the Newton correction)
    assert a["cost"] == pytest.approx(m4.attrs["cost"], rel=1e-6)
    np.testing.assert_allclose(ds.u.values, m4.u.values, atol=1e-6)
    np.testing.assert_allclose(ds.target.values, m4.target.values, atol=1e-12)


def test_the_short_bobup_is_a_minimum_by_its_parity(m4, m2):
    """A converged M4 solve records the parity of its second variation's index: the short
    bob-up's (a small manoeuvre, near the linearisation's linear-quadratic problem) is even;
    the linear models' are not checked."""
    assert m4.attrs["second_order"] == "even"
    assert "second_order" not in m2.attrs


@pytest.mark.slow  # M2 and two M4 solves at 60 kt, NS200-NI4
def test_a_stationary_solution_that_is_not_a_minimum_is_told_apart(real_linear):
    """The deceleration at 60 kt (M4, NS200-NI4, exact blocks): its branch of solutions crosses
    a singular point of the shooting Jacobian between 0.3 and 0.35 of the amplitude (measured
    with CI's linearisation: det M changes sign there, a flap mode at 2.6 s; this test's coarser
    one, 12 azimuth points, gives the same parities), so the solution at a quarter of the
    amplitude has even parity and the one at half odd: stationary, not a local minimum. Both
    converge: the first-order conditions cannot tell them apart."""
    from rotorstudy.aircraft import load_aircraft
    from conftest import planned_run, study_config

    cfg = study_config("ci.yaml")
    lin = real_linear["v60"]
    m2 = solve_planned(cfg, "decel_v60", "M2", 200, 4, lin)
    run = planned_run(cfg, "decel_v60", "M4", 200, 4, "warm:M2-NS200-NI4")
    ac = load_aircraft(run.aircraft.path)
    options = run.solver.for_retry()
    assert options.jacobian == "exact"
    quarter = solve.solve_maneuver(run.maneuver.scaled(0.25), "M4", 200, 4, lin, options, ac,
                                   warm=m2, start_scale=0.25)
    half = solve.solve_maneuver(run.maneuver.scaled(0.5), "M4", 200, 4, lin, options, ac,
                                warm=quarter, start_scale=2.0)
    assert quarter.attrs["converged"] == 1 and half.attrs["converged"] == 1
    assert quarter.attrs["max_hamiltonian_gradient"] < 1e-8
    assert half.attrs["max_hamiltonian_gradient"] < 1e-8
    assert quarter.attrs["second_order"] == "even"
    assert half.attrs["second_order"] == "odd"


def test_a_solve_that_converges_at_once_is_not_retried(m4):
    a = m4.attrs
    assert a["converged"] == 1 and a["path"] == "warm:M2-NS30-NI8"
    assert "continuation" not in a and "first_attempt" not in a and "retry" not in a


def _nl_problem(cfg, hover_linear, m2):
    from rotorstudy.shooting import MultipleShooting

    prob = problem_of(cfg, "short_bobup", "M4", hover_linear)
    gn = MultipleShooting(prob, NS, NI, jacobian="gauss_newton")
    fd = MultipleShooting(prob, NS, NI, jacobian="fd")
    Z0 = solve.warm_start_nodes(prob, m2, gn.t_nodes)
    return prob, gn, fd, Z0


@pytest.mark.slow  # central differences of M4's segment map
def test_gauss_newton_blocks_are_exact_where_the_dropped_terms_vanish(cfg, hover_linear, m2):
    """With Q = 0 and lambda = 0 at the nodes the costates stay zero along every segment, so the
    costate-weighted second derivatives that Gauss-Newton leaves out are zero: the blocks must
    then equal the derivative of the segment map (central differences, error O(step^2))."""
    from rotorstudy.kernels import layout

    prob, gn, fd, Z0 = _nl_problem(cfg, hover_linear, m2)
    n = prob.n
    for ms in (gn, fd):
        o = int(ms.P[layout.P_OFF_Q])
        ms.P[o:o + 12] = 0.0
    Z = Z0.copy()
    Z[:, n + 1:2 * n + 1] = 0.0
    G, ends, _, _ = gn.blocks(Z)
    steps = 0.1 * fd.fd_steps(Z)
    Gp, Gm = np.empty_like(G), np.empty_like(G)
    fd.kernels.fd(Z, fd.P, fd.tgt, steps, ends, Gp)
    fd.kernels.fd(Z, fd.P, fd.tgt, -steps, ends, Gm)
    Gc = 0.5 * (Gp + Gm)
    assert np.abs(G - Gc).max() < 1e-5 * np.abs(Gc).max()
    # with the tracking weights on, the dropped terms are not zero (the test can fail)
    prob, gn, fd, Z0 = _nl_problem(cfg, hover_linear, m2)
    Gw, _, _, _ = gn.blocks(Z0)
    Gf, _, _, _ = fd.blocks(Z0)
    assert np.abs(Gw - Gf).max() > 1e-2 * np.abs(Gf).max()


@pytest.fixture(scope="module")
def v60_slalom(cfg):
    """A short slalom at 60 kt (1 m over 1 s) and its M2 solution. Away from hover: there the
    wake-skew angle depends on the in-plane advance ratio mu = |v| (a cone at mu = 0), so
    second derivatives of the model are ill-defined (measured: exact blocks off by 7e-4)."""
    from rotorstudy import trim
    from rotorstudy.linear import linearize
    from rotorstudy.config import trim_slice

    c = copy.deepcopy(cfg)
    c["maneuvers"]["short_slalom"] = {"type": "slalom", "amplitude": 1.0, "t_entry": 0.1,
                                      "t_finish": 1.1, "t_final": 1.2, "start": "v60"}
    tds = trim.run(trim_slice(c, "v60"), "v60")
    lin = linearize.run(dict(c, linearize={"n_azimuth": 16, "floquet_steps": 32}), "v60", tds)
    m2 = solve_planned(c, "short_slalom", "M2", NS, NI, lin)
    assert m2.attrs["converged"] == 1
    return c, lin, m2


@pytest.mark.slow  # central differences of M3's and M4's segment maps
@pytest.mark.parametrize("model,tol", [("M4", 1e-5), ("M3", 1e-4)])
def test_exact_blocks_match_central_differences_with_costates_on(v60_slalom, model, tol):
    """With the tracking weights and the costates of a warm start on, the exact blocks (second
    derivatives of lambda^T f included) equal central differences of the segment map (measured:
    1.5e-6 for M4; 3e-5 for M3, the differences' own noise from its rotor solve); the
    Gauss-Newton blocks at the same point are off by 0.17-0.5 (the test can fail)."""
    from rotorstudy.shooting import MultipleShooting

    c, lin, m2 = v60_slalom
    prob = problem_of(c, "short_slalom", model, lin)
    ex = MultipleShooting(prob, NS, NI, jacobian="exact")
    Z = solve.warm_start_nodes(prob, m2, ex.t_nodes)
    G, ends, _, _ = ex.blocks(Z)
    Ggn, ends_gn, _, _ = ex.blocks(Z, method="gauss_newton")
    np.testing.assert_array_equal(ends, ends_gn)     # the same integration in both modes
    steps = 0.1 * ex.fd_steps(Z)
    Gp, Gm = np.empty_like(G), np.empty_like(G)
    ex.kernels.fd(Z, ex.P, ex.tgt, steps, ends, Gp)
    ex.kernels.fd(Z, ex.P, ex.tgt, -steps, ends, Gm)
    Gc = 0.5 * (Gp + Gm)
    scale = np.abs(Gc).max()
    assert np.abs(G - Gc).max() < tol * scale
    assert np.abs(Ggn - Gc).max() > 1e-2 * scale


@pytest.mark.slow  # two M4 solves at 60 kt
def test_exact_blocks_converge_fast_to_the_gauss_newton_solution(v60_slalom):
    """Exact blocks: Newton proper, so fewer iterations than Gauss-Newton, to the same point."""
    from rotorstudy.shooting import MultipleShooting

    c, lin, m2 = v60_slalom
    prob = problem_of(c, "short_slalom", "M4", lin)
    out = {}
    for method in ("exact", "gauss_newton"):
        ms = MultipleShooting(prob, NS, NI, jacobian=method, max_iterations=30)
        out[method] = ms.solve(solve.warm_start_nodes(prob, m2, ms.t_nodes))
        assert out[method].success, out[method].message
    ex, gn = out["exact"], out["gauss_newton"]
    assert ex.nit <= 5 and ex.nit < gn.nit
    assert ex.cost == pytest.approx(gn.cost, rel=1e-9)
    assert np.abs(ex.u - gn.u).max() < 1e-7


@pytest.mark.slow  # M3 solves with three kinds of blocks
def test_segment_hessian_blocks_are_close_to_exact_and_reach_the_same_solution(v60_slalom):
    """M3's blocks with the model's second derivatives of each segment's first stage (and each
    stage's costates): they differ from the exact blocks only by how those derivatives vary
    along a segment (40 ms here), far less than the Gauss-Newton blocks do (measured: 0.11 % of
    the largest entry against 17 %); Newton converges as fast, to the same J. (M4's second
    derivatives turn with the blades, 1.8 rad over such a segment: 2 % measured; its Newton
    histories still equal the exact blocks' on the study's NS300 bob-up.)
    """
    from rotorstudy.shooting import MultipleShooting

    c, lin, m2 = v60_slalom
    prob = problem_of(c, "short_slalom", "M3", lin)
    out = {}
    for method in ("exact", "segment_hessian"):
        ms = MultipleShooting(prob, NS, NI, jacobian=method, max_iterations=30)
        Z = solve.warm_start_nodes(prob, m2, ms.t_nodes)
        out[method] = (ms.blocks(Z)[0], ms.blocks(Z, method="gauss_newton")[0], ms.solve(Z))
    G, Ggn, ex = out["exact"]
    Gs, _, seg = out["segment_hessian"]
    scale = np.abs(G).max()
    err_seg = np.abs(Gs - G).max() / scale
    err_gn = np.abs(Ggn - G).max() / scale
    print(f"segment-Hessian blocks off by {err_seg:.2e}, Gauss-Newton by {err_gn:.2e}; "
          f"iterations {seg.nit} (exact {ex.nit})")
    assert 0.0 < err_seg < 1e-2 * err_gn, (err_seg, err_gn)
    assert ex.success and seg.success, (ex.message, seg.message)
    assert seg.nit <= ex.nit + 1
    assert seg.cost == pytest.approx(ex.cost, rel=1e-9)
    assert np.abs(seg.u - ex.u).max() < 1e-7


@pytest.mark.slow  # an M4 solve with finite-difference blocks
def test_gauss_newton_and_fd_blocks_reach_the_same_solution(cfg, hover_linear, m2, m4):
    """The residual is exact in both modes: the fixed point is the same to the tolerance."""
    prob, gn, fd, Z0 = _nl_problem(cfg, hover_linear, m2)
    res = fd.solve(Z0)
    assert res.success and res.nit <= 5          # Newton: quadratic (3 iterations measured)
    assert res.cost == pytest.approx(m4.attrs["cost"], rel=1e-9)
    assert np.abs(res.u - (m4.u.values - prob.u_trim)).max() < 1e-7


@pytest.mark.slow  # M1 to M4 solved, M4 at several rotor speeds
def test_fast_rotor_m4_approaches_m3(cfg, hover_linear):
    """A rotor made very fast (``rotor_time_factor`` k: the derivatives of M4's inflow and flap
    states times k) sits on its equilibrium, which is M3's quasi-static rotor: as k grows the
    M4 solution approaches M3's. Measured at NS60-NI16 (RK4 stable for k = 3): cost gap
    -0.226 (k = 1) -> -0.110 (k = 3), max |w(M4) - w(M3)| 0.11 -> 0.07 m/s. A floor remains: M3
    also leaves out the body accelerations' coupling into the flap equations.

    The rotor costates of the start are scaled by 1/k (k enters the costate equations through
    f_x^T lambda), continuing from the k = 1 solution.
    """
    from rotorstudy.kernels import params as kp
    from rotorstudy.shooting import MultipleShooting

    ns, ni = 60, 16
    m1 = solve_planned(cfg, "short_bobup", "M1", ns, ni, hover_linear)
    m2 = solve_planned(cfg, "short_bobup", "M2", ns, ni, hover_linear)
    p3 = problem_of(cfg, "short_bobup", "M3", hover_linear)
    ms3 = MultipleShooting(p3, ns, ni, jacobian="gauss_newton", max_iterations=30)
    r3 = ms3.solve(solve.warm_start_nodes(p3, m1, ms3.t_nodes))
    assert r3.success, r3.message
    gaps, prev = {}, None
    for k in (1.0, 3.0):
        p4 = problem_of(cfg, "short_bobup", "M4", hover_linear)
        p4.dynamics.aircraft.params[kp.P_KROTOR] = k
        ms4 = MultipleShooting(p4, ns, ni, jacobian="gauss_newton", max_iterations=40)
        if prev is None:
            Z0 = solve.warm_start_nodes(p4, m2, ms4.t_nodes)
        else:
            Z0 = prev.Z.copy()
            Z0[:, 22 + 12:22 + 21] /= k
        r4 = ms4.solve(Z0)
        assert r4.success, (k, r4.message)
        w = p4.state_names.index("w")
        gaps[k] = (abs(r4.cost - r3.cost), float(np.abs(r4.y[:, w] - r3.y[:, w]).max()))
        prev = r4
    assert gaps[1.0][0] > 0.02 * r3.cost           # the physical rotor does differ from M3
    assert gaps[3.0][0] < 0.6 * gaps[1.0][0]
    assert gaps[3.0][1] < 0.75 * gaps[1.0][1]


@pytest.mark.slow  # a second M4 solve
def test_m4_solve_is_bit_identical_twice(cfg, hover_linear, m2, m4):
    """numba's parallel segments write only their own rows: the same numbers on a second run."""
    again = solve_planned(cfg, "short_bobup", "M4", NS, NI, hover_linear, warm=m2, threads=2)
    for name in ("x", "u", "costate", "residual"):
        np.testing.assert_array_equal(again[name].values, m4[name].values, err_msg=name)
    assert again.attrs["cost"] == m4.attrs["cost"]
