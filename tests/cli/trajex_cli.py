"""What the command-line tests written in Python share: running trajex, and finding the real
takes (a skip without them on a user's machine, a failure under CI, which always has them)."""

import os
import subprocess
from pathlib import Path

import pytest

TRAJEX = os.environ["TRAJEX_CLI"]
PROJECT_DATA = Path(os.environ["TRAJEX_PROJECT_DATA_DIR"])


def in_ci():
    return os.environ.get("CI", "") not in ("", "0", "false")


def real_data():
    """The real takes, or a skip (a failure under CI, which always has them)."""
    folder = os.environ.get("TRAJEX_DATA_DIR") or os.environ.get("TRAJEX_DEFAULT_DATA_DIR", "")
    if folder and Path(folder).is_dir():
        return Path(folder)
    if in_ci():
        pytest.fail("real mocap data not found (set TRAJEX_DATA_DIR); CI must have it")
    pytest.skip("real mocap data not found: set TRAJEX_DATA_DIR to ../shared/data/mocap")


def run(*args, env=None):
    """trajex with these arguments: its CompletedProcess, whatever the exit code."""
    return subprocess.run([TRAJEX, *map(str, args)], capture_output=True, text=True,
                          env={**os.environ, **(env or {})})


def trajex(*args):
    """trajex's output, which must succeed."""
    done = run(*args)
    assert done.returncode == 0, done.stderr
    return done.stdout
