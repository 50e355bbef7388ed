"""Shared fixtures: the repository, the `aag` CLI binary the Python results
are compared with, and a runner for it."""

import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli() -> pathlib.Path:
    env = os.environ.get("AAG_BIN")
    if env:
        return pathlib.Path(env)
    for profile in ("release", "debug"):
        p = ROOT / "target" / profile / "aag"
        if p.is_file():
            return p
    subprocess.run(["cargo", "build", "--bin", "aag"], cwd=ROOT, check=True)
    return ROOT / "target" / "debug" / "aag"


@pytest.fixture(scope="session")
def root() -> pathlib.Path:
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with --quiet; returns the completed process (check=True)."""
    binary = _cli()

    def run(*args, check=True):
        return subprocess.run(
            [str(binary), "--quiet", *map(str, args)],
            cwd=ROOT,
            check=check,
            capture_output=True,
            text=True,
        )

    return run
