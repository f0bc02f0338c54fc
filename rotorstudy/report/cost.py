"""What an iteration costs per model: the paper's Figs. 19 (time per iteration relative to M1)
and 20 (model calls per iteration over one forward simulation), and the iteration-cost table
``results/tables/iteration_cost.{csv,md}``, ours beside the paper's numbers.

All three read the cost attributes of one solution per model (``seconds_per_iteration`` [s],
``calls_per_iteration``, ``call_ratio``); the paper's values are in
:data:`rotorstudy.report.paper_data.ITERATION_COST`.
"""
import logging

import numpy as np
import pandas as pd

from . import paper_data
from .common import (
    FIGSIZE,
    add_legend,
    add_title,
    attr,
    is_converged,
    load_all,
    model_of,
    models_in_order,
    new_figure,
    no_data,
    ns_ni,
    number,
    recorded_threads,
    solution_label,
    start_label,
    write_text,
)

log = logging.getLogger(__name__)

#: the paper's grid of its cost figures (Kim et al. 2008, Figs. 19-20), named in the subtitle
PAPER_COST_GRID = "bob-up NS1500-NI6"


def one_per_model(datasets):
    """{model: dataset} in M1..M4 order; of several per model the converged, largest-NS one."""
    by_model = {}
    for ds in datasets:
        by_model.setdefault(model_of(ds), []).append(ds)
    out = {}
    for model in models_in_order(datasets):
        group = by_model[model]
        if len(group) > 1:
            group = sorted(group, key=lambda d: (not is_converged(d), -ns_ni(d)[0]))
            log.warning("%d solutions of %s given; using %s", len(by_model[model]), model,
                        solution_label(group[0], ("code", "start")))
        out[model] = group[0]
    return out


def _row(model, ds, m1_seconds, ref):
    spi = number(attr(ds, "seconds_per_iteration"))
    return {
        "model": model,
        "maneuver": attr(ds, "maneuver", ""),
        "ns": attr(ds, "ns"),
        "ni": attr(ds, "ni"),
        "start": attr(ds, "start", ""),
        "threads": int(attr(ds, "threads", -1)),        # -1: not recorded
        "seconds_per_iteration": spi,
        "relative_to_M1": (spi / m1_seconds if np.isfinite(m1_seconds) and m1_seconds > 0
                           else np.nan),
        "calls_per_iteration": number(attr(ds, "calls_per_iteration")),
        "call_ratio": number(attr(ds, "call_ratio")),
        "iterations": attr(ds, "iterations"),
        "converged": int(is_converged(ds)),
        "reason": attr(ds, "reason", ""),
        "paper_seconds_per_iteration": number(ref.get("seconds")),
        "paper_relative_to_M1": number(ref.get("relative_time")),
        "paper_call_ratio": number(ref.get("call_ratio")),
    }


def iteration_cost(datasets, paper=None):
    """Per model: our time per iteration, relative to M1, call ratio, beside the paper's.

    Parameters
    ----------
    datasets : list of xarray.Dataset or path
        One solution per model (bob-up NS1500-NI6 in the paper).
    paper : dict, optional
        The paper's values per model (default :data:`~.paper_data.ITERATION_COST`).

    Returns
    -------
    pandas.DataFrame
        One row per model: ``model, maneuver, ns, ni, start, threads`` (numba threads of the
        solve; -1 if not recorded), ``seconds_per_iteration`` [s],
        ``relative_to_M1, calls_per_iteration, call_ratio, iterations, converged, reason,
        paper_seconds_per_iteration`` [s], ``paper_relative_to_M1, paper_call_ratio``.
    """
    paper = paper_data.ITERATION_COST if paper is None else paper
    chosen = one_per_model(load_all(datasets))
    if "M1" not in chosen:
        log.warning("no M1 solution: times relative to M1 cannot be computed")
    m1 = number(attr(chosen["M1"], "seconds_per_iteration")) if "M1" in chosen else np.nan
    return pd.DataFrame([_row(model, ds, m1, paper.get(model, {}))
                         for model, ds in chosen.items()])


def _threads_text(threads):
    """'1 thread', '2 threads', '1/2 threads': the recorded thread counts (> 0) of solutions."""
    counts = recorded_threads(threads)
    return f"{'/'.join(map(str, counts))} thread{'s' if counts != [1] else ''}"


def _g(value, fmt="{:.3g}"):
    value = number(value)
    return "" if not np.isfinite(value) else fmt.format(value)


_TABLE_INTRO = [
    "# Cost of one multiple-shooting iteration", "",
    "Ours: wall time per Newton iteration after JIT warm-up, and model calls per iteration "
    "divided by one forward simulation (NS·NI·4 calls). Paper (Kim et al. 2008, Figs. 19–20): "
    "bob-up NS1500-NI6, M1 = 45 s per iteration on a 2008 PC.", "",
    "A call is one evaluation of the augmented right-hand side (states, cost, costates and "
    "control law) or of its Jacobian. For M3 and M4 each such call evaluates the model itself "
    "many times: exact Jacobians by complex step (about 25 evaluations of M4, 18 rotor-averaged "
    "evaluations of M3) and the control law's inner iterations, so their call ratio counts far "
    "fewer calls than model evaluations.", ""]
_TABLE_HEAD = ["model", "condition", "s/iteration (ours)", "rel. M1 (ours)", "rel. M1 (paper)",
               "call ratio (ours)", "call ratio (paper)", "iterations", "converged"]


def iteration_cost_markdown(df):
    """The Markdown of the iteration-cost table (:func:`iteration_cost`); the non-converged
    solutions flagged with their reason."""
    lines = _TABLE_INTRO + ["| " + " | ".join(_TABLE_HEAD) + " |", "|" + "---|" * len(_TABLE_HEAD)]
    for row in df.itertuples(index=False):
        conv = "yes" if row.converged else f"**no** ({row.reason or 'reason not recorded'})"
        cond = f"{row.maneuver} NS{row.ns}-NI{row.ni}, {start_label(row.start)}"
        if row.threads > 0:
            cond += f", {_threads_text([row.threads])}"
        lines.append("| " + " | ".join([
            row.model, cond, _g(row.seconds_per_iteration), _g(row.relative_to_M1),
            _g(row.paper_relative_to_M1), _g(row.call_ratio, "{:.0f}"),
            _g(row.paper_call_ratio, "{:.0f}"), str(row.iterations), conv]) + " |")
    return "\n".join(lines) + "\n"


def write_iteration_cost_table(datasets, csv_path, md_path, paper=None):
    """The iteration-cost table (Figs. 19–20 in numbers), CSV and Markdown, written atomically.

    Returns
    -------
    pandas.DataFrame
        :func:`iteration_cost`.
    """
    df = iteration_cost(datasets, paper)
    write_text(csv_path, df.to_csv(index=False))
    write_text(md_path, iteration_cost_markdown(df))
    return df


# --------------------------------------------------------------------------------------------
# Figs. 19-20


def _bar_text(value):
    return f"{value:.0f}" if value >= 100 else f"{value:.3g}"


def _bar(ax, x, value, annotate=True, **style):
    """One bar with its value above it, if the value is positive; return whether drawn."""
    if not (np.isfinite(value) and value > 0):
        return False
    ax.bar(x, value, 0.38, **style)
    if annotate:
        ax.annotate(_bar_text(value), (x, value), ha="center", va="bottom", fontsize=8,
                    xytext=(0, 2), textcoords="offset points")
    return True


def _draw_pair(ax, i, row, ours_col, paper_col):
    """Our bar (hatched if not converged) and the paper's beside it; the values drawn."""
    ours, ref = number(getattr(row, ours_col)), number(getattr(row, paper_col))
    style = ({"color": "C0", "edgecolor": "k", "linewidth": 0.6, "label": "ours"}
             if row.converged else {"facecolor": "white", "edgecolor": "0.45", "hatch": "//",
                                    "label": "ours, not converged"})
    drawn = []
    if _bar(ax, i - 0.19, ours, **style):
        drawn.append(ours)
    else:
        ax.annotate("n/a", (i - 0.19, 1.0), ha="center", va="bottom", fontsize=8)
    if _bar(ax, i + 0.19, ref, color="0.75", edgecolor="k", linewidth=0.6,
            label="paper (Kim et al. 2008)"):
        drawn.append(ref)
    return drawn


def cost_bars(df, heading, ours_col, paper_col, ylabel, datasets, note="", paper_note=""):
    """Bars per model (log scale), ours beside the paper's; a non-converged model hatched and
    its tick labelled "not converged: <reason>".

    Parameters
    ----------
    df : pandas.DataFrame
        :func:`iteration_cost`.
    heading : str
        First title line.
    ours_col, paper_col : str
        Columns of ``df`` drawn.
    ylabel : str
        Axis label with unit.
    datasets : sequence of xarray.Dataset
        The solutions behind ``df`` (for the subtitle).
    note, paper_note : str
        Added to the subtitle after ours, and as the paper's part (if the paper is drawn).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, (ax,) = new_figure(FIGSIZE)
    positive = []
    for i, row in enumerate(df.itertuples(index=False)):
        positive += _draw_pair(ax, i, row, ours_col, paper_col)
    ax.set_yscale("log")
    if positive:
        ax.set_ylim(min(min(positive) / 3, 0.5), max(positive) * 4)
    else:
        no_data(ax)
    ticks = [row.model if row.converged else
             f"{row.model}\n(not converged:\n{row.reason or 'reason not recorded'})"
             for row in df.itertuples(index=False)]
    ax.set_xticks(np.arange(len(df)), ticks)
    ax.set_xlabel("model")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, axis="y", which="major")
    has_paper = bool(len(df)) and np.isfinite(df[paper_col].astype(float)).any()
    add_legend(fig, [ax])
    add_title(fig, heading, datasets, extra=note, paper=paper_note if has_paper else "")
    return fig


def iteration_time(datasets, heading, paper=None):
    """Time per MSM iteration relative to M1, per model, ours beside the paper's (paper Fig. 19;
    log scale). ``paper`` defaults to :data:`~.paper_data.ITERATION_COST` (M1 1, M2 4.5,
    M3 517, M4 390); pass ``{}`` to draw ours alone."""
    datasets = load_all(datasets)
    df = iteration_cost(datasets, paper)
    note = ""
    if "M1" in set(df["model"]):
        note = f"M1 = {_g(df.loc[df['model'] == 'M1', 'seconds_per_iteration'].iloc[0])} " \
               "s/iteration"
        if (df["threads"] > 0).any():
            note += f" ({_threads_text(df['threads'])})"
    return cost_bars(df, heading, "relative_to_M1", "paper_relative_to_M1",
                     "time per iteration / time of M1 [-]", datasets, note,
                     f"{PAPER_COST_GRID}, M1 = 45 s (2008 PC)")


def call_ratio(datasets, heading, paper=None):
    """Model calls per MSM iteration over one forward simulation, ours beside the paper's (paper
    Fig. 20: 830, 1796, 23994, 3152; log scale)."""
    datasets = load_all(datasets)
    return cost_bars(iteration_cost(datasets, paper), heading, "call_ratio", "paper_call_ratio",
                     "calls per iteration / forward simulation [-]", datasets, "",
                     PAPER_COST_GRID)
