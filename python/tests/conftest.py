"""Shared fixtures: the repository root and the ``ferrolink`` CLI to compare with."""

import os
import pathlib
import shutil
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _target_dir():
    env = os.environ.get("CARGO_TARGET_DIR")
    return pathlib.Path(env) if env else REPO / "target"


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def cli():
    """The ``ferrolink`` binary: $FERROLINK_BIN, else the debug build in the target
    directory (built here if missing: the CLI is what the package is compared with)."""
    env = os.environ.get("FERROLINK_BIN")
    if env:
        return env
    exe = _target_dir() / "debug" / "ferrolink"
    if not exe.exists():
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.skip("no ferrolink CLI to compare with (set FERROLINK_BIN)")
        subprocess.run(
            [cargo, "build", "-q", "-p", "ferrolink-tools", "--bin", "ferrolink"],
            cwd=REPO,
            check=True,
        )
    return str(exe)


@pytest.fixture
def in_repo(monkeypatch):
    """Run the test from the repository root, so diagram paths read as in the README."""
    monkeypatch.chdir(REPO)
    return REPO


def run_cli(cli, *args):
    """``ferrolink ARGS...`` with argv[0] ``ferrolink``, as a user types it: the command
    line is recorded in the log."""
    return subprocess.run(
        ["ferrolink", *args], executable=cli, capture_output=True, text=True, check=False
    )
