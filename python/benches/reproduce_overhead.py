"""Calling overhead of `clamp.reproduce` at N = 100: the wall time of the Python call
against the solve time Rust measures inside it (`report["solve"]["seconds"]`,
the number `clamp reproduce --repeat` reports), over repeated calls.

    python python/benches/reproduce_overhead.py [--repeat 200]

The difference is everything the call does besides the solve: reading the arguments,
building the events and the problem (`Setup::new`, which a Rust caller pays too), the
certificate, the report, and the arrays out.
"""

import argparse
import statistics
import time

import numpy as np

import clamp


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--repeat", type=int, default=200)
    args = p.parse_args()
    t = np.linspace(0.0, 2.0, 101)
    demos = [(t, np.column_stack([0.5 - 0.25 * t, -0.3 * t + 0.01 * k, 0.2 + 0.02 * k * t])) for k in range(6)]
    prior = clamp.learn(demos, steps=100)
    kwargs = dict(start=[0.5, 0.0, 0.2], goal=[0.0, -0.6, 0.25], solver="gauss-newton")
    clamp.reproduce(prior, **kwargs)  # warm up
    wall, solve = [], []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        r = clamp.reproduce(prior, **kwargs)
        wall.append(time.perf_counter() - t0)
        solve.append(r.report["solve"]["seconds"])
    w, s = statistics.median(wall), statistics.median(solve)
    print(f"N = {prior.steps}, {args.repeat} calls: median call {1e6 * w:.0f} us, "
          f"median solve (Rust) {1e6 * s:.0f} us, difference {1e6 * (w - s):.0f} us "
          f"({100 * (w - s) / s:.0f} % of the solve)")


if __name__ == "__main__":
    main()
