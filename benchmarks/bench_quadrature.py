"""Benchmark (run on demand): one full M3 and M4 Newton iteration with 3 and with 8 spanwise
Gauss points, side by side (A B A B).

    python benchmarks/bench_quadrature.py [--ns 1500] [--ni 6] [--rounds 3] [--models M3 M4]

The blade-element integrands are polynomials of degree <= 4 along the span, so 3 Gauss-Legendre
points give the integrals of 8 to rounding (tests/test_rotor_integrals.py); this measures what
the 5 extra points cost. Same inputs as benchmarks/bench_iteration_cost.py (the pipeline's
results/linear/hover.nc and the M1/M2 bob-up solutions as starts); the aircraft file is
config/aircraft/bo105.yaml with ``n_gauss`` set to each value, in a temporary copy. Prints each
iteration's wall time, the median time per value and the median of the paired ratios.
"""
import argparse
import re
import statistics
import tempfile
from pathlib import Path

import yaml

from bench_iteration_cost import ROOT, one_iteration
from rotorstudy import io


def aircraft_with_points(text, ng, folder):
    new, count = re.subn(r"(?m)^(\s*n_gauss:\s*)\d+", rf"\g<1>{ng}", text)
    if count != 1:
        raise SystemExit("bo105.yaml: expected one n_gauss line")
    path = Path(folder) / f"bo105-ng{ng}.yaml"
    path.write_text(new)
    return str(path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ns", type=int, default=1500)
    ap.add_argument("--ni", type=int, default=6)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--models", nargs="+", default=["M3", "M4"], choices=["M3", "M4"])
    ap.add_argument("--points", nargs=2, type=int, default=[3, 8])
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    text = (ROOT / cfg["aircraft"]).read_text()
    lin = io.read_dataset(ROOT / "results" / "linear" / "hover.nc")
    with tempfile.TemporaryDirectory() as tmp:
        files = {ng: aircraft_with_points(text, ng, tmp) for ng in args.points}
        print(f"bob-up NS{args.ns}-NI{args.ni}, {args.threads} threads, one full iteration "
              f"(blocks rebuilt), n_gauss {args.points[0]} vs {args.points[1]}")
        for model in args.models:
            times = {ng: [] for ng in args.points}
            for r in range(args.rounds):
                for ng in args.points:
                    sec, _ = one_iteration(dict(cfg, aircraft=files[ng]), model, "fast",
                                           args.ns, args.ni, lin, args.threads, ROOT)
                    times[ng].append(sec)
                    print(f"  {model} round {r + 1} n_gauss {ng}: {sec:.2f} s", flush=True)
            a, b = args.points
            ratios = [x / y for x, y in zip(times[a], times[b])]
            print(f"| {model} | n_gauss {a}: {statistics.median(times[a]):.2f} s | n_gauss {b}: "
                  f"{statistics.median(times[b]):.2f} s | ratio {statistics.median(ratios):.2f} |",
                  flush=True)


if __name__ == "__main__":
    main()
