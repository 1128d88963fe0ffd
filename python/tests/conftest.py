"""Fixtures of the clamp Python tests: the `clamp` command line to compare against, and
a reaching scenario (demonstrations and scenes) written by `clamp synth`."""

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]


def _binary():
    if os.environ.get("CLAMP_BIN"):
        return Path(os.environ["CLAMP_BIN"])
    for profile in ("debug", "release"):
        path = ROOT / "target" / profile / "clamp"
        if path.is_file():
            return path
    pytest.exit("no clamp binary: build it (cargo build) or set CLAMP_BIN", returncode=2)


class Cli:
    """The `clamp` command line, run in a folder."""

    def __init__(self, binary, cwd):
        self.binary = binary
        self.cwd = cwd

    def __call__(self, *args, check=True):
        r = subprocess.run(
            [str(self.binary), *map(str, args)],
            cwd=self.cwd,
            capture_output=True,
            text=True,
        )
        if check and r.returncode != 0:
            raise AssertionError(f"clamp {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r

    def error(self, *args):
        """The message of a failing command: its stderr after `clamp: error: `."""
        r = self(*args, check=False)
        assert r.returncode == 2, r.stderr
        line = [l for l in r.stderr.splitlines() if l.startswith("clamp: error: ")][-1]
        return line[len("clamp: error: "):]


@pytest.fixture(scope="session")
def cli(tmp_path_factory):
    return Cli(_binary(), tmp_path_factory.mktemp("cli"))


@pytest.fixture(scope="session")
def reaching(cli, tmp_path_factory):
    """The reaching scenario with 6 demonstrations: its folder."""
    out = tmp_path_factory.mktemp("reaching")
    cli("synth", "reaching", "--out", out, "--demos", 6, "--seed", 3)
    return out


def demo_paths(folder):
    return sorted(str(p) for p in Path(folder).rglob("*.csv"))


def scene_paths(folder):
    return sorted(str(p) for p in Path(folder).rglob("*.toml"))


def read_csv(path):
    """A CSV of numbers: its header and its rows as a float array."""
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
