"""Fixtures of the trajex Python module's tests (run by ctest, label python).

ctest sets PYTHONPATH to the built module, TRAJEX_CLI to the built `trajex` (the module's results
are checked against the command line's) and TRAJEX_DEFAULT_DATA_DIR to ../shared/data/mocap.
Tests on the real takes skip when they are absent and fail when CI is set, as the C++ tests do.
"""

import os
import pathlib
import subprocess

import pytest


def _real_data_dir():
    env = os.environ.get("TRAJEX_DATA_DIR")
    if env:
        return pathlib.Path(env) if os.path.isdir(env) else None
    default = os.environ.get("TRAJEX_DEFAULT_DATA_DIR", "")
    return pathlib.Path(default) if default and os.path.isdir(default) else None


def _running_in_ci():
    return os.environ.get("CI", "") not in ("", "0", "false")


@pytest.fixture(scope="session")
def data():
    """The real takes: ../shared/data/mocap or $TRAJEX_DATA_DIR."""
    found = _real_data_dir()
    if found is None:
        if _running_in_ci():
            pytest.fail("real mocap data not found (set TRAJEX_DATA_DIR or put ../shared beside "
                        "the checkout); CI must have it")
        pytest.skip("real mocap data not found: set TRAJEX_DATA_DIR to ../shared/data/mocap")
    return found


@pytest.fixture(scope="session")
def project_data():
    """The project's own data/ folder (the bundled walk, scenes)."""
    return pathlib.Path(os.environ["TRAJEX_PROJECT_DATA_DIR"])


@pytest.fixture(scope="session")
def test_data():
    """tests/data (hostile and malformed files)."""
    return pathlib.Path(__file__).resolve().parent.parent / "data"


class Cli:
    def __init__(self, program):
        self.program = program

    def run(self, *args, expect=0):
        """Runs `trajex ARGS`; fails the test unless it exits with `expect`."""
        done = subprocess.run([self.program, *map(str, args)], capture_output=True, text=True,
                              errors="replace")
        assert done.returncode == expect, (
            f"trajex {' '.join(map(str, args))} exited {done.returncode}:\n"
            f"{done.stdout}\n{done.stderr}")
        return done


@pytest.fixture(scope="session")
def cli():
    program = os.environ.get("TRAJEX_CLI")
    if not program:
        pytest.skip("the trajex command line is not built (TRAJEX_CLI unset)")
    return Cli(program)
