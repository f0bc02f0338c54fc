"""The report's tables (rotorstudy.report): iteration cost, smallest NS per start, Table 3 and the
eigenvalue map, from synthetic files with known content."""
import logging

import numpy as np
import pandas as pd
import pytest
import xarray as xr

from rotorstudy.io import complex_to_pairs
from rotorstudy.report import convergence, cost, eigenvalues, paper_data

from test_figures import make_solution, per_model


def test_iteration_cost_table(tmp_path):
    data = per_model("bobup", bad="M4")
    data[0].attrs["threads"] = 2                # the others: not recorded (older files)
    csv, md = tmp_path / "t" / "iteration_cost.csv", tmp_path / "t" / "iteration_cost.md"
    df = cost.write_iteration_cost_table(data, csv, md)
    back = pd.read_csv(csv)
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
    assert "| M2 | bobup NS50-NI6, impulsive start | 0.36 | 4.5 | 4.5 | 1796 | 1796 | 8 | yes |" \
        in text
    assert "**no** (diverged)" in text
    assert "| M1 | bobup NS50-NI6, impulsive start, 2 threads | " in text
    assert list(back["threads"]) == [2, -1, -1, -1]
    assert len(df) == 4
    assert sorted(p.name for p in csv.parent.iterdir()) == ["iteration_cost.csv",
                                                            "iteration_cost.md"]


def test_iteration_cost_without_m1(caplog):
    with caplog.at_level(logging.WARNING, logger="rotorstudy.report"):
        df = cost.iteration_cost(per_model("bobup")[1:])
    assert df["relative_to_M1"].isna().all()
    assert any("no M1" in r.getMessage() for r in caplog.records)


def test_iteration_cost_takes_the_converged_largest_ns_of_a_model():
    data = per_model("bobup") + [make_solution("M1", ns=100, ni=6, seconds_per_iteration=0.16),
                                 make_solution("M1", ns=200, ni=6, converged=False)]
    df = cost.iteration_cost(data)
    m1 = df.set_index("model").loc["M1"]
    assert m1["ns"] == 100 and m1["seconds_per_iteration"] == 0.16


def test_start_ns_table_gives_the_smallest_converged_ns_per_start(tmp_path):
    runs = [(60, "impulsive", False), (75, "impulsive", True), (100, "impulsive", True),
            (60, "warm:M2-NS1500-NI6", True), (100, "warm:M2-NS1500-NI6", True)]
    datasets = [make_solution("M4", "bobup", ns=ns, ni=6, converged=ok, start=start,
                              reason="converged" if ok else "too many iterations")
                for ns, start, ok in runs]
    datasets[0].attrs["threads"] = 1                    # the others: not recorded (older files)
    df = convergence.write_start_ns_table(datasets[::-1], tmp_path / "t.csv", tmp_path / "t.md")
    assert len(df) == 5
    md = (tmp_path / "t.md").read_text()
    assert "| impulsive | 75 | 60, 75, 100 |" in md
    assert "| warm:M2-NS1500-NI6 | 60 | 60, 100 |" in md
    assert "NS1500" in md and "Paper:" in md
    assert "| 60 | impulsive | too many iterations | 8 | – | 0.0 | 1 |  |" in md
    assert "| 75 | impulsive | converged | 8 | 12.5000 | 0.0 | ? |  |" in md
    assert sorted(df["threads"]) == [-1, -1, -1, -1, 1]
    assert pd.read_csv(tmp_path / "t.csv")["converged"].tolist() == [0, 1, 1, 1, 1]
    with pytest.raises(ValueError, match="no solution files"):
        convergence.write_start_ns_table([], tmp_path / "u.csv", tmp_path / "u.md")


# --------------------------------------------------------------------------------------------
# Table 3 and the eigenvalue map

ROOTS = {
    "eig_M2_averaged": [-0.1, -0.4 + 2.0j, -0.4 - 2.0j, -13.0 + 46.0j, -13.0 - 46.0j],
    "eig_M4_floquet": [-0.1, -0.38 + 1.9j, -0.38 - 1.9j],
    "eig_M3_averaged": [-0.102, -3.5, 0.48 + 0.25j, 0.48 - 0.25j],
    "eig_M1_reduced": [-0.3, -10.0],
}


def linear_file():
    ds = xr.Dataset(attrs={"flight": "v60"})
    for var, roots in ROOTS.items():
        ds[var] = complex_to_pairs(np.array(roots), dim=f"{var}_index")
    return ds


def test_table3_lists_our_roots_beside_the_paper(tmp_path):
    df = eigenvalues.write_table3(linear_file(), tmp_path / "t3.csv", tmp_path / "t3.md")
    ours = df[df["source"] == "rotorstudy"]
    m2 = ours[ours["column"] == "M2/M4 averaged"]
    np.testing.assert_allclose(m2["real"], [-0.1, -0.4, -13.0])       # one per pair, by |s|
    np.testing.assert_allclose(m2["imag"], [0.0, 2.0, 46.0])
    np.testing.assert_allclose(m2["zeta"], [1.0, 0.4 / abs(-0.4 + 2j), 13 / abs(-13 + 46j)])
    paper = df[(df["source"] == "paper") & (df["column"] == "M1 reduced")]
    assert len(paper) == len(paper_data.TABLE3["M1 reduced"])
    md = (tmp_path / "t3.md").read_text()
    assert md.startswith("# Table 3: system eigenvalues [rad/s], flight `v60`")
    assert "| M2/M4 averaged (ours) | M2/M4 averaged (paper) |" in md
    assert "| M3 averaged | 0.48 ± 0.25i |" in md
    assert "-0.415 +- 0.194i" in md                                   # the misprint flagged


def test_table3_without_the_paper(tmp_path):
    df = eigenvalues.write_table3(linear_file(), tmp_path / "t3.csv", tmp_path / "t3.md",
                                  with_paper=False)
    assert set(df["source"]) == {"rotorstudy"}
    assert "(paper)" not in (tmp_path / "t3.md").read_text()


def test_table3_and_map_name_the_aircraft_and_the_file_they_read(tmp_path):
    """A second aircraft's table and map carry its own name and results root (not the Bo-105's
    name, nor results/linear/ when its linear models are elsewhere)."""
    eigenvalues.write_table3(linear_file(), tmp_path / "t3.csv", tmp_path / "t3.md",
                             with_paper=False, aircraft="Westland Lynx",
                             source="results/lynx/linear/v60.nc")
    md = (tmp_path / "t3.md").read_text()
    assert md.startswith("# Table 3: system eigenvalues [rad/s], flight `v60`, Westland Lynx")
    assert "Ours from `results/lynx/linear/v60.nc`" in md and "results/linear/" not in md
    title = eigenvalues.build_eigenvalue_figure(linear_file(), with_paper=False,
                                                aircraft="Westland Lynx")._suptitle.get_text()
    assert "Westland Lynx" in title and "Bo-105" not in title


def test_eigenvalue_map_shows_every_model_and_the_paper():
    fig = eigenvalues.build_eigenvalue_figure(linear_file())
    left, zoom = fig.axes
    lines = {line.get_label(): line for line in left.get_lines()}
    m3 = lines["M3 averaged (ours)"]
    np.testing.assert_allclose(m3.get_xdata(), np.real(ROOTS["eig_M3_averaged"]))
    np.testing.assert_allclose(m3.get_ydata(), np.imag(ROOTS["eig_M3_averaged"]))
    paper = lines["M1 reduced (paper)"]
    assert len(paper.get_xdata()) == len(paper_data.table3_roots("M1 reduced"))
    assert left.get_xlabel() == "real part [rad/s]" and zoom.get_ylabel() == \
        "imaginary part [rad/s]"
    assert zoom.get_xlim() == eigenvalues.RIGID_BODY_ZOOM[0]
    assert "flight `v60`" in fig._suptitle.get_text()
