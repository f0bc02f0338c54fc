"""The run planner (rotorstudy.config.plan): the Start value, the planned starts and inputs of
the solves, and that the planner is the only place that spells a solution file's path."""
import ast
import copy
import re
from pathlib import Path

import pytest
import yaml

from rotorstudy.config import (
    SOLUTION_PATH, START_STUDY_PATH, START_TAG_PATTERN, Start, planned_start, solution_paths,
    solve_inputs, start_study_runs, validate_config, warm_sources,
)
from rotorstudy.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
CI = yaml.safe_load((ROOT / "config" / "ci.yaml").read_text())


# ------------------------------------------------------------------------------------ Start
def test_start_impulsive():
    s = Start.parse("impulsive", "bobup")
    assert not s.is_warm
    assert (s.spec, s.tag, s.label, str(s)) == ("impulsive",) * 4
    assert s.source_path is None and s.source_key is None
    assert Start.from_tag("impulsive", "bobup") == s


def test_start_warm():
    s = Start.parse("warm:M1-NS1500-NI6", "bobup")
    assert s.is_warm and (s.model, s.ns, s.ni) == ("M1", 1500, 6)
    assert s.spec == str(s) == "warm:M1-NS1500-NI6"
    assert s.tag == "M1-NS1500-NI6"
    assert s.label == "warm:M1-NS1500-NI6.nc"          # the solution file's `start` attribute
    assert s.source_key == ("bobup", "M1", 1500, 6)
    assert s.source_path == "results/solutions/bobup/M1-NS1500-NI6.nc"
    assert s.source_path == SOLUTION_PATH.format(maneuver="bobup", model="M1", ns=1500, ni=6)
    assert Start.from_tag("M1-NS1500-NI6", "bobup") == s
    assert re.fullmatch(START_TAG_PATTERN, s.tag)


@pytest.mark.parametrize("text", ["warm", "warm:M5-NS10-NI4", "warm:M1-NS10", "M1-NS10-NI4",
                                  "Impulsive", "warm:M1-NS10-NI4.nc",
                                  "warm:results/solutions/bobup/M1-NS10-NI4.nc", None])
def test_start_refuses_other_forms(text):
    with pytest.raises(ConfigError, match=r"start: got .*allowed: impulsive or warm:MODEL"):
        Start.parse(text, "bobup")


def test_planned_start_of_grid_and_start_study_runs():
    assert planned_start(CI, "bobup", "M3", "200", "4") == Start("bobup", "M1", 200, 4)
    assert planned_start(CI, "turn", "M1", 200, 4) == Start("turn")
    # a start study's solve: from the tag of its file
    assert planned_start(CI, "bobup", "M3", "200", "4", tag="M2-NS200-NI4") == \
        Start("bobup", "M2", 200, 4)


def test_solve_inputs():
    assert solve_inputs(CI, "slalom", "M3", "200", "4") == {
        "trim": "results/trim/v60.nc", "linear": "results/linear/v60.nc",
        "warm": "results/solutions/slalom/M4-NS200-NI4.nc"}
    assert solve_inputs(CI, "bobup", "M4", "100", "4", tag="impulsive") == {
        "trim": "results/trim/hover.nc", "linear": "results/linear/hover.nc"}
    assert list(solve_inputs(CI, "bobup", "M4", "100", "4", tag="M2-NS200-NI4")) == [
        "trim", "linear", "warm"]


def test_start_study_files_come_from_the_templates():
    for run in start_study_runs(CI, "start_ns_study"):
        template = START_STUDY_PATH if run["own"] else SOLUTION_PATH
        assert run["path"] == template.format(
            maneuver=run["maneuver"], model=run["model"], ns=run["ns"], ni=run["ni"],
            start=Start.parse(run["start"], run["maneuver"]).tag)
    assert solution_paths(CI, "start_study") == [r["path"] for r in start_study_runs(CI)]


# ------------------------------------------------------- the planner is the only path source
_TEMPLATE = re.compile(r"results/solutions|NS\{ns\}|NI\{ni\}")


def _python_strings(path):
    """String constants of a Python file, without docstrings."""
    tree = ast.parse(path.read_text())
    docstrings = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docstrings.add(id(body[0].value))
    return [n.value for n in ast.walk(tree) if isinstance(n, ast.Constant)
            and isinstance(n.value, str) and id(n) not in docstrings]


def _snakemake_code(path):
    """The lines of a Snakefile or .smk file without comments."""
    return [line.split("#")[0] for line in path.read_text().splitlines()]


def test_solution_path_templates_live_in_the_planner_only():
    """No code outside rotorstudy/config/plan.py spells a solution file's path (strings in code,
    docstrings and comments aside); the rules take the templates from the planner."""
    plan = ROOT / "rotorstudy" / "config" / "plan.py"
    offenders = []
    for path in sorted((ROOT / "rotorstudy").rglob("*.py")) + sorted(
            (ROOT / "workflow" / "scripts").glob("*.py")):
        if path != plan:
            offenders += [(path.name, s) for s in _python_strings(path) if _TEMPLATE.search(s)]
    for path in [ROOT / "Snakefile"] + sorted((ROOT / "workflow" / "rules").glob("*.smk")):
        offenders += [(path.name, line.strip()) for line in _snakemake_code(path)
                      if _TEMPLATE.search(line)]
    assert offenders == []
    assert any(_TEMPLATE.search(s) for s in _python_strings(plan))
    solve_rules = (ROOT / "workflow" / "rules" / "solve.smk").read_text()
    assert "from rotorstudy.config import" in solve_rules
    for name in ("SOLUTION_PATH", "START_STUDY_PATH", "solve_inputs", "planned_start"):
        assert name in solve_rules
    assert "SOLUTION_PATH" in (ROOT / "Snakefile").read_text()


def test_planned_warm_sources_are_planned_solution_files():
    """Every warm start's source is a solution file the planner plans (rule all or a study)."""
    cfg = validate_config(copy.deepcopy(CI), base_dir=ROOT)
    planned = set(solution_paths(cfg, "grids"))
    for study in ("ns_study", "ni_study", "ns_solution_study"):
        planned |= set(solution_paths(cfg, study))
    for run in start_study_runs(cfg, "start_study") + start_study_runs(cfg, "start_ns_study"):
        start = Start.parse(run["start"], run["maneuver"])
        assert not start.is_warm or start.source_path in planned


def test_warm_sources_of_the_committed_configurations():
    """The files the planned solves start from, spelled out from config/config.yaml's runs:
    M3 bob-up and turn from M1, M4 from M2 (all three manoeuvres), the M3 slalom grid and NS
    study from M4, the start studies from M1 and M2 (rule solve runs these first)."""
    full = validate_config(yaml.safe_load((ROOT / "config" / "config.yaml").read_text()),
                           base_dir=ROOT)
    assert warm_sources(full) == {
        f"results/solutions/{path}.nc" for path in (
            "bobup/M1-NS1500-NI6", "turn/M1-NS1500-NI6", "bobup/M2-NS1500-NI6",
            "slalom/M2-NS1500-NI6", "turn/M2-NS1500-NI6", "slalom/M4-NS1500-NI6")}
    ci = validate_config(copy.deepcopy(CI), base_dir=ROOT)
    assert "results/solutions/slalom/M4-NS200-NI4.nc" in warm_sources(ci)
    impulsive = copy.deepcopy(ci)
    impulsive["solve"] = {k: v for k, v in ci["solve"].items()
                          if k not in ("start_study", "start_ns_study", "ns_solution_study")}
    impulsive["solve"]["grids"] = [dict(g, start="impulsive") for g in ci["solve"]["grids"]]
    assert warm_sources(validate_config(impulsive, base_dir=ROOT)) == set()
