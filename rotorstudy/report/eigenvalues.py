"""Eigenvalues of every model: the paper's Table 3 (``results/tables/table3_eigenvalues*``) and the
eigenvalue maps (``results/figures/eigenvalues_{flight}.png``), from ``results/linear/{flight}.nc``
alone, ours beside the paper's printed roots [rad/s].
"""
import numpy as np
import pandas as pd

from ..io import pairs_to_complex
from . import paper_data
from .common import new_figure, save_figure, write_text

TABLE3_COLUMNS = {
    # column title: (variable in results/linear/{flight}.nc, paper column)
    "M2/M4 averaged": ("eig_M2_averaged", "M2/M4 averaged"),
    "M4 Floquet": ("eig_M4_floquet", "M2/M4 Floquet"),
    "M3 averaged": ("eig_M3_averaged", "M3 averaged"),
    "M1 reduced": ("eig_M1_reduced", "M1 reduced"),
}
#: marker and colour of each column in the eigenvalue map
MAP_STYLES = {"M2/M4 averaged": ("o", "C0"), "M4 Floquet": ("x", "C1"),
              "M3 averaged": ("s", "C2"), "M1 reduced": ("+", "C3")}
#: the zoom of the map's right panel: real and imaginary part limits [rad/s]
RIGID_BODY_ZOOM = ((-1.0, 0.7), (-2.5, 2.5))


def _upper(roots):
    """One root per conjugate pair (Im >= 0), sorted by |s| then Im."""
    r = np.asarray(roots, dtype=complex)
    r = r[r.imag >= -1e-12]
    return r[np.lexsort((r.imag, np.abs(r)))]


def _fmt(s):
    if s is None or (isinstance(s, float) and np.isnan(s)):
        return ""
    s = complex(s)
    if abs(s.imag) < 1e-9:
        return f"{s.real:.4g}"
    return f"{s.real:.4g} ± {abs(s.imag):.4g}i"


def eigen_table(linear_ds):
    """Our roots [rad/s] per Table 3 column, one per conjugate pair, as a dict of lists."""
    return {col: list(_upper(pairs_to_complex(linear_ds[var]).values))
            for col, (var, _) in TABLE3_COLUMNS.items()}


def _paper_upper(pcol):
    return list(_upper(paper_data.table3_roots(pcol)))


def table3_rows(ours, with_paper=True):
    """Table 3 in long form: ``column, source`` (rotorstudy | paper), ``index, real, imag, wn``
    [rad/s] and ``zeta`` [-]."""
    rows = []
    for col, (_, pcol) in TABLE3_COLUMNS.items():
        sources = [("rotorstudy", ours[col])]
        if with_paper:
            sources.append(("paper", _paper_upper(pcol)))
        for src, vals in sources:
            for i, s in enumerate(vals):
                wn = abs(s)
                rows.append({"column": col, "source": src, "index": i, "real": s.real,
                             "imag": s.imag, "wn": wn,
                             "zeta": -s.real / wn if wn > 0 else np.nan})
    return pd.DataFrame(rows)


def _side_by_side(ours, with_paper):
    """The Markdown lines of the side-by-side table: header, rule, one line per root index."""
    n = max(len(v) for v in ours.values())
    if with_paper:
        n = max(n, max(len(paper_data.TABLE3[c]) for c in paper_data.TABLE3))
    head = []
    for col, (_, pcol) in TABLE3_COLUMNS.items():
        head += [f"{col} (ours)"] + ([f"{pcol} (paper)"] if with_paper else [])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for i in range(n):
        cells = []
        for col, (_, pcol) in TABLE3_COLUMNS.items():
            cells.append(_fmt(ours[col][i]) if i < len(ours[col]) else "")
            if with_paper:
                p = _paper_upper(pcol)
                cells.append(_fmt(p[i]) if i < len(p) else "")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def table3_markdown(ours, flight, with_paper=True, aircraft=None, source=None):
    """The Markdown of Table 3: side by side with the paper's, then ζ and ωn of ours.

    ``aircraft`` (its file's ``name``) goes into the title; ``source`` is the linear-model file
    the roots come from (default ``results/linear/{flight}.nc``, the Bo-105's results root).
    """
    source = source or f"results/linear/{flight}.nc"
    of = f", {aircraft}" if aircraft else ""
    lines = [f"# Table 3: system eigenvalues [rad/s], flight `{flight}`{of}", "",
             "One entry per conjugate pair (a ± bi), each column sorted by modulus. Ours from "
             f"`{source}`; heading and position roots (zero) left out.",
             ""]
    if with_paper:
        lines += ["The paper does not state its flight condition nor publish its blade data; "
                  "its flap damping implies a Lock number near 6.5 where the Padfield set gives "
                  "5.07 (reference/bo105.md). "
                  + " ".join(f"Paper, {k}: {v}." for k, v in paper_data.TABLE3_NOTES.items()), ""]
    lines += _side_by_side(ours, with_paper)
    lines += ["", "## Our roots with damping ratio and natural frequency", "",
              "| model | root [rad/s] | damping ratio ζ | natural frequency ωn [rad/s] |",
              "|---|---|---|---|"]
    for col in TABLE3_COLUMNS:
        for s in ours[col]:
            wn = abs(s)
            zeta = -s.real / wn if wn > 0 else float("nan")
            lines.append(f"| {col} | {_fmt(s)} | {zeta:.3f} | {wn:.4g} |")
    return "\n".join(lines) + "\n"


def write_table3(linear_ds, csv_path, md_path, with_paper=True, aircraft=None, source=None):
    """Table 3: our roots in the paper's four columns, the paper's beside them.

    Parameters
    ----------
    linear_ds : xarray.Dataset
        ``results/linear/{flight}.nc`` (the variables of :data:`TABLE3_COLUMNS`).
    csv_path, md_path : path-like
        Outputs, written atomically. CSV: :func:`table3_rows`; Markdown: side by side, each
        column sorted by |s|, the paper's printed values where given.
    with_paper : bool
        Put the paper's roots beside ours (at the paper's flight condition only).
    aircraft, source : str, optional
        The aircraft's name and the linear-model file's path, for the Markdown's title and
        source line (:func:`table3_markdown`).

    Returns
    -------
    pandas.DataFrame
        :func:`table3_rows`.
    """
    ours = eigen_table(linear_ds)
    df = table3_rows(ours, with_paper)
    write_text(csv_path, df.to_csv(index=False))
    write_text(md_path, table3_markdown(ours, linear_ds.attrs.get("flight", "?"), with_paper,
                                        aircraft, None if source is None else str(source)))
    return df


def _map_panel(ax, linear_ds, with_paper, zoom):
    for col, (var, pcol) in TABLE3_COLUMNS.items():
        marker, color = MAP_STYLES[col]
        r = pairs_to_complex(linear_ds[var]).values
        ax.plot(r.real, r.imag, marker, color=color, mfc="none", ms=8, label=f"{col} (ours)")
        if with_paper:
            p = paper_data.table3_roots(pcol)
            ax.plot(p.real, p.imag, marker, color=color, alpha=0.45, ms=5,
                    label=f"{pcol} (paper)")
    ax.axvline(0, color="k", lw=0.6)
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel("real part [rad/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.grid(alpha=0.3)
    if zoom:
        ax.set_xlim(*RIGID_BODY_ZOOM[0])
        ax.set_ylim(*RIGID_BODY_ZOOM[1])
        ax.set_title("rigid-body region (zoom)")
    else:
        ax.set_title("all roots (flap, inflow, rigid body)")


def build_eigenvalue_figure(linear_ds, with_paper=True, aircraft="Bo-105 (Padfield set)"):
    """Complex plane [rad/s]: every model's roots, the paper's overlaid; left all roots, right
    the rigid-body region.

    Returns
    -------
    matplotlib.figure.Figure
    """
    # laid out by tight_layout below, with a band kept for the legend
    fig, axes = new_figure((12, 5.2), 1, 2, sharex=False, layout=None)
    for ax, zoom in zip(axes, (False, True)):
        _map_panel(ax, linear_ds, with_paper, zoom)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=4, frameon=False)
    note = " (paper: flight condition not stated)" if with_paper else ""
    fig.suptitle(f"Eigenvalues at flight `{linear_ds.attrs.get('flight', '?')}`, {aircraft}"
                 f"{note}")
    fig.tight_layout(rect=(0, 0.12 if with_paper else 0.07, 1, 1))
    return fig


def eigenvalue_figure(linear_ds, path, with_paper=True, aircraft="Bo-105 (Padfield set)"):
    """Write :func:`build_eigenvalue_figure` to ``path`` atomically; return the path.

    ``aircraft``: the name in the title (the rule passes the aircraft file's ``name``).
    """
    return save_figure(build_eigenvalue_figure(linear_ds, with_paper, aircraft), path)
