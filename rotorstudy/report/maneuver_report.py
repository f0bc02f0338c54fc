"""Every configured manoeuvre's own figures and performance table, whatever its type.

The paper's figures (:mod:`.catalogue`) exist for the paper's three types only; a user's
manoeuvre (``polynomial``, ``table``, ``outputs``) has none there. This module gives **every**
manoeuvre with ``solve.grids`` runs, the paper's three included, the same report, planned from
the run plan (:func:`plan_maneuver_reports`), never listed by hand:

- ``results/figures/maneuvers/NAME.png`` (:func:`overview`): its solved models overlaid: each
  reduced state it prescribes against its target (dashed black), the four controls, the
  attitudes phi, theta, psi and the body rates p, q, r;
- if the manoeuvre has ``performance`` bounds, ``results/figures/performance/NAME.png``
  (:func:`performance_figure`): per output with bounds its error to the target, with the
  desired and adequate bands and final-value boxes drawn around zero and the time limits, each
  model's verdict in the legend; and ``results/tables/performance_NAME.{csv,md}``
  (:func:`write_performance_table`): a row per solution (model, grid, start, converged, verdict,
  per output the shares of the window inside the bands, the final and largest errors, the
  settle times) read from the solution files' ``performance_*`` attributes
  (:func:`rotorstudy.solution.performance_attrs`, written by the solve stage); and, per
  solution, whether its model is good enough for this manoeuvre by the model-selection map's
  criterion (:func:`model_adequacy`): against M4 on the same grid, the largest RMS difference of
  the four controls and the cost's relative difference.

A solution that did not converge is drawn grey and dashed, its legend label "(not converged:
REASON)" (:func:`.common.solution_label`); it does not set the axis limits when a converged one
shares the panel; its performance is "not assessed" (its last iterate is not a solution) and its
table row says so. Angles in degrees, everything else SI, as in the paper's figures.
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..performance import LEVELS
from ..solution import NOT_ASSESSED, attr, is_converged
from ..states import CONTROL_NAMES
from .common import (
    TARGET_STYLE, add_legend, add_title, distinguishing_keys, limit_y, line_styles, load_all,
    new_figure, no_data, save_figure, solution_label, write_text,
)
from .series import PLOT_UNITS, axis_label, plotted_series, si_unit
from .sweep_metrics import difference_metrics

log = logging.getLogger(__name__)

__all__ = ["CONTROLS", "MANEUVER_FIGURE_DIR", "PERFORMANCE_FIGURE_DIR", "PERFORMANCE_TABLE",
           "RATES", "ATTITUDES", "ManeuverReport", "draw_overview", "draw_performance",
           "model_adequacy",
           "overview", "performance_figure", "performance_rows", "plan_maneuver_reports",
           "write_performance_table"]

#: figure stems under ``results/figures/``: the overview and the performance figure of NAME
MANEUVER_FIGURE_DIR = "maneuvers"
PERFORMANCE_FIGURE_DIR = "performance"
#: table stem under ``results/tables/`` (``.csv`` and ``.md``)
PERFORMANCE_TABLE = "performance_{maneuver}"
#: Which model is good enough (:func:`model_adequacy`): the reference model, and the largest
#: RMS difference of any control to its solution [deg]. Assumption: the model-selection map's
#: criterion and its default (config ``sweeps.NAME.tolerance.control_rms_deg: 0.5``), so that a
#: library manoeuvre's answer reads as the map's: the optimal controls, which the paper shows
#: differ with fidelity while the tracked outputs agree, judged against the highest fidelity.
ADEQUACY_REFERENCE = "M4"
ADEQUACY_CONTROL_RMS_DEG = 0.5

CONTROLS = CONTROL_NAMES
ATTITUDES = ("phi", "theta", "psi")
RATES = ("p", "q", "r")
#: panels per row of the overview (the four controls fill one row)
_COLUMNS = 4
#: the bands' colours (desired inside adequate) and the final-value boxes' edges
_BAND_COLORS = {"desired": "#b7e4b7", "adequate": "#fbe3a7"}
_FINAL_COLORS = {"desired": "#2e8b57", "adequate": "#d08a00"}
_NOT_CONVERGED = ("a grey short-dashed curve marks a solution that did not converge (its "
                  "legend label gives the reason)")


# ------------------------------------------------------------------------------- the plan
@dataclass(frozen=True)
class ManeuverReport:
    """The report files of one manoeuvre and the solutions they draw.

    Attributes
    ----------
    maneuver : str
        Its name (key under ``maneuvers``).
    spec : rotorstudy.maneuvers.ManeuverSpec
    inputs : tuple of str
        Its ``solve.grids`` solution files, in configuration order.
    """

    maneuver: str
    spec: object
    inputs: tuple

    @property
    def has_performance(self):
        return self.spec.performance is not None

    @property
    def overview_stem(self):
        """``maneuvers/NAME``: the overview's stem under ``results/figures/``."""
        return f"{MANEUVER_FIGURE_DIR}/{self.maneuver}"

    @property
    def performance_stem(self):
        """``performance/NAME``: the performance figure's stem under ``results/figures/``."""
        return f"{PERFORMANCE_FIGURE_DIR}/{self.maneuver}"

    @property
    def table_stem(self):
        """``performance_NAME``: the performance table's stem under ``results/tables/``."""
        return PERFORMANCE_TABLE.format(maneuver=self.maneuver)

    def _what(self):
        s = self.spec
        return (f"Manoeuvre {self.maneuver} (type {s.type}, from trim {s.start}, horizon "
                f"{s.t_final:g} s; prescribed: {', '.join(s.prescribed)})")

    @property
    def overview_caption(self):
        return (f"{self._what()}: its solve.grids solutions overlaid, one colour per model: "
                "each reduced state whose target differs from trim against that target (dashed "
                "black; a prescribed heading brings its rate, and a rate its heading), the four "
                "controls delta_0, delta_1c, delta_1s, delta_tr [deg] (full values, trim "
                "included), the attitudes phi, theta, psi [deg] and the body rates p, q, r "
                f"[deg/s]; {_NOT_CONVERGED}.")

    @property
    def performance_caption(self):
        p = self.spec.performance
        limit = ("" if p.time_limit is None else
                 f"; vertical lines: the time limits, desired {p.time_limit.desired:g} s and "
                 f"adequate {p.time_limit.adequate:g} s")
        return (f"{self._what()}: task performance. Per output with bounds, its error to the "
                "target (a held output's target is its trim), with the desired (green) and "
                "adequate (amber) bands the output must stay in for "
                f"{p.share:.0%} of the window [{p.window[0]:g}, {p.window[1]:g}] s, and the "
                "final-value bands (boxes at the end, from the time limit where there is "
                f"one){limit}. Legend: each solution's verdict (desired / adequate / "
                f"inadequate); a solution that did not converge is drawn grey and dashed and "
                "not assessed. Bounds are those of the manoeuvre's config (the library's are "
                "illustrative, docs/maneuver-library.md).")


def plan_maneuver_reports(plan):
    """The report of every configured manoeuvre that has ``solve.grids`` runs.

    Parameters
    ----------
    plan : rotorstudy.config.Plan

    Returns
    -------
    dict of str to ManeuverReport
        By manoeuvre name, in the order of ``maneuvers:``.
    """
    out = {}
    for name, spec in plan.maneuvers.items():
        paths = plan.solutions("grids", name)
        if paths:
            out[name] = ManeuverReport(name, spec, tuple(paths))
    return out


# ------------------------------------------------------------------------------- curves
def _plot_factor(name):
    """The factor from SI to plot units of reduced state ``name`` (deg for angles)."""
    return PLOT_UNITS.get(si_unit(name, "x") or "1", ("", 1.0))[1]


def _reduced(ds, name, var="reduced"):
    """(time [s], values in plot units) of reduced state ``name`` from ``var`` (``reduced`` or
    ``reduced_target``), None if the file lacks it."""
    if var not in ds.data_vars or "reduced_state" not in ds.coords:
        return None
    names = [str(n) for n in ds["reduced_state"].values]
    if name not in names:
        return None
    return (np.asarray(ds["time"].values, float),
            np.asarray(ds[var].sel(reduced_state=name).values, float) * _plot_factor(name))


def _draw_curves(ax, datasets, styles, keys, curves, label):
    """Draw one curve per dataset (``curves(ds)`` -> (t, y) or None); the y limits from the
    converged ones (all of them if none converged). Returns whether anything was drawn."""
    any_converged = any(is_converged(ds) for ds in datasets)
    limits, drawn = [], False
    for ds, style in zip(datasets, styles):
        got = curves(ds)
        if got is None:
            continue
        ax.plot(got[0], got[1], label=solution_label(ds, keys), **style)
        if is_converged(ds) or not any_converged:
            limits.append(got[1])
        drawn = True
    ax.set_ylabel(label)
    ax.grid(alpha=0.3)
    if not drawn:
        no_data(ax)
    return limits


def _output_panel(ax, datasets, styles, keys, name):
    limits = _draw_curves(ax, datasets, styles, keys, lambda ds: _reduced(ds, name),
                          axis_label(name, "x"))
    for ds in datasets:
        target = _reduced(ds, name, "reduced_target")
        if target is not None:
            ax.plot(*target, label="target (prescribed path)", **TARGET_STYLE)
            limits.append(target[1])
            break
    limit_y(ax, limits)
    ax.set_title(f"prescribed: {name}", fontsize=9)


def _series_panel(ax, datasets, styles, keys, name, source):
    def curve(ds):
        s = plotted_series(ds, name, source)
        return None if s is None else (s.time, s.values)

    limit_y(ax, _draw_curves(ax, datasets, styles, keys, curve, axis_label(name, source)))


def overview(datasets, spec, heading=None):
    """The overview figure of one manoeuvre: its solutions overlaid.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset or path
        Its solutions (any models and grids).
    spec : rotorstudy.maneuvers.ManeuverSpec
        The manoeuvre (its prescribed states: :attr:`~ManeuverSpec.tracked_names`).
    heading : str, optional
        First title line (default: the manoeuvre's name, type and start).

    Returns
    -------
    matplotlib.figure.Figure
        Rows of :data:`_COLUMNS` panels: the prescribed reduced states against their targets,
        the four controls, phi theta psi, p q r [deg, deg/s, SI].
    """
    datasets = load_all(datasets)
    outputs = list(spec.tracked_names)
    rows_out = max(1, math.ceil(len(outputs) / _COLUMNS))
    nrows = rows_out + 3
    fig, axes = new_figure((14, 2.5 * nrows + 1.2), nrows, _COLUMNS)
    keys = distinguishing_keys(datasets)
    styles = line_styles(datasets)
    grid = [axes[r * _COLUMNS:(r + 1) * _COLUMNS] for r in range(nrows)]
    out_axes = [ax for row in grid[:rows_out] for ax in row]
    for ax, name in zip(out_axes, outputs):
        _output_panel(ax, datasets, styles, keys, name)
    for ax in out_axes[len(outputs):]:
        ax.set_visible(False)
    panels = ([(ax, c, "u") for ax, c in zip(grid[rows_out], CONTROLS)]
              + [(ax, s, "x") for ax, s in zip(grid[rows_out + 1], ATTITUDES)]
              + [(ax, s, "x") for ax, s in zip(grid[rows_out + 2], RATES)])
    for ax, name, source in panels:
        _series_panel(ax, datasets, styles, keys, name, source)
    for row in grid[rows_out + 1:]:
        row[-1].set_visible(False)
    for ax in grid[-1][:-1] + [grid[rows_out][-1]]:
        ax.set_xlabel("time [s]")
    for ax in axes:
        ax.tick_params(labelbottom=True)
    add_legend(fig, [ax for ax in axes if ax.get_visible()])
    add_title(fig, heading or _heading(spec), datasets)
    return fig


def _heading(spec, what="solutions"):
    return (f"Manoeuvre {spec.name} ({spec.type}, from {spec.start}; prescribed "
            f"{', '.join(spec.prescribed)}): {what}")


# ------------------------------------------------------------------------------- performance
def _verdict(ds):
    """The solution's verdict as its file records it (:func:`rotorstudy.solution.performance_attrs`)."""
    return attr(ds, "performance_verdict") or "not recorded"


def _error(ds, bounds):
    """(time, value − target in the bound's unit) of one output, None if the file lacks it."""
    got, target = _reduced(ds, bounds.name), _reduced(ds, bounds.name, "reduced_target")
    if got is None or target is None:
        return None
    # plot units are deg for angles; the bound's unit may be rad (angle_unit: rad)
    to_bound = 1.0 / (_plot_factor(bounds.name) * bounds.scale)
    return got[0], (got[1] - target[1]) * to_bound


def _bands(ax, perf, bounds):
    w0, w1 = perf.window
    if bounds.band is not None:
        for level in reversed(LEVELS):        # adequate below, desired above it
            half = bounds.band.get(level)
            ax.fill_between([w0, w1], -half, half, color=_BAND_COLORS[level], alpha=0.8,
                            lw=0, label=f"{level} band", zorder=0)
    if bounds.final is not None:
        for level in LEVELS:
            half = bounds.final.get(level)
            # from the time limit (at least 3 % of the window wide, to be seen) to the end
            t0 = min(perf.time_limit.get(level) if perf.time_limit is not None else w1,
                     w1 - 0.03 * (w1 - w0))
            ax.add_patch(_box(t0, w1, half, _FINAL_COLORS[level], f"{level} final band"))
    if perf.time_limit is not None:
        for level in LEVELS:
            ax.axvline(perf.time_limit.get(level), color=_FINAL_COLORS[level], ls=":", lw=1.2,
                       label=f"{level} time limit")


def _box(t0, t1, half, color, label):
    from matplotlib.patches import Rectangle

    return Rectangle((t0, -half), t1 - t0, 2 * half, fill=False, edgecolor=color, lw=1.6,
                     label=label, zorder=3)


def performance_figure(datasets, spec, heading=None):
    """The task-performance figure of one manoeuvre (it must have ``performance`` bounds).

    One panel per output with bounds: ``value − target`` [the bound's unit] of each solution,
    the desired and adequate bands (filled), the final-value bands (boxes from the time limit,
    or over the last 3 % of the window, to its end) and the time limits (dotted). Each curve's
    legend label carries the verdict its file records.

    Returns
    -------
    matplotlib.figure.Figure
    """
    perf = spec.performance
    if perf is None:
        raise ValueError(f"manoeuvre {spec.name!r} has no performance bounds "
                         "(maneuvers.NAME.performance)")
    datasets = load_all(datasets)
    n = len(perf.outputs)
    ncols = 2 if n > 1 else 1
    nrows = math.ceil(n / ncols)
    fig, axes = new_figure((12 if ncols == 2 else 8, 3.0 * nrows + 1.6), nrows, ncols)
    keys = distinguishing_keys(datasets)
    styles = line_styles(datasets)
    labels = {id(ds): f"{solution_label(ds, keys)}: {_verdict(ds)}" for ds in datasets}
    any_converged = any(is_converged(ds) for ds in datasets)
    for ax, bounds in zip(axes, perf.outputs):
        _bands(ax, perf, bounds)
        limits = []
        for ds, style in zip(datasets, styles):
            got = _error(ds, bounds)
            if got is None:
                continue
            ax.plot(*got, label=labels[id(ds)], zorder=4, **style)
            if is_converged(ds) or not any_converged:
                inside = (got[0] >= perf.window[0]) & (got[0] <= perf.window[1])
                limits.append(got[1][inside])
        widest = max(b.adequate for b in (bounds.band, bounds.final) if b is not None)
        limits.append(np.array([-1.3 * widest, 1.3 * widest]))
        limit_y(ax, limits)
        ax.set_xlim(perf.window)
        ax.set_ylabel(f"{bounds.name} − target [{bounds.unit.replace(' s-1', '/s')}]")
        ax.grid(alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax in axes[max(0, n - ncols):n]:
        ax.set_xlabel("time [s]")
    for ax in axes:
        ax.tick_params(labelbottom=True)
    add_legend(fig, axes[:n], ncol=2, order=_solutions_first)
    add_title(fig, heading or _heading(spec, "task performance"), datasets)
    return fig


def _solutions_first(labels):
    """Legend order: the solutions (with their verdicts), then the bands and limits."""
    marks = [label for label in labels if label.startswith(LEVELS)]
    return [label for label in labels if label not in marks] + marks


def draw_overview(report, datasets, path):
    """:func:`overview` of ``report`` (a :class:`ManeuverReport`) written to ``path``."""
    return save_figure(overview(datasets, report.spec), path)


def draw_performance(report, datasets, figure_path, csv_path, md_path):
    """:func:`performance_figure` and :func:`write_performance_table` of ``report``."""
    datasets = load_all(datasets)
    save_figure(performance_figure(datasets, report.spec), figure_path)
    return write_performance_table(datasets, report.spec, csv_path, md_path)


# ------------------------------------------------------------------------------- the table
def _columns(perf):
    """The per-output columns of the table, ``(column, attribute suffix, heading)``."""
    cols = []
    for b in perf.outputs:
        unit = b.unit.replace(" s-1", "/s")
        if b.band is not None:
            for level in LEVELS:
                cols.append((f"{b.name}_share_{level}", f"{b.name}_share_{level}",
                             f"{b.name} share in {level} band"))
        if b.final is not None:
            cols.append((f"{b.name}_final_error", f"{b.name}_final_error",
                         f"{b.name} final error [{unit}]"))
        cols.append((f"{b.name}_max_error", f"{b.name}_max_error",
                     f"{b.name} max error [{unit}]"))
    if perf.time_limit is not None:
        for level in LEVELS:
            cols.append((f"settle_time_{level}", f"settle_time_{level}",
                         f"final bands reached ({level}) [s]"))
    return cols


def model_adequacy(datasets, reference=ADEQUACY_REFERENCE,
                   tolerance_deg=ADEQUACY_CONTROL_RMS_DEG):
    """Whether each solution's model is good enough for its manoeuvre, by the map's criterion.

    Each solution is compared with the ``reference`` model's solution on the same grid (NS, NI):
    good enough ("within") when both converged and every control's RMS difference over the
    horizon is at most ``tolerance_deg`` (:func:`.sweep_metrics.difference_metrics`).

    Returns
    -------
    list of dict
        Per dataset, in order: ``reference`` (its label, or None), ``cost_vs_reference`` (J / J_ref
        - 1), ``control_rms_vs_reference`` [deg] (the largest of the four), and ``adequacy``:
        ``reference`` (the reference itself), ``within``, ``outside``, ``not judged: …`` (no
        converged reference on its grid) or ``not converged``.
    """
    datasets = load_all(datasets)
    refs = {(attr(ds, "ns"), attr(ds, "ni")): ds for ds in datasets
            if attr(ds, "model") == reference}
    out = []
    for ds in datasets:
        grid = (attr(ds, "ns"), attr(ds, "ni"))
        ref = refs.get(grid)
        row = {"reference": None, "cost_vs_reference": np.nan,
               "control_rms_vs_reference": np.nan}
        if attr(ds, "model") == reference:
            row["adequacy"] = "reference" if is_converged(ds) else "not converged"
        elif not is_converged(ds):
            row["adequacy"] = "not converged"
        elif ref is None:
            row["adequacy"] = f"not judged: no {reference} on NS{grid[0]}-NI{grid[1]}"
        elif not is_converged(ref):
            row["adequacy"] = f"not judged: {reference} not converged"
        else:
            rms = float(np.max(difference_metrics(ds, ref)["control_rms"]))
            row.update(reference=f"{reference}-NS{grid[0]}-NI{grid[1]}",
                       cost_vs_reference=float(attr(ds, "cost")) / float(attr(ref, "cost")) - 1,
                       control_rms_vs_reference=rms,
                       adequacy="within" if rms <= tolerance_deg else "outside")
        out.append(row)
    return out


def performance_rows(datasets, spec):
    """The table's rows, one per solution (:data:`pandas.DataFrame`).

    Columns: ``maneuver``, ``model``, ``ns``, ``ni``, ``start``, ``converged`` (0/1),
    ``reason``, ``verdict`` (``desired``, ``adequate``, ``inadequate``, or ``not assessed`` for
    a solution that did not converge), ``desired_met``, ``adequate_met`` (1/0, NaN if not
    assessed) and per output ``NAME_share_desired`` / ``_adequate`` (share of the window inside
    the band), ``NAME_final_error`` (value − target at the window's end), ``NAME_max_error``,
    in the output's config unit, and ``settle_time_desired`` / ``_adequate`` [s] (when every
    final band is reached for good; NaN: never). Values are the files' ``performance_*``
    attributes. Then the cost ``J`` [s] (NaN if not converged) and :func:`model_adequacy`'s
    ``reference``, ``cost_vs_reference``, ``control_rms_vs_reference`` [deg] and ``adequacy``.
    """
    perf = spec.performance
    rows = []
    datasets = load_all(datasets)
    for ds, adequacy in zip(datasets, model_adequacy(datasets)):
        verdict = _verdict(ds)
        assessed = verdict != NOT_ASSESSED and verdict != "not recorded"
        row = {"maneuver": spec.name, "model": attr(ds, "model"), "ns": attr(ds, "ns"),
               "ni": attr(ds, "ni"), "start": attr(ds, "start"),
               "converged": int(is_converged(ds)), "reason": attr(ds, "reason"),
               "verdict": verdict}
        for level in LEVELS:
            row[f"{level}_met"] = (float(attr(ds, f"performance_{level}_met")) if assessed
                                   else np.nan)
        for col, suffix, _ in _columns(perf):
            value = attr(ds, f"performance_{suffix}") if assessed else None
            row[col] = np.nan if value is None else float(value)
        # a last iterate's cost is not a result: NaN unless converged
        row["J"] = float(attr(ds, "cost")) if is_converged(ds) else np.nan
        row.update(adequacy)
        rows.append(row)
    return pd.DataFrame(rows)


def _cell(value, fmt):
    if isinstance(value, float) and not np.isfinite(value):
        return "–"
    return format(value, fmt) if isinstance(value, float) else str(value)


def performance_markdown(df, spec):
    """The Markdown of :func:`performance_rows`."""
    perf = spec.performance
    cols = _columns(perf)
    head = (["model", "grid", "start", "converged", "verdict"] + [h for _, _, h in cols]
            + ["J [s]", f"J against {ADEQUACY_REFERENCE}",
               f"control RMS difference to {ADEQUACY_REFERENCE} [deg]",
               f"good enough (≤ {ADEQUACY_CONTROL_RMS_DEG:g}° RMS)"])
    bounds = []
    for b in perf.outputs:
        unit = b.unit.replace(" s-1", "/s")
        for crit, levels in (("band", b.band), ("final", b.final)):
            if levels is not None:
                bounds.append(f"{b.name} {crit} ±{levels.desired:g} / ±{levels.adequate:g} "
                              f"{unit}")
    limit = ("" if perf.time_limit is None else
             f" Time limit (every final band reached for good): {perf.time_limit.desired:g} s "
             f"desired, {perf.time_limit.adequate:g} s adequate.")
    lines = [f"# Task performance: {spec.name}", "",
             f"Window [{perf.window[0]:g}, {perf.window[1]:g}] s; a band is met when the output "
             f"is inside it for at least {perf.share:g} of the window. Bounds (desired / "
             f"adequate): {'; '.join(bounds)}.{limit} Verdict: desired when every desired "
             "criterion holds, else adequate when every adequate one does, else inadequate "
             "(rotorstudy.performance). A solution that did not converge is not assessed. "
             f"Good enough: the model-selection map's criterion, every control within "
             f"{ADEQUACY_CONTROL_RMS_DEG:g}° RMS of {ADEQUACY_REFERENCE}'s solution on the same "
             "grid, both converged.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for row in df.to_dict("records"):
        conv = "yes" if row["converged"] else f"**no** ({row['reason'] or 'reason not recorded'})"
        cells = [str(row["model"]), f"NS{row['ns']}-NI{row['ni']}", str(row["start"]), conv,
                 f"**{row['verdict']}**"]
        for col, _, _ in cols:
            fmt = ".3f" if "_share_" in col else ".3g"
            cells.append(_cell(row[col], fmt))
        rel = row["cost_vs_reference"]
        cells += [_cell(row["J"], ".6g"),
                  "–" if not np.isfinite(rel) else f"{100 * rel:+.2f} %",
                  _cell(row["control_rms_vs_reference"], ".3g"), str(row["adequacy"])]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_performance_table(datasets, spec, csv_path, md_path):
    """``results/tables/performance_NAME.{csv,md}``, written atomically; returns the rows."""
    df = performance_rows(datasets, spec)
    write_text(csv_path, df.to_csv(index=False))
    write_text(md_path, performance_markdown(df, spec))
    return df
