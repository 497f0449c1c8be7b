"""The Python function of each analysis, made from the library's description of it: its
options' names, types, defaults, bounds and docs come from the options' field lists, so the
signature, help() and the command line's --help say the same."""

import inspect
import os
import textwrap

import numpy as np

from . import _nsprc
from ._progress import progress_callback

_MODEL_DOC = "an nsprc.Model, or a built-in model's name (nsprc.models()) or a model file's path"
_PROGRESS_DOC = ("True for a progress bar on stderr, or a callable receiving (done, total) as "
                 "the {unit} complete")
_OUT_DOC = ("a folder (str or os.PathLike) to write the command line's files to, e.g. "
            "\"nsprc-out/sns-hip\". It holds one run, whole: this run's files replace whatever "
            "it held, so give a folder of its own, not \".\" (a run that fails or is "
            "interrupted writes its status and what it computed)")


def _field_line(field):
    """    phases (int, default 250; 1 <= phases <= 100000): Equally spaced ..."""
    kind = field["type"]
    if kind == "list[str]" and field["form"]:
        kind += " of " + field["form"]
    facts = [kind, "required" if field["required"] else "default %r" % (field["default"],)]
    extra = [text for text in (field["bounds"], field["unit"] and "in " + field["unit"]) if text]
    head = "%s (%s%s)" % (field["name"], ", ".join(facts), "; " + ", ".join(extra) if extra else "")
    return "    " + head + "\n" + textwrap.fill(field["doc"], 88, initial_indent=" " * 8,
                                             subsequent_indent=" " * 8, break_on_hyphens=False)


def _fill(text, hanging=""):
    # Not at hyphens: "nsprc-out/sns-hip" and "brute-force" stay whole.
    return textwrap.fill(text, 88, subsequent_indent=hanging, break_on_hyphens=False)


def _docstring(spec, record):
    unit = spec["progress_unit"] or "work items"
    model = "model: " + _MODEL_DOC
    if spec["default_model"]:
        model += " (default %r)" % spec["default_model"]
    lines = [_fill(spec["description"] + "."), "", _fill(model, "    "), "",
             "Keyword options (the command line's flags, from the library's field lists):"]
    lines += [_field_line(f) for f in spec["fields"]]
    if spec["name"] == "sweep":
        lines += ["", _fill("params may also be a dict {parameter: values}, e.g. "
                            "{\"gfb\": numpy.linspace(0.02, 0.4, 20)}: each parameter is swept "
                            "over exactly those values, in their order.")]
    progress = "progress: " + _PROGRESS_DOC.format(unit=unit)
    if not spec["progress_unit"]:
        progress += " (this analysis reports none)"
    if spec["name"] == "sweep":
        lines += ["", _fill("shard may also be a pair (k, n): shard=(2, 3) is shard='2/3'. "
                            "nsprc.sweep_merge joins the shards' folders.")]
    lines += ["", _fill(progress, "    "), _fill("out: " + _OUT_DOC, "    "), "",
              _fill("Returns an nsprc.%s (help(nsprc.%s) lists its results). Raises InputError "
                    "for bad options or models, before anything is computed or written; a "
                    "numerical failure is a record whose ok is False; OutputError if the system "
                    "refuses a write of out= (a full disk); Ctrl-C raises KeyboardInterrupt, "
                    "whose .record holds what was done (an exception the progress callable "
                    "raises stops the run the same way, and is raised with that .record)." % (record, record))]
    return "\n".join(lines)


def _signature(spec, positional):
    model_default = spec["default_model"] or inspect.Parameter.empty
    params = [inspect.Parameter("model", inspect.Parameter.POSITIONAL_OR_KEYWORD,
                                default=model_default)]
    fields = {f["name"]: f for f in spec["fields"]}
    for name in positional:
        params.append(inspect.Parameter(name, inspect.Parameter.POSITIONAL_OR_KEYWORD,
                                        default=None, annotation=fields[name]["type"]))
    params.append(inspect.Parameter("progress", inspect.Parameter.KEYWORD_ONLY, default=None))
    params.append(inspect.Parameter("out", inspect.Parameter.KEYWORD_ONLY, default=None))
    for f in spec["fields"]:
        if f["name"] in positional:
            continue
        params.append(inspect.Parameter(f["name"], inspect.Parameter.KEYWORD_ONLY,
                                        default=f["default"], annotation=f["type"]))
    return inspect.Signature(params)


def path_text(name, value, what="a path"):
    """A path argument (str, bytes or os.PathLike) as the library's text, or InputError naming
    the argument."""
    try:
        text = os.fsdecode(value)  # str(b"out") would be "b'out'", str(5) a folder named 5
    except TypeError:
        raise _nsprc.InputError("%s must be %s (str or os.PathLike), got '%s'"
                                % (name, what, type(value).__name__)) from None
    if not text:
        raise _nsprc.InputError("%s needs %s, got ''" % (name, what))
    if "\0" in text:  # the system would read the path only up to it
        raise _nsprc.InputError("%s must not contain a NUL character" % name)
    return text


def model_instance(model, load):
    """An nsprc.Model as it is; a name or a path loaded."""
    if isinstance(model, _nsprc.Model):
        return model
    return load(path_text("model", model, "an nsprc.Model, a model's name or a model file's path"))


def _axis_values(name, values):
    """A number or a 1-D sequence of numbers as a list of floats, or InputError."""
    try:
        array = np.asarray(values)
    except (TypeError, ValueError):  # ragged lists
        array = None
    # Integers and floats only: not True, None, strings or complex numbers.
    if array is None or array.ndim > 1 or array.dtype.kind not in "iuf":
        raise _nsprc.InputError("sweep of '%s': the values must be a number or a sequence of "
                                "numbers" % name)
    return np.atleast_1d(array).astype(float).tolist()


def _sweep_params(params):
    """A dict {name: values} as the library's explicit axes; text and lists pass as they are."""
    if isinstance(params, dict):
        axes = []
        for name, values in params.items():
            if not isinstance(name, str):
                raise _nsprc.InputError("sweep: the dict's keys must be parameter names, got '%s'"
                                        % type(name).__name__)
            axes.append(_nsprc.sweep_axis(name, _axis_values(name, values)))
        return axes
    return params


def _sweep_shard(shard):
    """A pair (k, n) as the library's text "k/n"; text passes as it is, None is the whole grid."""
    if shard is None:
        return ""
    if isinstance(shard, str):
        if not shard:
            raise _nsprc.InputError("shard '' is empty: give 'k/n' or (k, n), or None for the "
                                    "whole grid")
        return shard
    if (isinstance(shard, (tuple, list)) and len(shard) == 2
            and all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in shard)):
        return "%d/%d" % tuple(shard)
    raise _nsprc.InputError("shard must be a pair (k, n) of integers, shard k of n, or the text "
                            "'k/n', got %r" % (shard,))


def _command(name, model, options):
    """What summary.json records as the command: nsprc.iprc('sns-hip', phases=100)."""
    shown = (model.file or model.name) if isinstance(model, _nsprc.Model) else os.fsdecode(model)
    words = [repr(shown)] + ["%s=%r" % (k, v) for k, v in options.items()]
    return "python: nsprc.%s(%s)" % (name, ", ".join(words))


def make_analysis(spec, load):
    """The function nsprc.NAME for the analysis `spec` (an entry of _nsprc.analyses)."""
    name = spec["name"]
    native = getattr(_nsprc, name)
    record = spec["record"]
    fields = {f["name"] for f in spec["fields"]}
    # The list a command line repeats a flag for may come second, as in sweep(m, {"gfb": ...}).
    positional = ("params",) if "params" in fields else ()
    default_model = spec["default_model"]
    paths = [f["name"] for f in spec["fields"] if f["form"] == "FILE" and f["type"] == "str"]

    def run(model=default_model, *args, progress=None, out=None, **options):
        if model is None:
            raise TypeError("%s() missing the model" % name)
        if len(args) > len(positional):
            raise TypeError("%s() takes %d positional arguments" % (name, 1 + len(positional)))
        for key, value in zip(positional, args):
            if key in options:
                raise TypeError("%s() got multiple values for %r" % (name, key))
            options[key] = value
        if name == "sweep" and "params" in options:
            options["params"] = _sweep_params(options["params"])
        if name == "sweep" and "shard" in options:
            options["shard"] = _sweep_shard(options["shard"])
        if options.get("params", 0) is None:
            del options["params"]
        for key in paths:  # a file's path may be a pathlib.Path, as a model's may
            if key in options and not isinstance(options[key], str):
                options[key] = path_text(key, options[key])
        instance = model_instance(model, load)
        out = None if out is None else path_text("out", out, "a folder's path")
        callback = progress_callback(progress)
        command = _command(name, model, options) if out is not None else ""
        try:
            return native(instance, callback, out, command, **options)
        finally:
            if progress is True:  # our bar: end its line if the run stopped before the end
                callback.close()

    run.__name__ = run.__qualname__ = name
    run.__module__ = "nsprc"
    run.__doc__ = _docstring(spec, record)
    run.__signature__ = _signature(spec, positional)
    return run


def sweep_merge(shards, *, progress=None, out=None):
    """The folders of a sweep's shards (nsprc.sweep(..., shard=(k, n), out=FOLDER), one folder
    per shard, in any order) joined into the sweep as a single run gives it.

    shards: a list of folders (str or os.PathLike). out: a folder to write the single run's files
    to (sweep.csv, the iPRC files, summary.json, the plot), whose options are the whole sweep's
    (nsprc rerun repeats it whole). progress: as the analyses'.

    Returns an nsprc.SweepRun of every point; its iprc(point) is None (the iPRCs are the shards'
    files, and with out= the merged folder's). Raises InputError, before anything is written,
    naming the folder and what is wrong: a folder that is not a complete shard, shards of
    different sweeps (the field that differs), a shard given twice, shards missing (with their
    points).
    """
    if isinstance(shards, (str, bytes, os.PathLike)):
        raise _nsprc.InputError("shards must be a list of the shards' folders, got one path")
    try:
        folders = [path_text("shards", folder, "a shard's folder") for folder in shards]
    except TypeError:
        raise _nsprc.InputError("shards must be a list of the shards' folders, got '%s'"
                                % type(shards).__name__) from None
    out = None if out is None else path_text("out", out, "a folder's path")
    callback = progress_callback(progress)
    command = ("python: nsprc.sweep_merge(%r, out=%r)" % (folders, out)) if out is not None else ""
    try:
        return _nsprc.sweep_merge(folders, callback, out, command)
    finally:
        if progress is True:
            callback.close()
