"""Calling overhead of `clamp.reproduce` at N = 100 (issue 18: within 10 % or 50 µs of
the same solve in Rust).

The reproduction is the one `benches/reproduce_call.rs` times through the library: a
prior learned from six closed-form demos (the same floating-point operations as the
Rust bench, so the same bits), two obstacles, the default collision hinge,
`gauss-newton`. Run it against a release build of the package, then the Rust bench:

    maturin develop --release --manifest-path python/Cargo.toml   # in a virtual environment
    python python/benches/reproduce_overhead.py --rounds 5
    cargo bench --bench reproduce_call -- --warm-up-time 1 --measurement-time 5

Each round times `--calls` calls and reports their median; the line `cost ...,
iterations ...` must equal the Rust bench's (the same solve). The solve time Rust
measures inside each call (`report["solve"]["seconds"]`) is printed too: the difference
to the call is the setup, the certificate, the report and the crossing into Python.
"""

import argparse
import statistics
import time

import numpy as np

import clamp


def problem():
    """The prior, scene and keywords of the reproduction (see `benches/reproduce_call.rs`)."""
    t = 0.02 * np.arange(101)
    demos = [(t, np.column_stack([0.5 - 0.25 * t + 0.01 * (k % 3) * t * (2.0 - t),
                                  -0.3 * t + 0.004 * (k - 2.5) * (2.0 - t) * t,
                                  0.2 + 0.025 * t + 0.01 * k * t * (2.0 - t)]))
             for k in range(6)]
    prior = clamp.learn(demos, steps=100)
    scene = clamp.Scene([clamp.Box([0.1, 0.1, 0.1], [0.25, -0.3, 0.14]),
                         clamp.Sphere(0.05, [0.12, -0.45, 0.3])])
    kwargs = dict(scene=scene, start=[0.5, 0.0, 0.2], goal=[0.0, -0.6, 0.25], solver="gauss-newton")
    return prior, kwargs


def round_(prior, kwargs, calls):
    """The median wall time of `calls` calls, and the median solve time inside them (s)."""
    wall, solve = [], []
    for _ in range(calls):
        t0 = time.perf_counter()
        r = clamp.reproduce(prior, **kwargs)
        wall.append(time.perf_counter() - t0)
        solve.append(r.report["solve"]["seconds"])
    return statistics.median(wall), statistics.median(solve)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--calls", type=int, default=500, help="calls per round (default 500)")
    p.add_argument("--rounds", type=int, default=3, help="rounds (default 3)")
    args = p.parse_args()
    prior, kwargs = problem()
    r = clamp.reproduce(prior, **kwargs)
    print(f"N = {prior.steps}: cost {r.cost!r}, {r.report['solve']['iterations']} iterations, valid {r.valid}")
    for _ in range(50):  # warm up
        clamp.reproduce(prior, **kwargs)
    medians = []
    for k in range(args.rounds):
        w, s = round_(prior, kwargs, args.calls)
        medians.append(w)
        print(f"round {k + 1}: median call {1e6 * w:.1f} us over {args.calls} calls "
              f"(median solve inside {1e6 * s:.1f} us)")
    print(f"median of the rounds {1e6 * statistics.median(medians):.1f} us, "
          f"spread {1e6 * min(medians):.1f} .. {1e6 * max(medians):.1f} us")


if __name__ == "__main__":
    main()
