"""A sweep point is the study's own solve with one parameter changed: at the study's own value it
reproduces the study's solution; warm starts from a neighbour (stretched in time for a duration
sweep) or a source that did not converge."""
import copy
from pathlib import Path

import numpy as np
import pytest
import yaml

from rotorstudy import io, solve, sweep
from rotorstudy.config import sweep_point_input_slices, sweep_point_slice, validate_config
from rotorstudy.errors import InputFileError
from rotorstudy.testing import synthetic_linear_dataset

ROOT = Path(__file__).resolve().parents[1]
CI = yaml.safe_load((ROOT / "config" / "ci.yaml").read_text())
NS, NI = 100, 6


@pytest.fixture(scope="module")
def hover_lin():
    return synthetic_linear_dataset(speed=0.0, flight="hover")


@pytest.fixture(scope="module")
def cfg():
    out = copy.deepcopy(CI)
    common = {"maneuver": "bobup", "models": ["M1", "M2"], "reference": "M2", "ns": NS,
              "ni": NI, "tolerance": {"control_rms_deg": 0.5}}
    out["sweeps"] = {
        "hop": dict(common, parameter="amplitude", values=[10, 15, 20],
                    starts={"M2": "neighbour:M1"}),
        "quick": dict(common, parameter="duration", values=[10, 8], starts={"M1": "neighbour"}),
    }
    return validate_config(out, base_dir=ROOT)


@pytest.fixture(scope="module")
def own(hover_lin):
    """The study's own bob-up (15 m, 10 s) with M1 and M2 on the small grid."""
    return {m: solve.run(CI, "bobup", m, NS, NI, hover_lin) for m in ("M1", "M2")}


@pytest.mark.parametrize("name, tag", [("hop", "15"), ("quick", "10")])
@pytest.mark.parametrize("model", ["M1", "M2"])
def test_the_study_value_reproduces_the_study_solution(cfg, own, hover_lin, name, tag, model):
    ds = sweep.run_point(sweep_point_slice(cfg, name, tag), model, hover_lin)
    ref = own[model]
    assert ds.attrs["converged"] == 1 and ref.attrs["converged"] == 1
    assert ds.attrs["cost"] == pytest.approx(ref.attrs["cost"], rel=1e-8)
    np.testing.assert_allclose(ds["u"].values, ref["u"].values, rtol=0, atol=1e-10)
    assert (ds.attrs["sweep"], ds.attrs["sweep_value"], ds.attrs["sweep_value_unit"]) == (
        name, float(tag), "m" if name == "hop" else "s")
    assert ds.attrs["start"] == "impulsive"


def test_warm_start_from_the_cheaper_model_and_the_neighbour(cfg, hover_lin):
    m1 = sweep.run_point(sweep_point_slice(cfg, "hop", "20"), "M1", hover_lin)
    cold = sweep.run_point(sweep_point_slice(cfg, "hop", "20"), "M2", hover_lin)
    warm = sweep.run_point(sweep_point_slice(cfg, "hop", "20"), "M2", hover_lin, warm=m1,
                           source="M1-20")
    assert warm.attrs["start"] == "warm:M1-20.nc" and warm.attrs["converged"] == 1
    assert warm.attrs["cost"] == pytest.approx(cold.attrs["cost"], rel=1e-8)
    m1_15 = sweep.run_point(sweep_point_slice(cfg, "hop", "15"), "M1", hover_lin)
    nb = sweep.run_point(sweep_point_slice(cfg, "hop", "20"), "M1", hover_lin, warm=m1_15,
                         source="M1-15")
    assert nb.attrs["cost"] == pytest.approx(m1.attrs["cost"], rel=1e-8)


def test_a_duration_neighbour_is_stretched_onto_the_new_horizon(cfg, hover_lin):
    long = sweep.run_point(sweep_point_slice(cfg, "quick", "10"), "M1", hover_lin)
    cold = sweep.run_point(sweep_point_slice(cfg, "quick", "8"), "M1", hover_lin)
    warm = sweep.run_point(sweep_point_slice(cfg, "quick", "8"), "M1", hover_lin, warm=long,
                           source="M1-10")
    assert float(warm["time"][-1]) == pytest.approx(8.0)
    assert warm.attrs["converged"] == 1 and warm.attrs["start"] == "warm:M1-10.nc"
    assert warm.attrs["cost"] == pytest.approx(cold.attrs["cost"], rel=1e-8)
    problem = solve.build_problem(sweep_point_slice(cfg, "quick", "8"), "bobup", "M1", hover_lin)
    stretched = sweep.stretched_warm_start(long, problem, 8.0)
    np.testing.assert_allclose(stretched["time"].values, long["time"].values * 0.8)
    np.testing.assert_array_equal(stretched["u"].values, long["u"].values)
    assert sweep.stretched_warm_start(long, problem, 10.0) is long


def test_a_source_that_did_not_converge_is_not_used(cfg, hover_lin):
    bad = sweep.run_point(sweep_point_slice(cfg, "hop", "10"), "M1", hover_lin)
    bad.attrs.update(converged=0, reason="diverged")
    ds = sweep.run_point(sweep_point_slice(cfg, "hop", "10"), "M2", hover_lin, warm=bad,
                         source="M1-10")
    assert ds.attrs["start"] == "impulsive" and ds.attrs["start_planned"] == "warm:M1-10.nc"
    assert "did not converge (diverged)" in ds.attrs["start_note"]
    assert ds.attrs["converged"] == 1


def test_a_warm_start_file_must_be_the_planned_sweep_solve(cfg, hover_lin, tmp_path,
                                                           monkeypatch):
    """The sweep rule's inputs: the warm start's file is the solve the planner names (sweep,
    model, value) and was written with that point's slice; anything else is refused, naming the
    file, before the solve. (Trim and linear files: rotorstudy.inputs, tested with the solves.)"""
    monkeypatch.setattr(sweep.inputs, "read_trim", lambda *args: None)
    monkeypatch.setattr(sweep.inputs, "read_linear", lambda *args: hover_lin)
    point = sweep_point_slice(cfg, "hop", "10")
    m1 = sweep.run_point(point, "M1", hover_lin)
    path = tmp_path / "M1-10.nc"
    io.write_dataset(m1, path, config=point, maneuver="bobup", model="M1")
    paths = {"trim": "t.nc", "linear": "l.nc", "warm": str(path)}
    # hop's M2 starts from the neighbour, the first value from M1 at the same point
    slices = sweep_point_input_slices(cfg, "hop", "M2", "10")
    assert slices["source"] == {"sweep": "hop", "model": "M1", "value": 10.0}
    _, _, warm = sweep.read_point_inputs(paths, slices, point, "M2")
    assert warm.attrs["model"] == "M1" and warm.attrs["sweep_value"] == 10.0
    wrong = dict(slices, source=dict(slices["source"], value=15.0))
    with pytest.raises(InputFileError, match=r"M1-10\.nc: a warm start for M2 .* expected the "
                                             r"solve .*'value': 15\.0"):
        sweep.read_point_inputs(paths, wrong, point, "M2")
    stale = dict(slices, warm=sweep_point_slice(cfg, "hop", "15"))  # another point's settings
    with pytest.raises(InputFileError, match=r"M1-10\.nc"):
        sweep.read_point_inputs(paths, stale, point, "M2")
