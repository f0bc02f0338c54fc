"""Benchmark (run on demand, not in the tests): microseconds per M4 and M3 right-hand-side call
after JIT warm-up, and trim wall time per method.

    python benchmarks/bench_models.py
"""
import time
from pathlib import Path

import numpy as np

from rotorstudy.aircraft import load_aircraft
from rotorstudy.kernels.models import m3_jacobians, m3_rhs, m4_jacobians, m4_rhs
from rotorstudy.trim import KNOT, find_operating_point

ROOT = Path(__file__).resolve().parents[1]


def per_call(fun, n):
    fun()
    best = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(n):
            fun()
        best = min(best, (time.perf_counter() - t0) / n)
    return best * 1e6


def main():
    ac = load_aircraft(ROOT / "config/aircraft/bo105.yaml")
    P = ac.params
    hb = find_operating_point(ac, 60 * KNOT)
    x, u = hb.x.copy(), hb.u.copy()
    rotor = np.concatenate([x[12:15], x[18:21]])
    print(f"M4 rhs: {per_call(lambda: m4_rhs(x, u, 0.01, P), 20000):8.2f} us/call")
    xr = x[:12].copy()
    xr[0] += 0.5  # off-trim so the quasi-static rotor must iterate from its warm start
    def m3():
        r = rotor.copy()
        m3_rhs(xr, u, P, 8, r)
    print(f"M3 rhs (n_az=8, warm start, off-trim by 0.5 m/s): {per_call(m3, 500):8.2f} us/call")
    print(f"M4 f, f_x, f_u by complex step: {per_call(lambda: m4_jacobians(x, u, 0.01, P), 2000):8.2f}"
          " us/call")

    def m3j():
        m3_jacobians(xr, u, P, 8, rotor.copy())
    print(f"M3 f, f_x, f_u by complex step (n_az=8): {per_call(m3j, 50):8.2f} us/call")
    for V in (0.0, 60.0):
        for method in ("harmonic_balance", "m3", "periodic"):
            find_operating_point(ac, V * KNOT, method=method)  # warm-up
            t0 = time.perf_counter()
            r = find_operating_point(ac, V * KNOT, method=method)
            print(f"trim {V:4.0f} kt {method:17s}: {time.perf_counter() - t0:7.3f} s, "
                  f"{r.nit} it, residual {r.residual:.1e}")


if __name__ == "__main__":
    main()
