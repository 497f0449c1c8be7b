"""The type stubs say what the module has: each analysis's keywords and defaults are its field
list's, each class's attributes are the runtime's."""

import ast
import inspect
import os

import nsprc

STUB = os.path.join(os.path.dirname(nsprc.__file__), "__init__.pyi")


def _stub():
    with open(STUB) as f:
        tree = ast.parse(f.read())
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    return functions, classes


def _members(node):
    names = set()
    for item in node.body:
        if isinstance(item, ast.AnnAssign):
            names.add(item.target.id)
        elif isinstance(item, ast.FunctionDef) and not item.name.startswith("__"):
            names.add(item.name)
    return names


def test_the_package_is_typed():
    assert os.path.exists(os.path.join(os.path.dirname(STUB), "py.typed"))


def test_each_analysis_has_its_field_lists_keywords():
    functions, _ = _stub()
    for spec in nsprc._nsprc.analyses:
        stub = functions[spec["name"]]
        keywords = [a.arg for a in stub.args.kwonlyargs]
        defaults = [ast.literal_eval(d) for d in stub.args.kw_defaults]
        positional = [a.arg for a in stub.args.args]
        fields = [f for f in spec["fields"] if f["name"] not in positional]
        assert keywords == ["progress", "out"] + [f["name"] for f in fields], spec["name"]
        assert defaults[2:] == [f["default"] for f in fields], spec["name"]
        assert positional == ["model"] + (["params"] if any(
            f["name"] == "params" for f in spec["fields"]) else []), spec["name"]
        # The runtime signature says the same.
        runtime = inspect.signature(getattr(nsprc, spec["name"])).parameters
        assert list(runtime) == positional + keywords


def test_each_class_has_the_runtimes_attributes():
    _, classes = _stub()
    inherited = _members(classes["RunRecord"])
    # Every record class has its options (of its own analysis): the stub says so once, on the
    # base class.
    runtime_base_only = {"options"}
    for name, node in classes.items():
        runtime = getattr(nsprc, name, None)
        if runtime is None or not isinstance(runtime, type) or issubclass(runtime, Exception):
            continue
        public = {k for k in dir(runtime) if not k.startswith("_")}
        declared = _members(node) | (inherited if name.endswith("Run") else set())
        if name == "RunRecord":
            declared -= runtime_base_only
        assert declared == public, (name, declared ^ public)
