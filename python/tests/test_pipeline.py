"""Every function against the `clamp` command line on the same inputs: the same code
runs, so the numbers are identical, bit for bit."""

import json

import numpy as np
import pytest

import clamp
from conftest import demo_paths, read_csv


@pytest.fixture(scope="module")
def inputs(reaching):
    demos = demo_paths(reaching)
    scenes = [str(reaching / "room.toml"), str(reaching / "room_displaced.toml")]
    return demos, scenes


def test_learn_matches_cli(cli, inputs, tmp_path):
    demos, scenes = inputs
    out = tmp_path / "prior.json"
    cli("learn", *demos, "--scene", scenes[0], "--steps", 30, "-o", out)
    prior = clamp.learn(demos, scene=scenes[0], steps=30)
    assert prior.to_json() == out.read_text()
    assert prior.report["demos"] == len(demos)


def test_learn_from_arrays_matches_files(inputs):
    demos, scenes = inputs
    arrays = []
    for p in demos:
        header, rows = read_csv(p)
        arrays.append((rows[:, 0], rows[:, 1:4]))
    from_files = clamp.learn(demos, scene=clamp.Scene.load(scenes[0]), weight="obstacle-hinge:epsilon=0.3", steps=25)
    from_arrays = clamp.learn(arrays, scene=scenes[0], weight={"name": "obstacle-hinge", "epsilon": 0.3}, steps=25)
    assert from_files.to_json() == from_arrays.to_json()
    # Non-contiguous (a strided view) and integer-free float arrays give the same prior.
    strided = [(t, np.asfortranarray(x)) for t, x in arrays]
    assert clamp.learn(strided, scene=scenes[0], steps=25).to_json() == from_files.to_json()


def test_prior_arrays(inputs):
    demos, _ = inputs
    prior = clamp.learn(demos, steps=20)
    n, d = prior.steps, prior.state_dim
    doc = json.loads(prior.to_json())
    assert prior.mean.shape == (n + 1, d)
    assert prior.covariances.shape == (n + 1, d, d)
    t = prior.transitions
    assert t["phi"].shape == (n, d, d) and t["u"].shape == (n, d) and t["q"].shape == (n, d, d)
    assert np.array_equal(t["phi"][3], np.array(doc["transitions"][3]["phi"]))
    assert np.array_equal(t["q"][0], np.array(doc["transitions"][0]["q"]))
    assert np.array_equal(prior.initial_mean, np.array(doc["initial"]["mean"]))
    assert np.array_equal(prior.times, np.array(doc["times"]))
    assert np.array_equal(prior.mean[0], prior.initial_mean)
    m1 = t["phi"][0] @ prior.initial_mean + t["u"][0]
    assert np.allclose(prior.mean[1], m1, rtol=0, atol=1e-12)
    s = prior.sample(5, seed=7)
    assert s.shape == (5, n + 1, d)
    assert np.array_equal(s, prior.sample(5, seed=7))
    assert not np.array_equal(s, prior.sample(5, seed=8))
    s.flags.writeable and s.__setitem__((0, 0, 0), 1.0)


def test_round_trip_through_inspect(cli, inputs, tmp_path):
    demos, scenes = inputs
    prior = clamp.learn(demos, scene=scenes[0], steps=20)
    path = tmp_path / "p.json"
    prior.save(path)
    r = cli("inspect", path)
    assert "prior" in r.stdout
    again = clamp.Prior.load(path)
    assert again.to_json() == prior.to_json()
    assert clamp.Prior.from_json(prior.to_json()).to_json() == prior.to_json()


def test_weights_match_cli(cli, inputs, tmp_path):
    demos, scenes = inputs
    out = tmp_path / "w.csv"
    cli("weights", *demos[:3], "--scene", scenes[0], "--weight", "obstacle-hinge:epsilon=0.2", "-o", out)
    rows = out.read_text().splitlines()[1:]
    got = clamp.weights(demos[:3], scenes[0], weight="obstacle-hinge:epsilon=0.2")
    k = 0
    for demo, w in zip(demos[:3], got):
        for i in range(len(w["t"])):
            name, idx, t, d, wv = rows[k].rsplit(",", 4)
            assert name == demo and int(idx) == i
            assert (float(t), float(d), float(wv)) == (w["t"][i], w["d"][i], w["w"][i])
            k += 1
    assert k == len(rows)


def _report_without_timing(report):
    """The report without what differs between two runs: times, and the files written."""
    if isinstance(report, dict):
        return {k: _report_without_timing(v) for k, v in report.items() if "seconds" not in k and k != "outputs"}
    if isinstance(report, list):
        return [_report_without_timing(v) for v in report]
    return report


@pytest.mark.parametrize("solver", ["gauss-newton", "clarabel-sqp"])
def test_reproduce_matches_cli(cli, inputs, tmp_path, solver):
    demos, scenes = inputs
    prior_path = tmp_path / "prior.json"
    cli("learn", *demos, "--scene", scenes[0], "--steps", 40, "-o", prior_path)
    traj, report = tmp_path / "traj.csv", tmp_path / "report.json"
    start, goal = [0.45, -0.05, 0.25], [0.0, -0.65, 0.1]
    r = cli(
        "reproduce", "--prior", prior_path, "--scene", scenes[-1],
        "--start", ",".join(map(str, start)), "--goal", ",".join(map(str, goal)),
        "--event", "via-point:t=1.0,position=0.3;-0.3;0.2,sigma=0.05",
        "--solver", solver, "-o", traj, "--report", report, check=False,
    )
    assert r.returncode in (0, 1), r.stderr
    got = clamp.reproduce(
        clamp.Prior.load(prior_path), scene=scenes[-1], start=np.array(start), goal=goal,
        events=[{"name": "via-point", "t": 1.0, "position": [0.3, -0.3, 0.2], "sigma": 0.05}],
        solver=solver,
    )
    header, rows = read_csv(traj)
    assert header[1:] == got.names + ["d" + n for n in got.names]
    assert np.array_equal(rows[:, 0], got.times)
    assert np.array_equal(rows[:, 1:], got.states)
    assert got.to_csv() == traj.read_text()
    cli_report = json.loads(report.read_text())
    assert _report_without_timing(got.report) == _report_without_timing(cli_report)
    assert got.valid == cli_report["valid"] == (r.returncode == 0)
    assert got.verdict == cli_report["verdict"]
    assert np.array_equal(got.positions, got.states[:, :3])
    assert np.array_equal(got.velocities, got.states[:, 3:])


def test_reproduce_arm_matches_cli(cli, inputs, tmp_path):
    demos, scenes = inputs
    prior_path = tmp_path / "prior.json"
    cli("learn", *demos, "--steps", 20, "-o", prior_path)
    traj, report = tmp_path / "arm.csv", tmp_path / "arm.json"
    start, goal = "0.4,-0.2,0.3", "0.1,-0.6,0.2"
    r = cli("reproduce", "--prior", prior_path, "--robot", "jaco2", "--start", start, "--goal", goal,
            "-o", traj, "--report", report, check=False)
    assert r.returncode in (0, 1), r.stderr
    got = clamp.reproduce(str(prior_path), robot="jaco2", start=[0.4, -0.2, 0.3], goal=[0.1, -0.6, 0.2])
    _, rows = read_csv(traj)
    assert np.array_equal(rows[:, 1:], got.states)
    _, ee = read_csv(tmp_path / "arm_ee.csv")
    assert np.array_equal(ee[:, 1:], got.end_effector)
    assert _report_without_timing(got.report) == _report_without_timing(json.loads(report.read_text()))


def test_fk_ik_match_cli(cli, tmp_path):
    home = np.array([4.71, 2.84, 0.0, 0.75, 4.62, 4.48, 4.88])
    q = home + np.linspace(0, 0.3, 6)[:, None] * np.ones(7)
    t = np.linspace(0, 1, 6)
    joints = tmp_path / "q.csv"
    joints.write_text("t," + ",".join(f"q{k}" for k in range(1, 8)) + "\n" +
                      "".join(",".join(repr(float(v)) for v in [ti, *row]) + "\n" for ti, row in zip(t, q)))
    cli("fk", joints, "-o", tmp_path / "ee.csv")
    _, ee = read_csv(tmp_path / "ee.csv")
    got = clamp.fk(q, times=t)
    assert np.array_equal(ee[:, 1:], got)
    assert np.array_equal(clamp.fk(q[2]), got[2])
    cli("ik", tmp_path / "ee.csv", "-o", tmp_path / "q2.csv")
    _, q2 = read_csv(tmp_path / "q2.csv")
    assert np.array_equal(q2[:, 1:], clamp.ik(ee[:, 1:], times=t))


def test_plugins_match_cli(cli):
    listing = json.loads(cli("plugins", "--json").stdout)
    assert clamp.plugins() == listing
    names = {p["name"] for p in listing}
    assert {"batch", "incremental", "obstacle-hinge", "gauss-newton", "clarabel-sqp"} <= names


def test_scene_built_in_python_equals_file(tmp_path):
    scene = clamp.Scene([
        clamp.Box([0.1, 0.2, 0.3], [0.5, 0.0, 0.1], rpy=[0, 0, 0.3], name="crate"),
        clamp.Sphere(0.05, (0.0, -0.4, 0.2)),
        clamp.Cylinder(0.04, 0.3, [0.2, 0.2, 0.0]),
        clamp.Capsule(0.03, 0.1, [0.1, 0.1, 0.1]),
    ])
    assert len(scene) == 4
    path = tmp_path / "room.toml"
    scene.save(path)
    again = clamp.Scene.load(path)
    assert again.to_toml() == scene.to_toml()
    pts = np.array([[0.5, 0.0, 0.1], [1.0, 1.0, 1.0]])
    d = scene.distance(pts)
    assert d[0] < 0 < d[1]
    assert np.array_equal(d, again.distance(pts))
