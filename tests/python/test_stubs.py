"""The type stubs say what the module has: the names it exports, each analysis's keywords,
types and defaults (its field list's), every function's and method's parameters, and each
class's attributes with the types the runtime's values have."""

import ast
import inspect
import os
import re

import numpy as np
import pytest

import nsprc

STUB = os.path.join(os.path.dirname(nsprc.__file__), "__init__.pyi")

# The Python type of each field type, as the stub writes it.
FIELD_TYPES = {"int": "int", "float": "float", "bool": "bool", "str": "str",
               "float | None": "float | None", "float | dict[str, float]": "Tolerance",
               "list[float]": "float | Sequence[float]"}  # one number, or a list of them


def _stub():
    with open(STUB) as f:
        tree = ast.parse(f.read())
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    return tree, functions, classes


def _members(node):
    names = set()
    for item in node.body:
        if isinstance(item, ast.AnnAssign):
            names.add(item.target.id)
        elif isinstance(item, ast.FunctionDef) and not item.name.startswith("__"):
            names.add(item.name)
    return names


def _stub_parameters(function):
    """[(name, kind, default)] of a stub's def, self left out; default is its source text."""
    args = function.args
    out = []
    positional_defaults = [None] * (len(args.args) - len(args.defaults)) + args.defaults
    for arg, default in zip(args.args, positional_defaults):
        out.append((arg.arg, "positional", default and ast.unparse(default)))
    if args.vararg:
        out.append((args.vararg.arg, "*", None))
    for arg, default in zip(args.kwonlyargs, args.kw_defaults):
        out.append((arg.arg, "keyword", default and ast.unparse(default)))
    if args.kwarg:
        out.append((args.kwarg.arg, "**", None))
    return [p for p in out if p[0] != "self"]


def _split_top_level(text):
    """Splits "a: int, b: numpy.ndarray[numpy.float64[m, 1]]" at the commas outside brackets."""
    parts, depth, current = [], 0, ""
    for c in text:
        depth += c in "[(" and 1 or (c in "])" and -1 or 0)
        if c == "," and depth == 0:
            parts.append(current.strip())
            current = ""
        else:
            current += c
    return parts + ([current.strip()] if current.strip() else [])


def _runtime_parameters(function):
    """[(name, kind, default)] as the runtime has them: from the signature of a Python function,
    from the first line of a pybind11 function's docstring ("f(self: T, name: str) -> ...")."""
    try:
        signature = inspect.signature(function)
    except (TypeError, ValueError):
        signature = None
    kinds = {inspect.Parameter.POSITIONAL_OR_KEYWORD: "positional",
             inspect.Parameter.POSITIONAL_ONLY: "positional",
             inspect.Parameter.VAR_POSITIONAL: "*", inspect.Parameter.KEYWORD_ONLY: "keyword",
             inspect.Parameter.VAR_KEYWORD: "**"}
    if signature is not None:
        return [(p.name, kinds[p.kind],
                 None if p.default is inspect.Parameter.empty else repr(p.default))
                for p in signature.parameters.values() if p.name != "self"]
    head = function.__doc__.splitlines()[0]
    inside = re.match(r"\w+\((.*)\) ->", head)
    assert inside, head
    out = []
    for part in _split_top_level(inside.group(1)):
        name, _, rest = part.partition(":")
        default = rest.partition(" = ")[2] or None
        out.append((name.strip(), "positional", default))
    return [p for p in out if p[0] != "self"]


def test_the_package_is_typed():
    assert os.path.exists(os.path.join(os.path.dirname(STUB), "py.typed"))


def test_the_stub_declares_what_the_package_exports():
    tree, functions, classes = _stub()
    declared = set(functions) | set(classes)
    for node in tree.body:
        if isinstance(node, ast.AnnAssign):
            declared.add(node.target.id)
        elif isinstance(node, ast.ImportFrom) and node.module is None:  # from . import plot
            declared.update(alias.asname or alias.name for alias in node.names)
    aliases = {n.targets[0].id for n in tree.body if isinstance(n, ast.Assign)}  # Array, ...
    assert declared == set(nsprc.__all__), declared ^ set(nsprc.__all__)
    assert not aliases & set(dir(nsprc)), "a type alias shadows a runtime name"


def test_each_analysis_has_its_field_lists_keywords():
    _, functions, _ = _stub()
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


def test_each_analysis_has_its_field_lists_types_and_its_model_default():
    _, functions, _ = _stub()
    for spec in nsprc._nsprc.analyses:
        stub = functions[spec["name"]]
        types = {a.arg: ast.unparse(a.annotation) for a in stub.args.args + stub.args.kwonlyargs}
        for field in spec["fields"]:
            if field["type"] == "list[str]":  # one name, a list of them (and a sweep's dict)
                assert types[field["name"]].startswith("str | Sequence[str]"), spec["name"]
            elif field["form"] == "K/N":  # a sweep's shard: its text, or the pair (k, n)
                assert types[field["name"]] == "str | tuple[int, int]", spec["name"]
            else:
                assert types[field["name"]] == FIELD_TYPES[field["type"]], (spec["name"], field)
        assert types["model"] == "Model | Path" and ast.unparse(stub.returns) == spec["record"]
        # The model's default: the analysis's default model, or none (the model is required).
        model_defaults = stub.args.defaults[:1] if len(stub.args.defaults) == len(
            stub.args.args) else []
        expected = [spec["default_model"]] if spec["default_model"] else []
        assert [ast.literal_eval(d) for d in model_defaults] == expected, spec["name"]
        runtime = inspect.signature(getattr(nsprc, spec["name"])).parameters["model"].default
        assert runtime == (spec["default_model"] or inspect.Parameter.empty)


def test_the_other_functions_and_the_methods_take_what_the_runtime_takes():
    _, functions, classes = _stub()
    analyses = {spec["name"] for spec in nsprc._nsprc.analyses}
    compared = 0
    for name, stub in functions.items():
        if name in analyses:
            continue
        assert _stub_parameters(stub) == _runtime_parameters(getattr(nsprc, name)), name
        compared += 1
    for class_name, node in classes.items():
        runtime = getattr(nsprc, class_name)
        for item in node.body:
            if isinstance(item, ast.FunctionDef):
                names = [p[0] for p in _stub_parameters(item)]
                runtime_names = [p[0] for p in _runtime_parameters(getattr(runtime, item.name))]
                assert names == runtime_names, (class_name, item.name)
                compared += 1
    assert compared >= 20


def test_each_class_has_the_runtimes_attributes():
    _, _, classes = _stub()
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


ARRAYS = {"Array": np.float64, "npt.NDArray[np.float64]": np.float64,
          "npt.NDArray[np.complex128]": np.complex128, "npt.NDArray[np.int32]": np.int32,
          "npt.NDArray[np.bool_]": np.bool_}


def _has_type(value, annotation):
    """Whether a runtime value is of the stub's annotation (its outer type, for containers)."""
    if " | " in annotation:
        return any(_has_type(value, part) for part in annotation.split(" | "))
    if annotation in ARRAYS:
        return isinstance(value, np.ndarray) and value.dtype == ARRAYS[annotation]
    if annotation == "None":
        return value is None
    if annotation == "bool":
        return isinstance(value, bool)
    if annotation == "int":
        return isinstance(value, int) and not isinstance(value, bool)
    if annotation in ("float", "str"):
        return type(value).__name__ == annotation
    outer = annotation.split("[")[0]
    if outer in ("list", "dict"):
        return isinstance(value, {"list": list, "dict": dict}[outer])
    return isinstance(value, getattr(nsprc, annotation))


@pytest.fixture(scope="module")
def instances():
    """One value of each class of the stub, from small runs."""
    compare = nsprc.compare("square-walls", phases=4)
    iprc = nsprc.iprc("square-walls", phases=4)
    return {"Model": nsprc.load("stuart-landau"), "Cycle": iprc.cycle, "Iprc": iprc.iprc,
            "BruteForceIprc": compare.bruteforce, "SimulateRun": nsprc.simulate("stuart-landau"),
            "CycleRun": nsprc.cycle("square-walls"), "IprcRun": iprc,
            "BruteForceRun": nsprc.bruteforce("stuart-landau", phases=2), "CompareRun": compare,
            "SensitivityRun": nsprc.sensitivity("stuart-landau", ["w"], phases=4),
            "SweepRun": nsprc.sweep("stuart-landau", {"w": [2, 3]}, phases=4),
            "BenchRun": nsprc.bench("stuart-landau", phases=2)}


def test_each_attributes_type_is_the_runtimes(instances):
    _, _, classes = _stub()
    checked = 0
    for name, node in classes.items():
        if name not in instances and name != "RunRecord":
            continue
        targets = [instances[name]] if name in instances else [
            v for v in instances.values() if isinstance(v, nsprc.RunRecord)]
        for item in node.body:
            if not isinstance(item, ast.AnnAssign):
                continue
            annotation = ast.unparse(item.annotation)
            for value in targets:
                attribute = getattr(value, item.target.id)
                assert _has_type(attribute, annotation), (name, item.target.id, annotation,
                                                          type(attribute))
                checked += 1
    assert checked > 100
