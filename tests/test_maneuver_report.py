"""Every manoeuvre's own report (rotorstudy.report.maneuver_report) and the manoeuvre library in
the study (rotorstudy.config.library): the figures planned for users' types from the run plan,
the performance attributes of a solution file read back equal to assess_solution's, the table's
rows, the library files merged into the configuration."""
import copy
import math
import numpy as np
import pytest
import yaml

from rotorstudy import io
from rotorstudy.config import plan, validate_config
from rotorstudy.config.library import expand_library
from rotorstudy.errors import ConfigError
from rotorstudy.performance import assess_solution
from rotorstudy.report import maneuver_report as mr
from rotorstudy.solution import NOT_ASSESSED, performance_attrs
from rotorstudy.testing import synthetic_linear_dataset

from conftest import ROOT, raw_config, snakemake_plan, solve_planned

#: a user's polynomial manoeuvre without bounds: y_N by a cubic, hand-typed coefficients
POLY = {"type": "polynomial", "start": "hover", "t_final": 8.0, "tracked": "y_N",
        "breakpoints": [1.0, 6.0], "coefficients": [[0.0, 0.0, 1.44, -0.192]]}
#: a user's outputs manoeuvre with bounds: a 4 m climb and a 30 deg heading change
OUTPUTS = {"type": "outputs", "start": "hover", "t_final": 8.0,
           "outputs": {"h": {"ramp": {"t_start": 1.0, "t_end": 5.0, "change": 4.0}},
                       "psi": {"ramp": {"t_start": 1.0, "t_end": 5.0, "change": 30.0}}},
           "weights": {"q": {"x_E": 100.0}},
           "performance": {"time_limit": {"desired": 6.0, "adequate": 8.0},
                           "outputs": {"h": {"band": {"desired": 0.5, "adequate": 1.0},
                                             "final": {"desired": 0.2, "adequate": 0.4}},
                                       "psi": {"final": {"desired": 2.0, "adequate": 4.0}},
                                       "y_N": {"band": {"desired": 0.3, "adequate": 0.6}}}}}


def with_user_manoeuvres():
    """config/ci.yaml with the two user manoeuvres solved with M1 (and M2 for one)."""
    cfg = raw_config("ci.yaml")
    cfg["maneuvers"].update(user_poly=copy.deepcopy(POLY), user_outputs=copy.deepcopy(OUTPUTS))
    cfg["solve"]["grids"] = cfg["solve"]["grids"] + [
        {"maneuver": ["user_poly", "user_outputs"], "model": "M1", "ns": 100, "ni": 4},
        {"maneuver": "user_outputs", "model": "M2", "ns": 200, "ni": 4}]
    cfg["aircraft"] = str(ROOT / cfg["aircraft"])
    return cfg


# ------------------------------------------------------------------------------ the plan
def test_user_manoeuvres_get_their_figures_from_the_plan():
    reports = mr.plan_maneuver_reports(plan(validate_config(with_user_manoeuvres(),
                                                            base_dir=ROOT)))
    poly, outs = reports["user_poly"], reports["user_outputs"]
    assert poly.inputs == ("results/solutions/user_poly/M1-NS100-NI4.nc",)
    assert outs.inputs == ("results/solutions/user_outputs/M1-NS100-NI4.nc",
                           "results/solutions/user_outputs/M2-NS200-NI4.nc")
    assert (poly.overview_stem, poly.has_performance) == ("maneuvers/user_poly", False)
    assert (outs.performance_stem, outs.table_stem) == ("performance/user_outputs",
                                                        "performance_user_outputs")
    assert "type polynomial" in poly.overview_caption and "prescribed: y_N" in \
        poly.overview_caption
    # a manoeuvre without grids runs gets no report (the library's, outside CI's two)
    assert "pirouette" not in reports and {"hover_turn", "lateral_reposition"} <= set(reports)


def test_snakemake_plans_the_user_manoeuvres_figures_and_table(tmp_path):
    cfg = with_user_manoeuvres()
    summary = snakemake_plan(cfg, tmp_path)
    assert summary["results/figures/maneuvers/user_poly.png"] == "maneuver_figure"
    assert summary["results/figures/maneuvers/user_outputs.png"] == "maneuver_figure"
    for path in ("results/figures/performance/user_outputs.png",
                 "results/tables/performance_user_outputs.csv",
                 "results/tables/performance_user_outputs.md"):
        assert summary[path] == "maneuver_performance"
    assert "results/figures/performance/user_poly.png" not in summary
    # the paper's figures are still those of the catalogue, no more
    assert summary["results/figures/fig04_bobup_height.png"] == "figure"


# ------------------------------------------------------------------------------ solutions
@pytest.fixture(scope="module")
def solutions():
    """The outputs manoeuvre solved with M1, converged, and stopped after one iteration."""
    cfg = with_user_manoeuvres()
    lin = synthetic_linear_dataset(speed=0.0, flight="hover")
    good = solve_planned(cfg, "user_outputs", "M1", 100, 4, lin)
    bad = solve_planned(cfg, "user_outputs", "M1", 100, 4, lin, max_iterations=1)
    spec = plan(validate_config(cfg, base_dir=ROOT)).maneuvers["user_outputs"]
    return good, bad, spec


def test_performance_attributes_are_written_and_read_back_equal(solutions, tmp_path):
    good, bad, spec = solutions
    assert good.attrs["converged"] == 1 and bad.attrs["converged"] == 0
    ds = good.copy()
    attrs = performance_attrs(ds, spec.performance)
    ds.attrs.update(attrs)
    path = io.write_dataset(ds, tmp_path / "M1-NS100-NI4.nc", maneuver="user_outputs")
    back = io.read_dataset(path)
    expected = assess_solution(back, spec.performance).attrs()
    assert back.attrs["performance_assessed"] == 1
    for key, value in expected.items():
        got = back.attrs[key]
        if isinstance(value, str):
            assert got == value, key
        else:
            assert float(got) == value or (math.isnan(value) and math.isnan(float(got))), key
    # what the metric measured: the climb is tracked to its final band, y_N held near trim
    result = assess_solution(back, spec.performance)
    assert back.attrs["performance_verdict"] == result.verdict
    h_err = float(back["reduced"].sel(reduced_state="h")[-1]
                  - back["reduced_target"].sel(reduced_state="h")[-1])
    assert back.attrs["performance_h_final_error"] == pytest.approx(h_err, abs=1e-12)
    assert 0.0 <= back.attrs["performance_y_N_share_desired"] <= 1.0


def test_a_solution_that_did_not_converge_is_not_assessed(solutions):
    _, bad, spec = solutions
    attrs = performance_attrs(bad, spec.performance)
    assert attrs["performance_verdict"] == NOT_ASSESSED and attrs["performance_assessed"] == 0
    assert "did not converge" in attrs["performance_note"]
    assert not any(k.endswith("_share_desired") for k in attrs)
    assert performance_attrs(bad, None) == {}


def test_the_table_has_a_row_per_solution_with_the_files_values(solutions, tmp_path):
    good, bad, spec = solutions
    datasets = []
    for ds in (good.copy(), bad.copy()):
        ds.attrs.update(performance_attrs(ds, spec.performance))
        datasets.append(ds)
    report = mr.ManeuverReport("user_outputs", spec, ())
    csv, md = tmp_path / "p.csv", tmp_path / "p.md"
    df = mr.draw_performance(report, datasets, tmp_path / "p.png", csv, md)
    assert list(df["converged"]) == [1, 0]
    first, second = df.iloc[0], df.iloc[1]
    result = assess_solution(good, spec.performance)
    assert first["verdict"] == result.verdict
    by_output = {o.name: o for o in result.outputs}
    assert first["h_share_desired"] == by_output["h"].share.desired
    assert first["y_N_share_adequate"] == by_output["y_N"].share.adequate
    assert first["psi_final_error"] == pytest.approx(by_output["psi"].final_error)
    assert first["settle_time_desired"] == result.settle_time.desired
    assert second["verdict"] == NOT_ASSESSED and np.isnan(second["h_share_desired"])
    text = md.read_text()
    assert "| M1 | NS100-NI4 |" in text and "**not assessed**" in text and "**no**" in text
    assert "good enough (≤ 0.5° RMS)" in text and "not judged: no M4 on NS100-NI4" in text
    assert first["J"] == pytest.approx(float(good.attrs["cost"])) and np.isnan(second["J"])
    assert csv.read_text().splitlines()[0].startswith("maneuver,model,ns,ni,start,converged")
    assert (tmp_path / "p.png").stat().st_size > 10000


def _as_model(ds, model, shift_deg=0.0, control="delta_1s", cost=None):
    """A copy of ``ds`` relabelled ``model``, one control shifted by ``shift_deg`` throughout."""
    out = ds.copy(deep=True)
    out.attrs["model"] = model
    if cost is not None:
        out.attrs["cost"] = cost
    u = out["u"].values
    u[:, list(out["control"].values).index(control)] += np.radians(shift_deg)
    return out


def test_which_model_is_good_enough_is_judged_against_m4_on_the_same_grid(solutions):
    """A constant offset c of one control has an RMS difference of exactly c: 0.3 deg is
    within the map's 0.5 deg, 0.7 deg outside; the cost's relative difference is J/J_M4 - 1."""
    good, bad, _ = solutions
    j = float(good.attrs["cost"])
    m4 = _as_model(good, "M4")
    near = _as_model(good, "M1", 0.3, cost=1.1 * j)
    far = _as_model(good, "M2", -0.7, control="delta_tr")
    rows = mr.model_adequacy([near, far, m4, bad])
    assert [r["adequacy"] for r in rows] == ["within", "outside", "reference", "not converged"]
    assert rows[0]["control_rms_vs_reference"] == pytest.approx(0.3, rel=1e-9)
    assert rows[1]["control_rms_vs_reference"] == pytest.approx(0.7, rel=1e-9)
    assert rows[0]["cost_vs_reference"] == pytest.approx(0.1, rel=1e-9)
    assert rows[0]["reference"] == "M4-NS100-NI4"
    # no reference on its grid, or one that did not converge: not judged, never "within"
    assert mr.model_adequacy([near])[0]["adequacy"] == "not judged: no M4 on NS100-NI4"
    failed = _as_model(bad, "M4")
    assert mr.model_adequacy([near, failed])[0]["adequacy"] == "not judged: M4 not converged"


def test_the_figures_mark_a_solution_that_did_not_converge(solutions):
    good, bad, spec = solutions
    fig = mr.overview([good, bad], spec)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    # psi_dot, psi and h prescribed (psi brings psi_dot), four controls, phi theta psi, p q r
    assert len(visible) == 3 + 4 + 3 + 3
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert any("not converged: too many iterations" in label for label in labels)
    assert "target (prescribed path)" in labels
    perf = mr.performance_figure([good, bad], spec)
    labels = [t.get_text() for t in perf.legends[0].get_texts()]
    assert any(label.endswith(": not recorded") or label.endswith(NOT_ASSESSED)
               for label in labels)


# ------------------------------------------------------------------------------ the library
def _library(tmp_path, files):
    paths = []
    for name, data in files.items():
        path = tmp_path / name
        path.write_text(yaml.safe_dump(data))
        paths.append(str(path))
    return paths


def test_library_files_merge_under_the_configurations_own_manoeuvres(tmp_path):
    paths = _library(tmp_path, {"a.yaml": {"maneuvers": {"climb": dict(POLY)}}})
    cfg = {"maneuver_files": paths, "maneuvers": {"climb": {"t_final": 9.0},
                                                  "own": dict(POLY)}}
    out, problems = expand_library(cfg, tmp_path)
    assert problems == []
    assert list(out["maneuvers"]) == ["climb", "own"]
    assert out["maneuvers"]["climb"] == dict(POLY, t_final=9.0)      # key by key, own wins
    assert cfg["maneuvers"]["climb"] == {"t_final": 9.0}              # not modified


def test_a_resolved_study_holds_the_library_and_no_file_list():
    from conftest import study_config

    resolved = study_config()
    assert "maneuver_files" not in resolved
    assert resolved["maneuvers"]["hover_turn"]["type"] == "outputs"
    assert validate_config(resolved, base_dir=ROOT)["maneuvers"] == resolved["maneuvers"]


@pytest.mark.parametrize("files, expected", [
    ({"a.yaml": {"maneuvers": {"m": POLY}}, "b.yaml": {"maneuvers": {"m": POLY}}},
     "maneuver_files[1] (B): manoeuvre 'm' is defined in A too; allowed: each name in one "
     "library file"),
    ({"a.yaml": {"maneuvers": {"m": POLY}, "solve": {}}},
     "maneuver_files[0] (A): got the keys ['maneuvers', 'solve']; allowed: a file with the one "
     "key maneuvers"),
])
def test_a_bad_library_is_refused_naming_the_file(tmp_path, files, expected):
    paths = _library(tmp_path, files)
    expected = expected.replace("A", paths[0]).replace("(B)", f"({paths[-1]})")
    _, problems = expand_library({"maneuver_files": paths}, tmp_path)
    assert len(problems) == 1 and problems[0].startswith(expected), problems


def test_a_missing_library_file_is_refused_before_any_work():
    cfg = raw_config("ci.yaml")
    cfg["maneuver_files"] = ["config/maneuvers/nonexistent.yaml"]
    with pytest.raises(ConfigError, match=r"maneuver_files\[0\] \(config/maneuvers/"
                                          r"nonexistent.yaml\): manoeuvre library file not "
                                          r"found"):
        validate_config(cfg, base_dir=ROOT)


def test_a_duration_sweep_point_scales_the_performance_window_and_time_limits():
    """A turn flown in 7 s instead of 14: its window ends at 7 s and its time limits halve
    (otherwise the window would lie outside the point's horizon); the bands are kept."""
    from conftest import study_config

    turn = plan(study_config()).maneuvers["turn"]
    fast = turn.with_duration(7.0).performance
    assert fast.window == (0.0, 7.0)
    assert (fast.time_limit.desired, fast.time_limit.adequate) == (6.5, 7.0)
    assert fast.outputs == turn.performance.outputs
