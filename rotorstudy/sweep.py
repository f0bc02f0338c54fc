"""One solve of a model-selection sweep: a manoeuvre with one parameter changed, one model.

A sweep point is an ordinary solve (:func:`rotorstudy.solve.run`) of the configured manoeuvre
with the sweep's parameter set (:func:`rotorstudy.config.sweep_point_slice` builds its
configuration); this module adds what a sweep needs around it:

- the warm start from the sweep's source solve (another model at the same point, or the same
  model at the previous value); a source that did not converge is not used (its iterate may be
  any garbage, or NaN where its integration blew up): the point then starts impulsively and the
  file says so (``start_planned``, ``start_note``);
- a source at another duration (a ``duration`` sweep's neighbour) is stretched in time onto the
  new horizon first (:func:`stretched_warm_start`);
- the point's identity in the file's attributes: ``sweep``, ``sweep_parameter``,
  ``sweep_value``, ``sweep_value_unit``.
"""
from __future__ import annotations

import logging

import numpy as np

from rotorstudy import inputs, io
from rotorstudy.config import maneuver_flight, parameter_unit
from rotorstudy.errors import InputFileError
from rotorstudy.solution import is_converged
from rotorstudy.solve import build_problem, run

log = logging.getLogger(__name__)

__all__ = ["read_point_inputs", "run_point", "stretched_warm_start"]

#: the kinematic states whose trim part advances with time (x_E at 60 kt): stretched apart
_KINEMATIC = ("x_E", "y_N", "h")


def stretched_warm_start(warm, problem, t_final):
    """A solution stretched in time onto the horizon ``[0, t_final]`` (a warm start at another
    duration).

    Every variable on ``time`` keeps its values at the scaled times ``t * t_final / T`` (T the
    source's horizon), except that the trim part of the kinematic states, ``Xdot_trim t``,
    follows the new time (otherwise a stretched x_E at 60 kt would start hundreds of metres off
    its trim); perturbations, costates and the cost state are kept as they are, a first guess.

    Parameters
    ----------
    warm : xarray.Dataset
        A solution file of the same model (:mod:`rotorstudy.solution`).
    problem : rotorstudy.ocp.TrackingProblem
        The new point's problem (its trim gives ``Xdot_trim``).
    t_final : float
        The new horizon [s].

    Returns
    -------
    xarray.Dataset
        A copy with the new ``time`` coordinate; ``warm`` itself if the horizons are equal.
    """
    t = warm["time"].values.astype(float)
    if abs(t[-1] - t_final) <= 1e-12 * max(1.0, t_final):
        return warm
    factor = float(t_final) / t[-1]
    out = warm.copy(deep=True)
    names = [str(s) for s in warm["state"].values]
    zero = np.zeros((t.size, problem.n))
    trim_old, trim_new = problem.full_states(t, zero), problem.full_states(t * factor, zero)
    x = out["x"].values
    for name in _KINEMATIC:
        if name in names and name in problem.state_names:
            k = list(problem.state_names).index(name)
            x[:, names.index(name)] += trim_new[:, k] - trim_old[:, k]
    out["x"].values = x
    return out.assign_coords(time=out["time"] * factor)


def read_point_inputs(paths, slices, config, model):
    """Read and check the files one sweep solve reads, before it starts.

    The trim and linear model of the manoeuvre's start flight as every solve checks them
    (:func:`rotorstudy.inputs.read_trim`, :func:`~rotorstudy.inputs.read_linear`: flight,
    config hash, coordinates, finite values); the warm start's source must be the planned
    sweep solve (sweep, model and value in its attributes, the config hash of that point's
    slice). Its values are not required finite: a source that did not converge is not used
    (:func:`run_point` starts impulsively and says so).

    Parameters
    ----------
    paths : mapping
        ``{"trim", "linear"[, "warm"]}`` (:func:`rotorstudy.config.sweep_point_inputs`).
    slices : mapping
        :func:`rotorstudy.config.sweep_point_input_slices`.
    config : Mapping
        The point's configuration (:func:`rotorstudy.config.sweep_point_slice`).
    model : str

    Returns
    -------
    (linear, trim, warm) : xarray.Dataset, xarray.Dataset, xarray.Dataset or None
    """
    flight = maneuver_flight(config, config["sweep_point"]["maneuver"])
    trim_ds = inputs.read_trim(paths["trim"], flight, slices["trim"])
    linear_ds = inputs.read_linear(paths["linear"], flight, model, slices["linear"])
    if "warm" not in paths:
        return linear_ds, trim_ds, None
    warm = io.read_dataset(paths["warm"], expect_vars=("x", "costate", "u"),
                           config=slices["warm"])
    want = slices["source"]
    got = {"sweep": warm.attrs.get("sweep"), "model": warm.attrs.get("model"),
           "value": warm.attrs.get("sweep_value")}
    if got != want:
        raise InputFileError(f"{paths['warm']}: a warm start for {model} of sweep "
                         f"{config['sweep_point']['sweep']!r}, expected the solve {want}, the "
                         f"file records {got}; rerun the sweep (snakemake --forcerun "
                         "solve_sweep_point)")
    return linear_ds, trim_ds, warm


def _start(config, maneuver, model, linear_ds, warm, source):
    """The warm dataset to use (or None) and the attributes that describe the start."""
    if warm is None:
        return None, {}
    planned = f"warm:{source}.nc"
    if not is_converged(warm):
        note = (f"the planned start {source} did not converge "
                f"({warm.attrs.get('reason', 'reason not recorded')}): started impulsively")
        log.warning("%s", note)
        return None, {"start_planned": planned, "start_note": note}
    t_final = float(config["maneuvers"][maneuver].get("t_final", warm["time"].values[-1]))
    if abs(float(warm["time"].values[-1]) - t_final) > 1e-9:
        warm = stretched_warm_start(warm, build_problem(config, maneuver, model, linear_ds),
                                    t_final)
    return warm, {"start_planned": planned}


def run_point(config, model, linear_ds, warm=None, source=None, threads=None, trim_ds=None):
    """Solve one point of a sweep with one model.

    Parameters
    ----------
    config : Mapping
        The point's configuration, :func:`rotorstudy.config.sweep_point_slice` (its
        ``sweep_point`` section names the sweep, manoeuvre, parameter, value, NS and NI).
    model : {'M1', 'M2', 'M3', 'M4'}
        The model.
    linear_ds : xarray.Dataset
        Linearisation at the manoeuvre's start flight.
    warm : xarray.Dataset, optional
        The planned warm-start solution (another sweep solve); None: impulsive.
    source : str, optional
        The warm start's name for the file's ``start`` attribute, ``MODEL-VALUE``
        (e.g. ``M1-15``).
    threads : int, optional
        numba threads.
    trim_ds : xarray.Dataset, optional
        The start flight's trim file (recorded as in :func:`rotorstudy.solve.run`).

    Returns
    -------
    xarray.Dataset
        The solution dataset of :func:`rotorstudy.solve.run`, with the sweep attributes.
    """
    point = config["sweep_point"]
    maneuver = point["maneuver"]
    start_ds, attrs = _start(config, maneuver, model, linear_ds, warm, source)
    ds = run(config, maneuver, model, int(point["ns"]), int(point["ni"]), linear_ds,
             warm=start_ds, threads=threads, trim_ds=trim_ds)
    ds.attrs["start"] = f"warm:{source}.nc" if start_ds is not None else "impulsive"
    entry = config["maneuvers"][maneuver]
    ds.attrs.update(attrs, sweep=point["sweep"], sweep_parameter=point["parameter"],
                    sweep_value=float(point["value"]),
                    sweep_value_unit=parameter_unit(entry.get("type"), point["parameter"]))
    ds.attrs["title"] += f" (sweep {point['sweep']}: {point['parameter']} {point['value']:g})"
    return ds
