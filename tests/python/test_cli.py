"""The module against the command line: the same numbers, and with out= the same files."""

import json
import os

import numpy as np
import pytest

import nsprc


def _csv(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
    return header, np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


def _without_run_facts(summary):
    """summary.json less what differs from run to run: provenance and wall-clock times."""
    summary = dict(summary)
    summary.pop("provenance")
    summary.pop("timing", None)
    return summary


def test_sns_hip_iprc_equals_the_command_lines(cli, tmp_path):
    cli("iprc", "sns-hip", "--out", tmp_path / "cli")
    header, table = _csv(tmp_path / "cli" / "iprc.csv")
    r = nsprc.iprc("sns-hip")
    assert r.ok
    assert header == ["t"] + [s["name"] for s in r.model.states]
    assert np.array_equal(table[:, 0], r.t)  # the csv's numbers read back exactly
    assert np.array_equal(table[:, 1:], r.z)


def test_out_writes_the_command_lines_files(cli, tmp_path):
    cli("iprc", "stuart-landau", "--phases", "20", "--out", tmp_path / "cli")
    r = nsprc.iprc("stuart-landau", phases=20, out=tmp_path / "py")
    assert r.out == str(tmp_path / "py")
    assert sorted(os.listdir(tmp_path / "cli")) == sorted(os.listdir(tmp_path / "py"))
    assert sorted(os.path.basename(f) for f in r.files) == sorted(os.listdir(tmp_path / "py"))
    for name in ("iprc.csv", "iprc.gp"):
        with open(tmp_path / "cli" / name) as a, open(tmp_path / "py" / name) as b:
            assert a.read() == b.read(), name
    with open(tmp_path / "cli" / "summary.json") as a, open(tmp_path / "py" / "summary.json") as b:
        from_cli, from_python = json.load(a), json.load(b)
    assert from_python["provenance"]["command"] == "python: nsprc.iprc('stuart-landau', phases=20)"
    assert _without_run_facts(from_cli).keys() == _without_run_facts(from_python).keys()
    assert from_cli["options"] == from_python["options"]


def test_a_sweep_of_listed_values_writes_what_the_command_line_writes(cli, tmp_path):
    cli("sweep", "stuart-landau", "--param", "w=3,1.5,2", "--phases", "5", "--threads", "1",
        "--out", tmp_path / "cli")
    nsprc.sweep("stuart-landau", {"w": [3, 1.5, 2]}, phases=5, threads=1, out=tmp_path / "py")
    for name in ("sweep.csv", "iprc/point_0000.csv", "iprc/point_0002.csv"):
        with open(tmp_path / "cli" / name) as a, open(tmp_path / "py" / name) as b:
            assert a.read() == b.read(), name


def test_the_command_line_reruns_a_python_folder(cli, tmp_path):
    nsprc.iprc(nsprc.load("stuart-landau", w=2.5), phases=12, out=tmp_path / "py")
    cli("rerun", tmp_path / "py" / "summary.json", "--out", tmp_path / "again")
    with open(tmp_path / "py" / "iprc.csv") as a, open(tmp_path / "again" / "iprc.csv") as b:
        assert a.read() == b.read()


# Each analysis, small: its command line and its Python call.
ANALYSES = [
    (["simulate", "stuart-landau", "--t-end", "10"], lambda out: nsprc.simulate(
        "stuart-landau", t_end=10, out=out)),
    (["cycle", "square-walls"], lambda out: nsprc.cycle("square-walls", out=out)),
    (["bruteforce", "stuart-landau", "--phases", "3"], lambda out: nsprc.bruteforce(
        "stuart-landau", phases=3, out=out)),
    (["compare", "stuart-landau", "--phases", "3"], lambda out: nsprc.compare(
        "stuart-landau", phases=3, out=out)),
    (["sensitivity", "stuart-landau", "--param", "w", "--phases", "5"],
     lambda out: nsprc.sensitivity("stuart-landau", ["w"], phases=5, out=out)),
    (["sweep", "stuart-landau", "--param", "w=2:3:2", "--phases", "5"],
     lambda out: nsprc.sweep("stuart-landau", ["w=2:3:2"], phases=5, out=out)),
    (["bench", "stuart-landau", "--phases", "2"], lambda out: nsprc.bench(
        "stuart-landau", phases=2, out=out)),
]


@pytest.mark.parametrize("arguments, call", ANALYSES, ids=[a[0] for a, _ in ANALYSES])
def test_every_analysis_writes_the_command_lines_files(cli, tmp_path, arguments, call):
    cli(*arguments, "--out", tmp_path / "cli")
    record = call(tmp_path / "py")
    assert record.ok, record.message
    walk = lambda top: sorted(os.path.relpath(os.path.join(d, f), top)
                              for d, _, files in os.walk(top) for f in files)
    assert walk(tmp_path / "cli") == walk(tmp_path / "py")
    name = "bench.json" if arguments[0] == "bench" else "summary.json"
    with open(tmp_path / "py" / name) as f:
        assert json.load(f)["provenance"]["command"].startswith(
            "python: nsprc.%s('" % arguments[0])
