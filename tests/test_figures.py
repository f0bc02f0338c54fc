"""The paper's figures (rotorstudy.report) from small synthetic solutions with known content.

Each figure is built (not saved) and what it shows is checked: panels, the plotted line data
against the solution's data in the plotted units, axis labels with units, the legend naming the
models, a non-converged solution drawn dashed grey and labelled "not converged", and a title
naming the grid of the data (never a hard-coded one).
"""
import logging

import numpy as np
import pytest
import xarray as xr
from matplotlib.colors import to_rgba

from rotorstudy.report import catalogue, common
from rotorstudy.report.common import NOT_CONVERGED_GREYS
from rotorstudy.states import CONTROL_NAMES, MODEL_STATES

T_FINAL = 10.0
T_ENTRY, T_FINISH = 1.0, 9.0
#: plotted in degrees (states, the derived heading rate and every control)
DEGREES = {"phi", "theta", "psi", "p", "q", "r", "psi_dot", "beta_0", "beta_1c", "beta_1s",
           "beta_0_dot", "beta_1c_dot", "beta_1s_dot", *CONTROL_NAMES}


def _tbar(t):
    return np.clip((t - T_ENTRY) / (T_FINISH - T_ENTRY), 0.0, 1.0)


def _targets(kind, t):
    """Prescribed paths of the three manoeuvre types (Eqs. 12–14, simplified), SI units."""
    s = _tbar(t)
    if kind == "bobup":
        return {"h": 15.0 / 16.0 * (8 + np.cos(3 * np.pi * s) - 9 * np.cos(np.pi * s))}
    if kind == "slalom":
        y = 30.0 / 46.8 * (32 + np.sin(2 * np.pi * s) - 20 * np.sin(4 * np.pi * s)
                           + 2 * np.sin(8 * np.pi * s))
        return {"y_N": y - y[0]}
    rate = np.deg2rad(10.0) * (3 * s**2 - 2 * s**3)          # turn: heading rate ramps to 10 deg/s
    psi = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(t))])
    return {"psi_dot": rate, "psi": psi}


def _states(model, kind, t, k):
    """x(time, state) [SI, rad] of a synthetic solution; ``k`` shifts the curves per model."""
    states = list(MODEL_STATES[model])
    target = _targets(kind, t)
    x = np.zeros((t.size, len(states)))
    col = {s: i for i, s in enumerate(states)}
    x[:, col["u"]] = 30.0 if kind != "bobup" else 0.0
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
    return states, x, target


def make_solution(model="M1", kind="bobup", ns=50, ni=4, converged=True, reason="converged",
                  start="impulsive", seconds_per_iteration=0.1, call_ratio=800.0,
                  n_iterations=8, costate_prefix="lambda_", costate_layout="dim", offset=0.0,
                  maneuver=None):
    """A small dataset following the solution-file contract (manoeuvre named ``kind`` unless
    ``maneuver`` says otherwise).

    The contract's ``costate(time, costate)`` cannot be built in xarray (a data variable may not
    share its name with a dimension): ``costate_layout="dim"`` writes ``costate(time,
    costate_name)``, ``"var"`` writes ``lambda(time, costate)``.
    """
    t = np.linspace(0.0, T_FINAL, 201)
    k = {"M1": 0.0, "M2": 0.3, "M3": 0.6, "M4": 0.9}[model] + offset
    states, x, target = _states(model, kind, t, k)
    costates = [costate_prefix + s for s in states] + ["x_CO"]
    lam = np.zeros((t.size, len(costates)))
    for i in range(len(states)):
        lam[:, i] = (i + 1 + k) * np.exp(-(t - T_FINAL / 2) ** 2 / (1 + i)) / 10
    lam[:, -1] = 1.0
    u = np.deg2rad(np.column_stack([
        5 + k + 2 * np.sin(t), 0.5 * np.cos(t) + k / 5, -1 + 0.3 * np.sin(2 * t), 4 - 0.2 * k * t,
    ]))
    tracked = list(target)
    lam_var, lam_dim = (("costate", "costate_name") if costate_layout == "dim"
                        else ("lambda", "costate"))
    rng = np.random.default_rng(ns + ni)
    residual = 10.0 ** (2 - 1.5 * np.arange(n_iterations)) * (1 + 0.1 * rng.random(n_iterations))
    if not converged:
        residual = 10.0 ** (2 + 0.1 * np.arange(n_iterations))
    return xr.Dataset(
        {
            "x": (("time", "state"), x, {"units": "mixed", "long_name": "state"}),
            lam_var: (("time", lam_dim), lam, {"units": "mixed", "long_name": "costate"}),
            "u": (("time", "control"), u, {"units": "rad", "long_name": "controls"}),
            "target": (("time", "tracked"), np.column_stack([target[n] for n in tracked]),
                       {"units": "mixed", "long_name": "prescribed path"}),
            "residual": ("iteration", residual, {"units": "1", "long_name": "residual norm"}),
        },
        coords={
            "time": ("time", t, {"units": "s"}),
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
            "start": start, "model": model, "ns": ns, "ni": ni,
            "maneuver": maneuver or kind,
        },
    )


COST = {"M1": (0.08, 830.0), "M2": (0.36, 1796.0), "M3": (41.36, 23994.0), "M4": (31.2, 3152.0)}


def per_model(kind, bad="M3", flap_m3=False, ns=50, ni=6, maneuver=None):
    """M1..M4 of one manoeuvre; ``bad`` did not converge; M3 with other costate labels."""
    out = []
    for m, (spi, ratio) in COST.items():
        ds = make_solution(m, kind, ns=ns, ni=ni, converged=m != bad,
                           reason="converged" if m != bad else "diverged",
                           seconds_per_iteration=spi, call_ratio=ratio,
                           costate_prefix="" if m == "M3" else "lambda_",
                           costate_layout="var" if m == "M2" else "dim",
                           start="impulsive" if m in ("M1", "M2") else "warm:M1-NS50-NI6",
                           maneuver=maneuver)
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
            for ns, n in ((100, 5), (30, 12), (50, 7), (40, 9))]


def ni_study():
    return [make_solution("M1", ns=50, ni=ni, n_iterations=n)
            for ni, n in ((6, 6), (2, 10), (4, 8))]


def start_study():
    return [
        make_solution("M3", ns=50, ni=6, start="warm:results/solutions/bobup/M1-NS50-NI6.nc",
                      n_iterations=6),
        make_solution("M3", ns=50, ni=6, converged=False, reason="diverged", n_iterations=10),
        make_solution("M3", ns=50, ni=6, start="warm:results/solutions/bobup/M2-NS50-NI6.nc",
                      n_iterations=5),
    ]


def slalom_ns():
    return [make_solution("M3", "slalom", ns=ns, ni=6, converged=ns >= 60, offset=ns / 300,
                          start="warm:M4-NS120-NI6",
                          reason="converged" if ns >= 60 else "integration blew up")
            for ns in (120, 30, 60)]


# --------------------------------------------------------------------------------------------
# reading what a figure shows


def _title(fig):
    return fig._suptitle.get_text()


def _ours(fig):
    """The part of the title about our data (before the paper's part)."""
    return _title(fig).split("| paper:")[0]


def _lines(ax):
    return {line.get_label(): line for line in ax.get_lines()}


def _legend_texts(fig):
    return [t.get_text() for legend in fig.legends for t in legend.get_texts()]


def _expected(ds, source, name):
    """(time [s], values in plot units) computed here from the raw solution."""
    t = ds["time"].values
    if source == "u":
        values = ds["u"].sel(control=name).values
    elif source == "costate":
        var = ds["costate"] if "costate" in ds.data_vars else ds["lambda"]
        dim = next(d for d in var.dims if d != "time")
        label = next(lab for lab in var[dim].values if lab in (name, f"lambda_{name}"))
        return t, var.sel({dim: label}).values                  # a costate is not converted
    elif source == "target":
        values = ds["target"].sel(tracked=name).values
    elif name == "psi_dot":
        q, r, phi, theta = (ds["x"].sel(state=s).values for s in ("q", "r", "phi", "theta"))
        values = (q * np.sin(phi) + r * np.cos(phi)) / np.cos(theta)
    elif name in ds["state"].values:
        values = ds["x"].sel(state=name).values
    else:
        values = ds[name].values
    return t, np.rad2deg(values) if name in DEGREES else values


def _has(ds, source, name):
    if source == "u":
        return True
    if source == "costate":
        return "costate" in ds.data_vars or "lambda" in ds.data_vars
    return name in ds["state"].values or name in ds.data_vars or name == "psi_dot"


def _unit(source, name):
    if source == "costate":
        return "[cost/rad]"
    if name in ("h", "y_N"):
        return "[m]"
    return "[deg/s]" if name.endswith("_dot") or name in ("p", "q", "r") else "[deg]"


def _check_grey_dashed(line):
    assert line.get_linestyle() == "--"
    assert to_rgba(line.get_color()) in {to_rgba(g) for g in NOT_CONVERGED_GREYS}


def check_time_histories(fig, datasets, panels, keys=("model",)):
    """Every panel shows each solution's quantity (in plot units), its label and unit."""
    assert len(fig.axes) == len(panels)
    for ax, (source, name) in zip(fig.axes, panels):
        assert _unit(source, name) in ax.get_ylabel()
        lines = _lines(ax)
        for ds in datasets:
            if not _has(ds, source, name):
                continue
            line = lines.pop(common.solution_label(ds, keys))
            t, values = _expected(ds, source, name)
            np.testing.assert_allclose(line.get_xdata(), t)
            np.testing.assert_allclose(line.get_ydata(), values, rtol=1e-12)
            if not common.is_converged(ds):
                _check_grey_dashed(line)
            else:
                assert line.get_linestyle() == "-"
        if source == "x" and name in datasets[0]["tracked"].values:
            target = lines.pop("prescribed path (target)")
            np.testing.assert_allclose(target.get_ydata(), _expected(datasets[0], "target",
                                                                     name)[1])
        assert not lines, f"unexpected curves {list(lines)} in panel {name}"
    for ax in fig.axes[-(2 if len(panels) == 4 else 1):]:
        assert ax.get_xlabel() == "time [s]"


# --------------------------------------------------------------------------------------------
# the catalogue


def test_catalogue_names_numbers_captions_and_titles():
    assert [s.number for s in catalogue.CATALOGUE] == list(range(4, 22))
    for spec in catalogue.CATALOGUE:
        assert spec.name.startswith(f"fig{spec.number:02d}_")
        assert f"(paper Fig. {spec.number}" in spec.caption
        assert spec.heading.startswith(f"Fig. {spec.number} (Kim et al. 2008): ")
        # no grid is hard-coded in a title: the grid comes from the data
        assert not any(c in spec.title for c in ("NS1", "NS5", "NI6", "NI4", "M3-", "M1-"))
        assert (spec.solves == "grids") == (spec.maneuver_type is not None)
        assert spec.maneuver_type in (None, "bobup", "slalom", "turn")


def test_build_refuses_an_unknown_figure():
    with pytest.raises(ValueError, match="unknown figure 'fig99'"):
        catalogue.build("fig99", per_model("bobup"))


# --------------------------------------------------------------------------------------------
# time histories (Figs. 4-6, 10-18)

TIME_HISTORIES = {
    "fig04_bobup_height": ("bobup", [("x", "h")]),
    "fig05_slalom_lateral": ("slalom", [("x", "y_N")]),
    "fig06_turn_heading": ("turn", [("x", "psi_dot"), ("x", "psi")]),
    "fig10_bobup_controls": ("bobup", [("u", c) for c in CONTROL_NAMES]),
    "fig11_bobup_attitudes": ("bobup", [("x", "phi"), ("x", "theta"), ("x", "psi")]),
    "fig12_bobup_costates": ("bobup", [("costate", s) for s in ("phi", "theta", "psi")]),
    "fig13_slalom_controls": ("slalom", [("u", c) for c in CONTROL_NAMES]),
    "fig14_slalom_attitudes_heading_rate": ("slalom", [("x", "phi"), ("x", "theta"),
                                                       ("x", "psi_dot")]),
    "fig15_slalom_flap": ("slalom", [("x", s) for s in ("beta_0", "beta_1c", "beta_1s")]),
    "fig16_slalom_flap_rates": ("slalom", [("x", s + "_dot")
                                           for s in ("beta_0", "beta_1c", "beta_1s")]),
    "fig17_turn_attitudes": ("turn", [("x", "phi"), ("x", "theta"), ("x", "psi")]),
    "fig18_turn_costates": ("turn", [("costate", s) for s in ("phi", "theta", "psi")]),
}


@pytest.mark.parametrize("name", sorted(TIME_HISTORIES))
def test_time_history_figure_shows_the_solutions(name):
    kind, panels = TIME_HISTORIES[name]
    assert catalogue.FIGURES[name].maneuver_type == kind
    data = per_model(kind, flap_m3=True)
    fig = catalogue.build(name, data)
    check_time_histories(fig, data, panels, keys=("model", "start"))
    legend = _legend_texts(fig)
    drawn = [m for m in ("M1", "M2", "M3", "M4") if _has(data[int(m[1]) - 1], *panels[0])]
    for m in drawn:
        assert any(t.startswith(m + ",") for t in legend), (m, legend)
    assert ("M3, warm start from M1-NS50-NI6 (not converged: diverged)" in legend) == (
        "M3" in drawn)
    assert _title(fig).startswith(catalogue.FIGURES[name].heading)
    assert f"ours: {kind}; NS50-NI6" in _title(fig)


def test_flap_figure_leaves_out_the_models_without_flap():
    data = per_model("slalom")                      # M3 without its quasi-static flap angles
    fig = catalogue.build("fig15_slalom_flap", data)
    assert sorted(_lines(fig.axes[0])) == ["M2, impulsive start",
                                           "M4, warm start from M1-NS50-NI6"]


def test_title_names_the_grid_and_manoeuvre_of_the_data():
    fig = catalogue.build("fig04_bobup_height", per_model("bobup", ns=200, ni=4, maneuver="hop"))
    assert _title(fig).splitlines()[1] == "ours: hop; NS200-NI4"
    one = [make_solution("M1", ns=200, ni=4, maneuver="hop")]
    fig = catalogue.build("fig04_bobup_height", one)
    assert _title(fig).splitlines()[1] == "ours: hop; M1-NS200-NI4, impulsive start"


def test_a_non_converged_run_does_not_set_the_axis_limits():
    data = per_model("bobup", bad="M3")
    data[2]["x"].loc[{"state": "h"}] = 1e4             # a diverged last iterate
    ax = catalogue.build("fig04_bobup_height", data).axes[0]
    assert ax.get_ylim()[1] < 100


def test_missing_variable_is_skipped_with_warning(caplog):
    data = per_model("bobup")
    data[1] = data[1].drop_vars("lambda")              # M2's costate history
    data[2] = data[2].drop_vars(["x"])
    with caplog.at_level(logging.WARNING, logger="rotorstudy.report"):
        costates = catalogue.build("fig12_bobup_costates", data)
        attitudes = catalogue.build("fig11_bobup_attitudes", data)
    assert len(costates.axes[0].get_lines()) == 3      # M1, M3, M4
    assert len(attitudes.axes[0].get_lines()) == 3     # M1, M2, M4
    messages = [r.getMessage() for r in caplog.records]
    assert any("M2" in m and "costate of 'phi' missing" in m for m in messages)
    assert any("M3" in m and "state 'phi' missing" in m for m in messages)


def test_flap_of_rigid_models_not_a_warning(caplog):
    with caplog.at_level(logging.WARNING, logger="rotorstudy.report"):
        catalogue.build("fig15_slalom_flap", per_model("slalom"))
    assert not [r for r in caplog.records if "beta" in r.getMessage()]


def test_costate_labels_of_both_layouts():
    data = per_model("turn")
    fig = catalogue.build("fig18_turn_costates", data)
    theta = _lines(fig.axes[1])
    np.testing.assert_allclose(theta["M3, warm start from M1-NS50-NI6 (not converged: "
                                     "diverged)"].get_ydata(),
                               data[2]["costate"].sel(costate_name="theta").values)
    np.testing.assert_allclose(theta["M2, impulsive start"].get_ydata(),
                               data[1]["lambda"].sel(costate="lambda_theta").values)


# --------------------------------------------------------------------------------------------
# convergence (Figs. 7, 8, 9, 21)


@pytest.mark.parametrize("name, data, labels", [
    ("fig07_ns_study", ns_study, ["M1, NS=30 (not converged: too many iterations)",
                                  "M1, NS=40", "M1, NS=50", "M1, NS=100"]),
    ("fig08_ni_study", ni_study, ["M1, NI=2", "M1, NI=4", "M1, NI=6"]),
    ("fig09_start_study", start_study, ["M3, impulsive start (not converged: diverged)",
                                        "M3, warm start from M1-NS50-NI6",
                                        "M3, warm start from M2-NS50-NI6"]),
])
def test_residual_figure_shows_each_run(name, data, labels):
    data = data()
    fig = catalogue.build(name, data)
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    assert ax.get_xlabel() == "Newton iteration [-]" and "[-]" in ax.get_ylabel()
    assert [line.get_label() for line in ax.get_lines()] == labels   # in study order
    for line in ax.get_lines():
        ds = next(d for d in data if common.solution_label(d, ("model", name[6:8]
                                                                if name != "fig09_start_study"
                                                                else "start")) ==
                  line.get_label())
        np.testing.assert_allclose(line.get_ydata(), ds["residual"].values)
        np.testing.assert_allclose(line.get_xdata(), ds["iteration"].values)
        if not common.is_converged(ds):
            _check_grey_dashed(line)
    assert _legend_texts(fig) == labels


def test_study_titles_name_what_the_runs_share():
    assert _title(catalogue.build("fig07_ns_study", ns_study())).splitlines()[1] == \
        "ours: bobup; M1-NI6, impulsive start"
    assert _title(catalogue.build("fig08_ni_study", ni_study())).splitlines()[1] == \
        "ours: bobup; M1-NS50, impulsive start"
    assert _title(catalogue.build("fig09_start_study", start_study())).splitlines()[1] == \
        "ours: bobup; M3-NS50-NI6"


def test_fig21_shows_the_lateral_position_and_cyclic_by_ns():
    data = slalom_ns()
    fig = catalogue.build("fig21_slalom_ns", data)
    ordered = sorted(data, key=lambda ds: ds.attrs["ns"])
    check_time_histories(fig, ordered, [("x", "y_N"), ("u", "delta_1c")], keys=("model", "ns"))
    assert [t for t in _legend_texts(fig) if t.startswith("M3")] == [
        "M3, NS=30 (not converged: integration blew up)", "M3, NS=60", "M3, NS=120"]
    assert _title(fig).splitlines()[1] == "ours: slalom; M3-NI6, warm start from M4-NS120-NI6"


# --------------------------------------------------------------------------------------------
# cost (Figs. 19, 20)


def _bars(ax):
    """(x, height) of every bar, in drawing order."""
    return [(p.get_x() + p.get_width() / 2, p.get_height()) for p in ax.patches]


@pytest.mark.parametrize("name, ours, paper", [
    ("fig19_iteration_time", [1.0, 4.5, 517.0, 390.0], [1.0, 4.5, 517.0, 390.0]),
    ("fig20_call_ratio", [830, 1796, 23994, 3152], [830, 1796, 23994, 3152]),
])
def test_cost_figure_bars_ours_beside_the_paper(name, ours, paper):
    fig = catalogue.build(name, per_model("bobup", bad="M4"))
    (ax,) = fig.axes
    assert ax.get_yscale() == "log"
    bars = _bars(ax)
    np.testing.assert_allclose([h for _, h in bars[0::2]], ours)           # ours, M1..M4
    np.testing.assert_allclose([h for _, h in bars[1::2]], paper)          # the paper's
    assert ax.patches[6].get_hatch() == "//"                               # M4 did not converge
    ticks = [t.get_text() for t in ax.get_xticklabels()]
    assert ticks == ["M1", "M2", "M3", "M4\n(not converged:\ndiverged)"]
    assert set(_legend_texts(fig)) == {"ours", "ours, not converged", "paper (Kim et al. 2008)"}
    assert "ours: bobup; NS50-NI6" in _title(fig)
    assert "paper: bob-up NS1500-NI6" in _title(fig)
    assert "1500" not in _ours(fig)


def test_iteration_time_names_the_time_of_m1():
    data = per_model("bobup")
    fig = catalogue.build("fig19_iteration_time", data)
    assert "M1 = 0.08 s/iteration" in _ours(fig) and "thread" not in _ours(fig)  # not recorded
    for ds in data:
        ds.attrs["threads"] = 1
    fig = catalogue.build("fig19_iteration_time", data)
    assert "M1 = 0.08 s/iteration (1 thread)" in _ours(fig)
    # a subtitle too long for the figure puts the paper's part on a line of its own
    assert "(1 thread)\npaper: bob-up NS1500-NI6" in _title(fig)
    assert " | paper: bob-up" in _title(catalogue.build("fig19_iteration_time", per_model("bobup")))


# --------------------------------------------------------------------------------------------
# files


def test_draw_writes_a_png_atomically_from_paths(tmp_path):
    paths = []
    for ds in per_model("bobup"):
        p = tmp_path / "solutions" / "bobup" / f"{ds.attrs['model']}-NS50-NI6.nc"
        p.parent.mkdir(parents=True, exist_ok=True)
        ds.to_netcdf(p)
        paths.append(p)
    out = catalogue.draw("fig04_bobup_height", paths, tmp_path / "figures" / "fig04.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in out.parent.iterdir()] == ["fig04.png"]   # no temporary file left
    ref = tmp_path / "plain.txt"
    ref.write_text("x")
    assert out.stat().st_mode & 0o777 == ref.stat().st_mode & 0o777  # not mkstemp's 0600


def test_label_flags_non_converged():
    bad = make_solution("M3", converged=False, reason="diverged")
    good = make_solution("M1")
    assert common.solution_label(bad) == "M3 (not converged: diverged)"
    assert common.solution_label(good, ("model", "ns")) == "M1, NS=50"
    assert common.solution_label(good, ("code",)) == "M1-NS50-NI4"
    unknown = good.copy()
    unknown.attrs = {k: v for k, v in good.attrs.items() if k not in ("converged", "reason")}
    assert common.solution_label(unknown) == "M1 (not converged: reason not recorded)"
    assert not common.is_converged(unknown)
    with pytest.raises(ValueError, match="unknown label key 'colour'"):
        common.solution_label(good, ("colour",))
