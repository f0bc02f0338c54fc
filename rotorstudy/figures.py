"""The paper's Figures 4–21 and the iteration-cost table, from solution files alone (DESIGN §8).

Every function here reads only ``results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc`` files (or
the :class:`xarray.Dataset` read from them) following the solution contract:

- coordinates ``time`` [s], ``node``, ``iteration``, ``state`` (names from
  :mod:`rotorstudy.states`), the costate labels, ``control``, ``tracked`` (reduced names the
  manoeuvre tracks);
- variables ``x(time, state)`` full states (SI, rad; the linear models with trim added back),
  the costate history (see :data:`COSTATE_VARIABLES`), ``u(time, control)`` [rad],
  ``target(time, tracked)``,
  ``residual(iteration)``, ``step(iteration)``, ``damping(iteration)``;
- attributes ``converged`` (0/1), ``reason``, ``iterations``, ``cost``,
  ``seconds_per_iteration``, ``calls_per_iteration``, ``call_ratio``, ``start``
  (``impulsive`` | ``warm:<file>``), ``model``, ``ns``, ``ni``, ``maneuver``.

Conventions of every figure: angles stay in rad in the data and are converted to degrees only in
:func:`plotted_series`; axis labels carry units; the legend names the model (and NS, NI or start
where they distinguish the curves); a solution whose ``converged`` attribute is not 1 is drawn
dashed in grey and labelled "(not converged: <reason>)" (:func:`solution_label`), so it never
passes for a converged one; a missing variable or state is skipped with a logged warning; the
title names the paper's figure. Files are written atomically (temporary file in the same folder,
then :func:`os.replace`). Figures are built on :class:`matplotlib.figure.Figure` with the Agg
canvas, without pyplot, so nothing global is touched.
"""
from collections import namedtuple
import logging
import os
from pathlib import Path
import tempfile

import numpy as np
import xarray as xr
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from . import paper_data
from .states import CONTROL_LONG_NAMES, CONTROL_UNITS, MODELS, STATE_LONG_NAMES, STATE_UNITS

log = logging.getLogger(__name__)

DPI = 110
FIGSIZE = (8, 5)
FIGSIZE_PANELS = (10, 8)
RAD2DEG = 180.0 / np.pi

#: one colour per model, the same in every figure
MODEL_COLORS = {"M1": "C0", "M2": "C1", "M3": "C2", "M4": "C3"}
#: a non-converged solution: grey, short dashes (the prescribed path is black, long dashes)
NOT_CONVERGED_GREYS = ("0.45", "0.65", "0.3", "0.8")
NOT_CONVERGED_DASHES = (0, (3, 2))
TARGET_STYLE = {"color": "k", "linestyle": (0, (7, 3)), "linewidth": 1.3}

#: plot unit and factor for each SI unit of rotorstudy.states (angles to degrees here only)
PLOT_UNITS = {
    "rad": ("deg", RAD2DEG),
    "rad s-1": ("deg/s", RAD2DEG),
    "m": ("m", 1.0),
    "m s-1": ("m/s", 1.0),
    "1": ("-", 1.0),
}

#: derived quantities of the reduced cost vector (Eq. 16) that are not states
DERIVED_UNITS = {"psi_dot": "rad s-1"}
DERIVED_LONG_NAMES = {"psi_dot": "heading rate"}
#: axis-label names where the long name of rotorstudy.states is too long for an axis
AXIS_NAMES = {"x_E": "longitudinal position", "y_N": "lateral position"}

_SYMBOLS = {
    "u": "u", "v": "v", "w": "w", "p": "p", "q": "q", "r": "r",
    "phi": r"$\phi$", "theta": r"$\theta$", "psi": r"$\psi$", "psi_dot": r"$\dot\psi$",
    "x_E": r"$x_E$", "y_N": r"$y_N$", "h": "$h$",
    "lambda_0": r"$\lambda_0$", "lambda_1c": r"$\lambda_{1c}$", "lambda_1s": r"$\lambda_{1s}$",
    "beta_0": r"$\beta_0$", "beta_1c": r"$\beta_{1c}$", "beta_1s": r"$\beta_{1s}$",
    "beta_0_dot": r"$\dot\beta_0$", "beta_1c_dot": r"$\dot\beta_{1c}$",
    "beta_1s_dot": r"$\dot\beta_{1s}$",
    "delta_0": r"$\delta_0$", "delta_1c": r"$\delta_{1c}$", "delta_1s": r"$\delta_{1s}$",
    "delta_tr": r"$\delta_{TR}$",
}

FLAP_ANGLES = ("beta_0", "beta_1c", "beta_1s")
FLAP_RATES = ("beta_0_dot", "beta_1c_dot", "beta_1s_dot")
ATTITUDES = ("phi", "theta", "psi")
CONTROLS = ("delta_0", "delta_1c", "delta_1s", "delta_tr")

#: a time-history value ready to plot: time [s], values in plot units, unit, axis label
Series = namedtuple("Series", "time values unit label")


# --------------------------------------------------------------------------------------------
# reading and describing solutions


def _load(item):
    """A solution as a Dataset: Datasets pass through, paths are read with rotorstudy.io."""
    if isinstance(item, xr.Dataset):
        return item
    from .io import read_dataset

    return read_dataset(item)


def _as_list(datasets):
    if isinstance(datasets, (xr.Dataset, str, os.PathLike)):
        datasets = [datasets]
    return [_load(d) for d in datasets]


def _attr(ds, key, default=None):
    """An attribute as a plain Python value (netCDF gives numpy scalars or 1-element arrays)."""
    value = ds.attrs.get(key, default)
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.item()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bytes):
        value = value.decode()
    return value


def is_converged(ds):
    """True only if the file says ``converged == 1``; a missing or unreadable flag is False."""
    value = _attr(ds, "converged", 0)
    if isinstance(value, str):
        return value.strip().lower() in ("1", "true", "yes")
    try:
        return int(value) == 1
    except (TypeError, ValueError):
        return False


def _model(ds):
    model = _attr(ds, "model")
    if model is None:
        log.warning("solution without a 'model' attribute; labelled '?'")
        return "?"
    return str(model)


def start_label(start):
    """Readable start method: ``impulsive`` or ``warm:<file>`` → "warm start from <file stem>"."""
    if start is None:
        return "start not recorded"
    start = str(start)
    if start.startswith("warm:"):
        source = start[len("warm:"):].strip()
        stem = Path(source).stem if source else "?"
        return f"warm start from {stem}"
    if start == "impulsive":
        return "impulsive start"
    return f"{start} start"


def solution_label(ds, keys=("model",)):
    """Legend label of a solution, flagged if it did not converge.

    Parameters
    ----------
    ds : xarray.Dataset
        A solution (contract in the module docstring).
    keys : sequence of str
        What to name, in order, among ``model``, ``ns``, ``ni``, ``start`` and ``code`` (the
        paper's ``Mx-NSy-NIz``).

    Returns
    -------
    str
        E.g. ``"M1, NS=50"`` or ``"M3 (not converged: diverged)"``.
    """
    parts = []
    for key in keys:
        if key == "model":
            parts.append(_model(ds))
        elif key == "ns":
            parts.append(f"NS={_attr(ds, 'ns', '?')}")
        elif key == "ni":
            parts.append(f"NI={_attr(ds, 'ni', '?')}")
        elif key == "start":
            parts.append(start_label(_attr(ds, "start")))
        elif key == "code":
            parts.append(f"{_model(ds)}-NS{_attr(ds, 'ns', '?')}-NI{_attr(ds, 'ni', '?')}")
        else:
            raise ValueError(f"unknown label key {key!r}; allowed: model, ns, ni, start, code")
    label = ", ".join(parts)
    if not is_converged(ds):
        reason = _attr(ds, "reason") or "reason not recorded"
        label += f" (not converged: {reason})"
    return label


def _distinguishing_keys(datasets, base=("model",)):
    """``base`` plus ns, ni, start wherever they differ between the datasets."""
    keys = list(base)
    for key in ("ns", "ni", "start"):
        if key in keys:
            continue
        values = {str(_attr(ds, key)) for ds in datasets}
        if len(values) > 1:
            keys.append(key)
    return tuple(keys)


def _condition(datasets):
    """'NS1500-NI6' from what all datasets share ('NI6' if only NI is common), else ''."""
    parts = []
    for key in ("ns", "ni"):
        values = {_attr(ds, key) for ds in datasets}
        if len(values) == 1 and None not in values:
            parts.append(f"{key.upper()}{values.pop()}")
    return "-".join(parts)


def _styles(datasets, color_by="model"):
    """Line style per dataset: a colour per model (or per curve), grey dashes if not converged."""
    styles = []
    n_bad = 0
    for i, ds in enumerate(datasets):
        if not is_converged(ds):
            styles.append({"color": NOT_CONVERGED_GREYS[n_bad % len(NOT_CONVERGED_GREYS)],
                           "linestyle": NOT_CONVERGED_DASHES, "linewidth": 1.3})
            n_bad += 1
        elif color_by == "model" and _model(ds) in MODEL_COLORS:
            styles.append({"color": MODEL_COLORS[_model(ds)], "linestyle": "-", "linewidth": 1.6})
        else:
            styles.append({"color": f"C{i % 10}", "linestyle": "-", "linewidth": 1.6})
    return styles


# --------------------------------------------------------------------------------------------
# series in plot units


def _short(long_name):
    return long_name.split(" (")[0]


def _unit_of(name, source):
    if source == "u":
        return CONTROL_UNITS.get(name)
    return STATE_UNITS.get(name, DERIVED_UNITS.get(name))


def _axis_label(name, source):
    """'roll angle $\\phi$ [deg]' for a state, '$\\lambda_\\phi$ [cost/rad]' for a costate."""
    si = _unit_of(name, source) or "1"
    symbol = _SYMBOLS.get(name, name)
    if source == "costate":
        inner = symbol.strip("$") if symbol.startswith("$") else name
        per = {"rad": "cost/rad", "rad s-1": "cost/(rad/s)", "m": "cost/m", "m s-1": "cost/(m/s)",
               "1": "cost"}.get(si, f"cost/({si})")
        return f"costate $\\lambda_{{{inner}}}$ [{per}]"
    unit = PLOT_UNITS.get(si, (si, 1.0))[0]
    long = AXIS_NAMES.get(name) or (CONTROL_LONG_NAMES if source == "u" else STATE_LONG_NAMES
                                     ).get(name, DERIVED_LONG_NAMES.get(name, name))
    return f"{_short(long)} {symbol} [{unit}]"


def _labels(ds, dim):
    if dim not in ds.coords and dim not in ds.dims:
        return []
    values = ds[dim].values if dim in ds.coords else np.arange(ds.sizes[dim])
    return [v.decode() if isinstance(v, bytes) else str(v) for v in values]


#: names the costate history may have. The contract's ``costate(time, costate)`` cannot exist in
#: xarray as written (a data variable may not share its name with a dimension), so a writer must
#: rename either the variable (e.g. ``lambda``) or its label dimension (e.g. ``costate_name``).
COSTATE_VARIABLES = ("costate", "costates", "lambda", "lam", "adjoint")


def costate_variable(ds):
    """The costate history ``(time, <labels>)`` and its label dimension, or (None, None)."""
    for name in COSTATE_VARIABLES:
        if name in ds.data_vars and ds[name].ndim == 2 and "time" in ds[name].dims:
            var = ds[name]
            return var, next(d for d in var.dims if d != "time")
    return None, None


def costate_label(ds, state):
    """The costate coordinate label of ``state``: ``state`` itself, ``lambda_<state>``, or the
    one label ending in ``_<state>``; None if there is none."""
    _, dim = costate_variable(ds)
    labels = _labels(ds, dim) if dim else []
    for cand in (state, f"lambda_{state}"):
        if cand in labels:
            return cand
    ends = [lab for lab in labels if lab.endswith("_" + state)]
    if len(ends) > 1:
        ends.sort(key=len)
        log.warning("several costate labels end in %r (%s); using %r", state, ends, ends[0])
    return ends[0] if ends else None


def _warn_missing(ds, what, quiet):
    (log.info if quiet else log.warning)("%s: %s missing; skipped", solution_label(ds, ("code",)),
                                         what)


def _time(ds, var):
    dim = var.dims[0]
    return np.asarray(ds[dim].values if dim in ds.coords else np.arange(var.sizes[dim]), float)


def _state_values(ds, name):
    """A state's SI values from x(time, state), or from a data variable of that name (e.g. the
    quasi-static flap angles an M3 file may carry); None if absent."""
    if "x" in ds.data_vars and name in _labels(ds, "state"):
        var = ds["x"].sel(state=name)
        return _time(ds, var), np.asarray(var.values, float)
    if name in ds.data_vars and ds[name].ndim == 1 and "time" in ds[name].dims:
        var = ds[name]
        return _time(ds, var), np.asarray(var.values, float)
    return None


def plotted_series(ds, name, source="x", quiet=False):
    """The curve a figure draws for ``name``: time and values in plot units (angles in degrees).

    Parameters
    ----------
    ds : xarray.Dataset
        A solution.
    name : str
        A state, a control, or ``psi_dot`` (heading rate, computed from the state as
        ``(q sin phi + r cos phi) / cos theta`` [Eq. 16]).
    source : {"x", "u", "target", "costate"}
        State (or derived) history, control history, the prescribed target of a tracked
        quantity, or the costate of state ``name`` (not converted: a costate is not an angle).
    quiet : bool
        Log a missing quantity at INFO instead of WARNING (for states a model is known not to
        have, e.g. flap angles of M1).

    Returns
    -------
    Series or None
        ``Series(time [s], values, unit, label)``, or None (logged) if the file lacks it.
    """
    si = _unit_of(name, source) or "1"
    unit, factor = PLOT_UNITS.get(si, (si, 1.0))
    label = _axis_label(name, source)
    if source == "x":
        got = _state_values(ds, name)
        if got is None and name == "psi_dot":
            parts = [_state_values(ds, s) for s in ("q", "r", "phi", "theta")]
            if all(p is not None for p in parts):
                t = parts[0][0]
                q, r, phi, theta = (p[1] for p in parts)
                got = t, (q * np.sin(phi) + r * np.cos(phi)) / np.cos(theta)
        if got is None:
            _warn_missing(ds, f"state {name!r}", quiet)
            return None
        t, values = got
    elif source == "u":
        if "u" not in ds.data_vars or name not in _labels(ds, "control"):
            _warn_missing(ds, f"control {name!r}", quiet)
            return None
        var = ds["u"].sel(control=name)
        t, values = _time(ds, var), np.asarray(var.values, float)
    elif source == "target":
        if "target" not in ds.data_vars or name not in _labels(ds, "tracked"):
            return None  # an untracked quantity has no prescribed path: nothing to warn about
        var = ds["target"].sel(tracked=name)
        t, values = _time(ds, var), np.asarray(var.values, float)
    elif source == "costate":
        var, dim = costate_variable(ds)
        lab = costate_label(ds, name) if var is not None else None
        if lab is None:
            _warn_missing(ds, f"costate of {name!r}", quiet)
            return None
        var = var.sel({dim: lab})
        return Series(_time(ds, var), np.asarray(var.values, float), "", label)
    else:
        raise ValueError(f"unknown source {source!r}; allowed: x, u, target, costate")
    return Series(t, values * factor, unit, label)


# --------------------------------------------------------------------------------------------
# figure plumbing


def _new_figure(figsize, nrows=1, ncols=1, sharex=True):
    fig = Figure(figsize=figsize, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(nrows, ncols, sharex=sharex, squeeze=False)
    return fig, list(axes.ravel())


def _title(fig, number, caption, datasets=(), extra="", paper=""):
    cond = _condition(datasets) if datasets else ""
    maneuvers = sorted({str(_attr(ds, "maneuver")) for ds in datasets
                        if _attr(ds, "maneuver") is not None})
    bits = [b for b in (", ".join(maneuvers), cond, extra) if b]
    sub = f"\nours: {'; '.join(bits)}" if bits else ""
    if paper:
        sub += f"{' | ' if sub else chr(10)}paper: {paper}"
    fig.suptitle(f"Fig. {number} (Kim et al. 2008): {caption}{sub}", fontsize=11)


def _legend(fig, axes):
    """One legend for the figure, below the panels, each label once."""
    seen = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            seen.setdefault(lab, h)
    if seen:
        longest = max(map(len, seen))
        ncol = min(len(seen), 3 if longest <= 30 else 2 if longest <= 48 else 1)
        fig.legend(list(seen.values()), list(seen), loc="outside lower center", ncol=ncol,
                   fontsize=9, frameon=False)


def _no_data(ax, what="no data in the solution files"):
    ax.text(0.5, 0.5, what, transform=ax.transAxes, ha="center", va="center", color="0.4")


def _chmod_default(path):
    """Give a mkstemp file (mode 0600) the mode a plain open() would have (0666 & ~umask).

    The umask is read from /proc (Linux) rather than by setting it, which would race with other
    threads; elsewhere 022 is assumed.
    """
    umask = 0o022
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    umask = int(line.split()[1], 8)
                    break
    except (OSError, ValueError):
        pass
    os.chmod(path, 0o666 & ~umask)


def _save(fig, path):
    """Write ``fig`` to ``path`` atomically (PNG, DPI)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=path.suffix
                               or ".png")
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=DPI, format=path.suffix.lstrip(".") or "png")
        _chmod_default(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    log.info("wrote %s", path)
    return path


def _limit_y(ax, arrays):
    """y limits from the finite values of ``arrays`` (5 % margin), if there are any."""
    vals = [a[np.isfinite(a)] for a in arrays]
    vals = np.concatenate(vals) if vals else np.empty(0)
    if vals.size == 0:
        return
    lo, hi = float(vals.min()), float(vals.max())
    pad = 0.05 * (hi - lo) if hi > lo else max(abs(hi), 1.0) * 0.05
    ax.set_ylim(lo - pad, hi + pad)


def _time_histories(datasets, path, number, caption, panels, base_keys=("model",),
                    color_by="model", quiet_missing=(), targets=True):
    """Figure of time histories, one panel per (source, name), one curve per solution.

    ``quiet_missing``: names a model may lack by design (flap states of M1/M3), logged at INFO.
    """
    datasets = _as_list(datasets)
    n = len(panels)
    shape = (2, 2) if n == 4 else (n, 1)
    fig, axes = _new_figure(FIGSIZE if n == 1 else FIGSIZE_PANELS, *shape)
    keys = _distinguishing_keys(datasets, base_keys)
    styles = _styles(datasets, color_by)
    # a run that did not converge is drawn (grey dashes) but does not set the axis limits when
    # converged runs share the panel: its last iterate can be far off (thousands of degrees)
    any_converged = any(is_converged(ds) for ds in datasets)
    for ax, (source, name) in zip(axes, panels):
        drawn = False
        ylabel = _axis_label(name, source)
        limits = []
        for ds, style in zip(datasets, styles):
            s = plotted_series(ds, name, source, quiet=name in quiet_missing)
            if s is None:
                continue
            ax.plot(s.time, s.values, label=solution_label(ds, keys), **style)
            if is_converged(ds) or not any_converged:
                limits.append(np.asarray(s.values, dtype=float))
            drawn = True
        if targets and source == "x":
            for ds in datasets:
                s = plotted_series(ds, name, "target")
                if s is not None:
                    ax.plot(s.time, s.values, label="prescribed path (target)", **TARGET_STYLE)
                    limits.append(np.asarray(s.values, dtype=float))
                    break
        _limit_y(ax, limits)
        if not drawn:
            _no_data(ax)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
    for ax in axes[-shape[1]:]:
        ax.set_xlabel("time [s]")
    _legend(fig, axes)
    _title(fig, number, caption, datasets)
    return _save(fig, path)


def _convergence(datasets, path, number, caption, keys, sort_key):
    """Residual norm (log) against Newton iteration, one curve per solution."""
    datasets = sorted(_as_list(datasets), key=sort_key)
    fig, (ax,) = _new_figure(FIGSIZE)
    drawn = False
    for ds, style in zip(datasets, _styles(datasets, color_by="curve")):
        if "residual" not in ds.data_vars:
            _warn_missing(ds, "variable 'residual'", False)
            continue
        res = ds["residual"]
        it = _time(ds, res)
        values = np.asarray(res.values, float)
        ok = np.isfinite(values) & (values > 0)
        if not ok.any():
            _warn_missing(ds, "a positive finite residual", False)
            continue
        marker = "o" if ok.sum() <= 60 else None
        ax.semilogy(it[ok], values[ok], marker=marker, ms=3.5, label=solution_label(ds, keys),
                    **style)
        drawn = True
    if not drawn:
        _no_data(ax)
    ax.set_xlabel("Newton iteration [-]")
    ax.set_ylabel(r"residual norm $\|F\|$ [-] (scaled)")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(alpha=0.3, which="major")
    _legend(fig, [ax])
    _title(fig, number, caption, datasets)
    return _save(fig, path)


def _ns_ni(ds):
    def num(key):
        try:
            return float(_attr(ds, key))
        except (TypeError, ValueError):
            return np.inf
    return num("ns"), num("ni")


# --------------------------------------------------------------------------------------------
# Figures 4-6: tracking of the prescribed paths


def fig04_bobup_height(datasets, path):
    """Fig. 4: height h [m] during the bob-up, per model, prescribed path dashed."""
    return _time_histories(datasets, path, 4, "height during bob-up with different models",
                           [("x", "h")])


def fig05_slalom_lateral(datasets, path):
    """Fig. 5: lateral position y_N [m] during the slalom, per model, prescribed path dashed."""
    return _time_histories(datasets, path, 5, "y-position during slalom with different models",
                           [("x", "y_N")])


def fig06_turn_heading(datasets, path):
    """Fig. 6: heading rate psi_dot [deg/s] (from the state) and heading psi [deg] in the turn."""
    return _time_histories(datasets, path, 6,
                           "heading rate (a) and heading angle (b) in the turn",
                           [("x", "psi_dot"), ("x", "psi")])


# --------------------------------------------------------------------------------------------
# Figures 7-9: convergence


def fig07_ns_study(datasets, path):
    """Fig. 7: residual norm against iteration for several NS (M1 bob-up, NI6); legend NS=..."""
    return _convergence(datasets, path, 7,
                        "MSM convergence, bob-up, effect of the number of shooting nodes (M1-NI6)",
                        keys=("model", "ns"), sort_key=_ns_ni)


def fig08_ni_study(datasets, path):
    """Fig. 8: residual norm against iteration for several NI (M1 bob-up, NS50); legend NI=..."""
    return _convergence(datasets, path, 8,
                        "MSM convergence, bob-up, effect of the number of integration steps "
                        "(M1-NS50)",
                        keys=("model", "ni"), sort_key=lambda ds: _ns_ni(ds)[::-1])


def fig09_start_study(datasets, path):
    """Fig. 9: M3 bob-up convergence by start method (impulsive, warm from M1, from M2)."""
    def order(ds):
        start = str(_attr(ds, "start", ""))
        return (start != "impulsive", start)

    return _convergence(datasets, path, 9,
                        "effect of the initialisation on convergence (bob-up, M3-NS1500-NI6)",
                        keys=("model", "start"), sort_key=order)


# --------------------------------------------------------------------------------------------
# Figures 10-18: controls, attitudes, costates, flap


def fig10_bobup_controls(datasets, path):
    """Fig. 10: optimal controls [deg] of the bob-up, four panels, per model."""
    return _time_histories(datasets, path, 10, "optimal controls, bob-up",
                           [("u", c) for c in CONTROLS])


def fig11_bobup_attitudes(datasets, path):
    """Fig. 11: roll, pitch and heading angle [deg] in the bob-up, per model."""
    return _time_histories(datasets, path, 11, "attitude and heading angle, bob-up",
                           [("x", s) for s in ATTITUDES])


def fig12_bobup_costates(datasets, path):
    """Fig. 12: costates of phi, theta, psi in the bob-up, per model."""
    return _time_histories(datasets, path, 12,
                           "costates of the attitude and heading angles, bob-up",
                           [("costate", s) for s in ATTITUDES])


def fig13_slalom_controls(datasets, path):
    """Fig. 13: optimal controls [deg] of the slalom, four panels, per model."""
    return _time_histories(datasets, path, 13, "optimal controls, slalom",
                           [("u", c) for c in CONTROLS])


def fig14_slalom_attitudes_heading_rate(datasets, path):
    """Fig. 14: phi, theta [deg] and heading rate psi_dot [deg/s] (from the state), slalom."""
    return _time_histories(datasets, path, 14, "attitude and heading rate, slalom",
                           [("x", "phi"), ("x", "theta"), ("x", "psi_dot")])


def fig15_slalom_flap(datasets, path):
    """Fig. 15: tip-path-plane flap angles beta_0, beta_1c, beta_1s [deg] in the slalom.

    Drawn for the solutions that carry them: M2 and M4 as states; M3 if its file includes the
    quasi-static flap angles (as states or as variables of those names). M1 is skipped.
    """
    return _time_histories(datasets, path, 15, "flap angles (tip-path plane), slalom",
                           [("x", s) for s in FLAP_ANGLES], quiet_missing=FLAP_ANGLES)


def fig16_slalom_flap_rates(datasets, path):
    """Fig. 16: flap rates beta_0_dot, beta_1c_dot, beta_1s_dot [deg/s] in the slalom."""
    return _time_histories(datasets, path, 16, "flap angular rates (tip-path plane), slalom",
                           [("x", s) for s in FLAP_RATES], quiet_missing=FLAP_RATES)


def fig17_turn_attitudes(datasets, path):
    """Fig. 17: roll, pitch and heading angle [deg] in the turn, per model (heading target)."""
    return _time_histories(datasets, path, 17, "attitude and heading angle, turn",
                           [("x", s) for s in ATTITUDES])


def fig18_turn_costates(datasets, path):
    """Fig. 18: costates of phi, theta, psi in the turn.

    The paper's caption says "bob-up", but its text ("Fig. 17 ... turn maneuvers, and Fig. 18
    shows the corresponding costate variables") places it in the turn; drawn for the turn.
    """
    return _time_histories(datasets, path, 18,
                           "costates of the attitude and heading angles, turn",
                           [("costate", s) for s in ATTITUDES])


# --------------------------------------------------------------------------------------------
# Figures 19-20 and the iteration-cost table


def _float(value):
    try:
        value = float(value)
    except (TypeError, ValueError):
        return np.nan
    return value


def _one_per_model(datasets):
    """{model: dataset} in M1..M4 order; of several per model the converged, largest-NS one."""
    by_model = {}
    for ds in datasets:
        by_model.setdefault(_model(ds), []).append(ds)
    out = {}
    for model in [m for m in MODELS if m in by_model] + sorted(set(by_model) - set(MODELS)):
        group = by_model[model]
        if len(group) > 1:
            group = sorted(group, key=lambda d: (not is_converged(d), -_ns_ni(d)[0]))
            log.warning("%d solutions of %s given; using %s", len(by_model[model]), model,
                        solution_label(group[0], ("code", "start")))
        out[model] = group[0]
    return out


def iteration_cost(datasets, paper=None):
    """Per model: our time per iteration, relative to M1, call ratio, beside the paper's.

    Parameters
    ----------
    datasets : list of xarray.Dataset or path
        One solution per model (bob-up NS1500-NI6 in the paper).
    paper : dict, optional
        The paper's values per model (default :data:`rotorstudy.paper_data.ITERATION_COST`).

    Returns
    -------
    pandas.DataFrame
        One row per model: ``model, maneuver, ns, ni, start, seconds_per_iteration,
        relative_to_M1, calls_per_iteration, call_ratio, iterations, converged, reason,
        paper_seconds_per_iteration, paper_relative_to_M1, paper_call_ratio``.
    """
    import pandas as pd

    paper = paper_data.ITERATION_COST if paper is None else paper
    chosen = _one_per_model(_as_list(datasets))
    m1 = _float(_attr(chosen["M1"], "seconds_per_iteration")) if "M1" in chosen else np.nan
    if "M1" not in chosen:
        log.warning("no M1 solution: times relative to M1 cannot be computed")
    rows = []
    for model, ds in chosen.items():
        spi = _float(_attr(ds, "seconds_per_iteration"))
        ref = paper.get(model, {})
        rows.append({
            "model": model,
            "maneuver": _attr(ds, "maneuver", ""),
            "ns": _attr(ds, "ns"),
            "ni": _attr(ds, "ni"),
            "start": _attr(ds, "start", ""),
            "seconds_per_iteration": spi,
            "relative_to_M1": spi / m1 if np.isfinite(m1) and m1 > 0 else np.nan,
            "calls_per_iteration": _float(_attr(ds, "calls_per_iteration")),
            "call_ratio": _float(_attr(ds, "call_ratio")),
            "iterations": _attr(ds, "iterations"),
            "converged": int(is_converged(ds)),
            "reason": _attr(ds, "reason", ""),
            "paper_seconds_per_iteration": _float(ref.get("seconds")),
            "paper_relative_to_M1": _float(ref.get("relative_time")),
            "paper_call_ratio": _float(ref.get("call_ratio")),
        })
    return pd.DataFrame(rows)


def _atomic_text(path, text):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        _chmod_default(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _g(value, fmt="{:.3g}"):
    value = _float(value)
    return "" if not np.isfinite(value) else fmt.format(value)


def write_iteration_cost_table(datasets, csv_path, md_path, paper=None):
    """The iteration-cost table (Figs. 19–20 in numbers), CSV and Markdown, written atomically.

    Columns as :func:`iteration_cost`; the Markdown flags non-converged solutions.

    Returns
    -------
    pandas.DataFrame
    """
    df = iteration_cost(datasets, paper)
    _atomic_text(csv_path, df.to_csv(index=False))
    head = ["model", "condition", "s/iteration (ours)", "rel. M1 (ours)", "rel. M1 (paper)",
            "call ratio (ours)", "call ratio (paper)", "iterations", "converged"]
    lines = ["# Cost of one multiple-shooting iteration", "",
             "Ours: wall time per Newton iteration after JIT warm-up, and model calls per "
             "iteration divided by one forward simulation (NS·NI·4 calls). Paper (Kim et al. "
             "2008, Figs. 19–20): bob-up NS1500-NI6, M1 = 45 s per iteration on a 2008 PC.", "",
             "A call is one evaluation of the augmented right-hand side (states, cost, costates "
             "and control law) or of its Jacobian. For M3 and M4 each such call evaluates the "
             "model itself many times: exact Jacobians by complex step (about 25 evaluations "
             "of M4, 18 rotor-averaged evaluations of M3) and the control law's inner "
             "iterations, so their call ratio counts far fewer calls than model evaluations.",
             "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in df.itertuples(index=False):
        conv = "yes" if row.converged else f"**no** ({row.reason or 'reason not recorded'})"
        cond = f"{row.maneuver} NS{row.ns}-NI{row.ni}, {start_label(row.start)}"
        lines.append("| " + " | ".join([
            row.model, cond, _g(row.seconds_per_iteration), _g(row.relative_to_M1),
            _g(row.paper_relative_to_M1), _g(row.call_ratio, "{:.0f}"),
            _g(row.paper_call_ratio, "{:.0f}"), str(row.iterations), conv]) + " |")
    _atomic_text(md_path, "\n".join(lines) + "\n")
    return df


def _bar_text(value):
    return f"{value:.0f}" if value >= 100 else f"{value:.3g}"


def _paired_bars(df, path, number, caption, ours_col, paper_col, ylabel, datasets, note="",
                 paper_note=""):
    fig, (ax,) = _new_figure(FIGSIZE)
    x = np.arange(len(df))
    width = 0.38
    has_paper = np.isfinite(df[paper_col].astype(float)).any() if len(df) else False
    positive = []
    for i, row in enumerate(df.itertuples(index=False)):
        ours = _float(getattr(row, ours_col))
        good = bool(row.converged)
        style = ({"color": "C0", "edgecolor": "k", "linewidth": 0.6} if good else
                 {"facecolor": "white", "edgecolor": "0.45", "hatch": "//"})
        label = "ours" if good else "ours, not converged"
        if np.isfinite(ours) and ours > 0:
            ax.bar(x[i] - width / 2, ours, width, label=label, **style)
            ax.annotate(_bar_text(ours), (x[i] - width / 2, ours), ha="center", va="bottom",
                        fontsize=8, xytext=(0, 2), textcoords="offset points")
            positive.append(ours)
        else:
            ax.annotate("n/a", (x[i] - width / 2, 1.0), ha="center", va="bottom", fontsize=8)
        ref = _float(getattr(row, paper_col))
        if np.isfinite(ref) and ref > 0:
            ax.bar(x[i] + width / 2, ref, width, color="0.75", edgecolor="k", linewidth=0.6,
                   label="paper (Kim et al. 2008)")
            ax.annotate(_bar_text(ref), (x[i] + width / 2, ref), ha="center", va="bottom",
                        fontsize=8, xytext=(0, 2), textcoords="offset points")
            positive.append(ref)
    ax.set_yscale("log")
    if positive:
        ax.set_ylim(min(min(positive) / 3, 0.5), max(positive) * 4)
    else:
        _no_data(ax)
    ticks = []
    for row in df.itertuples(index=False):
        tick = row.model
        if not row.converged:
            tick += f"\n(not converged:\n{row.reason or 'reason not recorded'})"
        ticks.append(tick)
    ax.set_xticks(x, ticks)
    ax.set_xlabel("model")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, axis="y", which="major")
    if not has_paper:
        log.info("no paper values to draw in Fig. %d", number)
    _legend(fig, [ax])
    _title(fig, number, caption, datasets, extra=note, paper=paper_note if has_paper else "")
    return _save(fig, path)


def fig19_iteration_time(datasets, path, paper=None):
    """Fig. 19: time per MSM iteration relative to M1, per model, ours beside the paper's (log).

    ``paper`` defaults to :data:`rotorstudy.paper_data.ITERATION_COST` (M1 1, M2 4.5, M3 517,
    M4 390); pass ``{}`` to draw ours alone.
    """
    datasets = _as_list(datasets)
    df = iteration_cost(datasets, paper)
    note = ""
    if "M1" in set(df["model"]):
        m1 = df.loc[df["model"] == "M1", "seconds_per_iteration"].iloc[0]
        note = f"M1 = {_g(m1)} s/iteration"
    return _paired_bars(df, path, 19, "time per MSM iteration relative to M1",
                        "relative_to_M1", "paper_relative_to_M1",
                        "time per iteration / time of M1 [-]", datasets, note,
                        "bob-up NS1500-NI6, M1 = 45 s (2008 PC)")


def fig20_call_ratio(datasets, path, paper=None):
    """Fig. 20: model calls per MSM iteration over one forward simulation, ours beside the
    paper's (830, 1796, 23994, 3152; log scale)."""
    datasets = _as_list(datasets)
    df = iteration_cost(datasets, paper)
    return _paired_bars(df, path, 20, "model calls per iteration / one forward simulation",
                        "call_ratio", "paper_call_ratio",
                        "calls per iteration / forward simulation [-]", datasets, "",
                        "bob-up NS1500-NI6")


# --------------------------------------------------------------------------------------------
# Figure 21


def fig21_slalom_ns(datasets, path, control="delta_1c"):
    """Fig. 21: M3 slalom for several NS: y_N [m] (with the prescribed path) and ``control``
    [deg]; NS in the legend."""
    datasets = sorted(_as_list(datasets), key=_ns_ni)
    return _time_histories(datasets, path, 21,
                           "effect of the number of shooting nodes (slalom, M3-NI6)",
                           [("x", "y_N"), ("u", control)], base_keys=("model", "ns"),
                           color_by="curve")


#: every figure function by its file stem (results/figures/<stem>.png)
FIGURES = {f.__name__: f for f in (
    fig04_bobup_height, fig05_slalom_lateral, fig06_turn_heading, fig07_ns_study,
    fig08_ni_study, fig09_start_study, fig10_bobup_controls, fig11_bobup_attitudes,
    fig12_bobup_costates, fig13_slalom_controls, fig14_slalom_attitudes_heading_rate,
    fig15_slalom_flap, fig16_slalom_flap_rates, fig17_turn_attitudes, fig18_turn_costates,
    fig19_iteration_time, fig20_call_ratio, fig21_slalom_ns)}
