"""Bounds that follow from the physics and the machine (issue 33, items 3-5): the horizon and
the RK4 step at validation, the RK4 step against the model's own roots at the start of a solve,
the number of solves and jobs a configuration plans, and names no longer than a file name
allows."""
import copy
import errno
import math
import os
import re
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from rotorstudy.config import load_schema, plan, validate_config
from rotorstudy.config import rules, sweep_rules
from rotorstudy.errors import ConfigError

from conftest import raw_config

ROOT = Path(__file__).resolve().parents[1]


def _absolute(cfg):
    cfg["aircraft"] = str(ROOT / cfg["aircraft"])
    if "validation" in cfg:
        for key in ("reference", "trim_reference"):
            cfg["validation"][key] = str(ROOT / cfg["validation"][key])
    return cfg


def _whole(*overlays):
    """The study with ``overlays`` merged, its selection made (the reduced grid's one sweep and
    two variants), paths absolute: one configuration to change by hand."""
    cfg = _absolute(raw_config(*overlays))
    for key, names in cfg.pop("select", {}).items():
        section = cfg["sweeps"] if key == "sweeps" else cfg["validation"]["variants"]
        for name in list(section):
            if name not in names:
                del section[name]
    return cfg


@pytest.fixture(scope="module")
def ci():
    return _whole("ci.yaml")


@pytest.fixture(scope="module")
def study():
    return _whole()


def problems(cfg):
    try:
        validate_config(cfg)
    except ConfigError as exc:
        return [line.strip() for line in str(exc).splitlines()[1:]] or [str(exc)]
    return []


def with_table(cfg, t_final, ns=20, ni=2):
    """``cfg`` with a tabulated height change over ``t_final`` and an M1 solve of it."""
    out = copy.deepcopy(cfg)
    out["maneuvers"]["tiny"] = {"type": "table", "start": "hover", "tracked": "h",
                                "t_final": t_final, "table": [[0.0, 0.0], [t_final, 1.0]]}
    out["solve"]["grids"].append({"maneuver": "tiny", "model": "M1", "ns": ns, "ni": ni})
    return out


# ------------------------------------------------------------------ item 3: at validation
@pytest.mark.parametrize("t_final", [5e-324, 1e-6, 0.5])
def test_a_horizon_shorter_than_the_floor_is_refused(ci, t_final):
    """5e-324 validated and then hung before any Newton iteration; 1e-6 was accepted."""
    lines = problems(with_table(ci, t_final))
    assert lines == [f"maneuvers.tiny.t_final: got {t_final!r}; allowed: a horizon >= 1 s and "
                     "<= 600 s (the models hold for motions slower than a rotor revolution; a "
                     "longer one would need more RK4 steps than a solve may take to resolve the "
                     "rotor (config/README.md, 'Bounds'))"]


def test_a_duration_sweep_below_the_floor_is_refused(ci):
    cfg = copy.deepcopy(ci)
    cfg["sweeps"]["faster"] = {"maneuver": "bobup", "parameter": "duration",
                               "values": [10.0, 2.0, 0.25], "models": ["M1", "M4"], "ns": 100,
                               "ni": 4, "tolerance": {"control_rms_deg": 0.5}}
    lines = problems(cfg)
    assert len(lines) == 1 and lines[0].startswith("sweeps.faster.values[2]: got 0.25; allowed: "
                                                   "a horizon >= 1 s and <= 600 s")


def test_a_step_below_the_floor_is_refused(ci):
    lines = problems(with_table(ci, 1.0, ns=20000, ni=10))
    where = len(ci["solve"]["grids"])                     # the entry with_table appends
    assert len(lines) == 1
    assert lines[0].startswith(f"solve.grids[{where}]: NS20000-NI10 on the 1 s horizon of 'tiny' "
                               "takes RK4 steps of 5e-06 s; allowed: steps >= 1.93e-05 s, NS x NI "
                               "<= 51865 here")
    assert problems(with_table(ci, 1.0, ns=5000, ni=10)) == []        # 2e-5 s: above the floor


def test_the_bounds_are_what_their_reasons_say():
    from rotorstudy.config import bounds

    # the step floor: RK4's local error on a 100 rad/s mode, (h lambda)^5 / 5!, is round-off
    assert (bounds.STEP_MIN * bounds.ROTOR_MODE_RATE) ** 5 / 120 == pytest.approx(
        sys.float_info.epsilon, rel=1e-9)
    # the longest horizon: the finest grid at 3 ms steps; the schema says the same
    assert bounds.HORIZON_MAX == 600.0
    t_final = load_schema("config")["properties"]["maneuvers"]["additionalProperties"][
        "properties"]["t_final"]
    assert t_final["maximum"] == bounds.HORIZON_MAX
    # one Bo-105 rotor revolution (Omega = 44.4 rad/s, /work/shared/reference/bo105.md) fits
    # seven times in the shortest horizon
    assert bounds.HORIZON_MIN / (2 * math.pi / 44.4) > 7


# ------------------------------------------------------------- item 3: at the start of a solve
def test_rk4_real_axis_and_imaginary_axis_limits():
    """Where RK4's stability region meets the axes: -2.7853 on the real axis (the root of
    1 - s + s^2/2 - s^3/6 + s^4/24 = 1) and 2 sqrt(2) on the imaginary one."""
    from rotorstudy.step_limits import largest_stable_step, rk4_amplification

    s = largest_stable_step(-1.0)
    assert s == pytest.approx(2.785293563405, abs=1e-9)
    assert rk4_amplification(-s) == pytest.approx(1.0, abs=1e-12)
    assert largest_stable_step(-1e-12 + 1j) == pytest.approx(2 * math.sqrt(2), rel=1e-6)
    assert largest_stable_step(0.5 + 3j) == math.inf          # unstable roots are not checked


@pytest.mark.parametrize("root", [-13.5 + 91.7j, -0.26 + 0.66j, -13.8, -50 + 1j, -1 + 1000j])
def test_the_largest_stable_step_is_where_the_ray_leaves_the_region(root):
    from rotorstudy.step_limits import largest_stable_step, rk4_amplification

    h = largest_stable_step(root)
    steps = np.linspace(0.0, 1.5 * h, 30001)[1:]
    amp = rk4_amplification(steps * root)
    first_out = steps[np.argmax(amp > 1.0 + 1e-12)]
    assert first_out == pytest.approx(h, rel=1e-4)
    assert np.all(amp[steps < 0.999 * h] <= 1.0)


def test_a_solve_outside_the_stability_region_is_refused_with_the_smallest_stable_grid(
        real_linear):
    """The hover bob-up with M2 (its flap mode near -13.5 + 91.7i rad/s) and with M4, which is
    checked with M2's roots; M3 with M1's."""
    from rotorstudy.step_limits import check_rk4_step, smallest_stable_steps, stable_roots

    lin = real_linear["hover"]
    roots = stable_roots(lin, "M2")
    n_min = smallest_stable_steps(roots, 10.0)
    assert 300 < n_min < 330                        # h_max near 0.032 s on a 10 s horizon
    check_rk4_step(lin, "M4", 10.0, n_min, 1)       # just inside: accepted
    with pytest.raises(ConfigError) as err:
        check_rk4_step(lin, "M4", 10.0, n_min - 1, 1, source="results/linear/hover.nc",
                       run="manoeuvre 'bobup', M4-NS%d-NI1" % (n_min - 1))
    text = str(err.value)
    assert "\n" not in text
    assert text.startswith(f"manoeuvre 'bobup', M4-NS{n_min - 1}-NI1: RK4 step t_final/(NS NI) "
                           f"= 10/{n_min - 1} = ")
    assert re.search(r"for the root -13\.\d+\+91\.\d+i rad/s of M2 \(the linear model M4 is "
                     r"built on\) in results/linear/hover\.nc: \|R\(h lambda\)\| = 1\.0\d* > 1",
                     text)
    assert text.endswith(f"allowed: NS x NI >= {n_min} (steps <= {10.0 / n_min:.4g} s), "
                         f"e.g. NS{n_min} at NI1")
    # M3 and M1: M1's roots (the roll subsidence near -13.8 rad/s sets h_max = 0.2 s)
    m1 = smallest_stable_steps(stable_roots(lin, "M1"), 10.0)
    assert m1 == smallest_stable_steps(stable_roots(lin, "M3"), 10.0) < 60
    with pytest.raises(ConfigError, match=r"of M1 \(the linear model M3 is built on\)"):
        check_rk4_step(lin, "M3", 10.0, m1 - 1, 1)


@pytest.mark.parametrize("name", ["config", "ci"])
def test_every_planned_solve_of_the_shipped_configurations_is_stable(name, real_linear):
    """No solve the study plans is refused (the linear models of conftest's real_linear: the
    reduced azimuth grid; the closest solve, config.yaml's M4 bob-up at NS60-NI6, keeps a
    margin of 1.15 in the step)."""
    from rotorstudy.step_limits import check_solve_step, stable_roots, step_margin

    cfg = validate_config(_whole(*(("ci.yaml",) if name == "ci" else ())))
    margins = []
    for run in plan(cfg):
        lin = real_linear[run.flight]
        check_solve_step(run, lin)
        margins.append(step_margin(stable_roots(lin, run.model), run.maneuver.t_final, run.ns,
                                   run.ni)[0])
    assert len(margins) == (38 if name == "ci" else 118)
    assert min(margins) > 1.1


# ---------------------------------------------------------------------- item 4: job bombs
def test_150_sweeps_of_50_values_and_4_models_are_refused_at_once(study, monkeypatch):
    cfg = copy.deepcopy(study)
    cfg["sweeps"] = {f"s{i}": {"maneuver": "bobup", "parameter": "amplitude",
                               "values": [float(v + 1) for v in range(50)],
                               "models": ["M1", "M2", "M3", "M4"], "ns": 100, "ni": 4,
                               "tolerance": {"control_rms_deg": 0.5}} for i in range(150)}

    def not_reached(ctx):
        raise AssertionError("a rule after plan_size ran on a plan refused alone")

    monkeypatch.setattr(rules, "RULES", tuple(
        rules.Rule(r.target, not_reached) if r.check is sweep_rules.sweep_points else r
        for r in rules.RULES))
    t0 = time.process_time()
    lines = problems(cfg)
    elapsed = time.process_time() - t0
    assert lines == ["sweeps: the configuration plans 30054 solves (42 of solve.grids and the "
                     "run studies, 12 of the start studies, 30000 of 150 sweeps); allowed: at "
                     "most 2000 (config/README.md, 'Bounds': each solve is a job of seconds to "
                     "minutes)"]
    assert elapsed < 1.0


def test_50_grid_entries_of_100_manoeuvres_are_refused(study):
    cfg = copy.deepcopy(study)
    for i in range(100 - len(cfg["maneuvers"])):          # the most a configuration may have
        cfg["maneuvers"][f"m{i}"] = dict(cfg["maneuvers"]["bobup"])
    names = list(cfg["maneuvers"])
    cfg["solve"]["grids"] = [{"maneuver": names, "model": ["M1", "M2"], "ns": 100 + j, "ni": 4}
                             for j in range(50)]
    lines = problems(cfg)
    assert len(lines) == 1 and lines[0].startswith("solve: the configuration plans 10090 solves "
                                                   "(10013 of solve.grids")


def test_many_small_jobs_are_refused(ci):
    """Sweeps of one point and one model up to 2000 solves in all (beside config/ci.yaml's
    others), within their bound, but each sweep is two jobs (its solve, its collection)."""
    from rotorstudy.config import bounds

    cfg = copy.deepcopy(ci)
    base = {k: v for k, v in cfg["sweeps"]["bobup_height"].items() if k != "starts"}
    others = bounds.count_plan(dict(cfg, sweeps={}))["solves"]
    cfg["sweeps"] = {f"s{i}": dict(base, values=[5.0], models=["M1"], reference="M1")
                     for i in range(bounds.MAX_SOLVES - others)}
    n = bounds.count_plan(cfg)
    assert n["solves"] == bounds.MAX_SOLVES and n["jobs"] > bounds.MAX_JOBS
    lines = problems(cfg)
    assert len(lines) == 1 and lines[0].startswith(f"(top level): the configuration plans "
                                                   f"{n['jobs']} jobs")


def test_the_count_is_what_snakemake_plans(ci, tmp_path):
    """The planner's count of every rule that scales with the configuration equals the jobs of
    `snakemake --summary` (config/ci.yaml)."""
    from rotorstudy.config import bounds

    from conftest import snakemake_plan

    summary = snakemake_plan(ci, tmp_path)
    per_rule = {}
    for path, rule in summary.items():
        per_rule.setdefault(rule, set()).add(path)
    n = bounds.count_plan(ci)
    runs = plan(validate_config(ci))
    assert n["runs"] == len([r for r in runs if r.sweep is None and "/starts/" not in r.key])
    assert n["start_runs"] == len([r for r in runs if "/starts/" in r.key])
    assert n["sweep_solves"] == len([r for r in runs if r.sweep is not None])
    assert n["solves"] == len(per_rule["solve"]) == len(runs)
    assert n["trims"] == len(per_rule["trim"])
    assert n["linearizations"] == len(per_rule["linearize"])
    assert n["validation_points"] == len(per_rule["validation_point"])
    # every manoeuvre's figure, and a performance job (figure and two tables) for one with bounds
    assert n["maneuver_reports"] == len(per_rule["maneuver_figure"]) + len(
        per_rule["maneuver_performance"]) // 3 == 6 + 6


# ------------------------------------------------------------ item 5: names and file names
def test_a_sweep_name_longer_than_a_file_name_allows_is_refused(ci):
    """A 300-character sweep name was accepted (a file name has at most 255 bytes)."""
    for length in (300, 65):
        cfg = copy.deepcopy(ci)
        cfg["sweeps"] = {"s" * length: cfg["sweeps"]["bobup_height"]}
        lines = problems(cfg)
        assert len(lines) == 1 and "of at most 64 characters" in lines[0], lines
    cfg = copy.deepcopy(ci)
    cfg["sweeps"] = {"s" * 64: cfg["sweeps"]["bobup_height"]}
    assert problems(cfg) == []


def test_the_name_limits_are_what_the_file_system_allows(tmp_path):
    """At its limit, a name's longest file (temporary name included) can be created; one
    character more cannot."""
    from rotorstudy.filenames import NAME_MAX, WRITER_OVERHEAD, name_components, name_limits

    if os.pathconf(tmp_path, "PC_NAME_MAX") != NAME_MAX:
        pytest.skip("the temporary directory's file system has another NAME_MAX")
    limits = name_limits()
    assert limits == {"flight": 214, "maneuver": 201, "sweep": 214}
    for kind, limit in limits.items():
        part, writer = max(name_components(kind),
                           key=lambda c: len(c[0]) + WRITER_OVERHEAD[c[1]])
        for n, ok in ((limit, True), (limit + 1, False)):
            name = part.replace("{" + kind + "}", "a" * n) + "x" * WRITER_OVERHEAD[writer]
            try:
                (tmp_path / name).touch()
                assert ok, (kind, n)
            except OSError as exc:
                assert not ok and exc.errno == errno.ENAMETOOLONG, (kind, n, exc)


def _name_nodes(node, path=()):
    """Every schema node constraining a name (the names' pattern), with where it is."""
    if isinstance(node, dict):
        if node.get("pattern") == "^[A-Za-z0-9_]+$":
            yield path, node
        for key, value in node.items():
            yield from _name_nodes(value, path + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _name_nodes(value, path + (i,))


@pytest.mark.parametrize("schema", ["config", "sweeps"])
def test_every_name_in_the_schemas_is_bounded_below_its_file_name_limit(schema):
    from rotorstudy.filenames import name_limits

    limit = min(name_limits().values())
    nodes = list(_name_nodes(load_schema(schema)))
    assert nodes
    for path, node in nodes:
        assert node.get("maxLength", math.inf) <= limit, path


def test_every_rule_template_with_a_name_leaves_room_for_it():
    """Every string of workflow/rules/*.smk and the Snakefile with a {flight}, {maneuver},
    {sweep} or {fig} in a file name fits within NAME_MAX with its name at the limit (so a new
    template cannot make the limits wrong unseen)."""
    from rotorstudy.filenames import (
        LONGEST, NAME_MAX, WRITER_OVERHEAD, _FIGURE, name_limits,
    )

    limits = name_limits()
    texts = [p.read_text() for p in sorted((ROOT / "workflow" / "rules").glob("*.smk"))]
    texts.append((ROOT / "Snakefile").read_text())
    literals = {m for text in texts for m in re.findall(r'"([^"\n]*\{[a-z]+\}[^"\n]*)"', text)}
    checked = 0
    for literal in literals:
        literal = literal.replace("{fig}", _FIGURE)
        for kind, limit in limits.items():
            for part in literal.split("/"):
                if "{" + kind + "}" not in part:
                    continue
                writer = "io" if part.endswith(".nc") else "report"
                fill = dict(LONGEST, ext="csv", **{kind: "a" * limit})
                filled = re.sub(r"\{([a-z_]+)\}", lambda m: fill.get(m[1], "x" * 20), part)
                assert len(filled) + WRITER_OVERHEAD[writer] <= NAME_MAX, literal
                checked += 1
    assert checked >= 10
