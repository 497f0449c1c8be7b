"""Ctrl-C in a long call: KeyboardInterrupt promptly, the process ends cleanly, and an output
folder is whole (the interrupted run's, as the command line leaves it) with nothing staged left
beside it."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

from conftest import python_env

# Runs one long analysis; says "running" once the first item is done.
CHILD = textwrap.dedent("""
    import sys
    import nsprc
    kind, out, catch = sys.argv[1], sys.argv[2] or None, sys.argv[3] == "catch"

    def progress(done, total):
        if done == 1:
            print("running", flush=True)

    long_call = {
        "bruteforce": lambda: nsprc.bruteforce("stuart-landau", phases=20000, out=out,
                                               progress=progress),
        "sweep": lambda: nsprc.sweep("stuart-landau", ["w=1.5:3:5000"], phases=10, out=out,
                                     progress=progress),
        "coupling": lambda: nsprc.coupling(sys.argv[4], check=True, out=out, progress=progress),
    }[kind]
    if not catch:
        long_call()
    try:
        long_call()
        print("finished", flush=True)
    except KeyboardInterrupt as e:
        print("interrupted", e.record.status, e.record.ok, flush=True)
""")

PROMPT = 3.0  # seconds from the signal to the end of the process, at most
LEG = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "models", "sns_leg",
                   "sns_leg.toml")


def _interrupt(kind, out, catch):
    child = subprocess.Popen([sys.executable, "-c", CHILD, kind, str(out or ""),
                              "catch" if catch else "raise", LEG], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=python_env())
    assert child.stdout.readline().strip() == "running"
    time.sleep(0.3)  # well into the long part
    child.send_signal(signal.SIGINT)
    start = time.monotonic()
    stdout, stderr = child.communicate(timeout=60)
    return child.returncode, stdout, stderr, time.monotonic() - start


def _caught_interrupt_summary(analysis, out):
    """Interrupted and caught: the record says so at once, and the folder is the run's summary."""
    code, stdout, stderr, seconds = _interrupt(analysis, out, catch=True)
    assert code == 0, stderr
    assert stdout.strip() == "interrupted interrupted False", stdout + stderr
    assert seconds < PROMPT
    with open(out / "summary.json") as f:
        summary = json.load(f)
    assert summary["status"] == "interrupted"
    return summary


def test_an_interrupted_bruteforce_raises_keyboard_interrupt_with_its_record(tmp_path):
    out = tmp_path / "out"
    # The folder is the interrupted run's, whole: every phase a row, those not done nan.
    summary = _caught_interrupt_summary("bruteforce", out)
    with open(out / "bruteforce.csv") as f:
        rows = f.read().splitlines()[1:]
    assert len(rows) == 20000
    done = sum("nan" not in row for row in rows)
    assert 0 < done < 20000 and done == summary["bruteforce"]["phases_done"]
    assert [n for n in os.listdir(tmp_path) if not n.startswith(".")] == ["out"]


def test_an_interrupted_coupling_analysis_keeps_what_it_did(tmp_path):
    # It used to run on to the end (the command line) or lose everything (no record).
    summary = _caught_interrupt_summary("coupling", tmp_path / "out")
    assert len(summary["instances"]) == 3


def test_an_uncaught_interrupt_ends_a_sweep_as_python_does(tmp_path):
    code, stdout, stderr, seconds = _interrupt("sweep", tmp_path / "out", catch=False)
    assert code in (-signal.SIGINT, 128 + signal.SIGINT, 1), (code, stderr)
    assert "KeyboardInterrupt" in stderr
    assert seconds < PROMPT
    with open(tmp_path / "out" / "summary.json") as f:
        assert json.load(f)["status"] == "interrupted"
    assert [n for n in os.listdir(tmp_path) if not n.startswith(".")] == ["out"]


def test_a_progress_callable_that_raises_stops_the_run_and_keeps_what_was_done(tmp_path):
    import nsprc

    for raised in (KeyboardInterrupt(), ValueError("enough")):
        out = tmp_path / type(raised).__name__

        def progress(done, total):
            if done >= 3:
                raise raised

        try:
            nsprc.bruteforce("stuart-landau", phases=40, progress=progress, out=out, threads=1)
        except (KeyboardInterrupt, ValueError) as e:
            assert type(e) is type(raised)
            assert e.record.status == "interrupted" and not e.record.ok
        else:
            raise AssertionError("the callable's exception was not raised")
        with open(out / "summary.json") as f:
            summary = json.load(f)
        assert summary["status"] == "interrupted"
        assert 3 <= summary["bruteforce"]["phases_done"] < 40
