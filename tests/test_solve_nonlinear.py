"""Nonlinear models in the solver: M4 warm-started from M2 converges and is optimal.

A short, gentle bob-up (1 m over 1 s, 1.2 s horizon) keeps the grid small (NS 30 x NI 8, an RK4
step of 5 ms, inside RK4's stability region for the 92 rad/s advancing flap mode) so the test
runs in the suite; the segment blocks of M4 come from finite differences (the paper's way).
"""
import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from rotorstudy import solve
from rotorstudy.kernels.models import m4_rhs

ROOT = Path(__file__).resolve().parents[1]
CI = yaml.safe_load((ROOT / "config" / "ci.yaml").read_text())
NS, NI = 30, 8


@pytest.fixture(scope="module")
def cfg():
    c = copy.deepcopy(CI)
    c["aircraft"] = str(ROOT / c["aircraft"])
    c["maneuvers"]["short_bobup"] = {"type": "bobup", "amplitude": 1.0, "t_entry": 0.1,
                                     "t_finish": 1.1, "t_final": 1.2, "start": "hover"}
    c["solve"]["max_iterations"] = 8
    return c


@pytest.fixture(scope="module")
def hover_linear(cfg):
    from rotorstudy import linearize, trim
    from rotorstudy.config import trim_slice

    tds = trim.run(trim_slice(cfg, "hover"), "hover")
    lin = dict(cfg, linearize={"n_azimuth": 16, "floquet_steps": 32})
    return linearize.run(lin, "hover", tds)


@pytest.fixture(scope="module")
def m2(cfg, hover_linear):
    ds = solve.run(cfg, "short_bobup", "M2", NS, NI, hover_linear)
    assert ds.attrs["converged"] == 1
    return ds


@pytest.fixture(scope="module")
def m4(cfg, hover_linear, m2):
    return solve.run(cfg, "short_bobup", "M4", NS, NI, hover_linear, start=m2)


def test_m4_from_m2_converges_and_is_optimal(m4, m2, hover_linear):
    a = m4.attrs
    assert a["converged"] == 1, a["message"]
    assert a["model"] == "M4" and a["jacobian"] == "fd" and a["start"].startswith("warm:")
    assert a["iterations"] <= 5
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
    ds = solve.run(c, "short_bobup", "M4", 10, 4, hover_linear)
    assert ds.attrs["converged"] == 0
    assert ds.attrs["reason"] in ("too many iterations", "diverged", "integration blew up")
