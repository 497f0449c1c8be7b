"""The Python examples run (fig2.py with a few phases) and say what they should."""

import os
import subprocess
import sys

import pytest

from conftest import python_env


def _run(source_dir, script, *args, **env):
    path = os.path.join(source_dir, "examples", "python", script)
    done = subprocess.run([sys.executable, path, *map(str, args)], capture_output=True,
                          text=True, timeout=120, env={**python_env(), **env})
    assert done.returncode == 0, done.stdout + done.stderr
    return done.stdout


def test_tune_feedback(source_dir):
    out = _run(source_dir, "tune_feedback.py").splitlines()
    assert len(out) == 6
    assert out[1].startswith("gfb 0.1 uS: period 540.956 ms, dT/dgfb -76.7")
    assert "peaks at phase" in out[1]
    assert "no_oscillation" in out[-1]  # gfb 0.3: a failure is reported, the loop goes on


def test_fig2(source_dir, tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "fig2.png"
    out = _run(source_dir, "fig2.py", png, NSPRC_EXAMPLE_PHASES="4")
    assert "brute-force iPRC at 4 phases" in out
    assert png.stat().st_size > 20000
