#pragma once

// Python keyword arguments <-> an options struct, through its field list: the names, defaults and
// docs of every keyword are the library's (src/nsprc/model/option_fields.h).

#include <pybind11/pybind11.h>

#include <optional>
#include <string>
#include <vector>

#include "nsprc/model/option_fields.h"

namespace nsprc::python {

namespace py = pybind11;

// A real number or an integer, numpy's scalars included, and not a bool (True is no number of
// phases).
bool IsReal(py::handle value);
bool IsInteger(py::handle value);

// A real number's value (IsReal). An integer too large for a double is InputError naming `name`;
// an exception of the value's own conversion (a user class's __float__) comes through.
double RealValue(const std::string& name, py::handle value);

// Text for the library: InputError naming `name` if it holds a NUL character, which would cut
// it short in every path and message below.
std::string TextValue(const std::string& name, py::handle value);
std::string TextValue(const std::string& name, std::string text);

// Sets the fields named in `kwargs` (the others keep their defaults). Throws InputError for an
// unknown keyword (listing the known ones) or a value of the wrong type.
class KwargsApplier {
 public:
  explicit KwargsApplier(const py::dict& kwargs);
  void operator()(const Field& field, int& value);
  void operator()(const Field& field, long& value);
  void operator()(const Field& field, double& value);
  void operator()(const Field& field, bool& value);
  void operator()(const Field& field, std::string& value);
  void operator()(const Field& field, std::vector<std::string>& value);
  void operator()(const Field& field, std::vector<double>& value);  // numbers, or one
  void operator()(const Field& field, std::optional<double>& value);
  void operator()(const Field& field, NumberByName& value);  // a number, or {state: number}
  void CheckAllUsed() const;

 private:
  py::handle Take(const Field& field);
  const py::dict& kwargs_;
  std::vector<std::string> used_, known_;
};

template <class Options>
Options OptionsFromKwargs(const py::dict& kwargs) {
  Options options;
  KwargsApplier applier(kwargs);
  Options::Fields(options, applier);
  applier.CheckAllUsed();
  return options;
}

// What Python shows of each field: one dict per field, in list order, with its name, its Python
// type ("int", "float", "bool", "str", "list[str]", "float | None", "float | dict[str, float]"),
// its default as a Python value, its bounds as text ("1 <= phases <= 100000", or ""), the unit
// when the field is a time, whether a list is required, the form of its text ("NAME" or ""), its
// command-line flag, and its doc in Python's words (PythonWords). Signatures, docstrings and the
// type stubs are made from these, so that they say what the field lists say.
class FieldLister {
 public:
  void operator()(const Field& field, int value) {
    Add(field, Kind::kPlain, "int", py::int_(value));
  }
  void operator()(const Field& field, long value) {
    Add(field, Kind::kPlain, "int", py::int_(value));
  }
  void operator()(const Field& field, double value) {
    Add(field, Kind::kPlain, "float", py::float_(value));
  }
  void operator()(const Field& field, bool value) {
    Add(field, Kind::kBool, "bool", py::bool_(value));
  }
  void operator()(const Field& field, const std::string& value) {
    Add(field, Kind::kPlain, "str", py::str(value));
  }
  void operator()(const Field& field, const std::vector<std::string>& value);
  void operator()(const Field& field, const std::vector<double>& value);
  void operator()(const Field& field, const std::optional<double>& value);
  void operator()(const Field& field, const NumberByName& value);

  // The fields listed, their docs in Python's words.
  py::list Fields() const;
  // Text written for the command line's --help in the words of a Python call, for docstrings:
  // a flag is its keyword ("--param" -> "params", a bool's "--all" -> "all=True"), a repeated
  // flag is a list ("(repeatable)" goes), an override NAME=VALUE is a dict entry {NAME: VALUE},
  // and files are written with out= only.
  std::string PythonWords(std::string text) const;

 private:
  enum class Kind { kPlain, kBool, kList, kByName };
  struct Keyword {
    std::string name, flag, form, doc;
    Kind kind;
  };
  void Add(const Field& field, Kind kind, const char* type, py::object default_value);
  std::vector<Keyword> keywords_;
  std::vector<py::dict> fields_;
};

// The field list of Options (Fields() for the dicts, PythonWords for text that names them).
template <class Options>
FieldLister ListFields() {
  const Options options;
  FieldLister lister;
  Options::Fields(options, lister);
  return lister;
}

}  // namespace nsprc::python
