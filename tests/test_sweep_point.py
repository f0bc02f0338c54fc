"""A sweep point is the study's own solve with one parameter changed: at the study's own value it
reproduces the study's solution; warm starts from a cheaper model or a neighbour (stretched in
time for a duration sweep), or from a source that did not converge (then impulsively)."""
import copy

import numpy as np
import pytest

from rotorstudy import inputs, io, solve
from rotorstudy.config import plan, validate_config
from rotorstudy.errors import InputFileError
from rotorstudy.inputs import SolveInputs
from rotorstudy.testing import synthetic_linear_dataset

from conftest import ROOT, problem_of, raw_config, solve_planned

CI = raw_config("ci.yaml")
NS, NI = 100, 6


@pytest.fixture(scope="module")
def hover_lin():
    return synthetic_linear_dataset(speed=0.0, flight="hover")


@pytest.fixture(scope="module")
def runs():
    out = copy.deepcopy(CI)
    out.pop("select")
    common = {"maneuver": "bobup", "models": ["M1", "M2"], "reference": "M2", "ns": NS,
              "ni": NI, "tolerance": {"control_rms_deg": 0.5}}
    out["sweeps"] = {
        "plain": dict(common, parameter="amplitude", values=[15, 20]),
        "walk": dict(common, parameter="amplitude", values=[10, 15, 20],
                     starts={"M1": "neighbour", "M2": "M1"}),
        "quick": dict(common, parameter="duration", values=[10, 8], starts={"M1": "neighbour"}),
    }
    return plan(validate_config(out, base_dir=ROOT))


def point(runs, sweep, model, tag, linear, warm=None):
    return solve.run(runs[f"sweeps/{sweep}/{model}-{tag}"], SolveInputs(linear, warm=warm))


@pytest.fixture(scope="module")
def own(hover_lin):
    """The study's own bob-up (15 m, 10 s) with M1 and M2 on the small grid."""
    return {m: solve_planned(CI, "bobup", m, NS, NI, hover_lin) for m in ("M1", "M2")}


@pytest.mark.parametrize("name, tag", [("plain", "15"), ("quick", "10")])
@pytest.mark.parametrize("model", ["M1", "M2"])
def test_the_study_value_reproduces_the_study_solution(runs, own, hover_lin, name, tag, model):
    ds = point(runs, name, model, tag, hover_lin)
    ref = own[model]
    assert ds.attrs["converged"] == 1 and ref.attrs["converged"] == 1
    assert ds.attrs["cost"] == pytest.approx(ref.attrs["cost"], rel=1e-8)
    np.testing.assert_allclose(ds["u"].values, ref["u"].values, rtol=0, atol=1e-10)
    assert (ds.attrs["sweep"], ds.attrs["sweep_value"], ds.attrs["sweep_value_unit"]) == (
        name, float(tag), "m" if name == "plain" else "s")
    assert ds.attrs["start"] == "impulsive"        # quick: M1 from its neighbour, none at 10


def test_warm_start_from_the_cheaper_model_and_the_neighbour(runs, hover_lin):
    m1_15 = point(runs, "walk", "M1", "15", hover_lin, warm=point(runs, "walk", "M1", "10",
                                                                  hover_lin))
    m1 = point(runs, "walk", "M1", "20", hover_lin, warm=m1_15)
    assert m1.attrs["start"] == "warm:M1-15.nc" and m1.attrs["start_policy"] == "neighbour"
    cold = point(runs, "plain", "M2", "20", hover_lin)
    warm = point(runs, "walk", "M2", "20", hover_lin, warm=m1)
    assert warm.attrs["start"] == "warm:M1-20.nc" and warm.attrs["converged"] == 1
    assert warm.attrs["cost"] == pytest.approx(cold.attrs["cost"], rel=1e-8)
    assert m1.attrs["cost"] == pytest.approx(point(runs, "plain", "M1", "20", hover_lin)
                                             .attrs["cost"], rel=1e-8)


def test_a_duration_neighbour_is_stretched_onto_the_new_horizon(runs, hover_lin):
    long = point(runs, "quick", "M1", "10", hover_lin)
    cold = solve.run(runs["sweeps/quick/M2-8"], SolveInputs(hover_lin))
    warm = point(runs, "quick", "M1", "8", hover_lin, warm=long)
    assert float(warm["time"][-1]) == pytest.approx(8.0)
    assert warm.attrs["converged"] == 1 and warm.attrs["start"] == "warm:M1-10.nc"
    m1_cold = solve.solve_maneuver(runs["sweeps/quick/M1-8"].maneuver, "M1", NS, NI, hover_lin,
                                   runs["sweeps/quick/M1-8"].solver)
    assert warm.attrs["cost"] == pytest.approx(m1_cold.attrs["cost"], rel=1e-8)
    assert cold.attrs["converged"] == 1
    run = runs["sweeps/quick/M1-8"]
    problem = solve.build_problem(run.maneuver, "M1", hover_lin, run.solver)
    stretched = solve.stretched_warm_start(long, problem, 8.0)
    np.testing.assert_allclose(stretched["time"].values, long["time"].values * 0.8)
    np.testing.assert_array_equal(stretched["u"].values, long["u"].values)
    assert solve.stretched_warm_start(long, problem, 10.0) is long
    assert problem_of(CI, "bobup", "M1", hover_lin).t_final == 10.0


def test_a_source_that_did_not_converge_is_not_used(runs, hover_lin):
    bad = point(runs, "walk", "M1", "10", hover_lin)
    bad.attrs.update(converged=0, reason="diverged")
    ds = point(runs, "walk", "M2", "10", hover_lin, warm=bad)
    assert ds.attrs["start"] == "impulsive" and ds.attrs["start_planned"] == "warm:M1-10.nc"
    assert "did not converge (diverged)" in ds.attrs["start_note"]
    assert ds.attrs["converged"] == 1


def test_a_warm_start_file_must_be_the_planned_sweep_solve(runs, hover_lin, tmp_path,
                                                           monkeypatch):
    """The solve's inputs: the warm start's file is the solve the plan names (sweep, model,
    value) and was written with that run's provenance; anything else is refused, naming the
    file, before the solve. (Trim and linear files: rotorstudy.inputs, tested with the solves.)"""
    monkeypatch.setattr(inputs, "read_trim", lambda *args: None)
    monkeypatch.setattr(inputs, "read_linear", lambda *args: hover_lin)
    monkeypatch.chdir(tmp_path)
    source, target = runs["sweeps/walk/M1-10"], runs["sweeps/walk/M2-10"]
    assert target.start.source == source.output
    m1 = point(runs, "walk", "M1", "10", hover_lin)
    io.write_dataset(m1, source.output, config=source.provenance, maneuver="bobup", model="M1")
    warm = inputs.read_solve_inputs(target).warm
    assert warm.attrs["model"] == "M1" and warm.attrs["sweep_value"] == 10.0
    # another point's solve in its place: refused by its identity
    other = runs["sweeps/walk/M1-15"]
    wrong = point(runs, "walk", "M1", "15", hover_lin, warm=m1)
    io.write_dataset(wrong, source.output, config=source.provenance, maneuver="bobup",
                     model="M1")
    with pytest.raises(InputFileError, match=r"M1-10\.nc: is the solution with sweep_value "
                                             r"15\.0, expected 10\.0"):
        inputs.read_solve_inputs(target)
    # the right solve, written from other inputs (another run's provenance): stale
    io.write_dataset(m1, source.output, config=other.provenance, maneuver="bobup", model="M1")
    with pytest.raises(InputFileError, match=r"M1-10\.nc: written with config hash"):
        inputs.read_solve_inputs(target)


def test_a_sweep_runs_over_a_library_manoeuvre_as_over_the_papers(hover_lin):
    """The library's hover turn (type outputs, its amplitude a scale) swept like the paper's:
    at scale 1 the point is the study's own solve; at 0.5 the linear model's control
    perturbations are half of those at 1 (a linear-quadratic problem from trim is linear in its
    targets; the cost's exact yaw rate, a function of the attitudes, makes it nearly so)."""
    cfg = copy.deepcopy(CI)
    cfg.pop("select")
    cfg["sweeps"] = {"turn_scale": {
        "maneuver": "hover_turn", "parameter": "amplitude", "values": [0.5, 1.0],
        "models": ["M1"], "reference": "M1", "ns": 200, "ni": 4,
        "tolerance": {"control_rms_deg": 0.5}}}
    runs = plan(validate_config(cfg, base_dir=ROOT))
    half, full = (solve.run(runs[f"sweeps/turn_scale/M1-{v}"], SolveInputs(hover_lin))
                  for v in ("0.5", "1"))
    own = solve_planned(CI, "hover_turn", "M1", 200, 4, hover_lin)
    assert half.attrs["converged"] == full.attrs["converged"] == own.attrs["converged"] == 1
    assert full.attrs["cost"] == pytest.approx(own.attrs["cost"], rel=1e-8)
    du_half = half["u"].values - half["u_trim"].values
    du_full = full["u"].values - full["u_trim"].values
    scale = np.abs(du_full).max()
    np.testing.assert_allclose(du_half, 0.5 * du_full, rtol=0, atol=0.005 * scale)   # 0.0007 here
    assert not np.allclose(du_half, du_full, rtol=0, atol=0.1 * scale)
