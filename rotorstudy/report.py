"""Tables and figures from the pipeline's NetCDF files alone (DESIGN §8)."""
import logging

import numpy as np

from . import paper_data
from .figures import _atomic_text, _save

log = logging.getLogger(__name__)

TABLE3_COLUMNS = {
    # column title: (variable in results/linear/{flight}.nc, paper column)
    "M2/M4 averaged": ("eig_M2_averaged", "M2/M4 averaged"),
    "M4 Floquet": ("eig_M4_floquet", "M2/M4 Floquet"),
    "M3 averaged": ("eig_M3_averaged", "M3 averaged"),
    "M1 reduced": ("eig_M1_reduced", "M1 reduced"),
}


def _upper(roots):
    """One root per conjugate pair (Im >= 0), sorted by |s| then Im."""
    r = np.asarray(roots, dtype=complex)
    r = r[r.imag >= -1e-12]
    order = np.lexsort((r.imag, np.abs(r)))
    return r[order]


def _fmt(s):
    if s is None or (isinstance(s, float) and np.isnan(s)):
        return ""
    s = complex(s)
    if abs(s.imag) < 1e-9:
        return f"{s.real:.4g}"
    return f"{s.real:.4g} ± {abs(s.imag):.4g}i"


def eigen_table(linear_ds):
    """Our roots per Table 3 column, one per conjugate pair, as a dict of lists."""
    from .io import pairs_to_complex

    return {col: list(_upper(pairs_to_complex(linear_ds[var]).values))
            for col, (var, _) in TABLE3_COLUMNS.items()}


def write_table3(linear_ds, csv_path, md_path, with_paper=True):
    """Table 3: our roots in the paper's four columns, the paper's beside them.

    CSV (long format): column, source (rotorstudy | paper), index, real, imag, wn, zeta.
    Markdown: side by side, each column sorted by |s|; the paper's printed values where given.
    """
    import pandas as pd

    ours = eigen_table(linear_ds)
    flight = linear_ds.attrs.get("flight", "?")
    rows = []
    for col, (_, pcol) in TABLE3_COLUMNS.items():
        sources = [("rotorstudy", ours[col])]
        if with_paper:
            sources.append(("paper", list(_upper(paper_data.table3_roots(pcol)))))
        for src, vals in sources:
            for i, s in enumerate(vals):
                wn = abs(s)
                rows.append({"column": col, "source": src, "index": i, "real": s.real,
                             "imag": s.imag, "wn": wn,
                             "zeta": -s.real / wn if wn > 0 else np.nan})
    df = pd.DataFrame(rows)
    _atomic_text(csv_path, df.to_csv(index=False))
    n = max(len(v) for v in ours.values())
    if with_paper:
        n = max(n, max(len(paper_data.TABLE3[c]) for c in paper_data.TABLE3))
    head = []
    for col, (_, pcol) in TABLE3_COLUMNS.items():
        head.append(f"{col} (ours)")
        if with_paper:
            head.append(f"{pcol} (paper)")
    lines = [f"# Table 3: system eigenvalues [rad/s], flight `{flight}`", "",
             "One entry per conjugate pair (a ± bi), each column sorted by modulus. Ours from "
             "`results/linear/" + f"{flight}.nc`" + "; heading and position roots (zero) left out.",
             ""]
    if with_paper:
        lines += ["The paper does not state its flight condition nor publish its blade data; "
                  "its flap damping implies a Lock number near 6.5 where the Padfield set gives "
                  "5.07 (reference/bo105.md). "
                  + " ".join(f"Paper, {k}: {v}." for k, v in paper_data.TABLE3_NOTES.items()), ""]
    lines.append("| " + " | ".join(head) + " |")
    lines.append("|" + "---|" * len(head))
    for i in range(n):
        cells = []
        for col, (_, pcol) in TABLE3_COLUMNS.items():
            cells.append(_fmt(ours[col][i]) if i < len(ours[col]) else "")
            if with_paper:
                p = list(_upper(paper_data.table3_roots(pcol)))
                cells.append(_fmt(p[i]) if i < len(p) else "")
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "## Our roots with damping ratio and natural frequency", "",
              "| model | root [rad/s] | damping ratio ζ | natural frequency ωn [rad/s] |",
              "|---|---|---|---|"]
    for col in TABLE3_COLUMNS:
        for s in ours[col]:
            wn = abs(s)
            zeta = -s.real / wn if wn > 0 else float("nan")
            lines.append(f"| {col} | {_fmt(s)} | {zeta:.3f} | {wn:.4g} |")
    _atomic_text(md_path, "\n".join(lines) + "\n")
    return df


def eigenvalue_figure(linear_ds, path, with_paper=True):
    """Complex plane: every model's roots, the paper's overlaid; left all, right rigid-body zoom."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .io import pairs_to_complex

    flight = linear_ds.attrs.get("flight", "?")
    fig, axes = plt.subplots(1, 2, figsize=(12, 5.2))
    styles = {"M2/M4 averaged": ("o", "C0"), "M4 Floquet": ("x", "C1"),
              "M3 averaged": ("s", "C2"), "M1 reduced": ("+", "C3")}
    for ax, zoom in zip(axes, (False, True)):
        for col, (var, pcol) in TABLE3_COLUMNS.items():
            m, c = styles[col]
            r = pairs_to_complex(linear_ds[var]).values
            ax.plot(r.real, r.imag, m, color=c, mfc="none", ms=8, label=f"{col} (ours)")
            if with_paper:
                p = paper_data.table3_roots(pcol)
                ax.plot(p.real, p.imag, m, color=c, alpha=0.45, ms=5, label=f"{pcol} (paper)")
        ax.axvline(0, color="k", lw=0.6)
        ax.axhline(0, color="k", lw=0.6)
        ax.set_xlabel("real part [rad/s]")
        ax.set_ylabel("imaginary part [rad/s]")
        ax.grid(alpha=0.3)
        if zoom:
            ax.set_xlim(-1.0, 0.7)
            ax.set_ylim(-2.5, 2.5)
            ax.set_title("rigid-body region (zoom)")
        else:
            ax.set_title("all roots (flap, inflow, rigid body)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, fontsize=8, loc="lower center", ncol=4, frameon=False)
    note = " (paper: flight condition not stated)" if with_paper else ""
    fig.suptitle(f"Eigenvalues at flight `{flight}`, Bo-105 (Padfield set){note}")
    fig.tight_layout(rect=(0, 0.12 if with_paper else 0.07, 1, 1))
    _save(fig, path)
    plt.close(fig)


def write_start_ns_table(datasets, csv_path, md_path):
    """The smallest NS that converges from each start: one row per solution (NS, start, result,
    iterations, J, solve time), and the smallest converged NS per start.

    Parameters
    ----------
    datasets : sequence of xarray.Dataset
        Solutions of ``solve.start_ns_study`` (any order).
    csv_path, md_path : path-like
        Outputs (written atomically).
    """
    import pandas as pd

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
                     "jacobian": str(a.get("jacobian", ""))})
    if not rows:
        raise ValueError("start_ns_study: no solution files given")
    df = pd.DataFrame(rows).sort_values(["start", "ns"], kind="stable")
    _atomic_text(csv_path, df.to_csv(index=False))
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
    lines += ["", "| NS | start | result | iterations | J | solve time [s] | blocks |",
              "|---|---|---|---|---|---|---|"]
    for r in df.itertuples():
        cost = f"{r.cost:.4f}" if r.converged else "–"
        lines.append(f"| {r.ns} | {r.start} | {r.reason} | {r.iterations} | {cost} | "
                     f"{r.seconds:.1f} | {r.jacobian} |")
    _atomic_text(md_path, "\n".join(lines) + "\n")
    return df
