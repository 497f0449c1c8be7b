"""help() tells what each function takes and returns: options with their types, defaults,
bounds and units, from the field lists; every public function and class has a docstring."""

import inspect
import pydoc
import re

import nsprc


def test_the_analyses_docs_list_every_option():
    for spec in nsprc._nsprc.analyses:
        doc = getattr(nsprc, spec["name"]).__doc__
        for field in spec["fields"]:
            assert "    %s (%s" % (field["name"], field["type"]) in doc, (spec["name"], field)
        assert "progress:" in doc and "out:" in doc


def test_iprc_tells_defaults_bounds_and_units():
    doc = nsprc.iprc.__doc__
    assert "phases (int, default 250; 1 <= phases <= 100000)" in doc
    assert "rtol (float, default 1e-10; 1e-14 <= rtol < 1)" in doc
    assert "IprcRun" in doc
    assert "in the model's time unit" in nsprc.compare.__doc__  # event_window
    assert "5000 ms for sns-hip" in nsprc.simulate.__doc__     # t_end
    assert "--" not in nsprc.sensitivity.__doc__  # options named as keywords, not flags


def test_every_public_name_has_a_docstring():
    for name in nsprc.__all__:
        value = getattr(nsprc, name)
        if inspect.isclass(value) or inspect.isroutine(value) or inspect.ismodule(value):
            assert value.__doc__ and value.__doc__.strip(), name
    for name in nsprc.__all__:
        cls = getattr(nsprc, name)
        if not inspect.isclass(cls):
            continue
        for attr, member in vars(cls).items():
            if not attr.startswith("_") and isinstance(member, property):
                assert member.__doc__ and member.__doc__.strip(), (name, attr)


def test_the_docs_speak_python_not_the_command_line():
    # The field lists are written for --help: flags, "(repeatable)", NAME=VALUE overrides and
    # files written by every run. Python has keywords, lists, dicts and out=.
    for spec in nsprc._nsprc.analyses:
        doc = getattr(nsprc, spec["name"]).__doc__
        for field in spec["fields"]:
            assert not re.search(r"(?<![\w-])%s(?![\w-])" % re.escape(field["flag"]), doc), \
                (spec["name"], field["flag"])
        assert "--" not in doc and "repeatable" not in doc, spec["name"]
        assert "=VALUE" not in doc, spec["name"]
        for line in doc.splitlines():
            assert not re.search(r"; writes? ", line) or "with out=" in line, (spec["name"], line)
    sensitivity = " ".join(nsprc.sensitivity.__doc__.split())
    assert "iSRC) of each of params; all=True tabulates dT/dp" in sensitivity
    assert "of the shape for each of params" in sensitivity  # check's doc
    assert "a number for every state, a dict {STATE: VALUE} for one" in " ".join(
        nsprc.iprc.__doc__.split())
    assert "with out=, writes iprc.csv and a plot" in " ".join(nsprc.iprc.__doc__.split())


def test_help_shows_the_signature_and_the_units():
    text = pydoc.render_doc(nsprc.compare, renderer=pydoc.plaintext)
    assert "compare(model, *, progress=None, out=None, rtol: 'float' = 1e-10" in text
    assert "event_window (float | None, default None; 0 <= event_window, in the model's time " \
           "unit)" in " ".join(text.split())
    assert "nsprc-out/sns-hip" in text  # not broken at its hyphen
    for name in ("IprcRun", "CycleRun", "BruteForceRun"):
        cls = getattr(nsprc, name)
        assert "in the model's time unit" in cls.period.__doc__, name
        assert "in the model's time unit" in cls.t.__doc__, name
    assert "per unit of the state" in nsprc.IprcRun.z.__doc__
    assert "name" in pydoc.render_doc(nsprc.Model.__getitem__)  # not arg0
