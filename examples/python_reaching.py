"""Learn a reaching skill from demonstrations given as numpy arrays, reproduce it in a
room with a box in the way, and plot it (when matplotlib is installed).

    pip install ./python          # once
    python examples/python_reaching.py [--out reaching.png]

The demonstrations are made here: minimum-jerk reaches to a common goal from starts
spread around a point, half of them bending over a box that stood in their way.
"""

import argparse

import numpy as np

import clamp


def minimum_jerk(start, goal, t, bump=0.0):
    """A minimum-jerk reach from `start` to `goal` at times `t` (s), raised by `bump` (m)
    in z halfway."""
    s = t / t[-1]
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    path = start + np.outer(shape, goal - start)
    path[:, 2] += bump * np.sin(np.pi * s) ** 2
    return path


def demonstrations(rng, count=8):
    t = np.linspace(0.0, 2.0, 41)
    goal = np.array([0.0, -0.65, 0.1])
    demos = []
    for k in range(count):
        start = np.array([0.45, -0.05, 0.2]) + rng.normal(0.0, 0.03, 3)
        bump = 0.15 if k % 2 else 0.0  # the odd ones went over the box
        demos.append((t, minimum_jerk(start, goal, t, bump)))
    return demos


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="python_reaching.png", help="the figure (PNG)")
    args = parser.parse_args()

    rng = np.random.default_rng(1)
    demos = demonstrations(rng)
    recorded_in = clamp.Scene([clamp.Box([0.1, 0.1, 0.1], [0.25, -0.35, 0.1])])
    new_room = clamp.Scene([clamp.Sphere(0.05, [0.3, -0.1, 0.35])])

    # The paper's weights: states near the box count little, so the detours are not the skill.
    w = clamp.weights(demos, recorded_in, weight="obstacle-hinge:epsilon=0.3,sigma=0.01")
    print("mean weight per demo:", np.round([d["w"].mean() for d in w], 3))
    weighted = clamp.learn(demos, scene=recorded_in, steps=40)
    plain = clamp.learn(demos, weight="uniform", steps=40)

    for name, prior in [("weighted", weighted), ("uniform", plain)]:
        r = clamp.reproduce(prior, scene=new_room, start=[0.5, 0.0, 0.25], goal=[0.0, -0.65, 0.1])
        length = np.linalg.norm(np.diff(r.positions, axis=0), axis=1).sum()
        clearance = r.report["clearance"]["min"]
        print(f"{name}: {r.verdict}, {r.report['solve']['iterations']} iterations, "
              f"path length {length:.3f} m, certified clearance {clearance:.3f} m")
        if name == "weighted":
            best = r

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: no figure")
        return
    fig = plt.figure(figsize=(6, 5))
    ax = fig.add_subplot(projection="3d")
    for (_, x), d in zip(demos, w):
        ax.plot(*x.T, color=plt.cm.viridis(d["w"].mean()), lw=0.8)
    ax.plot(*weighted.mean[:, :3].T, "k--", label="weighted prior mean")
    ax.plot(*best.positions.T, "r", lw=2, label="reproduction (new room)")
    ax.legend()
    fig.savefig(args.out, dpi=120)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
