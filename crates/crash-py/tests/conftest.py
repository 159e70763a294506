"""Shared fixtures: the repository, the `crash` binary the results are checked against."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples"


def crash_binary() -> pathlib.Path:
    """$CRASH_BIN, else the workspace's release (then debug) build of `crash`."""
    env = os.environ.get("CRASH_BIN")
    if env:
        return pathlib.Path(env)
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "crash"
        if p.exists():
            return p
    pytest.skip("no crash binary: build it (cargo build --release -p crash) or set CRASH_BIN")


@pytest.fixture(scope="session")
def crash():
    """Run `crash ARGS…`: (exit code, stdout, stderr)."""
    binary = crash_binary()

    def call(*args, input=None):
        p = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True, input=input)
        return p.returncode, p.stdout, p.stderr

    return call


@pytest.fixture(scope="session")
def crash_json(crash):
    """`crash ARGS… --json` parsed; fails unless it exits 0."""

    def call(*args):
        code, out, err = crash(*args, "--json")
        assert code == 0, err
        return json.loads(out)

    return call
