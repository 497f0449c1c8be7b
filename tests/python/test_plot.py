"""nsprc.plot: Fitzpatrick et al.'s Fig. 1 and Fig. 2 as matplotlib figures, drawn off screen."""

import pytest

import nsprc

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")


def _panel_labels(fig):
    return [ax.get_ylabel() for ax in fig.axes]


def test_trajectory_has_the_models_panels(tmp_path):
    fig = nsprc.plot.trajectory(nsprc.simulate("sns-hip", t_end=1000))
    assert _panel_labels(fig) == ["U1, U2 [mV]", "h1, h2", "I [A]", "theta [deg]",
                                  "omega [rad/s]"]
    theta = fig.axes[3].lines[0].get_ydata()
    assert 30 < theta.max() < 40  # in degrees, as the command line's plot: up to 35.15
    fig.savefig(tmp_path / "fig1.png")
    assert (tmp_path / "fig1.png").stat().st_size > 10000


def test_trajectory_of_a_cycle():
    fig = nsprc.plot.trajectory(nsprc.cycle("square-walls"))
    assert _panel_labels(fig) == ["x", "y"]  # one panel per state without a layout


def test_compare_draws_lines_and_dots(tmp_path):
    r = nsprc.compare("square-walls", phases=10, central=True, eps=1e-5)
    fig = nsprc.plot.compare(r)
    assert _panel_labels(fig) == ["z_x", "z_y"]
    lines = fig.axes[0].lines
    assert len(lines) == 2  # the adjoint's line, the brute force's dots
    assert len(lines[0].get_xdata()) == len(r.adjoint.t)
    assert lines[1].get_linestyle() == "None" and len(lines[1].get_xdata()) == 10
    fig.savefig(tmp_path / "fig2.png")
    finer = nsprc.plot.compare(r, lines=nsprc.iprc("square-walls", phases=50))
    assert len(finer.axes[0].lines[0].get_xdata()) > len(r.adjoint.t)


def test_compare_needs_a_compare_record():
    with pytest.raises(TypeError, match="nsprc.compare"):
        nsprc.plot.compare(nsprc.iprc("stuart-landau", phases=5))


def test_trajectory_needs_a_trajectory():
    # Was AttributeError: 'int' object has no attribute 'model'.
    with pytest.raises(TypeError, match="nsprc.simulate or nsprc.cycle, got IprcRun"):
        nsprc.plot.trajectory(nsprc.iprc("stuart-landau", phases=5))
    with pytest.raises(TypeError, match="got int"):
        nsprc.plot.trajectory(5)


def test_a_failed_cycle_draws_empty_panels():
    r = nsprc.cycle(nsprc.load("stuart-landau", w=1))  # w = b: no oscillation
    assert not r.ok
    fig = nsprc.plot.trajectory(r)  # was an IndexError: the failed cycle's x had no columns
    assert _panel_labels(fig) == ["x", "y"] and len(fig.axes[0].lines[0].get_xdata()) == 0
