"""The sweeps' difference metrics on synthetic solutions with known answers, the sweep file
(model, value), its verdicts, tables and figures."""
import numpy as np
import pytest
import xarray as xr

from rotorstudy import io
from rotorstudy.report import sweep_metrics, sweep_report
from rotorstudy.report.sweep_metrics import difference_metrics, rms_and_peak, within_up_to
from rotorstudy.states import CONTROL_NAMES, REDUCED_NAMES, STATE_NAMES

T = 10.0
K = 2001                                    # 0.005 s steps: the trapezoidal RMS within 1e-6
TIME = np.linspace(0.0, T, K)
STATES = list(STATE_NAMES[:12]) + ["x_CO"]
REDUCED_UNITS = ["m s-1"] * 3 + ["rad s-1"] * 3 + ["rad"] * 3 + ["m"] * 3


def solution(model="M4", value=15.0, du=None, dx=None, dh=0.0, converged=True, seconds=1.0,
             cost=100.0, mtype="bobup", threads=1):
    """A synthetic solution file: trim-free, controls ``du`` (4 columns, rad), attitudes ``dx``
    (phi, theta, psi, rad), tracked ``h`` (target 15 sin, achieved target + ``dh``)."""
    u = np.zeros((K, 4)) if du is None else np.asarray(du, float)
    x = np.zeros((K, 13))
    if dx is not None:
        x[:, 6:9] = dx
    target = np.zeros((K, 12))
    target[:, 11] = value * np.sin(np.pi * TIME / T)
    reduced = target.copy()
    reduced[:, 11] += dh
    x[:, 11] = reduced[:, 11]
    ds = xr.Dataset(
        {"u": (("time", "control"), u), "x": (("time", "state"), x),
         "reduced": (("time", "reduced_state"), reduced),
         "reduced_target": (("time", "reduced_state"), target),
         "reduced_unit": ("reduced_state", REDUCED_UNITS),
         "target": (("time", "tracked"), target[:, [11]]),
         "seconds": ("iteration", np.full(4, seconds / 4))},
        coords={"time": TIME, "control": list(CONTROL_NAMES), "state": STATES,
                "reduced_state": list(REDUCED_NAMES), "tracked": ["h"],
                "iteration": np.arange(4)})
    ds.attrs.update(model=model, maneuver="bobup", maneuver_type=mtype, converged=int(converged),
                    reason="converged" if converged else "diverged", iterations=3, cost=cost,
                    seconds_per_iteration=seconds / 3, start="impulsive", sweep="hop",
                    sweep_parameter="amplitude", sweep_value=float(value), sweep_value_unit="m",
                    threads=threads)
    return ds


def test_rms_and_peak_known_answers():
    A = 0.3
    rms, peak = rms_and_peak(TIME, np.column_stack([A * np.sin(2 * np.pi * TIME / T),
                                                    np.full(K, -0.2), TIME / T]))
    np.testing.assert_allclose(rms, [A / np.sqrt(2), 0.2, 1 / np.sqrt(3)], rtol=1e-6)
    np.testing.assert_allclose(peak, [A, 0.2, 1.0], rtol=1e-12)
    bad = np.zeros(K)
    bad[3] = np.nan
    assert np.isnan(rms_and_peak(TIME, bad)[0]) and np.isnan(rms_and_peak(TIME, bad)[1])


def test_difference_metrics_known_answers():
    A = np.radians(0.8)                      # 0.8 deg of collective, sine over the horizon
    du = np.zeros((K, 4))
    du[:, 0] = A * np.sin(2 * np.pi * TIME / T)
    du[:, 3] = np.radians(-0.25)             # a constant pedal offset
    dx = np.zeros((K, 3))
    dx[:, 1] = np.radians(2.0) * TIME / T    # theta drifting to 2 deg
    m1 = solution("M1", du=du, dx=dx, dh=0.5)
    ref = solution("M4", dh=0.1)
    got = difference_metrics(m1, ref)
    np.testing.assert_allclose(got["control_rms"], [0.8 / np.sqrt(2), 0, 0, 0.25], rtol=1e-6,
                               atol=1e-12)
    np.testing.assert_allclose(got["control_peak"], [0.8, 0, 0, 0.25], rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(got["attitude_rms"], [0, 2 / np.sqrt(3), 0], rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(got["attitude_peak"], [0, 2.0, 0], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(got["tracked_rms"], [0.4], rtol=1e-9)      # 0.5 - 0.1 m
    np.testing.assert_allclose(got["tracking_error_rms"], [0.5], rtol=1e-9)
    # against itself: zero; a solve that did not converge: no numbers
    assert np.all(difference_metrics(ref, ref)["control_rms"] == 0)
    failed = difference_metrics(solution("M1", du=du, converged=False), ref)
    assert np.all(np.isnan(failed["control_rms"])) and np.all(np.isnan(failed["tracked_peak"]))
    assert np.all(np.isnan(difference_metrics(m1, solution(converged=False))["control_rms"]))
    # another time grid is interpolated onto the reference's
    coarse = m1.isel(time=slice(None, None, 4))
    np.testing.assert_allclose(difference_metrics(coarse, ref)["control_rms"],
                               got["control_rms"], rtol=1e-4, atol=1e-12)


SWEEP = {"name": "hop", "maneuver": "bobup", "parameter": "amplitude", "values": [5, 15, 30],
         "models": ["M1", "M4"], "ns": 200, "ni": 4, "tolerance": {"control_rms_deg": 0.5}}


def _m1(value, rms_deg, **kw):
    du = np.zeros((K, 4))
    du[:, 1] = np.radians(rms_deg)           # constant: its RMS is itself
    return solution("M1", value, du=du, **kw)


def test_sweep_file_verdicts_and_tables(tmp_path):
    datasets = [_m1(5, 0.1, seconds=0.2), _m1(15, 0.4), _m1(30, 0.9, cost=90.0),
                solution("M4", 5, seconds=8.0, threads=2), solution("M4", 15), solution("M4", 30)]
    ds = sweep_metrics.sweep_dataset(datasets[::-1], SWEEP)        # any order
    assert dict(ds.sizes) == {"model": 2, "value": 3, "control": 4, "attitude": 3, "tracked": 1}
    np.testing.assert_allclose(ds["control_rms_max"].sel(model="M1"), [0.1, 0.4, 0.9], rtol=1e-9)
    assert list(ds["within_tolerance"].sel(model="M1").values) == [1, 1, 0]
    assert str(ds["verdict"].sel(model="M1", value=30).values) == \
        "control RMS 0.9 deg > 0.5 deg"
    assert float(ds["cost_difference"].sel(model="M1", value=30)) == pytest.approx(-0.1)
    assert float(ds["seconds"].sel(model="M4", value=5)) == pytest.approx(8.0)
    assert ds["threads"].sel(model="M4").values.tolist() == [2, 1, 1]     # the wall times' threads
    assert within_up_to(ds) == {"M1": (15.0, "30: control RMS 0.9 deg > 0.5 deg"),
                                "M4": (30.0, None)}
    path = io.write_dataset(ds, tmp_path / "hop.nc", config=SWEEP)   # CF metadata complete
    back = io.read_dataset(path)
    xr.testing.assert_allclose(back["control_rms"], ds["control_rms"])
    df = sweep_report.write_sweep_table(back, tmp_path / "t.csv", tmp_path / "t.md")
    assert len(df) == 6 and list(df["within_tolerance"]) == [1, 1, 1, 1, 0, 1]
    md = (tmp_path / "t.md").read_text()
    assert "| 30 | M1 | converged |" in md and "control RMS 0.9 deg > 0.5 deg" in md
    assert "on 1/2 numba thread(s)" in md
    summary = sweep_report.write_summary_table([back], tmp_path / "s.csv", tmp_path / "s.md")
    assert list(summary["within_up_to"]) == [15.0, 30.0]
    assert "| hop (bobup) | amplitude | M1 | 15 m |" in (tmp_path / "s.md").read_text()


def test_failures_and_a_failed_reference_are_flagged():
    datasets = [_m1(5, 0.1, converged=False), _m1(15, 0.1), _m1(30, 0.1),
                solution("M4", 5), solution("M4", 15, converged=False), solution("M4", 30)]
    ds = sweep_metrics.sweep_dataset(datasets, SWEEP)
    assert list(ds["within_tolerance"].sel(model="M1").values) == [0, -1, 1]
    assert list(ds["within_tolerance"].sel(model="M4").values) == [1, 0, 1]
    assert str(ds["verdict"].sel(model="M1", value=5).values) == "not converged: diverged"
    assert "reference M4 not converged" in str(ds["verdict"].sel(model="M1", value=15).values)
    assert np.isnan(float(ds["control_rms_max"].sel(model="M1", value=5)))
    assert np.isnan(float(ds["cost"].sel(model="M4", value=15)))
    assert within_up_to(ds)["M1"] == (None, "5: not converged: diverged")


def test_missing_or_unplanned_solutions_refused():
    with pytest.raises(ValueError, match="no solution of M4 at 30"):
        sweep_metrics.sweep_dataset([_m1(5, 0.1), _m1(15, 0.1), _m1(30, 0.1),
                                     solution("M4", 5), solution("M4", 15)], SWEEP)
    with pytest.raises(ValueError, match="not a planned point"):
        sweep_metrics.sweep_dataset([_m1(7, 0.1)], SWEEP)


def test_figures_draw_every_sweep(tmp_path):
    a = sweep_metrics.sweep_dataset([_m1(5, 0.1), _m1(15, 0.4), _m1(30, 0.9, converged=False),
                                     solution("M4", 5), solution("M4", 15),
                                     solution("M4", 30)], SWEEP)
    b = sweep_metrics.sweep_dataset(
        [_m1(5, 0.3), _m1(15, 0.6), _m1(30, 0.7), solution("M4", 5),
         solution("M4", 15, converged=False), solution("M4", 30)], dict(SWEEP, name="hop2"))
    fig = sweep_report.map_figure([a, b])
    assert len(fig.axes) == 6
    labels = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"M1", "M4", "tolerance (0.5 deg RMS)"} <= labels
    assert any("not converged" in label for label in labels)
    fig = sweep_report.summary_figure([a, b])
    texts = [t.get_text() for ax in fig.axes for t in ax.get_yticklabels()]
    assert "within up to 15 m" in texts and "none within" not in texts
    assert "within up to 5 m" in texts                      # hop2: M1 0.6 deg at 15
    from rotorstudy.report.common import save_figure
    save_figure(fig, tmp_path / "s.png")
    assert (tmp_path / "s.png").stat().st_size > 0
