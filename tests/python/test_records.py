"""Every analysis's record: its results as arrays of the right shapes, to_dict as plain data,
report() as the command line's text, and to_pandas when pandas is there."""

import math
import pathlib
import sys

import numpy as np
import pytest

import nsprc


def _plain(value):
    """Only data: numbers, strings, None, lists, dicts and numpy arrays."""
    if isinstance(value, dict):
        return all(isinstance(k, str) and _plain(v) for k, v in value.items())
    if isinstance(value, (list, tuple)):
        return all(_plain(v) for v in value)
    return value is None or isinstance(value, (bool, int, float, complex, str, np.ndarray,
                                               np.generic))


def _common(record, command):
    assert record.command == command
    assert record.ok and record.status == "ok" and record.message == ""
    assert record.model.name + ":" in record.report().splitlines()[0]
    d = record.to_dict()
    assert _plain(d), d
    assert d["command"] == command and d["ok"] and d["options"] == record.options
    assert record.files == [] and record.out is None
    return d


def test_simulate():
    r = nsprc.simulate("stuart-landau", t_end=20)
    d = _common(r, "simulate")
    n = len(r.t)
    assert r.x.shape == (n, 2) and r.t[0] == 0 and r.t_end == 20
    assert r.last_period == pytest.approx(2 * math.pi, rel=1e-6)
    assert [e["kind"] for e in r.events] == ["crossing"] * len(r.events)
    assert np.array_equal(d["x"], r.x) and d["counters"]["steps"] > 0
    assert r.options == {"rtol": 1e-10, "atol": 1e-10, "t_end": 20.0}


def test_bruteforce():
    r = nsprc.bruteforce("stuart-landau", phases=6, central=True, eps=1e-3)
    d = _common(r, "bruteforce")
    assert r.z.shape == (6, 2) and np.all(np.isfinite(r.z))
    assert list(r.t) == pytest.approx([r.period * j / 6 for j in range(6)])
    assert r.sample_status == ["ok"] * 6
    assert r.bruteforce.side.shape == (6, 2) and np.all(r.bruteforce.side == 0)
    assert r.bruteforce.settled.all() and not r.interrupted
    assert r.simulations == 6 * (1 + 2 * 2)
    assert d["bruteforce"]["sample_status"] == ["ok"] * 6
    # Against the closed form (w = 2, b = 1): central differences of eps 1e-3.
    theta = 2 * math.pi * r.phase
    exact = np.stack([-np.sin(theta) - np.cos(theta), np.cos(theta) - np.sin(theta)], axis=1)
    assert np.max(np.abs(r.z - exact)) < 1e-4


def test_unsettled_samples_say_so():
    r = nsprc.bruteforce("stuart-landau", phases=3, settle=1)
    assert r.sample_status == ["unsettled"] * 3
    assert r.bruteforce.unsettled == 6 and not r.bruteforce.settled.any()


def test_compare():
    r = nsprc.compare("square-walls", phases=8, central=True, eps=1e-5)
    d = _common(r, "compare")
    assert [row["state"] for row in r.agreement] == ["x", "y"]
    assert r.worst == max(row["max_difference"] for row in r.agreement) and r.worst < 1e-4
    assert r.phases_compared + r.phases_near_events == 8
    assert r.adjoint_at_phases.shape == r.bruteforce.z.shape == (8, 2)
    assert np.max(np.abs(r.adjoint_at_phases - r.bruteforce.z)) < 1e-3
    assert r.times["speedup"] > 0
    # The report's table says the same numbers (to its 4 and 2 digits; differences in percent).
    cells = {line.split()[0]: line.split() for line in r.report().splitlines()
             if line.startswith("    ") and line.split()[0] in ("x", "y")}
    for row in r.agreement:
        state, max_z, max_diff, _, rms_diff, _, all_diff, _ = cells[row["state"]]
        assert float(max_z) == pytest.approx(row["max_abs_z"], rel=1e-3)
        assert float(max_diff) == pytest.approx(100 * row["max_difference"], rel=0.05)
        assert float(rms_diff) == pytest.approx(100 * row["rms_difference"], rel=0.05)
        assert float(all_diff) == pytest.approx(100 * row["max_difference_all"], rel=0.05)
    assert d["agreement"] == r.agreement


def test_sensitivity():
    r = nsprc.sensitivity("stuart-landau", ["w", "b"], check=True, phases=20)
    d = _common(r, "sensitivity")
    # T = 2 pi / (w - b): dT/dw = -2 pi / (w - b)^2 = -2 pi, dT/db = +2 pi (w = 2, b = 1).
    assert r.dT_dp["w"] == pytest.approx(-2 * math.pi, rel=1e-7)
    assert r.dT_dp["b"] == pytest.approx(2 * math.pi, rel=1e-7)
    rows = {row["parameter"]: row for row in r.table}
    assert rows["w"]["relative_effect"] == pytest.approx(-2, rel=1e-7)
    assert rows["w"]["fd_relative_difference"] < 1e-6 and rows["w"]["check_status"] == "ok"
    isrc = r.isrc["w"]
    assert isrc["status"] == "ok" and isrc["gamma1"].shape == (len(isrc["t"]), 2)
    assert isrc["check"]["samples_compared"] > 0
    assert set(d["isrc"]) == {"w", "b"}
    assert math.isnan(rows["w"]["fd_truncation"])  # the step h sufficed


def test_sensitivity_check_of_a_strongly_curved_period():
    # A LIF neuron just above threshold: the differences at h alone are off by 0.0034 of dT/dI,
    # those at h/2 too say how much, and their extrapolation agrees with the adjoint.
    lif = pathlib.Path(__file__).resolve().parents[2] / "models" / "lif" / "lif.toml"
    r = nsprc.sensitivity(nsprc.load(str(lif), I=1.001), ["I"], check=True, phases=20)
    row = r.table[0]
    assert r.ok and row["check_status"] == "ok"
    assert row["dT_dp"] == pytest.approx(1 / 1.001 - 1 / 0.001, rel=1e-8)
    assert row["fd_truncation"] / abs(row["dT_dp"]) == pytest.approx(0.0025, rel=0.1)
    assert row["fd_relative_difference"] < 1e-5
    assert r.isrc["I"]["check"]["components"]["v"]["max_truncation"] > 0


def test_sensitivity_table_of_every_parameter():
    r = nsprc.sensitivity("square-walls", all=True, phases=10)
    assert r.ok and {row["parameter"] for row in r.table} == {p["name"] for p in r.model.parameters}
    effects = [abs(row["relative_effect"]) for row in r.table]
    assert effects == sorted(effects, reverse=True)  # by relative effect, as the report
    assert all(math.isnan(row["fd_dT_dp"]) for row in r.table)  # no check asked for
    assert r.isrc == {}


def test_sweep_of_explicit_values():
    values = np.linspace(1.5, 3.0, 4)
    r = nsprc.sweep("stuart-landau", {"w": values}, phases=10)
    d = _common(r, "sweep")
    assert r.parameters == ["w"] and np.array_equal(r.axes["w"], values)
    assert np.array_equal(r.values[:, 0], values) and len(r) == 4
    assert r.point_status == ["ok"] * 4 and r.point_message == [""] * 4
    assert np.allclose(r.period, 2 * np.pi / (values - 1), rtol=1e-8)
    assert r.multipliers.shape == (4, 2) and np.all(r.max_multiplier < 1)
    assert r.same_rhythm == ["same"] * 4 and r.rhythm == [r.reference["rhythm"]] * 4
    assert r.iprc(0).z.shape[1] == 2 and r.iprc(-1).ok
    assert r.options["params"] == ["w=1.5,2,2.5,3"]  # the library's explicit axis, as text
    assert d["point_status"] == r.point_status


def test_sweep_of_values_in_any_order_and_two_axes():
    r = nsprc.sweep("stuart-landau", {"w": [3.0, 2.0], "b": np.array([0.5, 0.0, 0.25])},
                    phases=5)
    assert r.values.tolist() == [[3, 0.5], [3, 0], [3, 0.25], [2, 0.5], [2, 0], [2, 0.25]]
    w, b = r.values[:, 0], r.values[:, 1]
    assert np.allclose(r.period, 2 * np.pi / (w - b), rtol=1e-8)


def test_sweep_of_one_value():
    r = nsprc.sweep("stuart-landau", {"w": 3}, phases=5)
    assert r.values.tolist() == [[3.0]] and r.ok


def test_sweep_point_without_a_cycle_is_a_result():
    r = nsprc.sweep("stuart-landau", ["w=0.5:2:4"], phases=5)  # w = b = 1: no oscillation
    assert r.ok
    assert r.point_status[1] == "no_oscillation" and r.point_message[1]
    assert math.isnan(r.period[1]) and r.iprc(1) is None
    with pytest.raises(IndexError):
        r.iprc(4)


def test_bench():
    r = nsprc.bench("stuart-landau", phases=2)
    d = _common(r, "bench")
    timings = r.timings
    assert timings["period"] == pytest.approx(2 * math.pi, rel=1e-8)
    assert 0 < timings["adjoint_seconds"] and timings["runs"] == 5
    assert len(timings["adjoint_periods_by_round"]) == 5
    assert timings["ratio"] == pytest.approx(timings["bruteforce_seconds"]
                                             / timings["adjoint_seconds"])
    assert d["timings"] == timings


def test_a_run_is_on_a_copy_of_the_model():
    m = nsprc.load("stuart-landau", w=3)
    r = nsprc.cycle(m)
    m["w"] = 4
    assert r.model["w"] == 3 and r.period == pytest.approx(math.pi, rel=1e-8)
    # Nor can the record's own model be changed next to results computed for w = 3.
    r.model["w"] = 5
    assert r.model["w"] == 3 and r.to_dict()["parameters"]["w"] == 3


# One small run of each analysis with a table, shared by the to_pandas tests.
RECORDS = {
    "simulate": lambda: nsprc.simulate("stuart-landau", t_end=5),
    "cycle": lambda: nsprc.cycle("square-walls"),
    "iprc": lambda: nsprc.iprc("square-walls", phases=6),
    "bruteforce": lambda: nsprc.bruteforce("stuart-landau", phases=4, settle=1),
    "compare": lambda: nsprc.compare("stuart-landau", phases=4),
    "sensitivity": lambda: nsprc.sensitivity("stuart-landau", ["w", "b"], phases=5),
    "sweep": lambda: nsprc.sweep("stuart-landau", {"w": [1, 2, 3]}, phases=5),  # w = b: none
}


def _column(frame, name):
    return frame[name].to_numpy()


def _states_match(frame, record, table):
    for k, name in enumerate(_state_names(record)):
        assert np.array_equal(_column(frame, name), table[:, k], equal_nan=True), name


def _state_names(record):
    return [s["name"] for s in record.model.states]


def test_to_pandas_of_each_record_is_its_arrays():
    pytest.importorskip("pandas")
    r = RECORDS["simulate"]()
    frame = r.to_pandas()
    assert list(frame.columns) == ["t", "x", "y"] and len(frame) == len(r.t)
    assert np.array_equal(_column(frame, "t"), r.t)
    _states_match(frame, r, r.x)

    r = RECORDS["cycle"]()
    frame = r.to_pandas()
    assert list(frame.columns) == ["t", "x", "y"]
    assert np.array_equal(_column(frame, "t"), r.t)
    _states_match(frame, r, r.x)

    r = RECORDS["iprc"]()
    frame = r.to_pandas()
    assert list(frame.columns) == ["t", "phase", "event", "x", "y"] and len(frame) == len(r.t)
    for name in ("t", "phase", "event"):
        assert np.array_equal(_column(frame, name), getattr(r, name)), name
    assert (r.event >= 0).any()  # the event rows are there too
    _states_match(frame, r, r.z)

    r = RECORDS["bruteforce"]()
    frame = r.to_pandas()
    assert list(frame.columns) == ["t", "phase", "status", "x", "y"] and len(frame) == 4
    assert np.array_equal(_column(frame, "t"), r.t)
    assert np.array_equal(_column(frame, "phase"), r.phase)
    assert list(frame["status"]) == r.sample_status == ["unsettled"] * 4
    _states_match(frame, r, r.z)

    r = RECORDS["compare"]()
    frame = r.to_pandas()
    assert list(frame.columns) == ["t", "x_adjoint", "x_bruteforce", "y_adjoint", "y_bruteforce"]
    assert np.array_equal(_column(frame, "t"), r.bruteforce.t)
    for k, name in enumerate(_state_names(r)):
        assert np.array_equal(_column(frame, name + "_adjoint"), r.adjoint_at_phases[:, k])
        assert np.array_equal(_column(frame, name + "_bruteforce"), r.bruteforce.z[:, k])


def test_to_pandas_of_the_tables():
    pytest.importorskip("pandas")
    r = RECORDS["sensitivity"]()
    frame = r.to_pandas()
    assert list(frame["parameter"]) == [row["parameter"] for row in r.table] == ["w", "b"]
    assert list(frame.columns) == list(r.table[0])
    for column in ("dT_dp", "relative_effect", "fd_dT_dp"):
        assert np.array_equal(_column(frame, column),
                              np.array([row[column] for row in r.table]), equal_nan=True)
    assert list(frame["dT_dp"]) == [r.dT_dp["w"], r.dT_dp["b"]]

    r = RECORDS["sweep"]()
    frame = r.to_pandas()
    assert len(frame) == len(r) == 3
    assert np.array_equal(_column(frame, "w"), r.values[:, 0])
    assert list(frame["status"]) == r.point_status and r.point_status[0] == "no_oscillation"
    assert list(frame["message"]) == r.point_message
    for column in ("period", "max_multiplier", "max_normalization_error", "rhythm_period"):
        assert np.array_equal(_column(frame, column), getattr(r, column), equal_nan=True), column
    for column in ("rhythm", "same_rhythm"):
        assert list(frame[column]) == getattr(r, column), column
    assert np.array_equal(_column(frame, "observed"), r.observed)


@pytest.mark.parametrize("kind", ["cycle", "iprc", "bruteforce", "compare"])
def test_to_pandas_of_a_failed_run_has_its_columns_and_no_rows(kind):
    pytest.importorskip("pandas")
    m = nsprc.load("stuart-landau", w=1)  # w = b: no oscillation
    r = nsprc.cycle(m) if kind == "cycle" else getattr(nsprc, kind)(m, phases=4)
    assert not r.ok
    frame = r.to_pandas()  # was an IndexError: the failed run's arrays had no columns
    assert len(frame) == 0 and {"x", "y"} <= {c.split("_")[0] for c in frame.columns}


def test_a_failed_runs_arrays_have_a_column_per_state():
    m = nsprc.load("stuart-landau", w=1)
    assert nsprc.cycle(m).x.shape == (0, 2)
    r = nsprc.iprc(m, phases=4)
    assert r.z.shape == (0, 2) and r.t.shape == (0,)
    with pytest.raises(ValueError, match="no iPRC to interpolate: the run's status is "
                                         "'no_oscillation'"):
        r(0.5)  # was numpy's "need at least one array to stack"
    assert nsprc.bruteforce(m, phases=4).z.shape == (0, 2)


def test_to_pandas_without_pandas_says_what_is_missing(monkeypatch):
    records = [make() for make in RECORDS.values()]
    monkeypatch.setitem(sys.modules, "pandas", None)  # as if not installed: import fails
    for record in records:
        with pytest.raises(ImportError, match=r"to_pandas\(\) needs pandas \(pip install pandas"):
            record.to_pandas()
    assert not hasattr(nsprc.BenchRun, "to_pandas")  # timings, no table
