"""progress=True draws a bar on stderr; a callable receives (done, total) as items complete."""

import nsprc


def test_a_callable_receives_done_and_total():
    seen = []
    r = nsprc.bruteforce("stuart-landau", phases=5, threads=2,
                         progress=lambda done, total: seen.append((done, total)))
    assert r.ok
    assert seen == [(d, 5) for d in range(1, 6)]  # serialised, in order


def test_a_sweep_reports_its_points():
    seen = []
    nsprc.sweep("stuart-landau", {"w": [2, 3, 4]}, phases=5, progress=lambda *a: seen.append(a))
    assert seen[0] == (0, 3) and seen[-1] == (3, 3)  # the reference first, then each point


def test_a_bar_on_stderr(capsys):
    nsprc.bruteforce("stuart-landau", phases=4, progress=True)
    err = capsys.readouterr().err
    assert "4/4" in err and err.endswith("\n")


def test_progress_must_be_a_callable():
    import pytest
    with pytest.raises(TypeError, match="progress must be"):
        nsprc.bruteforce("stuart-landau", phases=4, progress="yes")
