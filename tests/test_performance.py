"""Task performance (rotorstudy.performance) on synthetic trajectories with known answers."""
import math

import numpy as np
import pytest
import xarray as xr

from rotorstudy.errors import ConfigError
from rotorstudy.performance import (
    ANGULAR_OUTPUTS, LEVELS, RESULT_COLUMNS, SHARE_DEFAULT, assess, assess_solution,
    performance_from_config, performance_problems,
)
from rotorstudy.states import REDUCED_NAMES


def entry(outputs, t_final=10.0, **perf):
    """A manoeuvre entry with a performance section (the manoeuvre's own keys do not matter)."""
    return {"type": "outputs", "start": "hover", "t_final": t_final,
            "performance": dict(perf, outputs=outputs)}


def levels(desired, adequate):
    return {"desired": desired, "adequate": adequate}


def spec_of(outputs, t_final=10.0, **perf):
    return performance_from_config("task", entry(outputs, t_final, **perf))


def run(spec, t, errors, name="h"):
    """Assess errors (value − target) given as arrays per output, targets non-zero so that a
    sign slip between value and target would show."""
    errors = errors if isinstance(errors, dict) else {name: errors}
    targets = {n: np.full_like(t, 3.0) for n in errors}
    values = {n: targets[n] + e for n, e in errors.items()}
    return assess(t, values, targets, spec)


def check(result, output, criterion, level):
    (row,) = [c for c in result.checks if (c.output, c.criterion, c.level)
              == (output, criterion, level)]
    return row


# ----------------------------------------------------------------------------- shares
def test_sine_crossing_a_band_has_the_closed_form_share():
    # e = A sin(ω t) over whole periods: |e| <= b for the share (2/π) arcsin(b/A) of the time
    amplitude, period = 2.0, 2.5
    spec = spec_of({"h": {"band": levels(1.0, math.sqrt(2.0))}})
    t = np.linspace(0.0, 10.0, 400_001)                      # four periods
    res = run(spec, t, amplitude * np.sin(2.0 * np.pi * t / period))
    (h,) = res.outputs
    assert h.share.desired == pytest.approx(2.0 / np.pi * np.arcsin(0.5), abs=1e-8)   # 1/3
    assert h.share.adequate == pytest.approx(0.5, abs=1e-8)  # arcsin(1/√2) = π/4
    assert h.max_error == pytest.approx(amplitude, abs=1e-6)
    assert res.verdict == "inadequate"                       # 1/3 and 1/2 are both below 0.9


def test_on_target_is_desired():
    spec = spec_of({"h": {"band": levels(1.0, 2.0), "final": levels(0.5, 1.0)},
                    "psi": {"band": levels(3.0, 6.0)}},
                   time_limit=levels(2.0, 4.0), window=[1.0, 9.0])
    t = np.linspace(0.0, 10.0, 101)
    res = run(spec, t, {"h": np.zeros_like(t), "psi": np.zeros_like(t)})
    assert res.verdict == "desired" and res.met("desired") and res.met("adequate")
    by_name = {o.name: o for o in res.outputs}
    assert (by_name["h"].share.desired, by_name["psi"].share.adequate) == (1.0, 1.0)
    assert by_name["h"].final_error == 0.0
    assert by_name["h"].entry_time.desired == 1.0            # the window's start
    assert res.settle_time.desired == 1.0


def test_leaving_the_desired_band_for_15_percent_is_adequate():
    # |e| > 1 on [2.5, 4.0] = 1.5 s of the 10 s window; peak 2 < adequate 3
    kinks_t = [0.0, 2.0, 3.0, 3.5, 4.5, 10.0]
    kinks_e = [0.0, 0.0, 2.0, 2.0, 0.0, 0.0]
    t = np.linspace(0.0, 10.0, 1001)
    spec = spec_of({"h": {"band": levels(1.0, 3.0)}})
    for sign in (1.0, -1.0):                                 # above and below the target alike
        res = run(spec, t, sign * np.interp(t, kinks_t, kinks_e))
        (h,) = res.outputs
        assert h.share.desired == pytest.approx(0.85, abs=1e-12)
        assert h.share.adequate == 1.0
        assert res.verdict == "adequate"
        assert not check(res, "h", "band", "desired").met
        assert check(res, "h", "band", "adequate").met
    # with share 0.8 the same trajectory is desired; with 0.86 it is not
    assert run(spec_of({"h": {"band": levels(1.0, 3.0)}}, share=0.8), t,
               np.interp(t, kinks_t, kinks_e)).verdict == "desired"
    assert run(spec_of({"h": {"band": levels(1.0, 3.0)}}, share=0.86), t,
               np.interp(t, kinks_t, kinks_e)).verdict == "adequate"


def test_a_final_value_outside_drops_the_level():
    t = np.linspace(0.0, 10.0, 201)
    spec = spec_of({"y_N": {"band": levels(2.0, 4.0), "final": levels(0.5, 1.0)}})
    ramp = np.clip((t - 8.0) / 2.0, 0.0, 1.0)                # 0 until 8 s, then to 1 at 10 s
    expected = {0.4: "desired", 0.8: "adequate", 1.2: "inadequate"}
    for end, verdict in expected.items():
        res = run(spec, t, end * ramp, "y_N")
        (y,) = res.outputs
        assert y.final_error == pytest.approx(end, abs=1e-12)
        assert y.share.desired == 1.0                        # the band alone would be desired
        assert res.verdict == verdict, end
    res = run(spec, t, -1.2 * ramp, "y_N")                   # the same below the target
    assert res.outputs[0].final_error == pytest.approx(-1.2) and res.verdict == "inadequate"


def test_a_time_limit_missed_by_a_known_margin():
    # e falls linearly from 2 at t = 0 to 0 at t = 8: it enters |e| <= 0.5 at 6 s, <= 1 at 4 s
    t = np.linspace(0.0, 10.0, 11)                           # samples 1 s apart
    e = np.clip(2.0 - 0.25 * t, 0.0, None)
    outputs = {"x_E": {"final": levels(0.5, 1.0)}}
    res = run(spec_of(outputs, time_limit=levels(5.0, 5.0)), t, e, "x_E")
    (x,) = res.outputs
    assert x.entry_time.desired == pytest.approx(6.0, abs=1e-12)
    assert x.entry_time.adequate == pytest.approx(4.0, abs=1e-12)
    limit = check(res, "all", "time_limit", "desired")
    assert limit.measured - limit.required == pytest.approx(1.0, abs=1e-12)   # 1 s late
    assert not limit.met and check(res, "all", "time_limit", "adequate").met
    assert res.verdict == "adequate"
    assert run(spec_of(outputs, time_limit=levels(6.0, 6.0)), t, e, "x_E").verdict == "desired"
    assert run(spec_of(outputs, time_limit=levels(3.0, 3.9)), t, e,
               "x_E").verdict == "inadequate"


def test_the_time_limit_is_measured_to_the_final_target_not_the_moving_one():
    """A reposition tracked exactly: the target ramps from 0 to 10 m on [0, 5] s and the value
    follows it with no error. It is within the 1 m final band of the end point (10 m) from
    4.5 s, within 2 m from 4 s, not from the start (the error to the moving target is zero
    throughout); a value lagging the target by 1 s enters at 5.5 s and 5 s."""
    t = np.linspace(0.0, 10.0, 101)
    target = np.clip(2.0 * t, 0.0, 10.0)
    spec = spec_of({"y_N": {"final": levels(1.0, 2.0)}}, time_limit=levels(5.0, 6.0))
    exact = assess(t, {"y_N": target}, {"y_N": target}, spec)
    (y,) = exact.outputs
    assert y.final_error == 0.0 and y.max_error == 0.0
    assert y.entry_time.desired == pytest.approx(4.5, abs=1e-12)
    assert y.entry_time.adequate == pytest.approx(4.0, abs=1e-12)
    assert exact.settle_time.desired == pytest.approx(4.5, abs=1e-12)
    assert exact.verdict == "desired"
    late = assess(t, {"y_N": np.clip(2.0 * (t - 1.0), 0.0, 10.0)}, {"y_N": target}, spec)
    assert late.outputs[0].entry_time.desired == pytest.approx(5.5, abs=1e-12)
    assert late.outputs[0].entry_time.adequate == pytest.approx(5.0, abs=1e-12)
    assert late.verdict == "adequate"                 # 0.5 s past the desired 5 s, inside 6 s


def test_entry_for_good_is_the_last_entry():
    # inside from 1 s to 3 s, out again until 6 s, inside from 7 s: it enters for good at 7 s
    t = np.array([0.0, 1.0, 3.0, 4.0, 6.0, 7.0, 10.0])
    e = np.array([2.0, 0.0, 0.0, 2.0, 2.0, 0.0, 0.0])
    res = run(spec_of({"h": {"final": levels(1.0, 1.5)}}, time_limit=levels(7.0, 8.0)), t, e)
    (h,) = res.outputs
    assert h.entry_time.desired == pytest.approx(6.5, abs=1e-12)    # |e| = 1 half way 6 -> 7
    assert h.entry_time.adequate == pytest.approx(6.25, abs=1e-12)
    assert res.settle_time.desired == pytest.approx(6.5, abs=1e-12)
    assert res.verdict == "desired"
    e[-1] = 1.2                                              # outside the desired band at the end
    res = run(spec_of({"h": {"final": levels(1.0, 1.5)}}, time_limit=levels(7.0, 8.0)), t, e)
    assert math.isnan(res.outputs[0].entry_time.desired)
    assert math.isnan(res.settle_time.desired)
    assert not check(res, "all", "time_limit", "desired").met
    assert res.verdict == "adequate"


def test_shares_are_exact_for_a_piecewise_linear_signal_whatever_its_sampling():
    rng = np.random.default_rng(32)
    kinks_t = np.array([0.0, 1.3, 2.0, 4.1, 5.0, 6.7, 8.2, 10.0])
    kinks_e = np.array([0.0, 1.7, -0.4, -2.6, 0.9, 0.9, -1.2, 0.1])
    spec = spec_of({"phi": {"band": levels(1.0, 2.0), "final": levels(0.05, 0.3)}},
                   window=[0.5, 9.5])
    base = run(spec, kinks_t, np.radians(kinks_e), "phi")
    extra = np.sort(np.concatenate([kinks_t, rng.uniform(0.0, 10.0, 997)]))
    dense = run(spec, extra, np.radians(np.interp(extra, kinks_t, kinks_e)), "phi")
    # the closed form, from the crossings of |e| = 1 deg and 2 deg on each straight piece
    def inside(b):
        total = 0.0
        for (t0, t1), (e0, e1) in zip(zip(kinks_t[:-1], kinks_t[1:]),
                                      zip(kinks_e[:-1], kinks_e[1:])):
            if e1 == e0:                                     # the flat piece
                total += (min(t1, 9.5) - max(t0, 0.5)) * (abs(e0) <= b)
                continue
            lo, hi = sorted(((-b - e0) / (e1 - e0), (b - e0) / (e1 - e0)))
            a, c = t0 + max(lo, 0.0) * (t1 - t0), t0 + min(hi, 1.0) * (t1 - t0)
            a, c = max(a, 0.5), min(c, 9.5)                  # the window
            total += max(c - a, 0.0)
        return total / 9.0
    for level, b in zip(LEVELS, (1.0, 2.0)):
        assert base.outputs[0].share.get(level) == pytest.approx(inside(b), abs=1e-12)
        assert dense.outputs[0].share.get(level) == pytest.approx(inside(b), abs=1e-12)
    # at 9.5 s e = -1.2 + 1.3 (1.3 / 1.8) = -0.261 deg: outside the desired final band (never
    # enters it), inside the adequate one from where e rises through -0.3 deg on [8.2, 10]
    assert base.outputs[0].final_error == pytest.approx(-1.2 + 1.3 * 1.3 / 1.8, abs=1e-12)
    assert math.isnan(base.outputs[0].entry_time.desired)
    assert math.isnan(dense.outputs[0].entry_time.desired)
    enter = 8.2 + (1.2 - 0.3) / 1.3 * 1.8
    assert base.outputs[0].entry_time.adequate == pytest.approx(enter, abs=1e-12)
    assert dense.outputs[0].entry_time.adequate == pytest.approx(enter, abs=1e-12)
    # |e| > 2 deg for 0.727 s of the 9 s window (share 0.919 >= 0.9), inside the adequate final
    # band at the end: adequate; the desired band (share < 0.9) and final band fail
    assert inside(2.0) == pytest.approx(1.0 - (0.6 / 2.2 * 2.1 + 0.6 / 3.5 * 0.9) / 9.0)
    assert base.verdict == dense.verdict == "adequate"


def test_units_a_deg_band_on_psi():
    t = np.linspace(0.0, 10.0, 11)
    err = {"psi": np.full_like(t, np.radians(2.0))}          # 2 deg off, as rad
    res = run(spec_of({"psi": {"band": levels(3.0, 6.0)}}), t, err)
    assert res.outputs[0].unit == "deg" and res.verdict == "desired"
    assert res.outputs[0].final_error == pytest.approx(2.0, abs=1e-12)       # reported in deg
    assert run(spec_of({"psi": {"band": levels(1.0, 3.0)}}), t, err).verdict == "adequate"
    assert run(spec_of({"psi": {"band": levels(0.5, 1.0)}}), t, err).verdict == "inadequate"
    # the manoeuvre gives psi in rad: the same bounds are now 1 and 3 rad
    rad = entry({"psi": {"band": levels(0.03, 0.04)}})
    rad["outputs"] = {"psi": {"ramp": {"t_start": 1, "t_end": 5, "change": 1.0},
                              "angle_unit": "rad"}}
    res = run(performance_from_config("task", rad), t, err)
    assert res.outputs[0].unit == "rad" and res.verdict == "adequate"   # 0.0349 rad
    # a user type's top-level angle_unit applies to its tracked state; rates are per second
    user = dict(entry({"psi_dot": {"band": levels(1.0, 2.0)}}), tracked="psi_dot",
                angle_unit="rad")
    assert performance_from_config("task", user).outputs[0].unit == "rad s-1"
    assert spec_of({"psi_dot": {"band": levels(1.0, 2.0)}}).outputs[0].unit == "deg s-1"
    assert spec_of({"u": {"band": levels(1.0, 2.0)}}).outputs[0].unit == "m s-1"
    assert set(ANGULAR_OUTPUTS) == {"p", "q", "psi_dot", "phi", "theta", "psi"}


# ----------------------------------------------------------------------------- the spec
def test_defaults_and_order():
    spec = spec_of({"h": {"band": levels(1, 2)}, "psi": {"final": levels(3, 6)}}, t_final=14.0)
    assert spec.window == (0.0, 14.0) and spec.share == SHARE_DEFAULT == 0.9
    assert spec.time_limit is None
    assert spec.output_names == ("psi", "h")                 # REDUCED_NAMES order
    assert spec.outputs[1].band.desired == 1.0 and isinstance(spec.outputs[1].band.desired, float)
    assert performance_from_config("task", {"type": "bobup"}) is None        # no performance
    # a built-in type's t_final may come from its defaults
    spec = performance_from_config("bobup", {"type": "bobup", "performance": {
        "outputs": {"h": {"final": levels(0.9, 1.8)}}}}, t_final=10.0)
    assert spec.window == (0.0, 10.0)


BAD = [
    ({"h": {"band": levels(-1.0, 2.0)}}, {},
     "maneuvers.task.performance.outputs.h.band.desired: got -1.0; allowed: a number > 0 [m]"),
    ({"h": {"band": levels(np.float64(2.0), np.float64(1.5))}}, {},
     "maneuvers.task.performance.outputs.h.band.adequate: got 1.5; allowed: a number >= desired "
     "= 2.0 [m] (the adequate band is at least as wide as the desired one)"),
    ({"psi": {"final": {"desired": 3.0}}}, {},
     "maneuvers.task.performance.outputs.psi.final.adequate: missing; required, a number > 0 "
     "[deg]"),
    ({"h": {"band": levels(1.0, 2.0)}}, {"window": [0.0, 20.0]},
     "maneuvers.task.performance.window: got [0.0, 20.0]; allowed: [start, end] with 0 <= start "
     "< end <= t_final = 10.0 [s]"),
    ({"h": {"band": levels(1.0, 2.0)}}, {"window": [5, 5]},
     "maneuvers.task.performance.window: got [5, 5]; allowed: [start, end] with 0 <= start < end "
     "<= t_final = 10.0 [s]"),
    ({"h": {"band": levels(1.0, 2.0)}}, {"share": 1.5},
     "maneuvers.task.performance.share: got 1.5; allowed: a number > 0 and <= 1 (the share of "
     "the window inside a band needed for its level)"),
    ({"h": {"final": levels(1.0, 2.0)}}, {"window": [1.0, 8.0], "time_limit": levels(0.5, 7.0)},
     "maneuvers.task.performance.time_limit.desired: got 0.5; allowed: a time in the window "
     "[1.0, 8.0] [s]"),
    ({"h": {"final": levels(1.0, 2.0)}}, {"time_limit": levels(6.0, 5.0)},
     "maneuvers.task.performance.time_limit.adequate: got 5.0; allowed: a number >= desired = "
     "6.0 [s] (the adequate time limit is not earlier than the desired one)"),
    ({"h": {"band": levels(1.0, 2.0)}}, {"time_limit": levels(5.0, 6.0)},
     "maneuvers.task.performance.time_limit: got {'desired': 5.0, 'adequate': 6.0}; allowed: a "
     "time limit only with a final band on at least one output (it is the time by which every "
     "final band is reached for good)"),
    ({"r": {"band": levels(1.0, 2.0)}}, {},
     "maneuvers.task.performance.outputs.r: unknown output; allowed: one of "
     + ", ".join(REDUCED_NAMES)),
    ({"h": {"band": levels(1.0, 2.0), "rate": levels(1, 2)}}, {},
     "maneuvers.task.performance.outputs.h.rate: unknown key; allowed keys here: band, final"),
    ({"h": {}}, {},
     "maneuvers.task.performance.outputs.h: got {}; allowed: a mapping with band and / or "
     "final, each {desired: .., adequate: ..}"),
    ({"h": {"band": levels(True, 2.0)}}, {},
     "maneuvers.task.performance.outputs.h.band.desired: got True; allowed: a number > 0 [m]"),
    ({}, {},
     "maneuvers.task.performance.outputs: got {}; allowed: a mapping of reduced states (at least "
     "one) to their band and / or final bounds"),
    ({"h": {"band": levels(1.0, 2.0)}}, {"tolerance": 0.1},
     "maneuvers.task.performance.tolerance: unknown key; allowed keys here: window, share, "
     "time_limit, outputs"),
]


@pytest.mark.parametrize("outputs, perf, message", BAD)
def test_spec_errors_name_the_key_in_plain_numbers(outputs, perf, message):
    with pytest.raises(ConfigError) as err:
        spec_of(outputs, **perf)
    assert str(err.value) == message
    assert "np." not in str(err.value) and "array(" not in str(err.value)
    assert performance_problems("task", entry(outputs, **perf)) == [message]


def test_every_problem_at_once_and_the_manoeuvre_keys():
    bad = entry({"h": {"band": levels(-1.0, 2.0)}, "psi": {"band": levels(3.0, 1.0)}},
                share=0.0)
    problems = performance_problems("task", bad)
    assert len(problems) == 3
    assert problems[0].startswith("maneuvers.task.performance.share: got 0.0;")
    with pytest.raises(ConfigError) as err:
        performance_from_config("task", bad)
    assert str(err.value).splitlines() == problems
    missing = {"type": "bobup", "performance": {"outputs": {"h": {"band": levels(1, 2)}}}}
    assert performance_problems("bobup", missing) == [
        "maneuvers.bobup.t_final: got None; allowed: a number > 0 [s] (the horizon the "
        "performance window lies in)"]
    unit = entry({"psi": {"band": levels(3.0, 6.0)}})
    unit["outputs"] = {"psi": {"table": [[0, 0], [5, 10]], "angle_unit": "grad"}}
    assert performance_problems("task", unit) == [
        "maneuvers.task.outputs.psi.angle_unit: got 'grad'; allowed: one of deg, rad"]
    assert performance_problems("task", {"type": "bobup"}) == []
    assert performance_problems("task", dict(entry({}), performance=[1, 2])) == [
        "maneuvers.task.performance: got [1, 2]; allowed: a mapping with the keys window, share, "
        "time_limit, outputs"]


# ----------------------------------------------------------------------------- results
def test_rows_and_netcdf_attributes(tmp_path):
    spec = spec_of({"h": {"band": levels(1.0, 2.0), "final": levels(0.5, 1.0)},
                    "psi": {"band": levels(3.0, 6.0)}}, time_limit=levels(8.0, 9.0))
    t = np.linspace(0.0, 10.0, 101)
    res = run(spec, t, {"h": np.interp(t, [0, 9, 10], [0.0, 0.0, 0.7]),
                        "psi": np.radians(np.full_like(t, 4.0))})
    assert res.verdict == "adequate"       # psi 4 deg > 3 deg all along; h ends 0.7 > 0.5
    rows = res.rows()
    assert all(tuple(r) == RESULT_COLUMNS for r in rows)
    assert len(rows) == 2 * (2 + 1) + 2    # psi band, h band + final, time limit, per level
    assert all(type(r[k]) in (str, float, bool) for r in rows for k in r)
    attrs = res.attrs()
    assert attrs["performance_verdict"] == "adequate"
    assert attrs["performance_psi_share_desired"] == 0.0
    assert attrs["performance_psi_share_adequate"] == 1.0
    assert attrs["performance_h_final_error"] == pytest.approx(0.7)
    assert attrs["performance_psi_unit"] == "deg" and attrs["performance_outputs"] == "psi h"
    assert math.isnan(attrs["performance_h_entry_time_desired"])
    assert attrs["performance_settle_time_adequate"] == 0.0   # 0.7 is inside 1.0 throughout
    assert attrs["performance_desired_met"] == 0.0 and attrs["performance_adequate_met"] == 1.0
    assert all(type(v) in (str, float) for v in attrs.values())
    path = tmp_path / "p.nc"
    xr.Dataset(attrs=attrs).to_netcdf(path)
    with xr.open_dataset(path) as back:
        for key, value in attrs.items():
            if isinstance(value, float) and math.isnan(value):
                assert math.isnan(back.attrs[key])
            else:
                assert back.attrs[key] == value, key


def test_assess_solution_reads_the_reduced_vector():
    t = np.linspace(0.0, 10.0, 51)
    target = np.zeros((t.size, len(REDUCED_NAMES)))
    target[:, REDUCED_NAMES.index("h")] = 5.0 * t
    achieved = target.copy()
    achieved[:, REDUCED_NAMES.index("h")] += np.interp(t, [0, 2, 3, 10], [0, 0, 2.0, 2.0])
    ds = xr.Dataset({"reduced": (("time", "reduced_state"), achieved),
                     "reduced_target": (("time", "reduced_state"), target)},
                    coords={"time": t, "reduced_state": list(REDUCED_NAMES)})
    spec = spec_of({"h": {"band": levels(1.0, 3.0)}})
    res = assess_solution(ds, spec)
    assert res.outputs[0].share.desired == pytest.approx(0.25, abs=1e-12)   # inside until 2.5 s
    assert res.verdict == "adequate"
    assert assess_solution(ds.transpose("reduced_state", "time"), spec) == res


def test_bad_trajectories_are_refused():
    spec = spec_of({"h": {"band": levels(1.0, 2.0)}})
    t = np.linspace(0.0, 9.0, 10)
    with pytest.raises(ValueError, match=r"window \[0.0, 10.0\] s is not inside the "
                                         r"trajectory's time \[0.0, 9.0\] s"):
        assess(t, {"h": t}, {"h": t}, spec)
    t = np.linspace(0.0, 10.0, 11)
    with pytest.raises(ValueError, match="values has no entry 'h'"):
        assess(t, {"psi": t}, {"h": t}, spec)
    with pytest.raises(ValueError, match=r"targets\['h'\] must be finite values on time"):
        assess(t, {"h": t}, {"h": t[:5]}, spec)
    with pytest.raises(ValueError, match="strictly increasing"):
        assess(t[::-1], {"h": t}, {"h": t}, spec)
    # the end of a solution's grid may miss t_final by a rounding error
    t = np.linspace(0.0, 10.0 - 1e-12, 11)
    assert assess(t, {"h": t}, {"h": t}, spec).verdict == "desired"


# ----------------------------------------------------------------------------- the schema
def test_the_schema_fragment_agrees_with_the_constructor():
    from rotorstudy.config.schema import load_schema, schema_problems

    load_schema("performance")                               # a valid Draft 2020-12 schema
    good = entry({"psi": {"band": levels(3.0, 6.0), "final": levels(3.0, 6.0)},
                  "h": {"band": levels(1.0, 1.5)}}, t_final=14.0,
                 window=[0.0, 14.0], share=0.9, time_limit=levels(10.0, 12.0))
    assert schema_problems(good["performance"], "performance") == []
    assert performance_from_config("task", good) is not None
    prefix = "maneuvers.task.performance"
    for outputs, perf, _ in BAD:
        doc = entry(outputs, **perf)["performance"]
        schema = schema_problems(doc, "performance", prefix=prefix)
        python = performance_problems("task", entry(outputs, **perf))
        assert python, outputs
        # what the schema can see, it refuses too (the cross-field rules -- adequate against
        # desired, window against t_final, time limits against the window and the final
        # bands -- are the constructor's alone)
        cross_field = any(s in python[0] for s in ("at least as wide", "not earlier",
                                                   "t_final", "time limit only", "in the window"))
        if not cross_field:
            assert schema, python
    assert schema_problems({"outputs": {"h": {"band": levels(-1.0, 2.0)}}}, "performance",
                           prefix=prefix) == [
        f"{prefix}.outputs.h.band.desired: got -1.0; allowed: a number > 0 and <= 1e+06 "
        "(desired band half-width (at most adequate) [output's config unit])"]


# ----------------------------------------------------------------------------- on a solve
def test_on_a_solved_bobup_the_terminal_constraint_meets_the_final_band():
    """The library's bob-up standards on an M1 solution of the synthetic linear model (the
    solver's test model, not the Bo-105: only what holds for any converged solve is checked)."""
    from pathlib import Path

    import yaml
    from conftest import solve_planned, study_config

    from rotorstudy.testing import synthetic_linear_dataset

    root = Path(__file__).resolve().parents[1]
    cfg = study_config("ci.yaml")
    bobup = yaml.safe_load((root / "config" / "maneuvers" / "bobup.yaml").read_text())
    ds = solve_planned(cfg, "bobup", "M1", 40, 4,
                       synthetic_linear_dataset(speed=0.0, flight="hover"))
    assert ds.attrs["converged"]
    spec = performance_from_config("bobup", bobup["maneuvers"]["bobup"])
    res = assess_solution(ds, spec)
    by_name = {o.name: o for o in res.outputs}
    # h has a weight, so the solve constrains h(t_f) to the target (docs/architecture.md): the final
    # error is the solver's, far inside the +-3 ft band, and met at both levels
    assert abs(by_name["h"].final_error) < 1e-6
    assert check(res, "h", "final", "desired").met
    assert 0.0 <= by_name["x_E"].share.desired <= by_name["x_E"].share.adequate <= 1.0
    # the result is the same as assess() on the reduced vector taken by hand
    i = list(ds["reduced_state"].values).index("h")
    by_hand = assess(ds["time"].values, {"h": ds["reduced"].values[:, i]},
                     {"h": ds["reduced_target"].values[:, i]},
                     performance_from_config("bobup", {"t_final": 10.0, "performance": {
                         "outputs": {"h": {"final": levels(0.9144, 1.8288)}}}}))
    assert by_hand.outputs[0].final_error == by_name["h"].final_error
