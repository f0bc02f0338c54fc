"""How the solves converge: the NS, NI and start studies (paper Figs. 7, 8, 9, 21) and the table
of the smallest NS that converges from each start (``results/tables/start_ns_study.{csv,md}``).

The figure builders take the study's solutions and the heading from
:mod:`rotorstudy.report.catalogue` and return a :class:`matplotlib.figure.Figure`; the legend
names what the study varies (NS, NI or start), the subtitle what its solutions share.
"""
import logging

import numpy as np
import pandas as pd
from matplotlib.ticker import MaxNLocator

from . import paper_data
from .common import (
    FIGSIZE,
    add_legend,
    add_title,
    attr,
    line_styles,
    load_all,
    new_figure,
    no_data,
    ns_ni,
    run_code,
    solution_label,
    write_text,
)
from .trajectories import time_histories

log = logging.getLogger(__name__)


def _residual(ds):
    """(iteration, residual) where the residual is finite and positive; None (logged)."""
    if "residual" not in ds.data_vars:
        log.warning("%s: variable 'residual' missing; skipped", run_code(ds))
        return None
    res = ds["residual"]
    dim = res.dims[0]
    it = np.asarray(ds[dim].values if dim in ds.coords else np.arange(res.sizes[dim]), float)
    values = np.asarray(res.values, float)
    ok = np.isfinite(values) & (values > 0)
    if not ok.any():
        log.warning("%s: a positive finite residual missing; skipped", run_code(ds))
        return None
    return it[ok], values[ok]


def residual_histories(datasets, heading, keys, sort_key):
    """Residual norm (log scale) against Newton iteration, one curve per solution.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset or path
    heading : str
        First title line.
    keys : sequence of str
        Legend keys (:func:`~.common.solution_label`), e.g. ``("model", "ns")``.
    sort_key : callable
        Orders the curves (Dataset -> sortable).

    Returns
    -------
    matplotlib.figure.Figure
    """
    datasets = sorted(load_all(datasets), key=sort_key)
    fig, (ax,) = new_figure(FIGSIZE)
    drawn = False
    for ds, style in zip(datasets, line_styles(datasets, color_by="curve")):
        got = _residual(ds)
        if got is None:
            continue
        marker = "o" if got[0].size <= 60 else None
        ax.semilogy(*got, marker=marker, ms=3.5, label=solution_label(ds, keys), **style)
        drawn = True
    if not drawn:
        no_data(ax)
    ax.set_xlabel("Newton iteration [-]")
    ax.set_ylabel(r"residual norm $\|F\|$ [-] (scaled)")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.grid(alpha=0.3, which="major")
    add_legend(fig, [ax])
    add_title(fig, heading, datasets)
    return fig


def ns_study(datasets, heading):
    """Residual histories for several NS (paper Fig. 7); legend NS=..."""
    return residual_histories(datasets, heading, keys=("model", "ns"), sort_key=ns_ni)


def ni_study(datasets, heading):
    """Residual histories for several NI (paper Fig. 8); legend NI=..."""
    return residual_histories(datasets, heading, keys=("model", "ni"),
                              sort_key=lambda ds: ns_ni(ds)[::-1])


def _impulsive_first(ds):
    start = str(attr(ds, "start", ""))
    return (start != "impulsive", start)


def start_study(datasets, heading):
    """Residual histories by start method, the impulsive start first (paper Fig. 9)."""
    return residual_histories(datasets, heading, keys=("model", "start"),
                              sort_key=_impulsive_first)


def ns_solution_study(datasets, heading, control="delta_1c"):
    """One model's solutions at several NS: y_N [m] with the prescribed path and ``control``
    [deg], NS in the legend (paper Fig. 21)."""
    datasets = sorted(load_all(datasets), key=ns_ni)
    return time_histories(datasets, heading, [("x", "y_N"), ("u", control)],
                          base_keys=("model", "ns"), color_by="curve")


# --------------------------------------------------------------------------------------------
# the smallest NS per start


def start_ns_rows(datasets):
    """One row per solution of ``solve.start_ns_study``, sorted by start, then NS.

    Returns
    -------
    pandas.DataFrame
        Columns ``maneuver, model, ns, ni, start, converged, reason, iterations, cost, seconds``
        (total solve time [s]), ``threads`` (numba threads it ran with; -1 for a file written
        before they were recorded) and ``jacobian`` (the blocks used); ``cost`` is NaN where the
        solve did not converge.
    """
    rows = []
    for ds in datasets:
        a = ds.attrs
        seconds = ds["seconds"].values if "seconds" in ds else np.array([])
        rows.append({"maneuver": a["maneuver"], "model": a["model"], "ns": int(a["ns"]),
                     "ni": int(a["ni"]), "start": str(a["start"]).removesuffix(".nc"),
                     "converged": int(a["converged"]), "reason": str(a["reason"]),
                     "iterations": int(a["iterations"]),
                     "cost": float(a["cost"]) if a["converged"] else np.nan,
                     "seconds": float(np.nansum(seconds)),
                     "threads": int(a.get("threads", -1)),
                     "jacobian": str(a.get("jacobian", ""))})
    if not rows:
        raise ValueError("start_ns_study: no solution files given")
    return pd.DataFrame(rows).sort_values(["start", "ns"], kind="stable")


def _start_ns_markdown(df):
    first = df.iloc[0]
    lines = [f"# Smallest NS that converges, {first['model']} {first['maneuver']}, "
             f"NI{first['ni']}", ""]
    note = paper_data.MIN_NS_NOTES.get(str(first["model"]))
    if note:
        lines += [f"Paper: {note}", ""]
    lines += ["| start | smallest converged NS | NS tried |", "|---|---|---|"]
    for start, grp in df.groupby("start", sort=False):
        ok = grp[grp["converged"] == 1]["ns"]
        lines.append(f"| {start} | {int(ok.min()) if len(ok) else 'none'} | "
                     + ", ".join(str(v) for v in grp["ns"]) + " |")
    lines += ["", "| NS | start | result | iterations | J | solve time [s] | threads | blocks |",
              "|---|---|---|---|---|---|---|---|"]
    for r in df.itertuples():
        cost = f"{r.cost:.4f}" if r.converged else "–"
        lines.append(f"| {r.ns} | {r.start} | {r.reason} | {r.iterations} | {cost} | "
                     f"{r.seconds:.1f} | {r.threads if r.threads > 0 else '?'} | {r.jacobian} |")
    return "\n".join(lines) + "\n"


def write_start_ns_table(datasets, csv_path, md_path):
    """The smallest NS that converges from each start: one row per solution (NS, start, result,
    iterations, J, solve time [s]), and the smallest converged NS per start.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset
        Solutions of ``solve.start_ns_study`` (any order).
    csv_path, md_path : path-like
        Outputs (written atomically).

    Returns
    -------
    pandas.DataFrame
        :func:`start_ns_rows`.
    """
    df = start_ns_rows(datasets)
    write_text(csv_path, df.to_csv(index=False))
    write_text(md_path, _start_ns_markdown(df))
    return df
