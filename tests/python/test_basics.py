"""The Python module over the api layer: models, records, errors, closed forms."""

import math

import numpy as np
import pytest

import nsprc


def test_models_and_load():
    assert nsprc.models() == ["sns-hip", "stuart-landau", "square-walls", "sns-chain-N"]
    m = nsprc.load("sns-hip", gfb=0.2, friction="omega")
    assert m.name == "sns-hip"
    assert m["gfb"] == 0.2
    assert m["friction"] == "omega"
    assert [s["name"] for s in m.states] == ["I", "theta", "omega", "U1", "U2", "h1", "h2"]
    assert m.parameters[0] == {"name": "Kv", "value": 5.7886, "default": 5.7886,
                               "unit": "V/(rad/s)", "doc": "motor speed constant",
                               "domain": "positive"}
    copy = m.copy()
    copy["gfb"] = 0.3
    assert m["gfb"] == 0.2 and copy["gfb"] == 0.3


def test_stuart_landau_closed_form():
    w, b = 2.5, 1.0
    r = nsprc.iprc(nsprc.load("stuart-landau", w=w, b=b), phases=40)
    assert r.ok and r.status == "ok" and r.message == ""
    period = 2 * math.pi / (w - b)
    assert r.period == pytest.approx(period, rel=1e-8)
    # On r = 1 at the angle theta = (w - b) t from the positive x axis (docs/method.md):
    # z = (-sin theta - b cos theta, cos theta - b sin theta) / (w - b).
    theta = 2 * math.pi * r.phase
    expected = np.stack([-np.sin(theta) - b * np.cos(theta), np.cos(theta) - b * np.sin(theta)],
                        axis=1) / (w - b)
    assert np.max(np.abs(r.z - expected)) < 1e-7
    assert r(r.t[5]) == pytest.approx(r.z[5], abs=1e-12)


def _square_walls_iprc(t):
    """The closed form of docs/method.md (Wang et al.'s square with hard walls, a = 0.2,
    w = 1): the first quarter, rotated by +90 degrees per quarter."""
    a, w = 0.2, 1.0
    landing, landing_x, period = 0.79373167047037, 0.65469560881530, 6.76618295818624
    quarter = math.floor(t / (period / 4))
    s = t - quarter * period / 4

    def rotate(v, q):
        return np.array([math.cos(q) * v[0] - math.sin(q) * v[1],
                         math.sin(q) * v[0] + math.cos(q) * v[1]])

    if s < landing:
        z = math.exp(-a * (s - landing)) * rotate([1 / (a * landing_x - w), 0.0], w * (s - landing))
    else:
        x_s = w / a + (landing_x - w / a) * math.exp(a * (s - landing))
        z = np.array([1 / (a * x_s - w), 0.0])
    return rotate(z, quarter * math.pi / 2)


def test_square_walls_closed_form():
    # 41 phases: none falls on a quarter's end, the liftoff where z jumps.
    r = nsprc.iprc("square-walls", phases=41)
    assert r.ok
    compared = 0
    for t, z, event in zip(r.t, r.z, r.event):
        if event >= 0 or abs(t - r.period) < 1e-9:  # an event's two sides: the jump itself
            continue
        exact = _square_walls_iprc(t)
        assert np.linalg.norm(z - exact) < 1e-6 * np.linalg.norm(exact), t
        compared += 1
    assert compared >= 39


def test_square_walls_period():
    c = nsprc.cycle("square-walls")
    assert c.ok
    assert c.period == pytest.approx(6.76618295818624, rel=1e-8)
    assert abs(c.multipliers[0] - 1) < 1e-6
    assert c.x.shape == (len(c.t), 2)
    assert [e["kind"] for e in c.events].count("landing") == 4


def test_errors():
    with pytest.raises(nsprc.InputError, match="phases must be at least 1"):
        nsprc.iprc("stuart-landau", phases=0)
    with pytest.raises(ValueError, match="unknown option 'phasez'"):
        nsprc.iprc("stuart-landau", phasez=3)
    with pytest.raises(nsprc.InputError, match="unknown model"):
        nsprc.load("no-such-model")
    with pytest.raises(nsprc.InputError, match="phases must be an integer"):
        nsprc.iprc("stuart-landau", phases=2.5)


def test_numerical_failure_is_a_record():
    # At rtol 0.3 no multiplier is near 1: the cycle is not ok, and says why.
    r = nsprc.cycle("stuart-landau", rtol=0.3, atol=0.3)
    assert not r.ok
    assert r.status != "ok" and r.message
    assert "no usable limit cycle" in r.report() or r.status in r.report()


def test_report_is_the_cli_text():
    r = nsprc.iprc("stuart-landau", phases=10)
    text = r.report()
    assert "stuart-landau: limit cycle found" in text
    assert "iPRC at 10 phases" in text
    d = r.to_dict()
    assert d["ok"] and d["status"] == "ok" and d["z"].shape == (len(d["t"]), 2)
