"""The model-selection sweeps' numbers: each model's difference to the reference at each point.

From the solution files of one sweep (``results/sweeps/{sweep}/{model}-{value}.nc``, written by
:func:`rotorstudy.sweep.run_point`), :func:`sweep_dataset` builds ``results/sweeps/{sweep}.nc``,
dimensions (model, value):

- per solve: ``converged``, ``reason``, ``start``, ``iterations``, the cost ``J`` [s] and its
  relative difference to the reference's, ``seconds`` (the solve's wall time, the sum over its
  Newton iterations after JIT warm-up, without process start-up) [s] and the numba
  ``threads`` it ran on;
- against the reference model at the same point (M4 unless the sweep says otherwise), the RMS
  over the horizon (trapezoidal, :func:`rms_and_peak`) and the peak of the difference of each
  control [deg] (``control_rms``, ``control_peak``), of the tracked outputs
  (``tracked_rms``, ``tracked_peak``, in ``tracked_unit``: m, deg, deg/s) and of the attitudes
  phi, theta, psi [deg] (``attitude_rms``, ``attitude_peak``); and each model's own tracking
  error against the target (``tracking_error_rms``, ``tracking_error_peak``);
- the verdict at the configured tolerance (``within_tolerance``: 1 within, 0 not, -1 not
  judged because the reference did not converge; ``verdict`` in words).

A model's differences are NaN where it or the reference did not converge: a non-converged
iterate is not a solution, and its numbers never pass for one.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import xarray as xr

from ..states import CONTROL_NAMES
from .common import attr, is_converged, load, model_of
from .series import PLOT_UNITS, RAD2DEG

__all__ = ["ATTITUDES", "OUTPUTS", "rms_and_peak", "difference_metrics", "sweep_dataset",
           "within_up_to", "sweep_rows"]

#: the attitudes compared (full Euler angles, 3-2-1)
ATTITUDES = ("phi", "theta", "psi")
#: the tracked output a manoeuvre type is judged by (the quantity its amplitude prescribes)
OUTPUTS = {"bobup": "h", "slalom": "y_N", "turn": "psi"}


# --------------------------------------------------------------------------------- metrics
def rms_and_peak(t, d):
    """RMS over the horizon and peak of a difference history.

    Parameters
    ----------
    t : array_like, shape (K,)
        Times [s], increasing.
    d : array_like, shape (K,) or (K, M)
        Differences (any unit), one column per quantity.

    Returns
    -------
    rms, peak : float or numpy.ndarray (M,)
        ``sqrt(∫ d² dt / (t[-1] - t[0]))`` by the trapezoidal rule, and ``max |d|``, in the unit
        of ``d``; NaN for a column with a non-finite value.
    """
    t = np.asarray(t, dtype=float)
    d = np.asarray(d, dtype=float)
    span = t[-1] - t[0]
    sq = d ** 2
    integral = np.sum(0.5 * (sq[1:] + sq[:-1]) * np.diff(t).reshape((-1,) + (1,) * (d.ndim - 1)),
                      axis=0)
    rms = np.sqrt(integral / span)
    peak = np.max(np.abs(d), axis=0)
    bad = ~np.all(np.isfinite(d), axis=0)
    return np.where(bad, np.nan, rms), np.where(bad, np.nan, peak)


def _on(t_ref, ds, values):
    """``values`` (on ``ds``'s time grid, columns) on ``t_ref`` (the same grid: unchanged)."""
    t = ds["time"].values.astype(float)
    if t.shape == t_ref.shape and np.allclose(t, t_ref, rtol=0, atol=1e-12):
        return values
    return np.column_stack([np.interp(t_ref, t, values[:, c]) for c in range(values.shape[1])])


def _plot_factor(ds, name):
    """Factor from SI to plot units of a reduced state (``reduced_unit``), and the plot unit."""
    si = "1"
    if "reduced_unit" in ds:
        units = dict(zip([str(s) for s in ds["reduced_state"].values],
                         [str(u) for u in ds["reduced_unit"].values]))
        si = units.get(name, "1")
    unit, factor = PLOT_UNITS.get(si, (si, 1.0))
    return factor, unit


def tracked_names(ds):
    """The tracked outputs of a solution (its ``tracked`` coordinate) as strings."""
    return [str(s) for s in ds["tracked"].values]


def difference_metrics(ds, ref):
    """The differences of one solution to the reference solution at the same point.

    Parameters
    ----------
    ds, ref : xarray.Dataset
        Two solution files of the same manoeuvre (:mod:`rotorstudy.solution`); ``ref``'s time
        grid is used (``ds`` is interpolated linearly onto it if its grid differs).

    Returns
    -------
    dict
        ``control_rms``, ``control_peak`` (4, deg), ``attitude_rms``, ``attitude_peak``
        (3, deg), ``tracked_rms``, ``tracked_peak`` (per tracked output, plot units),
        ``tracking_error_rms``, ``tracking_error_peak`` (``ds`` against its target, plot
        units); NaN where either did not converge (the tracking error: where ``ds`` did not).
    """
    t = ref["time"].values.astype(float)
    names = tracked_names(ref)
    factors = np.array([_plot_factor(ref, n)[0] for n in names])
    both = is_converged(ds) and is_converged(ref)
    out = {}
    u = _on(t, ds, ds["u"].sel(control=list(CONTROL_NAMES)).values)
    pairs = {
        "control": (u, ref["u"].sel(control=list(CONTROL_NAMES)).values, RAD2DEG),
        "attitude": (_on(t, ds, ds["x"].sel(state=list(ATTITUDES)).values),
                     ref["x"].sel(state=list(ATTITUDES)).values, RAD2DEG),
        "tracked": (_on(t, ds, ds["reduced"].sel(reduced_state=names).values),
                    ref["reduced"].sel(reduced_state=names).values, factors),
    }
    for key, (a, b, factor) in pairs.items():
        rms, peak = rms_and_peak(t, (a - b) * factor)
        out[f"{key}_rms"] = rms if both else np.full(rms.shape, np.nan)
        out[f"{key}_peak"] = peak if both else np.full(peak.shape, np.nan)
    own_t = ds["time"].values.astype(float)
    err = (ds["reduced"].sel(reduced_state=names).values
           - ds["reduced_target"].sel(reduced_state=names).values) * factors
    rms, peak = rms_and_peak(own_t, err)
    ok = is_converged(ds)
    out["tracking_error_rms"] = rms if ok else np.full(rms.shape, np.nan)
    out["tracking_error_peak"] = peak if ok else np.full(peak.shape, np.nan)
    return out


# --------------------------------------------------------------------------------- the file
def _var(dims, data, units, long_name, **extra):
    return xr.Variable(dims, data, {"units": units, "long_name": long_name, **extra})


def _verdict(row, sweep, output, unit):
    """``(within_tolerance, verdict)`` of one solve (``row``: its numbers)."""
    tol = sweep["tolerance"]
    if not row["converged"]:
        return 0, f"not converged: {row['reason']}"
    if not row["reference_converged"]:
        return -1, f"not judged: reference {sweep.get('reference', 'M4')} not converged"
    if row["control_rms_max"] > tol["control_rms_deg"]:
        return 0, (f"control RMS {row['control_rms_max']:.3g} deg > "
                   f"{tol['control_rms_deg']:g} deg")
    limit = tol.get("tracked_rms")
    if limit is not None and row["output_rms"] > limit:
        return 0, f"{output} RMS {row['output_rms']:.3g} {unit} > {limit:g} {unit}"
    return 1, "within"


def _by_point(datasets, sweep):
    """``{(model, value index): dataset}``, every planned solve exactly once."""
    values = [float(v) for v in sweep["values"]]
    found = {}
    for ds in datasets:
        model, value = model_of(ds), float(attr(ds, "sweep_value", np.nan))
        hits = [i for i, v in enumerate(values) if np.isclose(v, value, rtol=1e-12, atol=0)]
        if model not in sweep["models"] or not hits:
            raise ValueError(f"sweep {sweep['name']}: a solution of {model} at {value!r} is "
                             "not a planned point")
        if (model, hits[0]) in found:
            raise ValueError(f"sweep {sweep['name']}: two solutions of {model} at {value!r}")
        found[(model, hits[0])] = ds
    missing = [(m, v) for m in sweep["models"] for i, v in enumerate(values)
               if (m, i) not in found]
    if missing:
        raise ValueError(f"sweep {sweep['name']}: no solution of " + ", ".join(
            f"{m} at {v:g}" for m, v in missing))
    return found


def _arrays(found, sweep, names):
    """Every number of the sweep file as arrays (model, value[, component])."""
    models, nv = list(sweep["models"]), len(sweep["values"])
    reference = sweep.get("reference", "M4")
    sizes = {"control": len(CONTROL_NAMES), "attitude": len(ATTITUDES), "tracked": len(names),
             "tracking_error": len(names)}
    arr = {f"{k}_{s}": np.full((len(models), nv, n), np.nan)
           for k, n in sizes.items() for s in ("rms", "peak")}
    scalars = ("converged", "reference_converged", "iterations", "cost", "cost_difference",
               "seconds", "seconds_per_iteration", "threads")
    arr.update({k: np.full((len(models), nv), np.nan) for k in scalars})
    text = {k: np.empty((len(models), nv), dtype=object) for k in ("reason", "start")}
    for (model, j), ds in found.items():
        i, ref = models.index(model), found[(reference, j)]
        for key, values in difference_metrics(ds, ref).items():
            arr[key][i, j] = values
        a = {k: attr(ds, k) for k in ("iterations", "cost", "seconds_per_iteration")}
        arr["converged"][i, j] = int(is_converged(ds))
        arr["reference_converged"][i, j] = int(is_converged(ref))
        arr["iterations"][i, j] = a["iterations"]
        arr["cost"][i, j] = a["cost"] if is_converged(ds) else np.nan
        ref_cost = float(attr(ref, "cost")) if is_converged(ref) else np.nan
        arr["cost_difference"][i, j] = (arr["cost"][i, j] - ref_cost) / ref_cost
        arr["seconds"][i, j] = float(np.nansum(ds["seconds"].values)) if "seconds" in ds \
            else np.nan
        arr["seconds_per_iteration"][i, j] = a["seconds_per_iteration"]
        arr["threads"][i, j] = float(attr(ds, "threads", np.nan))   # NaN: not recorded
        text["reason"][i, j] = str(attr(ds, "reason", "not recorded"))
        text["start"][i, j] = str(attr(ds, "start", "not recorded"))
    return arr, text


def sweep_dataset(datasets, sweep):
    """The file ``results/sweeps/{sweep}.nc`` of one sweep (module docstring).

    Parameters
    ----------
    datasets : sequence of xarray.Dataset or path
        The sweep's solution files, every (model, value) once (any order).
    sweep : dict
        The sweep's configuration entry (``sweeps.NAME``) with its ``name``.

    Returns
    -------
    xarray.Dataset
        Dimensions ``model``, ``value``, ``control``, ``attitude``, ``tracked``.

    Raises
    ------
    ValueError
        If a planned solve is missing, given twice, or a file is not a planned solve.
    """
    found = _by_point([load(d) for d in datasets], sweep)
    first = next(iter(found.values()))
    names = tracked_names(first)
    mtype = str(attr(first, "maneuver_type", ""))
    output = OUTPUTS.get(mtype, names[0])
    units = [_plot_factor(first, n)[1] for n in names]
    arr, text = _arrays(found, sweep, names)
    ci = names.index(output)
    arr["control_rms_max"] = np.max(arr["control_rms"], axis=2)
    verdicts = [[_verdict({"converged": arr["converged"][i, j],
                           "reference_converged": arr["reference_converged"][i, j],
                           "reason": text["reason"][i, j],
                           "control_rms_max": arr["control_rms_max"][i, j],
                           "output_rms": arr["tracked_rms"][i, j, ci]}, sweep, output, units[ci])
                 for j in range(len(sweep["values"]))] for i in range(len(sweep["models"]))]
    ds = xr.Dataset(_variables(arr, text, verdicts), coords=_coordinates(sweep, names, units,
                                                                       first))
    ds.attrs.update(_attributes(sweep, first, output, units[ci]))
    return ds


def _variables(arr, text, verdicts):
    mv, ref = ("model", "value"), "the reference model at the same point"
    out = {
        "converged": _var(mv, arr["converged"].astype(np.int8), "1", "1 if the solve converged"),
        "reference_converged": _var(mv, arr["reference_converged"].astype(np.int8), "1",
                                    "1 if the reference's solve at this point converged"),
        "reason": _var(mv, text["reason"].astype(str), "1", "the solver's reason for stopping"),
        "start": _var(mv, text["start"].astype(str), "1", "initial guess: impulsive or "
                      "warm:<source>.nc"),
        "iterations": _var(mv, arr["iterations"], "1", "Newton iterations"),
        "cost": _var(mv, arr["cost"], "s", "cost J (NaN if not converged)"),
        "cost_difference": _var(mv, arr["cost_difference"], "1",
                                f"(J - J_ref) / J_ref, J_ref of {ref}"),
        "seconds": _var(mv, arr["seconds"], "s", "wall time of the solve: its Newton "
                        "iterations after JIT warm-up (no process start-up)"),
        "seconds_per_iteration": _var(mv, arr["seconds_per_iteration"], "s",
                                      "wall time per Newton iteration"),
        "threads": _var(mv, arr["threads"], "1", "numba threads of the solve (its wall times "
                        "were measured with them; NaN: not recorded)"),
        "control_rms_max": _var(mv, arr["control_rms_max"], "deg", "largest over the controls "
                                f"of the RMS difference to {ref}"),
        "within_tolerance": _var(mv, np.array([[v[0] for v in row] for row in verdicts],
                                              dtype=np.int8), "1",
                                 "1 within the tolerance, 0 not (or not converged), -1 not "
                                 "judged (the reference did not converge)"),
        "verdict": _var(mv, np.array([[v[1] for v in row] for row in verdicts], dtype=str), "1",
                        "the tolerance verdict in words"),
    }
    parts = {"control": ("control", "deg", f"the control's difference to {ref}"),
             "attitude": ("attitude", "deg", f"the attitude's difference to {ref}"),
             "tracked": ("tracked", "see tracked_unit",
                         f"the tracked output's difference to {ref}"),
             "tracking_error": ("tracked", "see tracked_unit",
                                "the tracked output's error against its target")}
    for key, (dim, unit, what) in parts.items():
        out[f"{key}_rms"] = _var(mv + (dim,), arr[f"{key}_rms"], unit,
                                 f"RMS over the horizon of {what}")
        out[f"{key}_peak"] = _var(mv + (dim,), arr[f"{key}_peak"], unit, f"peak of {what}")
    return out


def _coordinates(sweep, names, units, first):
    unit = str(attr(first, "sweep_value_unit", "1"))
    return {
        "model": _var("model", list(sweep["models"]), "1", "model"),
        "value": _var("value", np.array(sweep["values"], dtype=float), unit,
                      f"the swept parameter, {sweep['parameter']}"),
        "control": _var("control", list(CONTROL_NAMES), "1", "control name"),
        "attitude": _var("attitude", list(ATTITUDES), "1", "Euler angle (3-2-1)"),
        "tracked": _var("tracked", names, "1", "tracked output of the manoeuvre"),
        "tracked_unit": _var("tracked", units, "1", "plot unit of each tracked output"),
    }


def _attributes(sweep, first, output, unit):
    tol = sweep["tolerance"]
    out = {
        "title": f"rotorstudy sweep {sweep['name']}: {attr(first, 'maneuver')} over "
                 f"{sweep['parameter']}, models " + " ".join(sweep["models"]),
        "sweep": sweep["name"], "maneuver": str(attr(first, "maneuver")),
        "maneuver_type": str(attr(first, "maneuver_type", "")),
        "parameter": sweep["parameter"],
        "value_unit": str(attr(first, "sweep_value_unit", "1")),
        "reference": sweep.get("reference", "M4"), "output": output, "output_unit": unit,
        "ns": int(sweep["ns"]), "ni": int(sweep["ni"]),
        "tolerance_control_rms_deg": float(tol["control_rms_deg"]),
    }
    if "tracked_rms" in tol:
        out["tolerance_tracked_rms"] = float(tol["tracked_rms"])
    return out


# --------------------------------------------------------------------------------- verdicts
def within_up_to(ds):
    """Up to which value each model stays within tolerance, along the sweep's order.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep file (:func:`sweep_dataset`); its values are listed in the order of rising
        aggressiveness.

    Returns
    -------
    dict
        ``{model: (last value, first failure)}``: the last value up to which every point is
        within tolerance (None if the first is not), and ``"VALUE: verdict"`` of the first point
        that is not (None if all are).
    """
    values = ds["value"].values
    out = {}
    for model in [str(m) for m in ds["model"].values]:
        within = ds["within_tolerance"].sel(model=model).values
        verdict = ds["verdict"].sel(model=model).values
        last, first_out = None, None
        for value, ok, text in zip(values, within, verdict):
            if ok != 1:
                first_out = f"{value:g}: {text}"
                break
            last = float(value)
        out[model] = (last, first_out)
    return out


def sweep_rows(ds):
    """One row per (model, value) of a sweep file, for the CSV table.

    Returns
    -------
    pandas.DataFrame
        ``sweep, maneuver, parameter, value, model, converged, reason, start, iterations,
        cost, cost_difference, seconds``, the largest control RMS and peak difference [deg],
        each control's RMS difference [deg], the output's RMS and peak difference and RMS
        tracking error (output unit), the largest attitude RMS difference [deg], the verdict.
    """
    output = ds.attrs["output"]
    rows = []
    for value in ds["value"].values:
        for model in ds["model"].values:
            p = ds.sel(model=model, value=value)
            row = {"sweep": ds.attrs["sweep"], "maneuver": ds.attrs["maneuver"],
                   "parameter": ds.attrs["parameter"], "value": float(value),
                   "model": str(model), "converged": int(p["converged"]),
                   "reason": str(p["reason"].values), "start": str(p["start"].values),
                   "iterations": int(p["iterations"]), "cost": float(p["cost"]),
                   "cost_difference": float(p["cost_difference"]),
                   "seconds": float(p["seconds"]),
                   "control_rms_max_deg": float(p["control_rms_max"]),
                   "control_peak_max_deg": float(p["control_peak"].max(skipna=False))}
            row.update({f"{c}_rms_deg": float(p["control_rms"].sel(control=c))
                        for c in CONTROL_NAMES})
            row.update({f"{output}_rms": float(p["tracked_rms"].sel(tracked=output)),
                        f"{output}_peak": float(p["tracked_peak"].sel(tracked=output)),
                        f"{output}_tracking_error_rms":
                            float(p["tracking_error_rms"].sel(tracked=output)),
                        "attitude_rms_max_deg": float(p["attitude_rms"].max(skipna=False)),
                        "within_tolerance": int(p["within_tolerance"]),
                        "verdict": str(p["verdict"].values)})
            rows.append(row)
    return pd.DataFrame(rows)
