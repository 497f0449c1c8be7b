"""Phase response curves of non-smooth oscillators.

    import nsprc
    m = nsprc.load("sns-hip", gfb=0.2)        # a built-in model's name, or a model file's path
    r = nsprc.iprc(m, phases=250)             # r.t, r.phase, r.z, r.cycle; r(t) interpolates
    print(r.report())                         # the text the command line prints

One function per analysis, as the command line's subcommands: simulate, cycle, iprc, bruteforce,
compare, sensitivity, sweep, coupling (of a network file's instances), bench. Their keyword options are the command line's flags (help()
on each lists them with defaults, bounds and units); out="DIR" writes the command line's files.
sweep_merge joins the folders of a sweep's shards (sweep(..., shard=(k, n), out=...)).

Every analysis returns a record with .ok, .status, .message, .report(), .to_dict() and, where a
table makes sense, .to_pandas(). A numerical failure is a record whose .ok is False (with what
was computed before it); bad input raises nsprc.InputError (a ValueError) before anything is
computed or written; a bug raises RuntimeError. Long calls release the interpreter lock and stop
cleanly on Ctrl-C: KeyboardInterrupt, whose .record holds what was done.
"""

import os as _os
import stat as _stat

from ._nsprc import (InputError, OutputError, Model, RunRecord, Cycle, Iprc, BruteForceIprc,
                     SimulateRun, CycleRun, IprcRun, BruteForceRun, CompareRun, SensitivityRun,
                     SweepRun, CouplingRun, BenchRun, models, __version__)
from . import _nsprc
from . import plot
from ._analysis import make_analysis as _make_analysis, path_text as _path_text, sweep_merge
from ._records import install as _install_records

__all__ = ["InputError", "OutputError", "Model", "RunRecord", "Cycle", "Iprc", "BruteForceIprc",
           "SimulateRun", "CycleRun", "IprcRun", "BruteForceRun", "CompareRun", "SensitivityRun",
           "SweepRun", "CouplingRun", "BenchRun", "models", "load", "simulate", "cycle", "iprc",
           "bruteforce", "compare", "sensitivity", "sweep", "sweep_merge", "coupling", "bench",
           "plot", "__version__"]


def _regular_file(what, path):
    """InputError for a pipe or a device: the library would read it without end (a FIFO
    without a writer blocks, beyond the reach of Ctrl-C; /dev/zero fills the memory)."""
    try:
        mode = _os.stat(path).st_mode
    except OSError:
        return  # missing or unreadable: the library says which
    if not (_stat.S_ISREG(mode) or _stat.S_ISDIR(mode)):
        shown = path if len(path) <= 60 else path[:60] + "..."
        raise InputError("%s '%s' is not a regular file" % (what, shown))


def load(model, params=None, **settings):
    """A model by built-in name (nsprc.models()) or model-file path (docs/model-files.md).

    model and params: str or os.PathLike. params: a JSON parameter file applied first;
    settings: parameter values (numbers, in the parameter's unit, Model.parameters) and choice
    values (strings) by name, e.g. load("sns-hip", gfb=0.2, friction="omega"). Raises
    InputError naming an unknown model, parameter or choice, or a bad value or file.
    """
    model = _path_text("model", model, "a model's name or a model file's path")
    if params is not None:
        params = _path_text("params", params)
        _regular_file("parameter file", params)
    return _nsprc.load(model, params, **settings)


_analyses = {spec["name"]: _make_analysis(spec, load) for spec in _nsprc.analyses}
simulate = _analyses["simulate"]
cycle = _analyses["cycle"]
iprc = _analyses["iprc"]
bruteforce = _analyses["bruteforce"]
compare = _analyses["compare"]
sensitivity = _analyses["sensitivity"]
sweep = _analyses["sweep"]
coupling = _analyses["coupling"]
bench = _analyses["bench"]

_install_records()
