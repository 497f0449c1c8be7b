"""Wrong input of every kind raises InputError naming what is wrong, in a short message without
the C++ or pybind11 types underneath; each case here was once a RuntimeError, a message cut
short, a misleading message or a file written where none was meant."""

import numbers
import os
import pathlib

import numpy as np
import pytest

import nsprc

# What a message must never show: the binding's or the standard library's own words.
LEAKS = ("Unable to cast", "pybind11", "std::", "filesystem error", "PYBIND11")


def _input_error(call, problem):
    with pytest.raises(nsprc.InputError) as raised:
        call()
    message = str(raised.value)
    assert problem in message, message
    assert not any(leak in message for leak in LEAKS), message
    assert len(message) < 300, message
    return message


@pytest.mark.parametrize("call, problem", [
    # Integers beyond a C long, and beyond any double: were pybind11's "Unable to cast".
    (lambda: nsprc.iprc("stuart-landau", phases=10**30), "phases is out of range, got '1000"),
    (lambda: nsprc.iprc("stuart-landau", phases=-10**30), "phases is out of range"),
    (lambda: nsprc.bruteforce("stuart-landau", threads=2**31), "threads is out of range"),
    (lambda: nsprc.iprc("stuart-landau", phases=10**5000), "phases is out of range"),
    (lambda: nsprc.iprc("stuart-landau", rtol=10**400), "rtol is out of range"),
    (lambda: nsprc.compare("stuart-landau", event_window=10**400), "event_window is out of range"),
    (lambda: nsprc.iprc("stuart-landau", atol=10**400), "atol is out of range"),
    (lambda: nsprc.iprc("stuart-landau", atol={"x": 10**400}), "atol 'x' is out of range"),
    (lambda: nsprc.load("stuart-landau", w=10**400), "parameter 'w' is out of range"),
])
def test_numbers_beyond_range_name_the_option(call, problem):
    _input_error(call, problem)


def test_setting_a_parameter_beyond_range_names_it():
    m = nsprc.load("stuart-landau")
    _input_error(lambda: m.__setitem__("w", 10**400), "parameter 'w' is out of range")
    assert m["w"] == 2


class _Unconvertible(numbers.Real):
    """A number by its class whose conversion fails: the caller's own error, raised as is."""

    def __float__(self):
        raise ArithmeticError("no float for you")

    # The abstract methods, none of which the module calls.
    __abs__ = __add__ = __ceil__ = __eq__ = __floor__ = __floordiv__ = __le__ = __lt__ = \
        __mod__ = __mul__ = __neg__ = __pos__ = __pow__ = __radd__ = __rfloordiv__ = \
        __rmod__ = __rmul__ = __round__ = __rpow__ = __rtruediv__ = __truediv__ = \
        __trunc__ = lambda *args: 0


@pytest.mark.parametrize("call", [
    lambda: nsprc.iprc("stuart-landau", rtol=_Unconvertible()),
    lambda: nsprc.iprc("stuart-landau", atol={"x": _Unconvertible()}),
    lambda: nsprc.load("stuart-landau", w=_Unconvertible()),
])
def test_a_numbers_own_failing_conversion_comes_through(call):
    with pytest.raises(ArithmeticError, match="no float for you"):  # was RuntimeError
        call()


def test_tolerance_dicts_name_the_key_or_the_value():
    # A key that is no name was reported as a value of the wrong type.
    _input_error(lambda: nsprc.iprc("stuart-landau", atol={1: 1e-3}),
                 "atol: the dict's keys must be names (strings), got 'int'")
    _input_error(lambda: nsprc.iprc("stuart-landau", atol={"x": "1e-3"}),
                 "atol 'x' must be a number, got 'str'")


# A NUL ended every message (and path) there: "model file 'relay" for "relay\0.toml", and an
# output folder named "a" for "a\0b".
@pytest.mark.parametrize("call, problem", [
    (lambda: nsprc.load("stuart-landau\0x"), "model must not contain a NUL character"),
    (lambda: nsprc.iprc("stuart-landau\0x"), "model must not contain a NUL character"),
    (lambda: nsprc.load("stuart-landau", params="p\0.json"), "params must not contain a NUL"),
    (lambda: nsprc.load("stuart-landau", **{"w\0": 1}), "a parameter's name must not contain"),
    (lambda: nsprc.load("sns-hip", friction="omega\0"), "parameter 'friction' must not contain"),
    (lambda: nsprc.load("stuart-landau")["w\0"], "a parameter's name must not contain"),
    (lambda: nsprc.sensitivity("stuart-landau", ["w\0"]), "params must not contain a NUL"),
    (lambda: nsprc.sweep("stuart-landau", ["w=1:2:2\0"]), "params must not contain a NUL"),
    (lambda: nsprc.iprc("stuart-landau", atol={"x\0": 1e-3}), "atol must not contain a NUL"),
    (lambda: nsprc.bench("stuart-landau", file="m\0.toml"), "file must not contain a NUL"),
    (lambda: nsprc.iprc("stuart-landau", **{"pha\0ses": 3}), "unknown option 'pha?ses'"),
])
def test_nul_characters_are_refused(call, problem):
    _input_error(call, problem)


def test_an_output_path_with_a_nul_writes_nothing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    _input_error(lambda: nsprc.iprc("stuart-landau", phases=3, out="a\0b"),
                 "out must not contain a NUL character")
    assert os.listdir(tmp_path) == []


def test_out_must_be_a_folders_path(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    # '' was a std::filesystem error (RuntimeError); 5 and b"x" wrote folders named "5" and
    # "b'x'".
    _input_error(lambda: nsprc.iprc("stuart-landau", phases=3, out=""),
                 "out needs a folder's path, got ''")
    _input_error(lambda: nsprc.iprc("stuart-landau", phases=3, out=5),
                 "out must be a folder's path (str or os.PathLike), got 'int'")
    assert os.listdir(tmp_path) == []
    r = nsprc.iprc("stuart-landau", phases=3, out=b"bytes")
    assert r.out == "bytes" and os.path.isfile(tmp_path / "bytes" / "iprc.csv")


@pytest.mark.parametrize("call, problem", [
    # Were "unknown model '5'", "unknown model \"b'stuart-landau'\"" and "parameter file '5'
    # cannot be read".
    (lambda: nsprc.iprc(5), "model must be an nsprc.Model, a model's name or a model file's "
                            "path (str or os.PathLike), got 'int'"),
    (lambda: nsprc.iprc(["stuart-landau"]), "got 'list'"),
    (lambda: nsprc.load(None), "model must be a model's name or a model file's path"),
    (lambda: nsprc.load(""), "model needs a model's name or a model file's path, got ''"),
    (lambda: nsprc.load(nsprc.load("stuart-landau")), "got 'Model'"),
    (lambda: nsprc.load("stuart-landau", params=5), "params must be a path"),
    (lambda: nsprc.bench("stuart-landau", phases=2, file=5), "file must be a path"),
])
def test_paths_of_the_wrong_type(call, problem):
    _input_error(call, problem)


def test_paths_may_be_bytes_or_path_like(tmp_path, monkeypatch):
    assert nsprc.load(b"stuart-landau").name == "stuart-landau"
    params = tmp_path / "params.json"
    params.write_text('{"w": 3}')
    assert nsprc.load("stuart-landau", params=params)["w"] == 3
    # bench's file= too, as a model's path: a pathlib.Path reaches the library as its text.
    monkeypatch.chdir(tmp_path)
    _input_error(lambda: nsprc.bench("stuart-landau", phases=2, file=pathlib.Path("none.toml")),
                 "model file 'none.toml' does not exist")


def test_a_folder_or_a_missing_file_as_a_model(tmp_path):
    _input_error(lambda: nsprc.load(tmp_path), "is a folder, not a file")
    _input_error(lambda: nsprc.iprc(tmp_path / "none.toml"), "does not exist")
    _input_error(lambda: nsprc.load("stuart-landau", params=tmp_path), "is a folder, not a file")


@pytest.mark.parametrize("values", [None, [True, False], ["1"], [1j], [[1, 2]], object()])
def test_sweep_values_are_numbers(values):
    # None was swept as 'w=nan' (a message about a value never given) and True as 1.
    _input_error(lambda: nsprc.sweep("stuart-landau", {"w": values}),
                 "sweep of 'w': the values must be a number or a sequence of numbers")


def test_sweep_keys_are_names():
    _input_error(lambda: nsprc.sweep("stuart-landau", {1: [1, 2]}),
                 "sweep: the dict's keys must be parameter names, got 'int'")
    r = nsprc.sweep("stuart-landau", {"w": np.array([2, 3])}, phases=3)  # integers are numbers
    assert r.values.tolist() == [[2.0], [3.0]]


@pytest.mark.parametrize("call, problem", [
    (lambda: nsprc.iprc("stuart-landau", phases="10"), "phases must be an integer, got 'str'"),
    (lambda: nsprc.iprc("stuart-landau", phases=float("nan")), "phases must be an integer"),
    (lambda: nsprc.iprc("stuart-landau", phases=-5), "phases must be at least 1"),
    (lambda: nsprc.iprc("stuart-landau", rtol=float("nan")), "rtol must be a finite number"),
    (lambda: nsprc.iprc("stuart-landau", rtol=None), "rtol must be a number, got 'NoneType'"),
    (lambda: nsprc.iprc("stuart-landau", rtol=np.array([1e-8])), "rtol must be a number"),
    (lambda: nsprc.simulate("stuart-landau", t_end=float("inf")), "t_end must be a positive"),
    (lambda: nsprc.simulate("stuart-landau", t_end=1e300), "t_end = 1e+300 is beyond"),
    (lambda: nsprc.bruteforce("stuart-landau", central="yes"), "central must be True or False"),
    (lambda: nsprc.bruteforce("stuart-landau", threads=-1), "threads must be at least 0"),
    (lambda: nsprc.compare("stuart-landau", event_window=-1), "event_window must be a finite"),
    (lambda: nsprc.sensitivity("stuart-landau", 5), "params must be a list of strings"),
    (lambda: nsprc.sensitivity("stuart-landau", ["zz"]), "has no parameter 'zz'"),
    (lambda: nsprc.sweep("stuart-landau", ["w=1:2:1000000000000"]), "COUNT must be from 1"),
    (lambda: nsprc.sweep("stuart-landau", {"w": np.linspace(1.5, 3, 2000),
                                           "b": np.linspace(0, 1, 2000)}), "more than 1000000"),
    (lambda: nsprc.load("stuart-landau", zz=1), "unknown parameter 'zz'"),
    (lambda: nsprc.load("stuart-landau", w=float("nan")), "parameter 'w' must be finite"),
    (lambda: nsprc.load("stuart-landau", w="abc"), "parameter 'w': 'abc' is not a number"),
    (lambda: nsprc.load("sns-hip", friction="zzz"), "choice 'friction' cannot be 'zzz'"),
    (lambda: nsprc.load("stuart-landau", w=None), "parameter 'w' must be a number"),
])
def test_wrong_values_of_every_kind(call, problem):
    _input_error(call, problem)


MODEL = """format = "nsprc-model 1"
name = "bad"
state = [{ name = "x", init = 1 }, { name = "y", init = 0 }]
[dynamics]
equations = \"""
x' = y
y' = -(x
\"""
[phase]
surface = "x"
direction = "rising"
"""


def test_a_model_file_with_a_syntax_error_names_the_place(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with open("bad.toml", "w") as f:
        f.write(MODEL)
    assert _input_error(lambda: nsprc.iprc("bad.toml"), "bad.toml:").count("expected ')'") == 1
    with open("good.toml", "w") as f:
        f.write(MODEL.replace("-(x", "-x"))
    assert nsprc.load("good.toml").name == "bad"  # the same file less the error loads
    binary = tmp_path / "binary.toml"  # not even text
    binary.write_bytes(b"\x00\xff\xfe" * 10)
    _input_error(lambda: nsprc.load(binary), "binary.toml")


@pytest.mark.parametrize("x", [[1, 2, 3], "ab", None, [[1, 0]], [1j, 0], ["1", "0"], [[1], [2, 3]]])
def test_a_state_is_one_number_per_state(x):
    # Strings, None and nested lists were pybind11's TypeError listing C++ types; complex numbers
    # lost their imaginary part.
    m = nsprc.load("stuart-landau")
    _input_error(lambda: m.field(x), "x must be 2 numbers, one per state")
    _input_error(lambda: m.jacobian(x), "x must be 2 numbers, one per state")


def test_a_one_state_model_asks_for_1_number(tmp_path):
    # It asked for "1 numbers".
    path = tmp_path / "one.toml"
    path.write_text('format = "nsprc-model 1"\nname = "one"\nstate = [{ name = "x" }]\n'
                    '[dynamics]\nequations = "x\' = -x"\n[phase]\nsurface = "x"\n')
    m = nsprc.load(path)
    _input_error(lambda: m.field([1, 2]), "x must be 1 number, one per state")


def test_a_state_may_be_any_real_sequence():
    m = nsprc.load("stuart-landau")
    assert m.field((1, 0)).tolist() == m.field(np.array([1.0, 0.0])).tolist() == \
        m.field(np.array([1, 0], dtype=np.int32)).tolist()
    assert m.jacobian([1, 0]).shape == (2, 2)


@pytest.mark.parametrize("special", ["fifo", "/dev/zero"])
def test_a_parameter_file_that_never_ends_is_refused(tmp_path, special):
    # A FIFO without a writer blocked load() beyond Ctrl-C; /dev/zero was read until the memory
    # ran out.
    if special == "fifo":
        special = str(tmp_path / "fifo")
        os.mkfifo(special)
    elif not os.path.exists(special):
        pytest.skip("no " + special)
    _input_error(lambda: nsprc.load("stuart-landau", params=special), "is not a regular file")
    _input_error(lambda: nsprc.iprc(nsprc.load("stuart-landau", params=special)), "parameter file")
