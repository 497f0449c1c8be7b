#include "options.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc::python {
namespace {

std::string TypeName(py::handle value) {
  return py::str(py::type::of(value).attr("__name__")).cast<std::string>();
}

[[noreturn]] void WrongType(const Field& field, const char* expected, py::handle value) {
  throw InputError(std::string(field.name) + " must be " + expected + ", got " +
                   QuoteInput(TypeName(value)));
}

// ", got 1000...": the value as Python writes it, if it can (an int of more than 4300 digits
// cannot be written by default).
std::string GotText(py::handle value) {
  PyObject* text = PyObject_Str(value.ptr());
  if (text == nullptr) {
    PyErr_Clear();
    return "";
  }
  const std::string got = py::reinterpret_steal<py::str>(text).cast<std::string>();
  return ", got " + QuoteInput(got);
}

[[noreturn]] void OutOfRange(const std::string& name, py::handle value) {
  throw InputError(name + " is out of range" + GotText(value));
}

bool IsBool(py::handle v) {
  return py::isinstance<py::bool_>(v) || TypeName(v) == "bool_";  // numpy's
}

// The numbers module's abstract classes, which numpy registers its scalar types with.
py::object NumbersClass(const char* name) { return py::module_::import("numbers").attr(name); }

// An integer's value (IsInteger), by its own __index__; InputError beyond a long.
long IntegerValue(const std::string& name, py::handle v) {
  int overflow = 0;
  const long value = PyLong_AsLongAndOverflow(v.ptr(), &overflow);
  if (overflow != 0) OutOfRange(name, v);
  if (value == -1 && PyErr_Occurred()) throw py::error_already_set();
  return value;
}

}  // namespace

bool IsReal(py::handle v) {
  return !IsBool(v) && (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v) ||
                        py::isinstance(v, NumbersClass("Real")));
}

bool IsInteger(py::handle v) {
  return !IsBool(v) && (py::isinstance<py::int_>(v) || py::isinstance(v, NumbersClass("Integral")));
}

double RealValue(const std::string& name, py::handle v) {
  const double value = PyFloat_AsDouble(v.ptr());
  if (value == -1.0 && PyErr_Occurred()) {
    if (PyErr_ExceptionMatches(PyExc_OverflowError)) {  // an int beyond 1.8e308
      PyErr_Clear();
      OutOfRange(name, v);
    }
    throw py::error_already_set();
  }
  return value;
}

std::string TextValue(const std::string& name, py::handle v) {
  return TextValue(name, v.cast<std::string>());
}

std::string TextValue(const std::string& name, std::string text) {
  if (text.find('\0') != std::string::npos) {
    throw InputError(name + " must not contain a NUL character");
  }
  return text;
}

KwargsApplier::KwargsApplier(const py::dict& kwargs) : kwargs_(kwargs) {}

py::handle KwargsApplier::Take(const Field& field) {
  const std::string name(field.name);
  known_.push_back(name);
  if (!kwargs_.contains(name)) return py::handle();
  used_.push_back(name);
  return kwargs_[py::str(name)];
}

void KwargsApplier::operator()(const Field& field, long& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (!IsInteger(v)) WrongType(field, "an integer", v);
  value = IntegerValue(std::string(field.name), v);
}

void KwargsApplier::operator()(const Field& field, int& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (!IsInteger(v)) WrongType(field, "an integer", v);
  const long wide = IntegerValue(std::string(field.name), v);
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
    OutOfRange(std::string(field.name), v);
  }
  value = static_cast<int>(wide);
}

void KwargsApplier::operator()(const Field& field, double& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (!IsReal(v)) WrongType(field, "a number", v);
  value = RealValue(std::string(field.name), v);
}

void KwargsApplier::operator()(const Field& field, bool& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (!py::isinstance<py::bool_>(v) && !IsBool(v)) WrongType(field, "True or False", v);
  value = PyObject_IsTrue(v.ptr()) == 1;
}

void KwargsApplier::operator()(const Field& field, std::string& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (!py::isinstance<py::str>(v)) WrongType(field, "a string", v);
  value = TextValue(std::string(field.name), v);
}

void KwargsApplier::operator()(const Field& field, std::vector<std::string>& value) {
  const py::handle v = Take(field);
  if (!v) return;
  const std::string name(field.name);
  if (py::isinstance<py::str>(v)) {  // one name for a list of one
    value = {TextValue(name, v)};
    return;
  }
  if (!py::isinstance<py::sequence>(v)) WrongType(field, "a list of strings", v);
  value.clear();
  for (py::handle item : v) {
    if (!py::isinstance<py::str>(item)) WrongType(field, "a list of strings", item);
    value.push_back(TextValue(name, item));
  }
}

void KwargsApplier::operator()(const Field& field, std::vector<double>& value) {
  const py::handle v = Take(field);
  if (!v) return;
  const std::string name(field.name);
  if (IsReal(v)) {  // one number for a list of one
    value = {RealValue(name, v)};
    return;
  }
  if (!py::isinstance<py::sequence>(v) || py::isinstance<py::str>(v)) {
    WrongType(field, "a list of numbers", v);
  }
  value.clear();
  for (py::handle item : v) {
    if (!IsReal(item)) WrongType(field, "a list of numbers", item);
    value.push_back(RealValue(name, item));
  }
}

void KwargsApplier::operator()(const Field& field, std::optional<double>& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (v.is_none()) {
    value.reset();
    return;
  }
  if (!IsReal(v)) WrongType(field, "a number or None", v);
  value = RealValue(std::string(field.name), v);
}

void KwargsApplier::operator()(const Field& field, NumberByName& value) {
  const py::handle v = Take(field);
  if (!v) return;
  const std::string name(field.name);
  if (IsReal(v)) {
    value.all = RealValue(name, v);
    value.by_name.clear();
    return;
  }
  if (!py::isinstance<py::dict>(v)) WrongType(field, "a number or a dict {state: number}", v);
  value.by_name.clear();
  for (auto [key, number] : v.cast<py::dict>()) {
    if (!py::isinstance<py::str>(key)) {
      throw InputError(name + ": the dict's keys must be names (strings), got " +
                       QuoteInput(TypeName(key)));
    }
    const std::string item = TextValue(name, key);
    if (!IsReal(number)) {
      throw InputError(name + " " + QuoteInput(item) + " must be a number, got " +
                       QuoteInput(TypeName(number)));
    }
    value.by_name.emplace_back(item, RealValue(name + " " + QuoteInput(item), number));
  }
}

void KwargsApplier::CheckAllUsed() const {
  for (auto [key, value] : kwargs_) {
    std::string name = py::str(key).cast<std::string>();
    if (std::find(used_.begin(), used_.end(), name) != used_.end()) continue;
    std::string known;
    for (const std::string& k : known_) known += (known.empty() ? "" : ", ") + k;
    std::replace(name.begin(), name.end(), '\0', '?');  // a NUL would end the message there
    throw InputError("unknown option " + QuoteInput(name) + " (known: " + known + ")");
  }
}

namespace {

// 100000 rather than 1e+05: bounds are mostly counts.
std::string BoundText(double value) {
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    return std::to_string(static_cast<long long>(value));
  }
  return FormatNumber(value);
}

// "1 <= phases <= 100000", "0 < event_window", "" when unbounded.
std::string BoundsText(const Field& field) {
  const Bounds& b = field.bounds;
  const bool low = std::isfinite(b.min), high = std::isfinite(b.max);
  std::string text;
  if (low) {
    text += BoundText(b.min);
    text += b.min_exclusive ? " < " : " <= ";
  }
  if (low || high) text += field.name;
  if (high) {
    text += b.max_exclusive ? " < " : " <= ";
    text += BoundText(b.max);
  }
  return text;
}

}  // namespace

void FieldLister::operator()(const Field& field, const std::vector<std::string>& value) {
  py::list items;
  for (const std::string& v : value) items.append(v);
  Add(field, Kind::kList, "list[str]", items);
}

void FieldLister::operator()(const Field& field, const std::vector<double>& value) {
  py::list items;
  for (double v : value) items.append(v);
  Add(field, Kind::kList, "list[float]", items);
}

void FieldLister::operator()(const Field& field, const std::optional<double>& value) {
  Add(field, Kind::kPlain, "float | None",
      value ? py::object(py::float_(*value)) : py::object(py::none()));
}

void FieldLister::operator()(const Field& field, const NumberByName& value) {
  Add(field, Kind::kByName, "float | dict[str, float]", py::float_(value.all));
}

void FieldLister::Add(const Field& field, Kind kind, const char* type, py::object default_value) {
  py::dict d;
  d["name"] = std::string(field.name);
  d["type"] = type;
  d["default"] = std::move(default_value);
  d["bounds"] = BoundsText(field);
  d["unit"] = field.noun == "time" ? "the model's time unit" : "";
  d["required"] = field.required;
  d["form"] = std::string(field.type_name);  // the text a list's items take, if it says
  d["flag"] = CommandLineFlag(field);
  fields_.push_back(d);
  keywords_.push_back({std::string(field.name), CommandLineFlag(field),
                       std::string(field.type_name), std::string(field.doc), kind});
}

py::list FieldLister::Fields() const {
  py::list out;
  for (size_t i = 0; i < fields_.size(); ++i) {
    fields_[i]["doc"] = PythonWords(keywords_[i].doc);
    out.append(fields_[i]);
  }
  return out;
}

namespace {

bool InWord(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; }

// Every `from` in `text` that is not part of a longer word or flag ("--param" but not
// "--params"), as `to`.
std::string ReplaceWord(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    const size_t end = at + from.size();
    if ((at > 0 && InWord(text[at - 1])) || (end < text.size() && InWord(text[end]))) {
      at = end;
      continue;
    }
    text.replace(at, from.size(), to);
    at += to.size();
  }
  return text;
}

std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

}  // namespace

std::string FieldLister::PythonWords(std::string text) const {
  for (const Keyword& k : keywords_) {
    if (k.kind == Kind::kList) text = ReplaceWord(text, "each " + k.flag, "each of " + k.name);
    text = ReplaceWord(text, k.flag, k.kind == Kind::kBool ? k.name + "=True" : k.name);
    if (k.kind != Kind::kByName) continue;
    // "VALUE|STATE=VALUE": the override is a dict's entry.
    for (size_t start = 0; start <= k.form.size();) {
      const size_t bar = std::min(k.form.find('|', start), k.form.size());
      const std::string form = k.form.substr(start, bar - start);
      const size_t eq = form.find('=');
      if (eq != std::string::npos) {
        text = ReplaceWord(text, form,
                           "a dict {" + form.substr(0, eq) + ": " + form.substr(eq + 1) + "}");
      }
      start = bar + 1;
    }
  }
  // A list is given whole, not by repeating a flag.
  text = ReplaceAll(text, " (repeatable)", "");
  text = ReplaceAll(text, "(repeatable; ", "(");
  text = ReplaceAll(text, "(repeatable: ", "(");
  // Files are written only into the folder out= names.
  text = ReplaceAll(text, "; writes ", "; with out=, writes ");
  text = ReplaceAll(text, "; write ", "; with out=, writes ");
  return text;
}

}  // namespace nsprc::python
