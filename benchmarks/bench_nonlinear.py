"""Benchmark (run on demand, not in the tests): M4 bob-up warm-started from M2.

    python benchmarks/bench_nonlinear.py [--ns 500] [--ni 6] [--threads 2]

Needs results/linear/hover.nc (run the pipeline first). Solves the configured bob-up with M2
(impulsive start), then with M4 from that solution; prints iterations, cost, seconds per Newton
iteration (after JIT warm-up), the call ratio (augmented right-hand-side evaluations per iteration
over one forward simulation; each costs 1-3 exact Jacobian evaluations of M4) and max |dH/du|.
"""
import argparse
from pathlib import Path
import time

import yaml

from rotorstudy import io, solve

ROOT = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ns", type=int, default=500)
    ap.add_argument("--ni", type=int, default=6)
    ap.add_argument("--threads", type=int, default=2)
    args = ap.parse_args()
    cfg = yaml.safe_load((ROOT / "config" / "config.yaml").read_text())
    cfg["aircraft"] = str(ROOT / cfg["aircraft"])
    lin = io.read_dataset(ROOT / "results" / "linear" / "hover.nc")
    t0 = time.perf_counter()
    m2 = solve.run(cfg, "bobup", "M2", args.ns, args.ni, lin, threads=args.threads)
    m4 = solve.run(cfg, "bobup", "M4", args.ns, args.ni, lin, start=m2, threads=args.threads)
    for ds in (m2, m4):
        a = ds.attrs
        print(f"{a['model']} NS{a['ns']}-NI{a['ni']}: {a['reason']}, {a['iterations']} it, "
              f"J = {a['cost']:.4f}, {a['seconds_per_iteration']:.2f} s/it, call ratio "
              f"{a['call_ratio']:.1f}, max |dH/du| {a['max_hamiltonian_gradient']:.1e}")
    print(f"total {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
