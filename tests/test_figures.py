"""Figures 4–21 and the iteration-cost table from synthetic solution files (DESIGN §8 contract)."""
import logging

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from rotorstudy import figures, paper_data
from rotorstudy.states import CONTROL_NAMES, MODEL_STATES

T_FINAL = 10.0
T_ENTRY, T_FINISH = 1.0, 9.0


def _tbar(t):
    return np.clip((t - T_ENTRY) / (T_FINISH - T_ENTRY), 0.0, 1.0)


def _targets(maneuver, t):
    """Prescribed paths of the three manoeuvres (Eqs. 12–14, simplified), SI units."""
    s = _tbar(t)
    if maneuver == "bobup":
        return {"h": 15.0 / 16.0 * (8 + np.cos(3 * np.pi * s) - 9 * np.cos(np.pi * s))}
    if maneuver == "slalom":
        y = 30.0 / 46.8 * (32 + np.sin(2 * np.pi * s) - 20 * np.sin(4 * np.pi * s)
                           + 2 * np.sin(8 * np.pi * s))
        return {"y_N": y - y[0]}
    rate = np.deg2rad(10.0) * (3 * s**2 - 2 * s**3)          # turn: heading rate ramps to 10 deg/s
    psi = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    return {"psi_dot": rate, "psi": psi}


def make_solution(model="M1", maneuver="bobup", ns=50, ni=4, converged=True, reason="converged",
                  start="impulsive", seconds_per_iteration=0.1, call_ratio=800.0,
                  n_iterations=8, costate_prefix="lambda_", costate_layout="dim", offset=0.0):
    """A small dataset following the solution-file contract.

    The contract's ``costate(time, costate)`` cannot be built in xarray (a data variable may not
    share its name with a dimension): ``costate_layout="dim"`` writes ``costate(time,
    costate_name)``, ``"var"`` writes ``lambda(time, costate)``.
    """
    states = list(MODEL_STATES[model])
    t = np.linspace(0.0, T_FINAL, 201)
    target = _targets(maneuver, t)
    k = {"M1": 0.0, "M2": 0.3, "M3": 0.6, "M4": 0.9}[model] + offset
    x = np.zeros((t.size, len(states)))
    col = {s: i for i, s in enumerate(states)}
    x[:, col["u"]] = 30.0 if maneuver != "bobup" else 0.0
    x[:, col["phi"]] = np.deg2rad(3.0 + k) * np.sin(2 * np.pi * t / 5.0)
    x[:, col["theta"]] = np.deg2rad(2.0 - k) + np.deg2rad(1.0) * np.cos(2 * np.pi * t / 4.0)
    x[:, col["q"]] = np.deg2rad(1.0) * np.sin(t)
    x[:, col["r"]] = target.get("psi_dot", 0.0 * t) * (1 + 0.05 * k)
    x[:, col["psi"]] = target.get("psi", 0.0 * t) * (1 + 0.02 * k) + np.deg2rad(0.5 * k) * t / 10
    x[:, col["h"]] = target.get("h", 0.0 * t) * (1 - 0.02 * k)
    x[:, col["y_N"]] = target.get("y_N", 0.0 * t) * (1 - 0.03 * k)
    x[:, col["x_E"]] = x[:, col["u"]] * t
    if "beta_0" in col:
        x[:, col["beta_0"]] = np.deg2rad(4.0) + np.deg2rad(0.5) * np.sin(3 * t) * np.exp(-t)
        x[:, col["beta_1c"]] = np.deg2rad(1.0 + 0.2 * k) * np.sin(2 * np.pi * t / 5)
        x[:, col["beta_1s"]] = np.deg2rad(-0.5) * np.cos(2 * np.pi * t / 5)
        for b in ("beta_0", "beta_1c", "beta_1s"):
            x[:, col[b + "_dot"]] = np.gradient(x[:, col[b]], t)
        x[:, col["lambda_0"]] = 0.05
    costates = [costate_prefix + s for s in states] + ["x_CO"]
    lam = np.zeros((t.size, len(costates)))
    for i in range(len(states)):
        lam[:, i] = (i + 1 + k) * np.exp(-(t - T_FINAL / 2) ** 2 / (1 + i)) / 10
    lam[:, -1] = 1.0
    u = np.deg2rad(np.column_stack([
        5 + k + 2 * np.sin(t), 0.5 * np.cos(t) + k / 5, -1 + 0.3 * np.sin(2 * t), 4 - 0.2 * k * t,
    ]))
    tracked = list(target)
    lam_var, lam_dim = ("costate", "costate_name") if costate_layout == "dim" else ("lambda",
                                                                                  "costate")
    rng = np.random.default_rng(ns + ni)
    residual = 10.0 ** (2 - 1.5 * np.arange(n_iterations)) * (1 + 0.1 * rng.random(n_iterations))
    if not converged:
        residual = 10.0 ** (2 + 0.1 * np.arange(n_iterations))
    ds = xr.Dataset(
        {
            "x": (("time", "state"), x, {"units": "mixed", "long_name": "state"}),
            lam_var: (("time", lam_dim), lam, {"units": "mixed", "long_name": "costate"}),
            "u": (("time", "control"), u, {"units": "rad", "long_name": "controls"}),
            "target": (("time", "tracked"), np.column_stack([target[n] for n in tracked]),
                       {"units": "mixed", "long_name": "prescribed path"}),
            "residual": ("iteration", residual, {"units": "1", "long_name": "residual norm"}),
            "step": ("iteration", residual / 2, {"units": "1", "long_name": "step norm"}),
            "damping": ("iteration", np.ones(n_iterations), {"units": "1",
                                                             "long_name": "damping"}),
        },
        coords={
            "time": ("time", t, {"units": "s"}),
            "node": ("node", np.linspace(0, T_FINAL, ns + 1), {"units": "s"}),
            "iteration": ("iteration", np.arange(1, n_iterations + 1)),
            "state": ("state", states),
            lam_dim: (lam_dim, costates),
            "control": ("control", list(CONTROL_NAMES)),
            "tracked": ("tracked", tracked),
        },
        attrs={
            "converged": int(converged), "reason": reason, "iterations": n_iterations,
            "cost": 12.5, "seconds_per_iteration": seconds_per_iteration,
            "calls_per_iteration": call_ratio * ns * ni * 4, "call_ratio": call_ratio,
            "start": start, "model": model, "ns": ns, "ni": ni, "maneuver": maneuver,
        },
    )
    return ds


COST = {"M1": (0.08, 830.0), "M2": (0.36, 1796.0), "M3": (41.36, 23994.0), "M4": (31.2, 3152.0)}


def per_model(maneuver, bad="M3", flap_m3=False):
    """M1..M4 for one manoeuvre; ``bad`` did not converge; M3 with alternate costate labels."""
    out = []
    for m, (spi, ratio) in COST.items():
        ds = make_solution(m, maneuver, ns=1500 // 30, ni=6, converged=m != bad,
                           reason="converged" if m != bad else "diverged",
                           seconds_per_iteration=spi, call_ratio=ratio,
                           costate_prefix="" if m == "M3" else "lambda_",
                           costate_layout="var" if m == "M2" else "dim")
        if m == "M3" and flap_m3:
            t = ds["time"].values
            ds["beta_0"] = ("time", np.deg2rad(4.2) + 0 * t)
            ds["beta_1c"] = ("time", np.deg2rad(1.1) * np.sin(2 * np.pi * t / 5))
            ds["beta_1s"] = ("time", np.deg2rad(-0.4) * np.cos(2 * np.pi * t / 5))
        out.append(ds)
    return out


def ns_study():
    return [make_solution("M1", ns=ns, ni=6, n_iterations=n, converged=ns >= 40,
                          reason="converged" if ns >= 40 else "too many iterations")
            for ns, n in ((30, 12), (40, 9), (50, 7), (100, 5))]


def ni_study():
    return [make_solution("M1", ns=50, ni=ni, n_iterations=n)
            for ni, n in ((2, 10), (4, 8), (6, 6))]


def start_study():
    return [
        make_solution("M3", ns=50, ni=6, converged=False, reason="diverged", n_iterations=10),
        make_solution("M3", ns=50, ni=6, start="warm:results/solutions/bobup/M1-NS50-NI6.nc",
                      n_iterations=6),
        make_solution("M3", ns=50, ni=6, start="warm:results/solutions/bobup/M2-NS50-NI6.nc",
                      n_iterations=5),
    ]


def slalom_ns():
    return [make_solution("M3", "slalom", ns=ns, ni=6, converged=ns >= 60, offset=ns / 300,
                          reason="converged" if ns >= 60 else "integration blew up")
            for ns in (30, 60, 120)]


INPUTS = {
    "fig04_bobup_height": lambda: per_model("bobup"),
    "fig05_slalom_lateral": lambda: per_model("slalom"),
    "fig06_turn_heading": lambda: per_model("turn"),
    "fig07_ns_study": ns_study,
    "fig08_ni_study": ni_study,
    "fig09_start_study": start_study,
    "fig10_bobup_controls": lambda: per_model("bobup"),
    "fig11_bobup_attitudes": lambda: per_model("bobup"),
    "fig12_bobup_costates": lambda: per_model("bobup"),
    "fig13_slalom_controls": lambda: per_model("slalom"),
    "fig14_slalom_attitudes_heading_rate": lambda: per_model("slalom"),
    "fig15_slalom_flap": lambda: per_model("slalom", flap_m3=True),
    "fig16_slalom_flap_rates": lambda: per_model("slalom"),
    "fig17_turn_attitudes": lambda: per_model("turn"),
    "fig18_turn_costates": lambda: per_model("turn"),
    "fig19_iteration_time": lambda: per_model("bobup", bad="M4"),
    "fig20_call_ratio": lambda: per_model("bobup", bad="M4"),
    "fig21_slalom_ns": slalom_ns,
}


def test_every_figure_has_inputs():
    assert set(INPUTS) == set(figures.FIGURES)


@pytest.mark.parametrize("name", sorted(INPUTS))
def test_figure_written(name, tmp_path):
    out = tmp_path / "figures" / f"{name}.png"
    result = figures.FIGURES[name](INPUTS[name](), out)
    assert result == out
    assert out.is_file()
    assert out.stat().st_size > 10_000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == [out.name]  # no temporary file left


def test_figures_from_paths(tmp_path):
    paths = []
    for ds in per_model("bobup"):
        p = tmp_path / "solutions" / "bobup" / f"{ds.attrs['model']}-NS50-NI6.nc"
        p.parent.mkdir(parents=True, exist_ok=True)
        ds.to_netcdf(p)
        paths.append(p)
    out = figures.fig04_bobup_height(paths, tmp_path / "fig04.png")
    assert out.stat().st_size > 10_000
    assert figures.is_converged(xr.open_dataset(paths[0])) is True
    assert figures.is_converged(xr.open_dataset(paths[2])) is False  # M3, diverged


def test_label_flags_non_converged():
    bad = make_solution("M3", converged=False, reason="diverged")
    good = make_solution("M1")
    assert figures.solution_label(bad) == "M3 (not converged: diverged)"
    assert "not converged" not in figures.solution_label(good)
    assert figures.solution_label(good, ("model", "ns")) == "M1, NS=50"
    assert figures.solution_label(good, ("code",)) == "M1-NS50-NI4"
    warm = make_solution("M3", start="warm:results/solutions/bobup/M1-NS50-NI6.nc")
    assert figures.solution_label(warm, ("model", "start")) == "M3, warm start from M1-NS50-NI6"
    # a missing flag or reason never passes for converged
    unknown = good.copy()
    unknown.attrs = {k: v for k, v in good.attrs.items() if k not in ("converged", "reason")}
    assert figures.solution_label(unknown) == "M1 (not converged: reason not recorded)"
    assert not figures.is_converged(unknown)


def test_non_converged_style_is_grey_dashed():
    styles = figures._styles(per_model("bobup", bad="M3"))
    assert styles[2]["color"] in figures.NOT_CONVERGED_GREYS
    assert styles[2]["linestyle"] == figures.NOT_CONVERGED_DASHES
    assert styles[0]["color"] == figures.MODEL_COLORS["M1"] and styles[0]["linestyle"] == "-"


def test_plotted_series_converts_angles_to_degrees():
    ds = make_solution("M1", "turn")
    phi = figures.plotted_series(ds, "phi")
    np.testing.assert_allclose(phi.values, np.rad2deg(ds["x"].sel(state="phi").values))
    assert phi.unit == "deg" and "[deg]" in phi.label
    p = figures.plotted_series(ds, "p")
    assert p.unit == "deg/s"
    h = figures.plotted_series(ds, "h")
    np.testing.assert_allclose(h.values, ds["x"].sel(state="h").values)  # metres stay metres
    assert h.unit == "m" and "[m]" in h.label
    d1c = figures.plotted_series(ds, "delta_1c", "u")
    np.testing.assert_allclose(d1c.values, np.rad2deg(ds["u"].sel(control="delta_1c").values))
    assert d1c.unit == "deg"
    psi_t = figures.plotted_series(ds, "psi", "target")
    np.testing.assert_allclose(psi_t.values, np.rad2deg(ds["target"].sel(tracked="psi").values))
    assert figures.plotted_series(ds, "phi", "target") is None  # not tracked: no prescribed path


def test_heading_rate_from_state():
    ds = make_solution("M2", "turn")
    x = ds["x"]
    q, r, phi, theta = (x.sel(state=s).values for s in ("q", "r", "phi", "theta"))
    expected = np.rad2deg((q * np.sin(phi) + r * np.cos(phi)) / np.cos(theta))
    s = figures.plotted_series(ds, "psi_dot")
    np.testing.assert_allclose(s.values, expected)
    assert s.unit == "deg/s" and "[deg/s]" in s.label
    # the turn target of psi_dot reaches 10 deg/s and is converted too
    assert figures.plotted_series(ds, "psi_dot", "target").values.max() == pytest.approx(10.0)


def test_costate_labels_both_styles():
    a = make_solution("M1", costate_prefix="lambda_", costate_layout="var")
    b = make_solution("M3", costate_prefix="")
    assert figures.costate_label(a, "phi") == "lambda_phi"
    assert figures.costate_label(b, "phi") == "phi"
    assert figures.costate_label(a, "beta_0") is None  # M1 has no flap
    c = make_solution("M2", costate_prefix="lam_")
    assert figures.costate_label(c, "beta_0") == "lam_beta_0"  # not lam_beta_0_dot
    s = figures.plotted_series(b, "theta", "costate")
    np.testing.assert_allclose(s.values, b["costate"].sel(costate_name="theta").values)  # as is
    s = figures.plotted_series(a, "theta", "costate")
    np.testing.assert_allclose(s.values, a["lambda"].sel(costate="lambda_theta").values)


def test_missing_variable_is_skipped_with_warning(tmp_path, caplog):
    data = per_model("bobup")
    data[1] = data[1].drop_vars("lambda")  # M2's costate history
    data[2] = data[2].drop_vars(["x"])
    with caplog.at_level(logging.WARNING, logger="rotorstudy.figures"):
        out = figures.fig12_bobup_costates(data, tmp_path / "fig12.png")
        figures.fig11_bobup_attitudes(data, tmp_path / "fig11.png")
    assert out.stat().st_size > 10_000
    messages = [r.getMessage() for r in caplog.records]
    assert any("M2" in m and "costate of 'phi' missing" in m for m in messages)
    assert any("M3" in m and "state 'phi' missing" in m for m in messages)


def test_flap_of_rigid_models_not_a_warning(tmp_path, caplog):
    with caplog.at_level(logging.WARNING, logger="rotorstudy.figures"):
        figures.fig15_slalom_flap(per_model("slalom"), tmp_path / "fig15.png")
    assert not [r for r in caplog.records if "beta" in r.getMessage()]


def test_iteration_cost_table(tmp_path):
    data = per_model("bobup", bad="M4")
    csv, md = tmp_path / "t" / "iteration_cost.csv", tmp_path / "t" / "iteration_cost.md"
    df = figures.write_iteration_cost_table(data, csv, md)
    back = pd.read_csv(csv)
    for col in ("paper_relative_to_M1", "paper_call_ratio", "paper_seconds_per_iteration",
                "seconds_per_iteration", "relative_to_M1", "call_ratio", "iterations",
                "converged"):
        assert col in back.columns
    assert list(back["model"]) == ["M1", "M2", "M3", "M4"]
    np.testing.assert_allclose(back["relative_to_M1"], [1.0, 4.5, 517.0, 390.0])
    np.testing.assert_allclose(back["call_ratio"], [830, 1796, 23994, 3152])
    for m, row in back.set_index("model").iterrows():
        ref = paper_data.ITERATION_COST[m]
        assert row["paper_relative_to_M1"] == ref["relative_time"]
        assert row["paper_call_ratio"] == ref["call_ratio"]
        assert row["paper_seconds_per_iteration"] == ref["seconds"]
    assert list(back["converged"]) == [1, 1, 1, 0]
    text = md.read_text()
    assert "rel. M1 (paper)" in text and "call ratio (paper)" in text
    assert "**no** (diverged)" in text
    assert len(df) == 4
    assert sorted(p.name for p in csv.parent.iterdir()) == ["iteration_cost.csv",
                                                            "iteration_cost.md"]


def test_iteration_cost_without_m1(caplog):
    data = per_model("bobup")[1:]
    with caplog.at_level(logging.WARNING, logger="rotorstudy.figures"):
        df = figures.iteration_cost(data)
    assert df["relative_to_M1"].isna().all()
    assert any("no M1" in r.getMessage() for r in caplog.records)


def test_written_files_are_not_private(tmp_path):
    """Atomic writes go through mkstemp (mode 0600); the result must get the usual mode."""
    out = figures.fig04_bobup_height(per_model("bobup"), tmp_path / "fig04.png")
    ref = tmp_path / "plain.txt"
    ref.write_text("x")
    assert out.stat().st_mode & 0o777 == ref.stat().st_mode & 0o777


def test_every_figure_has_a_report_caption():
    """The figure rule's one caption file (Snakemake does not expand wildcards in a caption
    path, so ``{fig}.rst`` broke ``snakemake --report``) renders, as Snakemake renders it with
    Jinja, one sentence per figure naming the paper's figure."""
    from pathlib import Path
    from types import SimpleNamespace

    import jinja2

    root = Path(__file__).resolve().parents[1]
    rule = (root / "workflow" / "rules" / "figures.smk").read_text()
    assert 'caption="../report/figure.rst"' in rule
    template = jinja2.Environment().from_string(
        (root / "workflow" / "report" / "figure.rst").read_text())
    for name in figures.FIGURES:
        text = template.render(snakemake=SimpleNamespace(wildcards=SimpleNamespace(fig=name)))
        assert f"(paper Fig. {int(name[3:5])}" in text, name
        assert "{" not in text and text.strip().count("\n") == 0


def test_start_ns_table_gives_the_smallest_converged_ns_per_start(tmp_path):
    from rotorstudy import report

    runs = [(60, "impulsive", False), (75, "impulsive", True), (100, "impulsive", True),
            (60, "warm:M2-NS1500-NI6", True), (100, "warm:M2-NS1500-NI6", True)]
    datasets = [make_solution("M4", "bobup", ns=ns, ni=6, converged=ok, start=start,
                              reason="converged" if ok else "too many iterations")
                for ns, start, ok in runs]
    df = report.write_start_ns_table(datasets[::-1], tmp_path / "t.csv", tmp_path / "t.md")
    assert len(df) == 5
    md = (tmp_path / "t.md").read_text()
    assert "| impulsive | 75 | 60, 75, 100 |" in md
    assert "| warm:M2-NS1500-NI6 | 60 | 60, 100 |" in md
    assert "NS1500" in md and "Paper:" in md
    assert pd.read_csv(tmp_path / "t.csv")["converged"].tolist() == [0, 1, 1, 1, 1]
