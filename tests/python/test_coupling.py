"""nsprc.coupling on a network file: the same numbers as the library's closed-form test (two
Stuart-Landau oscillators, diffusive both ways: H = (k/2)(sin 2 pi psi - cos 2 pi psi + 1)),
the record's arrays, to_pandas, and the error for a single model."""

import json
import math

import numpy as np
import pytest

import nsprc

NETWORK = """format = "nsprc-network 1"
name = "pair"
[instances.a]
model = "stuart-landau"
[instances.b]
model = "stuart-landau"
init = { x = -0.5 }
[parameters]
k = 0.05
[[coupling]]
name = "a_to_b"
target = "b.x"
term = "k*(a.x - b.x)"
[[coupling]]
name = "b_to_a"
target = "a.x"
term = "k*(b.x - a.x)"
"""


@pytest.fixture
def network(tmp_path):
    path = tmp_path / "pair.toml"
    path.write_text(NETWORK)
    return path


def test_h_and_locks_match_the_closed_form(network):
    r = nsprc.coupling(network, lags=20)
    assert r.ok, r.message
    psi = r.lags
    assert psi.shape == (20,)
    exact = 0.025 * (np.sin(2 * math.pi * psi) - np.cos(2 * math.pi * psi) + 1)
    for name in ("a_to_b", "b_to_a"):
        # The library's own test holds this to 1e-8 (rtol 1e-10).
        np.testing.assert_allclose(r.terms[name]["h"], exact, atol=1e-8)
    (pair,) = r.pairs
    assert (pair["first"], pair["second"]) == ("a", "b")
    lags = [(round(lock["lag"], 6), lock["stable"]) for lock in pair["locks"]]
    assert lags == [(0.0, True), (0.5, False)]
    assert r.pairs_are_network
    assert [i["name"] for i in r.instances] == ["a", "b"]
    assert r.instances[0]["period"] == pytest.approx(2 * math.pi, rel=1e-8)


def diffusive(driver, driven):
    return (f'[[coupling]]\nname = "{driver}_to_{driven}"\ntarget = "{driven}.x"\n'
            f'term = "k*({driver}.x - {driven}.x)"\n')


# A ring of three: a drives b, b drives c, c drives a.
THIRD = '[instances.c]\nmodel = "stuart-landau"\ninit = { y = 0.5 }\n'
RING = (NETWORK.replace('name = "pair"', 'name = "ring"')
        .replace("[parameters]", THIRD + "[parameters]")
        .split("[[coupling]]")[0]
        + diffusive("a", "b") + diffusive("b", "c") + diffusive("c", "a"))


def test_a_ring_of_three_has_the_whole_networks_locks(tmp_path):
    path = tmp_path / "ring.toml"
    path.write_text(RING)
    r = nsprc.coupling(path, lags=40)
    assert r.ok, r.message
    assert not r.pairs_are_network
    # Every lag round the ring equal, three of them a whole cycle: in phase and a third of a
    # cycle are stable; two thirds, and the lags (1/4, 1/4, 1/2) in any order, are not (the
    # library's test has the closed forms).
    def phases(stable):
        return [(round(lock["phases"]["b"], 6), round(lock["phases"]["c"], 6))
                for lock in r.network_locks if lock["stable"] == stable]
    assert phases(True) == [(0.0, 0.0), (round(2 / 3, 6), round(1 / 3, 6))]
    assert phases(False) == [(round(1 / 3, 6), round(2 / 3, 6)), (0.5, 0.25), (0.75, 0.25),
                             (0.75, 0.5)]
    assert all((lock["growth"] < 0) == lock["stable"] for lock in r.network_locks)


def test_to_pandas_has_the_columns_of_coupling_csv(network):
    pd = pytest.importorskip("pandas")
    frame = nsprc.coupling(network, lags=10).to_pandas()
    assert list(frame.columns) == ["psi", "H_a_to_b", "H_b_to_a", "drift_b-a"]
    assert isinstance(frame, pd.DataFrame) and len(frame) == 10


def test_to_dict_is_plain_data_down_to_the_instances(network):
    d = nsprc.coupling(network, lags=10).to_dict()
    instance = d["instances"][0]
    assert isinstance(instance["cycle"], dict) and "period" in instance["cycle"]
    assert instance["iprc"] is None or isinstance(instance["iprc"], dict)


def test_a_single_model_is_refused():
    with pytest.raises(nsprc.InputError, match="coupling reads a network"):
        nsprc.coupling("stuart-landau")


def test_network_parameters_are_settable_by_their_dotted_names(network):
    m = nsprc.load(network, **{"b.w": 2.2, "k": 0.01})
    assert m["b.w"] == 2.2 and m["a.w"] == 2.0
    assert m["coupling_scale"] == 1.0


def test_lag_sensitivity_of_a_detuned_drive(tmp_path):
    # One-way drive k a.x onto b.x: d psi*/d w_b = 1 / (sqrt(2) pi k) at the lock psi = 7/8.
    text = NETWORK.split("[[coupling]]")[0] + (
        '[[coupling]]\nname = "drive"\ntarget = "b.x"\nterm = "k*a.x"\n')
    path = tmp_path / "drive.toml"
    path.write_text(text)
    r = nsprc.coupling(path, lags=16, lag_params=["b.w"])
    (s,) = r.lag_sensitivities
    assert (s["parameter"], s["first"], s["second"]) == ("b.w", "a", "b")
    assert s["lag"] == pytest.approx(7 / 8, abs=1e-8)
    assert s["dlag_dp"] == pytest.approx(1 / (math.sqrt(2) * math.pi * 0.05), abs=1e-5)
    assert math.isnan(s["measured_dlag_dp"])


def test_the_check_runs_at_the_strengths_given(network):
    r = nsprc.coupling(nsprc.load(network, k=0.02), lags=16, check=True, check_strengths=[0.5])
    assert r.ok, r.message
    assert [c["coupling_scale"] for c in r.checks] == [0.5]
    assert r.options["check_strengths"] == [0.5]
    with pytest.raises(nsprc.InputError, match="check_strengths"):
        nsprc.coupling(network, check=True, check_strengths=["half"])
    # Without the check they would be ignored.
    with pytest.raises(nsprc.InputError,
                       match="check_strengths has no use without check: add check, or leave "
                             "check_strengths out"):
        nsprc.coupling(network, check_strengths=[0.5])


def test_an_atol_for_no_state_of_the_network_is_refused(network):
    # As cycle refuses it: the network's states are a.x, a.y, b.x, b.y.
    for name in ("zz", "x"):
        with pytest.raises(nsprc.InputError, match="no state '%s'" % name):
            nsprc.coupling(network, lags=16, atol={name: 1e-9})
    assert nsprc.coupling(network, lags=16, atol={"a.x": 1e-9}).ok


def test_the_checks_count_configurations_from_one_as_checks_csv(network, tmp_path):
    r = nsprc.coupling(network, lags=16, check=True, check_strengths=[1.0], out=tmp_path / "o")
    assert r.ok, r.message
    assert [c["configuration"] for c in r.checks] == [1]
    rows = (tmp_path / "o" / "checks.csv").read_text().splitlines()
    assert rows[1].startswith("1,")


# Writing the folder of a run stopped before its terms' H were done used to crash the interpreter.
CHILD = """
import json, sys
import nsprc

def progress(done, total):
    raise KeyboardInterrupt

try:
    nsprc.coupling(sys.argv[1], lags=16, check=True, out=sys.argv[2], progress=progress)
    print("finished")
except KeyboardInterrupt as e:
    r = e.record
    print(r.status, len(r.terms["a_to_b"]["h"]), len(r.terms["b_to_a"]["h"]))
"""


def test_a_progress_callable_raising_at_once_keeps_what_was_done(network, tmp_path):
    import subprocess
    import sys

    from conftest import python_env

    out = tmp_path / "out"
    done = subprocess.run([sys.executable, "-c", CHILD, str(network), str(out)],
                          capture_output=True, text=True, env=python_env(), timeout=120)
    assert done.returncode == 0, done.stderr
    # The first term's H is done when progress is first called; the second's is not.
    assert done.stdout.split() == ["interrupted", "16", "0"], done.stdout + done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "interrupted"
    assert [t["tabulated"] for t in summary["terms"]] == [True, False]
    assert "not done: H of 1 of 2 coupling terms" in summary["message"]
    assert (out / "coupling.csv").read_text().splitlines()[0] == "psi,H_a_to_b"


def test_an_interrupted_records_frame_has_the_columns_it_has_values_for(network):
    pytest.importorskip("pandas")

    def progress(done, total):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt) as raised:
        nsprc.coupling(network, lags=16, progress=progress)
    assert list(raised.value.record.to_pandas().columns) == ["psi", "H_a_to_b"]
