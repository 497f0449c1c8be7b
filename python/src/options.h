#pragma once

// Python keyword arguments <-> an options struct, through its field list: the names, defaults and
// docs of every keyword are the library's (src/nsprc/model/option_fields.h).

#include <pybind11/pybind11.h>

#include <string>

#include "nsprc/model/option_fields.h"

namespace nsprc::python {

namespace py = pybind11;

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

// "name: doc (default: value)" lines, for a docstring.
class DocWriter {
 public:
  template <class T>
  void operator()(const Field& field, const T& value) {
    Line(field, Default(value));
  }
  std::string text;

 private:
  void Line(const Field& field, const std::string& default_text);
  static std::string Default(int v) { return std::to_string(v); }
  static std::string Default(long v) { return std::to_string(v); }
  static std::string Default(double v);
  static std::string Default(bool v) { return v ? "True" : "False"; }
  static std::string Default(const std::string& v) { return v.empty() ? "''" : "'" + v + "'"; }
  static std::string Default(const std::vector<std::string>&) { return "[]"; }
  static std::string Default(const std::optional<double>& v);
  static std::string Default(const NumberByName& v);
};

template <class Options>
std::string OptionsDoc() {
  const Options options;
  DocWriter writer;
  Options::Fields(options, writer);
  return writer.text;
}

}  // namespace nsprc::python
