"""Shared by the Python tests: the command line to compare with, and subprocesses that import
the module the tests import."""

import os
import subprocess
import sys

import pytest


@pytest.fixture
def cli():
    """The nsprc command line (ctest passes its path as NSPRC_CLI); a function running it."""
    path = os.environ.get("NSPRC_CLI")
    if not path:
        pytest.skip("NSPRC_CLI is not set (ctest sets it to the built command line)")
    assert os.path.exists(path), path

    def run(*args, check=True):
        done = subprocess.run([path, *map(str, args)], capture_output=True, text=True,
                              timeout=120)
        if check:
            assert done.returncode == 0, done.stdout + done.stderr
        return done

    return run


def python_env():
    """The environment for a Python subprocess that imports this nsprc."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
    return env


@pytest.fixture
def source_dir():
    """The project's source tree (ctest passes it; else found from this file)."""
    return os.environ.get("NSPRC_SOURCE_DIR") or os.path.dirname(
        os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
