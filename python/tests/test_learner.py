"""The incremental learner: its state is the file of `clamp learn --state` and
`clamp update`; saved and resumed, it equals one fed every demo."""

import clamp
from conftest import demo_paths


def test_learner_matches_cli_and_resumes(cli, reaching, tmp_path):
    demos = demo_paths(reaching)
    room = str(reaching / "room.toml")
    state, prior = tmp_path / "state.json", tmp_path / "prior.json"
    cli("learn", *demos[:3], "--scene", room, "--learner", "incremental", "--steps", 20,
        "-o", prior, "--state", state)
    inc = clamp.Learner(steps=20)
    inc.update(demos[:3], scene=room)
    assert inc.count == 3
    assert inc.prior.to_json() == prior.read_text()
    assert inc.state_json() == state.read_text()

    cli("update", "--state", state, *demos[3:], "--scene", room, "-o", prior)
    saved = tmp_path / "py_state.json"
    inc.save_state(saved)
    resumed = clamp.Learner.load_state(saved)
    resumed.update(demos[3:], scene=room)
    inc.update(demos[3:], scene=room)
    assert resumed.prior.to_json() == inc.prior.to_json() == prior.read_text()
    assert resumed.state_json() == inc.state_json() == state.read_text()
    assert clamp.Learner.load_state(state).count == len(demos)


def test_learner_bad_input(tmp_path):
    import pytest

    with pytest.raises(clamp.InputError):
        clamp.Learner(learner="batch")
    with pytest.raises(clamp.InputError):
        clamp.Learner().state_json()
    bad = tmp_path / "s.json"
    bad.write_text('{"format": "clamp-prior", "version": 1}')
    with pytest.raises(clamp.InputError):
        clamp.Learner.load_state(bad)


def test_learner_saved_and_resumed_equals_one_fed_all_demos(reaching, tmp_path):
    demos = demo_paths(reaching)
    room = str(reaching / "room.toml")
    whole = clamp.Learner(steps=20, weight="obstacle-hinge:epsilon=0.2")
    whole.update(demos, scene=room)
    first = clamp.Learner(steps=20, weight="obstacle-hinge:epsilon=0.2")
    first.update(demos[:2], scene=room)
    first.save_state(tmp_path / "state.json")
    resumed = clamp.Learner.load_state(tmp_path / "state.json")
    for demo in demos[2:]:
        resumed.update([demo], scene=room)
    assert resumed.count == whole.count == len(demos)
    assert resumed.prior.to_json() == whole.prior.to_json()
    assert resumed.state_json() == whole.state_json()
