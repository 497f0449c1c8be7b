"""Sweeps in shards from Python: shard=(k, n) computes shard k's points as the whole sweep does,
nsprc.sweep_merge joins the shards' folders into the whole sweep's record and files, and bad
shards and merges raise InputError naming them."""

import numpy as np
import pytest

import nsprc

# 5 x 2 points, two without a cycle (w = b); the model's own w = b has none either, so that
# rhythms are compared with the first ok point, which only shard 2 holds.
GRID = {"w": [1, 1.5, 2, 2.5, 3], "b": [1, 1.5]}


def _sweep(tmp_path, name, **options):
    model = nsprc.load("stuart-landau", w=1)
    return nsprc.sweep(model, GRID, phases=6, threads=1, out=tmp_path / name, **options)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("shards")
    whole = _sweep(tmp, "whole")
    shards = [_sweep(tmp, str(k), shard=(k, 3)) for k in (1, 2, 3)]
    return tmp, whole, shards


def test_a_shard_computes_its_points_as_the_whole_sweep(runs):
    _, whole, shards = runs
    for k, part in enumerate(shards, 1):
        assert list(part.point_index) == list(range(k - 1, 10, 3))
        np.testing.assert_array_equal(part.values, whole.values[k - 1::3])
        np.testing.assert_array_equal(part.period, whole.period[k - 1::3])
        np.testing.assert_array_equal(part.multipliers, whole.multipliers[k - 1::3])
        assert part.options["shard"] == "%d/3" % k
    assert "(10 points), shard 2/3: its 3 points in" in shards[1].report()


def test_merged_shards_are_the_whole_sweep(runs):
    tmp, whole, shards = runs
    merged = nsprc.sweep_merge([tmp / "3", str(tmp / "1"), tmp / "2"], out=tmp / "merged")
    assert merged.ok and len(merged) == 10
    assert list(merged.point_index) == list(range(10))
    for name in ("values", "period", "multipliers", "max_multiplier", "trivial_multiplier_error",
                 "max_normalization_error", "rhythm_period", "observed"):
        np.testing.assert_array_equal(getattr(merged, name), getattr(whole, name), err_msg=name)
    for name in ("point_status", "point_message", "rhythm", "rhythm_events", "same_rhythm",
                 "counters", "options"):
        assert getattr(merged, name) == getattr(whole, name), name
    # Without a cycle at the model's own values the reference's period is NaN, unequal to itself.
    assert {**merged.reference, "period": 0} == {**whole.reference, "period": 0}
    assert merged.reference["point"] == 1
    for k, part in enumerate(shards, 1):  # each point's time is its shard's
        np.testing.assert_array_equal(merged.point_seconds[k - 1::3], part.point_seconds)
    assert whole.iprc(1) is not None and merged.iprc(1) is None  # the iPRCs are files
    for name in ("sweep.csv", "sweep.gp", "iprc/point_0001.csv", "iprc/point_0009.csv"):
        assert (tmp / "merged" / name).read_bytes() == (tmp / "whole" / name).read_bytes(), name
    assert "merged from 3 shards" in merged.report()
    # Without out= the record alone.
    assert nsprc.sweep_merge([tmp / "1", tmp / "2", tmp / "3"]).point_status == whole.point_status


@pytest.mark.parametrize("shard, problem", [
    ((0, 3), "shard '0/3': K must be from 1 to N = 3"),
    ((4, 3), "shard '4/3': K must be from 1 to N = 3"),
    ("a/b", "shard 'a/b': expected K/N"),
    ((1, 11), "the grid has 10 points, fewer than its 11 shards"),
    ((1.5, 3), "shard must be a pair (k, n) of integers"),
    ((True, 3), "shard must be a pair (k, n) of integers"),
    (3, "shard must be a pair (k, n) of integers"),
    ("", "shard '' is empty"),
])
def test_bad_shards_are_named(tmp_path, shard, problem):
    with pytest.raises(nsprc.InputError, match=problem.replace("(", r"\(").replace(")", r"\)")):
        _sweep(tmp_path, "out", shard=shard)
    assert not (tmp_path / "out").exists()


def test_bad_merges_are_named(runs, tmp_path):
    tmp, _, _ = runs
    cases = [
        ([tmp / "1", tmp / "3"], "missing shard 2/3 (3 of the 10 points: 1, 4, 7)"),
        ([tmp / "1", tmp / "2", tmp / "2", tmp / "3"], "shard 2/3 is given twice"),
        ([tmp / "whole"], "holds a sweep run whole, not a shard"),
        ([], "no folders given"),
        (str(tmp / "1"), "shards must be a list of the shards' folders, got one path"),
        (5, "shards must be a list of the shards' folders, got 'int'"),
    ]
    for shards, problem in cases:
        with pytest.raises(nsprc.InputError) as error:
            nsprc.sweep_merge(shards, out=tmp_path / "out")
        assert problem in str(error.value), shards
        assert not (tmp_path / "out").exists()
