"""Each kind of error as the architecture has it: bad input raises InputError (a ValueError)
before anything is computed or written; a numerical failure is a record whose ok is False; an
exception from the caller's own code comes through as it was raised."""

import json
import os
import re
import subprocess
import sys
import textwrap

import pytest

import nsprc
from conftest import python_env


@pytest.mark.parametrize("call, problem", [
    (lambda: nsprc.iprc("stuart-landau", phases=0), "phases must be at least 1"),
    (lambda: nsprc.iprc("stuart-landau", phases=True), "phases must be an integer"),
    (lambda: nsprc.iprc("stuart-landau", rtol="1e-8"), "rtol must be a number"),
    (lambda: nsprc.iprc("stuart-landau", phasez=3), "unknown option 'phasez'"),
    (lambda: nsprc.iprc("stuart-landau", atol={"q": 1e-3}), "no state 'q'"),
    (lambda: nsprc.bruteforce("stuart-landau", eps=1e-9), "eps = 1e-09 is below 1000 x rtol"),
    (lambda: nsprc.simulate("stuart-landau", t_end=-1), "t_end"),
    (lambda: nsprc.sensitivity("stuart-landau"), "give the parameters"),
    (lambda: nsprc.sensitivity("sns-hip", ["friction"]), "'friction' is a choice"),
    (lambda: nsprc.sweep("stuart-landau"), "params is required"),
    (lambda: nsprc.sweep("stuart-landau", {"w": []}), "'w': no values"),
    (lambda: nsprc.sweep("stuart-landau", {"w": ["a"]}), "must be a number or a sequence"),
    (lambda: nsprc.sweep("stuart-landau", {"w": [[1, 2]]}), "must be a number or a sequence"),
    (lambda: nsprc.sweep("stuart-landau", {"q": [1, 2]}), "unknown parameter 'q'"),
    (lambda: nsprc.sweep("square-walls", {"a": [0.1, -1]}), "'a' must be positive, got -1"),
    (lambda: nsprc.sweep("stuart-landau", ["w=1:2"]), "expected NAME=START:STOP:COUNT"),
])
def test_bad_options_raise_input_error(call, problem):
    with pytest.raises(nsprc.InputError, match=problem.replace("(", r"\(").replace("+", r"\+")):
        call()


def test_messages_name_keywords_not_flags():
    # The library's messages outside the command line: "set it with set friction=VALUE" and
    # "params NAME (repeatable) ... or all" were the command line's words with the dashes gone.
    with pytest.raises(nsprc.InputError) as raised:
        nsprc.sensitivity("sns-hip", ["friction"])
    message = str(raised.value)
    assert "set it among the model's settings, friction=VALUE" in message
    assert "--" not in message and "set friction" not in message
    with pytest.raises(nsprc.InputError) as raised:
        nsprc.sensitivity("stuart-landau")
    message = str(raised.value)
    assert "give the parameters: params=[NAME, ...] for dT/dp and the iSRC of each, or all=True " \
           "for the table" in message
    assert "repeatable" not in message


def test_bad_models_and_files_raise_input_error(tmp_path):
    with pytest.raises(nsprc.InputError, match="unknown model 'no-such-model'"):
        nsprc.load("no-such-model")
    with pytest.raises(nsprc.InputError, match="unknown model"):
        nsprc.iprc("no-such-model")
    with pytest.raises(nsprc.InputError, match="'gfb' must be non-negative"):
        nsprc.load("sns-hip", gfb=-1)
    with pytest.raises(nsprc.InputError, match="must be a number"):
        nsprc.load("sns-hip", gfb=[0.1])
    with pytest.raises(nsprc.InputError, match="does not exist"):
        nsprc.load(tmp_path / "missing.toml")
    with pytest.raises(nsprc.InputError, match="looks like a model's text: save it as a .toml file"):
        nsprc.load('format = "nsprc-model 1"\nname = "m"\n')
    with pytest.raises(nsprc.InputError, match="cannot be read"):
        nsprc.load("stuart-landau", params=tmp_path / "missing.json")
    bad = tmp_path / "bad.toml"
    bad.write_text('format = "nsprc-model 1"\nname = "bad"\nstate = [\n')
    with pytest.raises(nsprc.InputError, match=r"bad\.toml:\d+:\d+"):
        nsprc.load(bad)
    params = tmp_path / "params.json"
    params.write_text("{ not json")
    with pytest.raises(nsprc.InputError):
        nsprc.load("stuart-landau", params=params)
    assert issubclass(nsprc.InputError, ValueError)


def test_an_initial_value_not_finite_with_a_setting_names_its_place(tmp_path):
    # Finite at the default p = 1, infinite with p = 0: the error named neither the state nor
    # its place ("initial state must have 2 finite values").
    model = tmp_path / "initp.toml"
    model.write_text('format = "nsprc-model 1"\nname = "initp"\n'
                     'state = [{ name = "x", init = "1/p" }, { name = "y" }]\n'
                     '[parameters]\np = 1\n[dynamics]\nequations = "x\' = y\\ny\' = -x"\n'
                     '[phase]\nsurface = "x"\n')
    problem = "initp.toml:3:32: the initial value of 'x' is not finite with p = 0"
    with pytest.raises(nsprc.InputError, match=re.escape(problem)):
        nsprc.iprc(nsprc.load(model, p=0))


def test_an_xppaut_file_says_how_to_convert_it(tmp_path, monkeypatch):
    (tmp_path / "ml1.ode").write_text("x'=y\ny'=-x\n")
    monkeypatch.chdir(tmp_path)
    advice = "'ml1.ode' is an XPPAUT file: convert it first with nsprc import-ode ml1.ode -o ml1.toml"
    with pytest.raises(nsprc.InputError, match=re.escape(advice)):
        nsprc.load("ml1.ode")
    with pytest.raises(nsprc.InputError, match=re.escape(advice)):
        nsprc.iprc("ml1.ode")
    with pytest.raises(nsprc.InputError, match="is an XPPAUT file: convert it first"):
        nsprc.load(tmp_path / "ml1.ode")


def test_bad_input_writes_nothing(tmp_path):
    with pytest.raises(nsprc.InputError):
        nsprc.iprc("stuart-landau", phases=0, out=tmp_path / "out")
    assert os.listdir(tmp_path) == []


def test_a_numerical_failure_is_a_record(tmp_path):
    # At rtol 0.3 no multiplier is near 1: there is no usable cycle, and the record says why.
    r = nsprc.iprc("stuart-landau", rtol=0.3, atol=0.3, out=tmp_path / "out")
    assert not r.ok and r.status != "ok" and r.message
    assert r.status in r.report() or "no usable limit cycle" in r.report()
    assert not r.cycle.ok and r.iprc.t.shape == (0,)
    # Its folder holds the summary alone, with the status, as the command line's.
    assert os.listdir(tmp_path / "out") == ["summary.json"]
    with open(tmp_path / "out" / "summary.json") as f:
        assert json.load(f)["status"] == r.cycle.status


def test_an_exception_from_the_progress_callable_comes_through_with_what_was_done(tmp_path):
    class Stop(Exception):
        pass

    def progress(done, total):
        if done == 2:
            raise Stop("enough")

    with pytest.raises(Stop, match="enough") as raised:
        nsprc.bruteforce("stuart-landau", phases=8, threads=1, progress=progress,
                         out=tmp_path / "out")
    # It stopped the run as Ctrl-C does: the record and the folder hold the phases done.
    assert raised.value.record.status == "interrupted"
    assert [name for name in os.listdir(tmp_path) if not name.startswith(".")] == ["out"]
    with open(tmp_path / "out" / "summary.json") as f:
        assert json.load(f)["status"] == "interrupted"


def test_an_internal_error_is_a_runtime_error():
    # No input reaches a broken invariant (bad input is InputError, the rest are statuses), so
    # the module has a run that breaks one: a std::logic_error on the worker thread.
    m = nsprc.load("stuart-landau")
    with pytest.raises(RuntimeError, match="a broken invariant") as raised:
        nsprc._nsprc._internal_error_for_tests(m)
    assert not isinstance(raised.value, (ValueError, OSError, nsprc.InputError))
    assert nsprc.cycle(m).ok  # and the module goes on working


def test_an_unwritable_output_path_is_refused_before_the_run(tmp_path):
    # A path under a file cannot be a folder: refused as input, before any work, with nothing
    # written (OutputError is for a write the system refuses later).
    (tmp_path / "file").write_text("x")
    with pytest.raises(nsprc.InputError, match="exists and is not a") as raised:
        nsprc.iprc("stuart-landau", phases=5, out=tmp_path / "file" / "out")
    assert str(tmp_path / "file") in str(raised.value)
    with pytest.raises(nsprc.InputError, match="exists and is not a folder"):
        nsprc.iprc("stuart-landau", phases=5, out=tmp_path / "file")
    assert sorted(os.listdir(tmp_path)) == ["file"]
    assert (tmp_path / "file").read_text() == "x"


# A write the system refuses midway: files limited to 200 bytes (RLIMIT_FSIZE holds for root as
# well, where a read-only folder would not), in a child so that the limit ends with it.
FULL_DISK = textwrap.dedent("""
    import os, resource, signal, sys
    import nsprc
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # else the signal ends the process
    resource.setrlimit(resource.RLIMIT_FSIZE, (200, resource.RLIM_INFINITY))
    try:
        nsprc.iprc("stuart-landau", phases=50, out=sys.argv[1])
        print("written")
    except nsprc.OutputError as e:
        print("OutputError:", e)
""")


def test_a_refused_write_raises_output_error_and_leaves_the_folder_as_it_was(tmp_path):
    out = tmp_path / "out"
    before = nsprc.iprc("stuart-landau", phases=5, out=out)
    with open(out / "iprc.csv") as f:
        earlier = f.read()
    done = subprocess.run([sys.executable, "-c", FULL_DISK, str(out)], capture_output=True,
                          text=True, env=python_env(), timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("OutputError: "), done.stdout + done.stderr
    assert "File too large" in done.stdout and ".csv" in done.stdout  # the file and the reason
    assert issubclass(nsprc.OutputError, OSError)
    # The earlier run's folder is whole, and nothing staged is left beside it.
    assert sorted(os.listdir(out)) == sorted(os.path.basename(f) for f in before.files)
    with open(out / "iprc.csv") as f:
        assert f.read() == earlier
    assert [n for n in os.listdir(tmp_path) if not n.startswith(".")] == ["out"]
