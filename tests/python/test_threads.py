"""The parallel analyses give the same numbers, bit for bit, whatever the thread count."""

import numpy as np

import nsprc


def test_bruteforce_with_one_and_two_threads():
    one = nsprc.bruteforce("square-walls", phases=12, central=True, eps=1e-3, threads=1)
    two = nsprc.bruteforce("square-walls", phases=12, central=True, eps=1e-3, threads=2)
    assert one.threads == 1 and two.threads == 2
    assert np.array_equal(one.z, two.z) and np.array_equal(one.t, two.t)
    assert one.sample_status == two.sample_status
    assert np.array_equal(one.bruteforce.side, two.bruteforce.side)
    assert one.simulations == two.simulations


def test_sweep_with_one_and_two_threads():
    grid = {"w": np.linspace(1.5, 3, 5), "b": [0.5, 1.0]}
    one = nsprc.sweep("stuart-landau", grid, phases=10, threads=1)
    two = nsprc.sweep("stuart-landau", grid, phases=10, threads=2)
    assert one.threads == 1 and two.threads == 2
    for name in ("values", "period", "multipliers", "max_multiplier", "max_normalization_error",
                 "rhythm_period"):
        assert np.array_equal(getattr(one, name), getattr(two, name), equal_nan=True), name
    assert one.point_status == two.point_status and one.rhythm == two.rhythm
    for j in range(len(one)):
        assert np.array_equal(one.iprc(j).z, two.iprc(j).z)
