"""Phase response curves of non-smooth oscillators.

    import nsprc
    m = nsprc.load("sns-hip", gfb=0.2)        # a built-in model's name, or a model file's path
    r = nsprc.iprc(m, phases=250)             # r.t, r.phase, r.z, r.cycle; r(t) interpolates
    print(r.report())

Every analysis returns a record with .ok, .status, .message, .report() and .to_dict(): a
numerical failure is a record whose .ok is False (with what was computed), bad input raises
nsprc.InputError (a ValueError), a bug raises RuntimeError. Long calls release the interpreter
lock and stop cleanly on Ctrl-C (KeyboardInterrupt).
"""

from ._nsprc import InputError, OutputError, Model, RunRecord, Cycle, Iprc, models
from . import _nsprc
from ._records import install as _install_records
from ._progress import progress_callback as _progress_callback

__all__ = ["InputError", "OutputError", "Model", "models", "load", "simulate", "cycle", "iprc",
           "bruteforce", "compare", "sensitivity", "sweep", "bench"]


def load(model, params=None, **settings):
    """A model by built-in name (nsprc.models()) or model-file path (docs/model-files.md).

    params: a JSON parameter file applied first; settings: parameter values (numbers) and choice
    values (strings) by name, e.g. load("sns-hip", gfb=0.2, friction="omega").
    """
    return _nsprc.load(str(model), params, **settings)


def _model(model):
    return model if isinstance(model, Model) else load(model)


def _analysis(name):
    native = getattr(_nsprc, name)

    def run(model, *, progress=None, **options):
        return native(_model(model), _progress_callback(progress), **options)

    run.__name__ = name
    run.__qualname__ = name
    run.__doc__ = (native.__doc__.split("\n", 1)[1] if native.__doc__ else "") + (
        "\n    progress: True for a progress bar on stderr, or a callable receiving (done, total)\n"
        "\nmodel: an nsprc.Model or a model name or file path.")
    return run


simulate = _analysis("simulate")
cycle = _analysis("cycle")
iprc = _analysis("iprc")
bruteforce = _analysis("bruteforce")
compare = _analysis("compare")
sensitivity = _analysis("sensitivity")
sweep = _analysis("sweep")
bench = _analysis("bench")

_install_records()
