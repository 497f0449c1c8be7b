"""Figures of the records with matplotlib (imported only when a figure is drawn):

    fig = nsprc.plot.trajectory(nsprc.simulate("sns-hip"))    # Fitzpatrick et al.'s Fig. 1
    fig = nsprc.plot.compare(nsprc.compare("sns-hip", phases=50, central=True, eps=1e-3))
    fig.savefig("fig2.png")                                    # Fig. 2

Panels follow the model's plot layout (Model.plot_panels) and its display units (theta in
degrees for sns-hip), as the command line's plots do. Each function returns a
matplotlib.figure.Figure, made without pyplot, so that it touches no global state: save it, or
let a notebook show it.
"""

from . import _nsprc


def _figure(panels, title, x_label, width=8.0, panel_height=1.6):
    from matplotlib.figure import Figure  # here: matplotlib is needed only to draw

    fig = Figure(figsize=(width, 0.8 + panel_height * len(panels)), layout="constrained")
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    fig.suptitle(title)
    axes[-1].set_xlabel(x_label)
    return fig, axes


def _panels(model):
    """Per panel of the model's plot layout, its states as (index, name, state info); a state's
    display_scale takes a value to its display_unit."""
    states = model.states
    index = {s["name"]: k for k, s in enumerate(states)}
    return [[(index[name], name, states[index[name]]) for name in panel]
            for panel in model.plot_panels]


def _label(names, unit):
    return ", ".join(names) + ("" if unit in ("", "1") else " [%s]" % unit)


def trajectory(result):
    """The states against time, one panel per group of the model's plot layout: Fitzpatrick et
    al.'s Fig. 1 for sns-hip. `result`: a record of nsprc.simulate or nsprc.cycle (anything
    with t, x and model)."""
    if not all(hasattr(result, name) for name in ("t", "x", "model")):
        raise TypeError("plot.trajectory needs the record of nsprc.simulate or nsprc.cycle, got %s"
                        % type(result).__name__)
    model = result.model
    t, x = result.t, result.x
    unit = model.time_unit
    panels = _panels(model)
    fig, axes = _figure(panels, model.title, "t" if unit == "1" else "t [%s]" % unit)
    for ax, panel in zip(axes, panels):
        for k, name, state in panel:
            ax.plot(t, x[:, k] * state["display_scale"], label=name, linewidth=1.2)
        ax.set_ylabel(_label([name for _, name, _ in panel], panel[-1][2]["display_unit"]))
        if len(panel) > 1:
            ax.legend(loc="upper right", fontsize="small")
        ax.grid(True, alpha=0.3)
    return fig


def compare(result, lines=None):
    """The adjoint iPRC (lines: both sides of each jump) and the brute force (black dots) per
    state, in the model's plot layout: Fitzpatrick et al.'s Fig. 2 for sns-hip. `result`: a
    record of nsprc.compare. `lines`: the record of nsprc.iprc of the same model at more
    phases, for smoother lines than the brute force's phases give (the compare's own adjoint
    if None)."""
    if not isinstance(result, _nsprc.CompareRun):
        raise TypeError("plot.compare needs the record of nsprc.compare, got %s"
                        % type(result).__name__)
    model = result.model
    unit = model.time_unit
    panels = _panels(model)
    fig, axes = _figure(panels, "%s\niPRC: adjoint (lines), brute force at %d phases (dots)"
                        % (model.title, len(result.bruteforce.t)),
                        "t since phase zero" + ("" if unit == "1" else " [%s]" % unit))
    adjoint = result.adjoint if lines is None else lines.iprc
    direct = result.bruteforce
    for ax, panel in zip(axes, panels):
        for k, name, state in panel:
            # z is time per unit of the state: per display unit, divide by the display scale.
            scale = 1.0 / state["display_scale"]
            ax.plot(adjoint.t, adjoint.z[:, k] * scale, label="z_" + name, linewidth=1.2)
        for i, (k, name, state) in enumerate(panel):
            ax.plot(direct.t, direct.z[:, k] / state["display_scale"], "k.", markersize=3,
                    label="brute force" if i == 0 else None)
        per = _nsprc.per_unit(unit, panel[-1][2]["display_unit"])
        ax.set_ylabel(_label(["z_" + name for _, name, _ in panel], per))
        ax.legend(loc="upper right", fontsize="small")
        ax.grid(True, alpha=0.3)
    return fig
