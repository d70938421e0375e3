#!/usr/bin/env python
"""Benchmark: Theorem 1 maximum gamma as ONE SDP vs the paper's bisection, same run.

Prints the median wall time of each path (several repetitions, interleaved so machine load
affects both alike) and the ratio bisection / one-SDP. Both use the same cached, compiled
cvxpy problem (DPP parameters), so the comparison is solve against solves, not compile time;
the one-SDP time with a fresh compile is printed too. Target: ratio >= 10.

    /work/venv/bin/python scripts/bench_synthesis.py [--robot paper] [--repeats 15]
"""

from __future__ import annotations

import argparse
import statistics
import time

from wholebody.lipm import discretize
from wholebody.params import load_robot_params
from wholebody.synthesis import bisect_max_gamma, max_gamma


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robot", default="paper")
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--rtol", type=float, default=1e-4, help="bisection relative width (default 1e-4)")
    args = ap.parse_args()
    params = load_robot_params(args.robot)
    lipm = discretize(params)
    sigma = params.sigma_x_m
    # Warm up both cached problems (first compile) before timing.
    max_gamma(lipm, sigma).check()
    bisect_max_gamma(lipm, sigma, rtol=args.rtol).check()
    one, fresh, bis = [], [], []
    n_solves = 0
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        r1 = max_gamma(lipm, sigma)
        one.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        max_gamma(lipm, sigma, fresh=True)
        fresh.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        rb = bisect_max_gamma(lipm, sigma, rtol=args.rtol)
        bis.append(time.perf_counter() - t0)
        n_solves = rb.n_solves
    m1, mf, mb = statistics.median(one), statistics.median(fresh), statistics.median(bis)
    print(f"robot {args.robot}, axis x, sigma {sigma} m, {args.repeats} repeats (medians)")
    print(f"one SDP (cached problem)      : {1e3 * m1:8.2f} ms   gamma_max {r1.gamma_max:.4f} "
          f"(certified {r1.gamma_certified:.4f})")
    print(f"one SDP (fresh compile)       : {1e3 * mf:8.2f} ms")
    print(f"bisection, rtol {args.rtol:g} ({n_solves} SDPs): {1e3 * mb:8.2f} ms   gamma_max {rb.gamma_max:.4f} "
          f"(certified {rb.gamma_certified:.4f})")
    print(f"ratio bisection / one SDP (cached)      : {mb / m1:6.1f}x  (target >= 10x: "
          f"{'met' if mb / m1 >= 10 else 'NOT met'})")
    print(f"ratio bisection / one SDP (fresh compile): {mb / mf:6.1f}x")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
