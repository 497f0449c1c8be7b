"""help() tells what each function takes and returns: options with their types, defaults,
bounds and units, from the field lists; every public function and class has a docstring."""

import inspect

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
