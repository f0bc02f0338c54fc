"""The solve stage: solve.run's dataset (docs/architecture.md §13), its failure records, warm starts, and the
maneuvers/solve configuration (schema, cross-references, slices, the runs rule all builds)."""
import copy
from pathlib import Path

import numpy as np
import pytest

from rotorstudy import io, solve
from rotorstudy.config import plan, validate_config
from rotorstudy.inputs import SolveInputs
from rotorstudy.errors import ConfigError
from rotorstudy.states import CONTROL_NAMES, STATE_NAMES
from rotorstudy.testing import synthetic_linear_dataset

from conftest import planned_run, raw_config, solve_planned, study_config

ROOT = Path(__file__).resolve().parents[1]
CI = raw_config("ci.yaml")
FULL = raw_config()


def cfg_with(**solve_overrides):
    cfg = copy.deepcopy(CI)
    cfg["solve"].update(solve_overrides)
    return cfg


@pytest.fixture(scope="module")
def hover_lin():
    return synthetic_linear_dataset(speed=0.0, flight="hover")


@pytest.fixture(scope="module")
def bobup_m1(hover_lin):
    return solve_planned(CI, "bobup", "M1", 40, 4, hover_lin)


def test_dataset_contract(bobup_m1, tmp_path):
    ds = bobup_m1
    assert set(ds.dims) >= {"time", "node", "iteration", "state", "control", "tracked"}
    assert ds.costate.dims == ("time", "state")          # costates labelled by their state
    assert ds.sizes["time"] == 40 * 4 + 1 and ds.sizes["node"] == 41
    assert list(ds.state.values) == list(STATE_NAMES[:12]) + ["x_CO"]
    assert list(ds.control.values) == list(CONTROL_NAMES)
    assert list(ds.tracked.values) == ["h"]
    for name in ("x", "costate", "u", "target", "residual", "step", "damping"):
        assert name in ds
    a = ds.attrs
    assert a["converged"] == 1 and a["reason"] == "converged" and a["start"] == "impulsive"
    assert (a["model"], a["ns"], a["ni"], a["maneuver"]) == ("M1", 40, 4, "bobup")
    for key in ("iterations", "cost", "seconds_per_iteration", "calls_per_iteration",
                "call_ratio"):
        assert np.isfinite(a[key])
    assert ds.sizes["iteration"] == a["iterations"] + 1
    # full states: the trim added back; the bob-up climbs 15 m above the trim altitude
    lin = synthetic_linear_dataset(speed=0.0)
    np.testing.assert_allclose(ds.x.isel(time=0).values[:12], lin.x_trim.values[:12], atol=1e-12)
    assert float(ds.x.sel(state="h").isel(time=-1)) == pytest.approx(
        float(lin.x_trim.sel(state="h")) + 15.0, abs=1e-8)
    assert float(ds.target.sel(tracked="h").isel(time=-1)) == pytest.approx(
        float(lin.x_trim.sel(state="h")) + 15.0)
    np.testing.assert_allclose(ds.u.isel(time=-1).values, lin.u_trim.values, atol=1e-3)
    assert float(np.abs(ds.hamiltonian_gradient).max()) < 1e-9
    assert a["cost"] == pytest.approx(float(ds.x.sel(state="x_CO").isel(time=-1)))
    # CF metadata everywhere, and the file round-trips
    run = planned_run(CI, "bobup", "M1", 40, 4)
    path = io.write_dataset(ds, tmp_path / "s.nc", config=run.provenance)
    back = io.read_dataset(path, expect_vars=("x", "costate", "u"), config_hash=run.config_hash)
    np.testing.assert_array_equal(back.x.values, ds.x.values)
    assert back.attrs["converged"] == 1


def test_the_solution_records_its_threads(hover_lin):
    """The wall times of a solution depend on its numba threads: the file says how many."""
    import numba
    before = numba.get_num_threads()
    try:
        ds = solve_planned(CI, "bobup", "M1", 20, 2, hover_lin, threads=1)
        assert ds.attrs["threads"] == 1 and numba.get_num_threads() == 1
        if numba.config.NUMBA_NUM_THREADS >= 2:
            assert solve_planned(CI, "bobup", "M1", 20, 2, hover_lin,
                                 threads=2).attrs["threads"] == 2
    finally:
        numba.set_num_threads(before)


def test_failures_still_make_flagged_datasets(hover_lin, tmp_path):
    ds = solve_planned(cfg_with(max_iterations=1), "bobup", "M1", 40, 4, hover_lin)
    assert ds.attrs["converged"] == 0 and ds.attrs["reason"] == "too many iterations"
    io.write_dataset(ds, tmp_path / "a.nc")
    bad = hover_lin.copy(deep=True)
    bad["A_M1"][0, 0] = 1e4
    ds = solve_planned(CI, "bobup", "M1", 4, 5, bad)
    assert ds.attrs["converged"] == 0 and ds.attrs["reason"] == "integration blew up"
    assert ds.attrs["failed_iteration"] == 0
    io.write_dataset(ds, tmp_path / "b.nc")
    nob = hover_lin.copy(deep=True)
    nob["B_M1"][:] = 0.0
    ds = solve_planned(CI, "bobup", "M1", 20, 2, nob)
    assert ds.attrs["converged"] == 0 and ds.attrs["reason"] == "singular Jacobian"
    io.write_dataset(ds, tmp_path / "c.nc")


def test_warm_start_from_file_and_m1_to_m2(bobup_m1, hover_lin, tmp_path):
    path = io.write_dataset(bobup_m1, tmp_path / "M1-NS40-NI4.nc")
    ds = solve_planned(CI, "bobup", "M1", 60, 4, hover_lin, start="warm:M1-NS40-NI4",
                       warm=io.read_dataset(path))
    assert ds.attrs["start"] == "warm:M1-NS40-NI4.nc" and ds.attrs["converged"] == 1
    assert ds.attrs["iterations"] <= bobup_m1.attrs["iterations"]
    # M2 from the M1 solution: rotor states from their quasi-static values
    m2 = solve_planned(CI, "bobup", "M2", 100, 6, hover_lin, warm=bobup_m1)
    cold = solve_planned(CI, "bobup", "M2", 100, 6, hover_lin)
    assert m2.attrs["converged"] == 1 and cold.attrs["converged"] == 1
    assert m2.attrs["iterations"] <= cold.attrs["iterations"]
    assert m2.attrs["cost"] == pytest.approx(cold.attrs["cost"], rel=1e-8)


def test_a_planned_start_that_did_not_converge_is_used_and_noted(bobup_m1, hover_lin):
    """A grid's warm start from a source that did not converge (a finite last iterate): the
    solve uses it as planned, and the file says the source did not converge; a converged
    source leaves no note."""
    bad = solve_planned(CI, "bobup", "M1", 40, 4, hover_lin, max_iterations=1)
    assert bad.attrs["converged"] == 0
    ds = solve_planned(CI, "bobup", "M1", 60, 4, hover_lin, start="warm:M1-NS40-NI4",
                       warm=bad)
    assert ds.attrs["start"] == "warm:M1-NS40-NI4.nc" and ds.attrs["converged"] == 1
    note = ds.attrs["start_note"]
    assert "warm:M1-NS40-NI4.nc did not converge (too many iterations)" in note
    assert "last iterate was used" in note
    good = solve_planned(CI, "bobup", "M1", 60, 4, hover_lin, start="warm:M1-NS40-NI4",
                         warm=bobup_m1)
    assert "start_note" not in good.attrs


def test_models_and_starts_checked(hover_lin, bobup_m1):
    run = planned_run(CI, "bobup", "M1", 10, 2)
    with pytest.raises(ValueError, match="model"):
        solve.solve_maneuver(run.maneuver, "M5", 10, 2, hover_lin, run.solver)
    with pytest.raises(ValueError, match="start"):
        planned_run(CI, "bobup", "M1", 10, 2, start="cold")
    warm_run = planned_run(CI, "bobup", "M1", 10, 2, start="warm:M1-NS40-NI4")
    with pytest.raises(ValueError, match="warm-start solution is missing"):
        solve.run(warm_run, SolveInputs(hover_lin))
    with pytest.raises(ValueError, match="given to an impulsive start"):
        solve.run(run, SolveInputs(hover_lin, warm=bobup_m1))


def test_solver_options_from_config():
    opts = planned_run(cfg_with(jacobian="fd", reuse=2, broyden=True), "bobup", "M1", 10,
                       2).solver.shooting_kwargs()
    assert opts["jacobian"] == "fd" and opts["reuse"] == 2 and opts["broyden"] is True
    assert opts["tol"] == CI["solve"]["tolerance"]


def test_continuation_options_from_config():
    """The schema's defaults: no continuation, a retry through 0.25, 0.5, 1 for M3 and M4 only
    (the linear models get none); a grids entry's keys replace the section's for its runs."""
    m1 = planned_run(CI, "bobup", "M1", 10, 2).solver
    m4 = planned_run(CI, "bobup", "M4", 10, 2).solver
    assert m1.continuation == (1.0,) and m1.retry == ()
    assert m4.continuation == (1.0,) and m4.retry == (0.25, 0.5, 0.75, 1.0)
    assert m1.retry_jacobian is None and m4.retry_jacobian == "exact"
    assert m4.for_retry().jacobian == "exact" and m4.jacobian == "segment_hessian"
    cfg = copy.deepcopy(CI)
    cfg["solve"]["continuation"] = {"retry": [0.5, 1.0], "retry_jacobian": "same"}
    cfg["solve"]["grids"] = [
        {"maneuver": "bobup", "model": ["M1", "M4"], "ns": 10, "ni": 2,
         "continuation": {"amplitude": [0.5, 1.0]}},
        {"maneuver": "slalom", "model": "M4", "ns": 10, "ni": 2, "continuation": {"retry": []}}]
    for key in ("ns_study", "ni_study", "start_study", "start_ns_study", "ns_solution_study"):
        cfg["solve"].pop(key, None)
    cfg.pop("sweeps", None)
    cfg.pop("select", None)
    cfg["aircraft"] = str(ROOT / cfg["aircraft"])
    p = plan(study_config_of(cfg))
    bob1, bob4 = p["solutions/bobup/M1-NS10-NI2"].solver, p["solutions/bobup/M4-NS10-NI2"].solver
    slalom = p["solutions/slalom/M4-NS10-NI2"].solver
    assert bob1.continuation == bob4.continuation == (0.5, 1.0)
    assert bob1.retry == () and bob4.retry == (0.5, 1.0)        # the section's retry kept
    assert bob4.retry_jacobian is None and bob4.for_retry() is bob4
    assert slalom.continuation == (1.0,) and slalom.retry == ()
    # the convergence studies never retry (they measure where a start converges); a grids run
    # that a start study reuses keeps its own
    ci = plan(study_config("ci.yaml"))
    assert ci["solutions/bobup/starts/M3-NS200-NI4-impulsive"].solver.retry == ()
    assert ci["solutions/bobup/M3-NS200-NI4"].study == "grids"
    assert ci["solutions/bobup/M3-NS200-NI4"].solver.retry == (0.25, 0.5, 0.75, 1.0)
    assert ci["solutions/slalom/M4-NS200-NI4"].solver.retry == (0.25, 0.5, 0.75, 1.0)
    # the continuation is part of what a solution depends on (its hash)
    assert p["solutions/bobup/M4-NS10-NI2"].provenance["solver"]["continuation"] == [0.5, 1.0]


def study_config_of(cfg):
    from rotorstudy.config import load_schema
    from rotorstudy.config.defaults import with_defaults

    validate_config(cfg, base_dir=ROOT)
    return with_defaults(cfg, load_schema("config"))


@pytest.mark.parametrize("cont, match", [
    ({"amplitude": [0.5, 0.25, 1.0]}, r"solve\.continuation\.amplitude: got \[0\.5, 0\.25, "
     r"1\.0\]; allowed: increasing fractions in \(0, 1\] ending in 1"),
    ({"amplitude": [0.25, 0.5]}, r"solve\.continuation\.amplitude: .*ending in 1"),
    ({"amplitude": []}, r"solve\.continuation\.amplitude"),
    ({"retry": [0.0, 1.0]}, r"solve\.continuation\.retry\[0\]: got 0\.0"),
    ({"retry": [0.5, 1.5]}, r"solve\.continuation\.retry\[1\]: got 1\.5"),
    ({"steps": 3}, r"solve\.continuation\.steps: unknown key"),
    ({"retry_jacobian": "newton"}, r"solve\.continuation\.retry_jacobian: got 'newton'; "
     r"allowed: one of: 'exact', 'segment_hessian', 'gauss_newton', 'fd', 'same'"),
])
def test_bad_continuation_is_refused_naming_the_key(cont, match):
    cfg = copy.deepcopy(CI)
    cfg["solve"]["continuation"] = cont
    with pytest.raises(ConfigError, match=match):
        validate_config(cfg, base_dir=ROOT)
    cfg = copy.deepcopy(CI)
    cfg["solve"]["grids"][0]["continuation"] = cont
    with pytest.raises(ConfigError, match=match.replace(r"solve\.continuation",
                                                        r"solve\.grids\[0\]\.continuation")):
        validate_config(cfg, base_dir=ROOT)


# ------------------------------------------------------------------------- configuration
def test_runs_of_the_committed_configs():
    runs = plan(study_config())
    keys = {(r.maneuver.name, r.model, r.ns, r.ni) for r in runs if r.study != "sweep"
            and "/starts/" not in r.key}
    assert len(keys) == len([r for r in runs if r.study != "sweep" and "/starts/" not in r.key])
    for man in ("bobup", "slalom", "turn"):
        for model in ("M1", "M2", "M3", "M4"):
            assert (man, model, 1500, 6) in keys
    assert {("slalom", "M3", ns, 6) for ns in (150, 300, 600, 1500)} <= keys
    assert {("bobup", "M1", ns, 6) for ns in (20, 30, 40, 50, 100, 200)} <= keys
    assert {("bobup", "M1", 50, ni) for ni in (2, 4, 6, 8)} <= keys
    ci = plan(validate_config(CI, base_dir=ROOT))
    assert {r.model for r in ci} == {"M1", "M2", "M3", "M4"}
    assert not ci["solutions/bobup/M1-NS100-NI4"].start.is_warm
    assert ci["solutions/turn/M1-NS200-NI4"].flight == "v60"
    assert ci["solutions/bobup/M1-NS200-NI4"].flight == "hover"
    # the start study: the grids run from M1 reuses its file, the others get their own
    assert [r.split("/")[-1] for r in runs.solutions("start_study")] == [
        "M3-NS1500-NI6-impulsive.nc", "M3-NS1500-NI6.nc", "M3-NS1500-NI6-M2-NS1500-NI6.nc"]
    assert runs.solutions("start_study")[1] == "results/solutions/bobup/M3-NS1500-NI6.nc"


def test_start_ns_study_runs_and_their_iteration_limit():
    """Every NS from every start; a start the grids run reuses that file; the study's own
    iteration limit reaches its solves; a file shared with the start study must have one limit."""
    p = plan(validate_config(CI, base_dir=ROOT))
    assert p.solutions("start_ns_study") == [
        "results/solutions/bobup/starts/M4-NS100-NI4-impulsive.nc",
        "results/solutions/bobup/starts/M4-NS100-NI4-M2-NS200-NI4.nc",
        "results/solutions/bobup/starts/M4-NS200-NI4-impulsive.nc",
        "results/solutions/bobup/M4-NS200-NI4.nc"]
    assert p["solutions/bobup/starts/M4-NS100-NI4-impulsive"].solver.max_iterations == 40
    assert p["solutions/bobup/starts/M3-NS200-NI4-impulsive"].solver.max_iterations == \
        CI["solve"]["start_study"]["max_iterations"]
    cfg = copy.deepcopy(CI)
    cfg["solve"]["start_ns_study"].update(model="M3", ns=[200], starts=["impulsive"])
    with pytest.raises(ConfigError, match=r"solve\.start_ns_study\.max_iterations"):
        validate_config(cfg, base_dir=ROOT)


def test_models_m3_m4_in_a_grid_are_built():
    cfg = copy.deepcopy(CI)
    cfg["solve"]["grids"].append({"maneuver": "bobup", "model": "M4", "ns": 1500, "ni": 6})
    p = plan(validate_config(cfg, base_dir=ROOT))
    assert p["solutions/bobup/M4-NS1500-NI6"].model == "M4"


@pytest.mark.parametrize("mutate, match", [
    (lambda c: c["maneuvers"]["bobup"].update(start="v80"), r"maneuvers\.bobup\.start"),
    (lambda c: c["solve"]["grids"][0].update(maneuver=["bobup", "loop"]),
     r"solve\.grids\[0\]\.maneuver: got 'loop'"),
    (lambda c: c["solve"]["ns_study"].update(maneuver="loop"), r"solve\.ns_study\.maneuver"),
    (lambda c: c["solve"]["grids"].append({"maneuver": "bobup", "model": "M1", "ns": 100,
                                            "ni": 4, "start": "warm:M2-NS10-NI4"}),
     "one start per solution file"),
    (lambda c: c["solve"]["grids"].append({"maneuver": "bobup", "model": "M2", "ns": 300,
                                            "ni": 4, "start": "warm:M1-NS999-NI4"}),
     r"add M1 NS999 NI4"),
    (lambda c: c["maneuvers"]["turn"].update(weights={"q": {"psi": -1.0}}),
     r"maneuvers\.turn\.weights\.q\.psi"),
    (lambda c: c["solve"].update(broyden=True, reuse=0), r"solve\.broyden"),
    (lambda c: c.update(select={"sweeps": ["loop"]}), r"select\.sweeps\[0\]: got 'loop'"),
])
def test_cross_reference_errors(mutate, match):
    cfg = copy.deepcopy(CI)
    mutate(cfg)
    with pytest.raises(ConfigError, match=match):
        validate_config(cfg, base_dir=ROOT)


def test_weights_and_terminal_overrides_reach_the_problem(hover_lin):
    cfg = copy.deepcopy(CI)
    cfg["maneuvers"]["bobup"]["weights"] = {"q": {"h": 60.0}, "r": {"delta_0": 1800.0}}
    cfg["maneuvers"]["bobup"]["terminal"] = ["h", "w", "u", "v"]
    validate_config(cfg, base_dir=ROOT)
    ds = solve_planned(cfg, "bobup", "M1", 40, 4, hover_lin)
    assert float(ds.q_weight.sel(reduced_state="h")) == 60.0
    assert float(ds.r_weight.sel(control="delta_0")) == 1800.0
    assert ds.attrs["terminal"] == "u v w h"
    assert ds.attrs["converged"] == 1


def test_amplitude_continuation_reaches_the_direct_solution(hover_lin, bobup_m1):
    """Continuation through half the bob-up height ends at the direct solution. For a linear
    model the solution nearly scales with the amplitude (only psi_dot in the cost, from the full
    state, is nonlinear), so the scaled start of the last step is close: measured residual
    3e-3, 2 iterations against the first step's 3."""
    cfg = cfg_with()
    ns, ni = int(bobup_m1.attrs["ns"]), int(bobup_m1.attrs["ni"])
    ds = solve_planned(cfg, "bobup", "M1", ns, ni, hover_lin, continuation=[0.5, 1.0])
    a = ds.attrs
    assert a["converged"] == 1 and a["continuation"] == "0.5 1"
    first, last = (int(v) for v in a["continuation_iterations"].split())
    assert last <= 2 < first
    assert a["cost"] == pytest.approx(bobup_m1.attrs["cost"], rel=1e-9)
    np.testing.assert_allclose(ds.u.values, bobup_m1.u.values, atol=1e-9)
    with pytest.raises(ValueError, match="continuation"):
        solve_planned(cfg, "bobup", "M1", ns, ni, hover_lin, continuation=[1.0, 0.5])


class _Scaled:
    """A manoeuvre stand-in that knows only its amplitude fraction."""

    def __init__(self, fraction=1.0):
        self.fraction = fraction

    def scaled(self, fraction):
        return _Scaled(self.fraction * fraction)


def _continue(monkeypatch, fails, steps=(0.25, 0.5, 0.75, 1.0), halvings=4):
    """solve._continuation over ``steps`` with a stand-in solve that fails where
    ``fails(fraction, last converged fraction)`` (3 iterations when it converges, 7 when it
    fails): its dataset and the calls made, ``(fraction, start's fraction, secant's older
    fraction)``."""
    import types

    import xarray as xr

    calls = []

    def fake(maneuver, model, ns, ni, linear, options, aircraft, warm=None, start_label=None,
             threads=None, trim_ds=None, start_scale=1.0, secant=None, second_order=True):
        f = maneuver.fraction
        assert second_order == (f == 1.0)         # the parity of the last step only
        last = warm.attrs.get("fraction", 0.0)
        ok = not fails(f, last)
        calls.append((f, last, secant[0].attrs.get("fraction") if secant else None))
        return xr.Dataset(attrs={"converged": int(ok), "iterations": 3 if ok else 7,
                                 "reason": "converged" if ok else "diverged",
                                 "message": "ok" if ok else "damping factor below 0.0001",
                                 **({"fraction": f} if ok else {})})

    monkeypatch.setattr(solve, "solve_maneuver", fake)
    run = types.SimpleNamespace(maneuver=_Scaled(), model="M4", ns=10, ni=4,
                                solver=types.SimpleNamespace(halvings=halvings))
    inputs = types.SimpleNamespace(linear=None, aircraft=None, trim=None)
    start = xr.Dataset(attrs={"converged": 1})
    return solve._continuation(run, inputs, start, "warm", list(steps), None), calls


def _near_singular(f, last):
    """Fails a step longer than 0.2 beyond 0.8, or one ending in [0.86, 0.9] (a singular point
    of the branch there)."""
    return f > 0.8 and f - last > 0.2 or 0.86 <= f <= 0.9


def test_continuation_halves_a_failed_step_and_goes_on(monkeypatch):
    ds, calls = _continue(monkeypatch, _near_singular)
    a = ds.attrs
    assert a["converged"] == 1 and a["amplitude_fraction"] == 1.0
    assert a["continuation"] == "0.25 0.5 0.75 1 0.875 0.8125 0.9375 1"
    assert a["continuation_path"] == "0.25 0.5 0.75 0.8125 0.9375 1"
    assert a["continuation_halved"] == "1 0.875"
    assert a["continuation_iterations"] == "3 3 3 7 7 3 3 3"
    assert a["iterations_total"] == 32
    # every try starts from the last converged solution, the secant through the two before it
    # (never from a failed solve); after 0.8125 the step doubles (0.0625 -> 0.125)
    assert [c[1] for c in calls] == [0.0, 0.25, 0.5, 0.75, 0.75, 0.75, 0.8125, 0.9375]
    assert [c[2] for c in calls][2:] == [0.25, 0.5, 0.5, 0.5, 0.75, 0.8125]


def test_continuation_never_retries_the_fraction_that_failed(monkeypatch):
    """The step doubles after a success only up to the fraction aimed at, so that halving it
    after a failure gives a shorter step: with every step longer than 0.1 to beyond 0.9 failing,
    0.75 -> 1 fails, 0.875 converges, 0.875 -> 1 fails, and the next try is 0.9375 (the doubled
    step 0.25, halved again, would have tried 1 once more)."""
    ds, calls = _continue(monkeypatch, lambda f, last: f > 0.9 and f - last > 0.1,
                          steps=(0.75, 1.0))
    assert ds.attrs["converged"] == 1
    assert [c[0] for c in calls] == [0.75, 1.0, 0.875, 1.0, 0.9375, 1.0]


def test_continuation_stops_when_its_halvings_are_used_up(monkeypatch):
    ds, _ = _continue(monkeypatch, _near_singular, halvings=1)
    a = ds.attrs
    assert a["converged"] == 0 and a["amplitude_fraction"] == 0.875
    assert a["message"] == ("continuation stopped at amplitude fraction 0.875 (last converged "
                            "0.75, the step halved 1 times): damping factor below 0.0001")
    assert a["continuation_halved"] == "1" and a["continuation_path"] == "0.25 0.5 0.75"
    ds, _ = _continue(monkeypatch, _near_singular, halvings=0)
    assert ds.attrs["message"] == ("continuation stopped at amplitude fraction 1: damping "
                                   "factor below 0.0001")
    assert "continuation_halved" not in ds.attrs


def test_a_listed_fraction_that_fails_is_passed(monkeypatch):
    """A singular point exactly at 0.75 (it fails from any start): the continuation passes it
    (0.625, then 0.875) instead of aiming at it until the halvings are used up."""
    ds, calls = _continue(monkeypatch, lambda f, last: abs(f - 0.75) < 1e-9)
    assert ds.attrs["converged"] == 1
    assert [c[0] for c in calls] == [0.25, 0.5, 0.75, 0.625, 0.875, 1.0]
    assert ds.attrs["continuation_path"] == "0.25 0.5 0.625 0.875 1"


def test_a_step_never_ends_on_a_fraction_that_failed(monkeypatch):
    """After 0.75 (everywhere) and 0.875 (from 0.625) fail, the halved step from 0.625 would end
    on 0.75 again: it is halved once more (0.6875). The last fraction, 1, is aimed at again
    after it failed (test_continuation_halves_a_failed_step_and_goes_on)."""
    ds, calls = _continue(monkeypatch, lambda f, last: abs(f - 0.75) < 1e-9 or (
        abs(f - 0.875) < 1e-9 and abs(last - 0.625) < 1e-9))
    assert ds.attrs["converged"] == 1
    assert [c[0] for c in calls] == [0.25, 0.5, 0.75, 0.625, 0.875, 0.6875, 0.8125, 1.0]
