"""The checks of every input file a pipeline stage reads, in one place (issue 14).

A stage reads its input files with a ``read_*`` function here: the file goes through
:func:`rotorstudy.io.read_dataset` (present, readable NetCDF, the expected variables and
coordinate labels, the config hash of the configuration slice it was written with) and then
through the matching ``check_*`` function, which checks what the file is about (its flight,
manoeuvre, model, grid) and its values (finite, converged where that matters). The stage
functions (:func:`rotorstudy.solve.run`, :func:`rotorstudy.linear.linearize.run`) call the
``check_*`` functions themselves on the datasets they are given, so a dataset that did not come
from a file is checked the same way, and a solve never marks ``converged = 1`` on inputs it did
not check.

Each refusal is an :class:`~rotorstudy.errors.InputFileError` whose message starts with the file
(for a dataset built in memory: what it is, e.g. ``the linear-model dataset``) and says what is
wrong and what to do::

    results/linear/v60.nc: is the linear model of flight 'v60', expected 'hover' (manoeuvre
    'bobup' starts from flight 'hover'); ...
    results/trim/hover.nc: variable 'x' has 1 non-finite value(s) (nan at state='u'); ...

Which configuration slice each file is hashed with (:mod:`rotorstudy.config.slices`): the trim
file :func:`~rotorstudy.config.trim_slice`, the linear file
:func:`~rotorstudy.config.linear_slice`, a solution file (a warm start's source)
:func:`~rotorstudy.config.solve_slice`; :func:`~rotorstudy.config.solve_input_slices` gives all
three for one solve (its rule passes them as ``params.inputs``).
"""
import numpy as np

from rotorstudy import io
from rotorstudy.config import (
    Start, maneuver_flight, planned_start, solution_run, solve_slice, start_study_slice,
)
from rotorstudy.errors import InputFileError
from rotorstudy.states import CONTROL_NAMES, N_RIGID, STATE_NAMES, model_spec

__all__ = [
    "LINEAR_COORDS", "TRIM_COORDS", "check_finite", "check_linear", "check_solve_inputs",
    "check_trim", "check_warm", "linear_vars", "read_linear", "read_solution",
    "read_solve_inputs", "read_trim", "read_warm", "source_of",
]

#: coordinate labels of a trim file and of a linear-model file
TRIM_COORDS = {"state": list(STATE_NAMES), "control": list(CONTROL_NAMES)}
LINEAR_COORDS = {"state": list(STATE_NAMES), "equation": list(STATE_NAMES),
                 "rigid_state": list(STATE_NAMES[:N_RIGID]),
                 "rigid_equation": list(STATE_NAMES[:N_RIGID]), "control": list(CONTROL_NAMES)}
TRIM_VARS = ("x", "u", "converged")
PERIODIC_VARS = ("x_periodic", "u_periodic", "converged_periodic")
WARM_VARS = ("time", "x", "costate", "u")
#: largest difference between a trim file's state and the x_trim its linear file copied [SI]
TRIM_MATCH = 1e-9
_RERUN = "rerun the stage that writes it"


def source_of(ds, what):
    """How messages name a dataset: its file when it was read from one, else ``the WHAT
    dataset``."""
    source = ds.encoding.get("source") if hasattr(ds, "encoding") else None
    return str(source) if source else f"the {what} dataset"


def _fail(source, text):
    raise InputFileError(f"{source}: {text}")


def _label_at(da, flat_index):
    """``state='u'`` for the first bad element of a variable (its dims' labels)."""
    index = np.unravel_index(flat_index, da.shape)
    parts = []
    for dim, i in zip(da.dims, index):
        label = da[dim].values[i] if dim in da.coords else i
        label = label.decode() if isinstance(label, bytes) else label
        parts.append(f"{dim}={label.item() if isinstance(label, np.generic) else label!r}")
    return ", ".join(parts)


def check_finite(ds, names, source):
    """Every value of the variables ``names`` (those the dataset has) is finite."""
    for name in names:
        if name not in ds.variables:
            continue
        values = np.asarray(ds[name].values)
        if values.dtype.kind not in "fc":
            continue
        bad = ~np.isfinite(values)
        if bad.any():
            first = int(np.flatnonzero(bad.ravel())[0])
            where = _label_at(ds[name], first) if values.ndim else "its only value"
            _fail(source, f"variable {name!r} has {int(bad.sum())} non-finite value(s) "
                          f"({values.ravel()[first]} at {where}); the stage that wrote it "
                          f"failed: {_RERUN}")


def _check_attr(ds, attr, expected, source, what, why):
    got = ds.attrs.get(attr)
    got = got.item() if isinstance(got, np.generic) else got
    if got is None or str(got) != str(expected):
        _fail(source, f"is the {what} {got!r}, expected {expected!r} ({why}); the file was "
                      f"replaced or written for another run: {_RERUN}")


def _require(ds, names, source, why):
    missing = [name for name in names if name not in ds.variables]
    if missing:
        _fail(source, f"missing variable(s) {', '.join(missing)} ({why}); {_RERUN}")


# ------------------------------------------------------------------------------------- trim
def check_trim(ds, flight, source=None, periodic=False):
    """A trim dataset of ``flight``: its flight, converged, finite; with ``periodic`` (the
    configuration's ``trim.periodic``) its periodic trim too, which is then checked the same way
    (as it is whenever the file has one)."""
    source = source or source_of(ds, "trim")
    _require(ds, TRIM_VARS, source, "a trim file")
    _check_attr(ds, "flight", flight, source, "trim of flight", f"expected the trim of {flight!r}")
    if periodic:
        _require(ds, PERIODIC_VARS, source, "trim.periodic is true: the Floquet analysis needs "
                                            "the periodic trim")
    periodic = all(name in ds.variables for name in PERIODIC_VARS)
    check_finite(ds, TRIM_VARS + (PERIODIC_VARS if periodic else ()), source)
    if int(ds["converged"]) != 1:
        _fail(source, f"the trim of {flight} did not converge ({ds.attrs.get('message')}); "
                      "refusing to use it")
    if periodic and int(ds["converged_periodic"]) != 1:
        _fail(source, f"the periodic trim of {flight} did not converge "
                      f"({ds.attrs.get('message')}); refusing to use it")
    return ds


def read_trim(path, flight, trim_config):
    """Read and check ``results/trim/{flight}.nc`` (hashed with ``trim_slice``)."""
    ds = io.read_dataset(path, expect_vars=TRIM_VARS, expect_coords=TRIM_COORDS,
                         config=trim_config)
    return check_trim(ds, flight, str(path), periodic=bool(trim_config["trim"]["periodic"]))


# ----------------------------------------------------------------------------------- linear
def linear_vars(model):
    """The variables of a linear-model file that ``model`` (or its base model) reads."""
    a_name, b_name, _, _ = model_spec(model).matrices
    return (a_name, b_name, "x_trim", "u_trim")


def check_linear(ds, flight, model, source=None, why=None):
    """A linear-model dataset of ``flight`` with ``model``'s variables, finite."""
    source = source or source_of(ds, "linear-model")
    names = linear_vars(model)
    _require(ds, names, source, f"the linear model {model} reads them")
    _check_attr(ds, "flight", flight, source, "linear model of flight",
                why or f"expected the linear model of {flight!r}")
    check_finite(ds, names, source)
    return ds


def read_linear(path, flight, model, linear_config, extra_vars=()):
    """Read and check ``results/linear/{flight}.nc`` (hashed with ``linear_slice``); the
    reports name the further variables they read in ``extra_vars``."""
    ds = io.read_dataset(path, expect_vars=linear_vars(model) + tuple(extra_vars),
                         expect_coords=LINEAR_COORDS, config=linear_config)
    return check_linear(ds, flight, model, str(path))


# ------------------------------------------------------------------------------------- warm
def check_warm(ds, start, source=None):
    """A warm start's source solution: the run ``start`` names (manoeuvre, model, NS, NI),
    finite states, costates and controls."""
    source = source or source_of(ds, "warm-start solution")
    _require(ds, WARM_VARS, source, "a solution file")
    why = f"the start {start.spec} of manoeuvre {start.maneuver!r}"
    for attr, want in (("maneuver", start.maneuver), ("model", start.model), ("ns", start.ns),
                       ("ni", start.ni)):
        _check_attr(ds, attr, want, source, f"solution with {attr}", why)
    check_finite(ds, WARM_VARS, source)
    return ds


def read_warm(path, start, solve_config):
    """Read and check a warm start's source solution file (hashed with ``solve_slice``)."""
    ds = io.read_dataset(path, expect_vars=WARM_VARS, config=solve_config)
    return check_warm(ds, start, str(path))


# -------------------------------------------------------------------------------- one solve
def check_solve_inputs(config, maneuver, model, linear_ds, trim_ds=None, warm=None, start=None):
    """Everything one solve reads, checked before it starts (:func:`rotorstudy.solve.run`).

    The linear model and the trim are those of the manoeuvre's start flight, with finite values;
    the trim file's state is the ``x_trim`` the linear model was linearised about; the warm
    start's source is the run ``start`` names.
    """
    flight = maneuver_flight(config, maneuver)
    lin_src = source_of(linear_ds, "linear-model")
    check_linear(linear_ds, flight, model, lin_src,
                 f"manoeuvre {maneuver!r} starts from flight {flight!r}")
    if trim_ds is not None:
        trim_src = source_of(trim_ds, "trim")
        check_trim(trim_ds, flight, trim_src)
        xt = trim_ds["x"].sel(state=list(STATE_NAMES)).values
        xl = linear_ds["x_trim"].sel(state=list(STATE_NAMES)).values
        gap = float(np.max(np.abs(xt - xl)))
        if gap > TRIM_MATCH * max(1.0, float(np.max(np.abs(xt)))):
            _fail(trim_src, f"its trim state differs from the x_trim of {lin_src} by {gap:.3g}: "
                            "the two files come from different trims; rerun the linearisation")
    if warm is not None:
        check_warm(warm, start, source_of(warm, "warm-start solution"))


def read_solve_inputs(paths, slices, maneuver, model, start):
    """Read and check the files of one solve (the solve rules' adapter).

    Parameters
    ----------
    paths : mapping
        ``{"trim": path, "linear": path}`` and ``"warm"`` for a warm start
        (:func:`rotorstudy.config.solve_inputs`).
    slices : mapping
        ``{"trim", "linear", "warm"}``: the configuration slices the files were written with
        (:func:`rotorstudy.config.solve_input_slices`).
    maneuver, model : str
    start : rotorstudy.config.Start

    Returns
    -------
    (linear, trim, warm) : xarray.Dataset, xarray.Dataset, xarray.Dataset or None
    """
    flight = maneuver_flight(slices["warm"], maneuver)
    trim_ds = read_trim(paths["trim"], flight, slices["trim"])
    linear_ds = read_linear(paths["linear"], flight, model, slices["linear"])
    warm = read_warm(paths["warm"], start, slices["warm"]) if start.is_warm else None
    return linear_ds, trim_ds, warm


# ------------------------------------------------------------------ solutions, for the reports
def read_solution(path, config=None):
    """Read a solution file for a report: the run its path names
    (:func:`rotorstudy.config.solution_run`: manoeuvre, model, NS, NI and,
    with ``config``, its start) and, with ``config`` (the full configuration), the config hash of
    the slice its solve rule wrote it with. Its values are not required finite: a failed solve's
    file is drawn, flagged, as such."""
    run = solution_run(path)
    expected = None
    if run is not None and config is not None:
        man, model, ns, ni, tag = run
        expected = (solve_slice(config, man) if tag is None
                    else start_study_slice(config, man, model, ns, ni, tag))
    ds = io.read_dataset(path, expect_vars=WARM_VARS, config=expected)
    if run is not None:
        man, model, ns, ni, tag = run
        start = (Start.from_tag(tag, man) if tag is not None
                 else planned_start(config, man, model, ns, ni) if config is not None else None)
        why = f"its file name is that of {model}-NS{ns}-NI{ni} of {man!r}"
        for attr, want in (("maneuver", man), ("model", model), ("ns", ns), ("ni", ni),
                           ("start", None if start is None else start.label)):
            if want is not None:
                _check_attr(ds, attr, want, str(path), f"solution with {attr}", why)
    return ds
