"""Shared fixtures: the `forage-cli` binary (FORAGE_CLI, or the release/debug build under the
cargo target folder) and a small finished sweep folder."""

import os
import shutil
import subprocess
from pathlib import Path

import pytest

import forage

ROOT = Path(__file__).resolve().parents[3]

#: The small grid of these tests: 2 strategies x 2 structures x 1 team size x 1 challenge x 2
#: replicates of 300 steps (8 episodes).
SMALL = dict(strategies=["m-agu", "greedy"], topologies=["none", "full"], robots=[4],
             challenges=["step-down"], reps=2, seed=5, steps=300)


def cli_args(grid):
    return ["--strategies", ",".join(grid["strategies"]), "--topologies",
            ",".join(grid["topologies"]), "--robots", ",".join(map(str, grid["robots"])),
            "--challenge", ",".join(grid["challenges"]), "--reps", str(grid["reps"]),
            "--seed", str(grid["seed"]), "--steps", str(grid["steps"])]


@pytest.fixture(scope="session")
def cli():
    env = os.environ.get("FORAGE_CLI")
    if env:
        return env
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for profile in ("release", "debug"):
        p = target / profile / "forage-cli"
        if p.exists():
            return str(p)
    found = shutil.which("forage-cli")
    assert found, "forage-cli not found: build it (cargo build --release -p forage-cli) or set FORAGE_CLI"
    return found


def run_cli(cli, *args):
    return subprocess.run([cli, *args], check=True, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="session")
def small_sweep(tmp_path_factory):
    """A finished small sweep folder written by `forage.sweep` (with baselines)."""
    out = tmp_path_factory.mktemp("sweeps") / "small"
    forage.sweep(**SMALL, baselines=True, out=str(out), bootstrap=50)
    return out
