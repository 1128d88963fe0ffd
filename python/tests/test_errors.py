"""Bad input raises clamp.InputError (a ValueError) with the command line's message, and
never crashes the interpreter: wrong shapes, dtypes, NaN, strided arrays, empty lists."""

import numpy as np
import pytest

import clamp
from conftest import demo_paths


def _demo(n=10, d=3):
    t = np.linspace(0.0, 1.0, n)
    return t, np.column_stack([t * (k + 1) for k in range(d)])


def test_exception_classes():
    assert issubclass(clamp.InputError, ValueError)
    assert issubclass(clamp.NumericalError, RuntimeError)


def test_bad_demo_file_same_message_as_cli(cli, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,x\n0,0\n0.1,NaN\n0.2,1\n0.3,2\n")
    message = cli.error("learn", bad, "-o", tmp_path / "p.json")
    with pytest.raises(clamp.InputError) as e:
        clamp.learn([str(bad)])
    assert str(e.value) == message
    assert "not a finite number" in message


def test_bad_scene_file_same_message_as_cli(cli, reaching, tmp_path):
    bad = tmp_path / "room.toml"
    bad.write_text('[[obstacle]]\nshape = "cone"\nposition = [0, 0, 0]\n')
    demos = demo_paths(reaching)
    message = cli.error("learn", *demos, "--scene", bad, "-o", tmp_path / "p.json")
    with pytest.raises(clamp.InputError) as e:
        clamp.learn(demos, scene=str(bad))
    assert str(e.value) == message
    with pytest.raises(clamp.InputError) as e:
        clamp.Scene.load(bad)
    assert str(e.value) == message


def test_bad_prior_file_same_message_as_cli(cli, tmp_path):
    bad = tmp_path / "p.json"
    bad.write_text('{"format": "clamp-prior", "version": 99}')
    message = cli.error("reproduce", "--prior", bad, "-o", tmp_path / "t.csv")
    with pytest.raises(clamp.InputError) as e:
        clamp.reproduce(str(bad))
    assert str(e.value) == message
    with pytest.raises(clamp.InputError) as e:
        clamp.Prior.load(bad)
    assert str(e.value) == message


@pytest.mark.parametrize("flag,keyword,word", [
    ("--weight", "weight", "no-such-weight"),
    ("--learner", "learner", "batch:no_such_key=1"),
    ("--learner", "learner", "batch:lambda=-1"),
    ("--align", "align", "sideways"),
])
def test_bad_words_same_message_as_cli(cli, reaching, tmp_path, flag, keyword, word):
    demos = demo_paths(reaching)
    message = cli.error("learn", *demos, flag, word, "-o", tmp_path / "p.json")
    with pytest.raises(clamp.InputError) as e:
        clamp.learn(demos, **{keyword: word})
    # The origin is the keyword where the command line names its flag.
    assert str(e.value) == message.replace(flag, keyword)


def test_bad_solver_and_event_words(cli, reaching, tmp_path):
    demos = demo_paths(reaching)
    prior = clamp.learn(demos, steps=10)
    path = tmp_path / "p.json"
    prior.save(path)
    message = cli.error("reproduce", "--prior", path, "--solver", "newton", "-o", tmp_path / "t.csv")
    with pytest.raises(clamp.InputError) as e:
        clamp.reproduce(prior, solver="newton")
    assert str(e.value) == message.replace("--solver", "solver")
    message = cli.error("reproduce", "--prior", path, "--event", "via-point:t=x", "-o", tmp_path / "t.csv")
    with pytest.raises(clamp.InputError) as e:
        clamp.reproduce(prior, events=["via-point:t=x"])
    assert str(e.value) == message.replace("--event", "event")
    message = cli.error("reproduce", "--prior", path, "--start", "0,NaN,0", "-o", tmp_path / "t.csv")
    with pytest.raises(clamp.InputError) as e:
        clamp.reproduce(prior, start=[0.0, np.nan, 0.0])
    assert str(e.value) == message.replace("--start", "start")
    message = cli.error("reproduce", "--prior", path, "--start", "0,0", "-o", tmp_path / "t.csv")
    with pytest.raises(clamp.InputError) as e:
        clamp.reproduce(prior, start=[0.0, 0.0])
    assert str(e.value) == message.replace("--start", "start")


def test_array_demos_bad_input():
    t, x = _demo()
    cases = [
        ([], "demos: too few rows: no demonstrations given"),
        ([(t, x[:, 0])], "demos[0]: positions: wrong matrix size: found an array of shape [10], expected a 2-D array (rows × columns) of real numbers"),
        ([(t, x.astype(str))], "demos[0]: positions: wrong type: found an array of dtype <U32, expected a 2-D array (rows × columns) of real numbers"),
        ([(t, x.astype(complex))], "demos[0]: positions: wrong type: found an array of dtype complex128, expected a 2-D array (rows × columns) of real numbers"),
        ([(t, [[1, 2], [3]])], None),
        ([(t, x[:5])], None),
        ([(t[:3], x[:3])], "demos[0]: too few rows: 3 samples, expected at least 4"),
        ([(t, x, x[:, :2])], None),
        ([(t[::-1], x)], None),
        ([(t, x), (t, x[:, :2])], None),
        ([object()], None),
        ([(t,)], None),
        ("demo.csv", "demos: wrong type: expected a list of demonstrations"),
        ([str("no/such/file.csv")], None),
    ]
    for demos, message in cases:
        with pytest.raises(clamp.InputError) as e:
            clamp.learn(demos)
        if message is not None:
            assert str(e.value) == message, demos
    bad = x.copy()
    bad[4, 1] = np.nan
    with pytest.raises(clamp.InputError) as e:
        clamp.learn([(t, bad)])
    assert "not a finite number" in str(e.value) and str(e.value).startswith("demos[0]")
    bad[4, 1] = np.inf
    with pytest.raises(clamp.InputError):
        clamp.weights([(t, bad)], [])


def test_integer_and_strided_arrays_are_read():
    t, x = _demo(20)
    big = np.zeros((40, 6))
    big[::2, ::2] = x
    a = clamp.learn([(t, x), (t, x * 1.01)])
    b = clamp.learn([(t, big[::2, ::2]), (t, x * 1.01)])
    assert a.to_json() == b.to_json()
    ti = np.arange(20)
    xi = np.arange(60).reshape(20, 3)
    assert clamp.learn([(ti, xi), (ti, xi + 1)]).to_json() == clamp.learn([(ti.astype(float), xi.astype(float)), (ti, xi + 1.0)]).to_json()


def test_scene_bad_input():
    with pytest.raises(clamp.InputError):
        clamp.Box([0.1, 0.1], [0, 0, 0])
    with pytest.raises(clamp.InputError):
        clamp.Box([0.1, -0.1, 0.1], [0, 0, 0])
    with pytest.raises(clamp.InputError):
        clamp.Sphere(0.1, [0, np.nan, 0])
    with pytest.raises(clamp.InputError):
        clamp.Scene([1, 2])
    with pytest.raises(clamp.InputError):
        clamp.learn([_demo()], scene=42)
    with pytest.raises(clamp.InputError):
        clamp.Scene().distance(np.zeros((3, 2)))


def test_other_bad_input():
    t, x = _demo(12)
    prior = clamp.learn([(t, x), (t, x + 0.01)])
    with pytest.raises(clamp.InputError):
        clamp.reproduce(prior, start="0,0,0")
    with pytest.raises(clamp.InputError):
        clamp.reproduce(prior, verdict="min_clearance=abc")
    with pytest.raises(clamp.InputError):
        clamp.reproduce(prior, robot="jaco2", start=[0.4, 0, 0.3])
    with pytest.raises(clamp.InputError):
        clamp.reproduce(prior, robot="no-such-robot", start=[0.4, 0, 0.3], goal=[0.1, 0.1, 0.1])
    with pytest.raises(clamp.InputError):
        clamp.reproduce(prior, radius=-1.0)
    with pytest.raises(clamp.InputError):
        clamp.reproduce(prior, events=[{"t": 1.0}])
    with pytest.raises(clamp.InputError):
        clamp.reproduce(42)
    with pytest.raises(clamp.InputError):
        prior.sample(2, start=[0.0])
    with pytest.raises(clamp.InputError):
        clamp.fk(np.zeros(3))
    with pytest.raises(clamp.InputError):
        clamp.fk(np.zeros((5, 7)), frames="some")
    with pytest.raises(clamp.InputError):
        clamp.ik(np.zeros((2, 3)))
    with pytest.raises(clamp.InputError):
        clamp.learn([(t, x)], learner={"lambda": 1.0})
    with pytest.raises(clamp.InputError):
        clamp.learn([(t, x)], learner=3)
    with pytest.raises(clamp.InputError):
        clamp.run("no/such/experiment.toml")
