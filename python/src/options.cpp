#include "options.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc::python {
namespace {

[[noreturn]] void WrongType(const Field& field, const char* expected, py::handle value) {
  throw InputError(std::string(field.name) + " must be " + expected + ", got " +
                   QuoteInput(py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
}

bool IsBool(py::handle v) {
  return py::isinstance<py::bool_>(v) ||
         py::str(py::type::of(v).attr("__name__")).cast<std::string>() == "bool_";  // numpy's
}

// The numbers module's abstract classes, which numpy registers its scalar types with.
py::object NumbersClass(const char* name) { return py::module_::import("numbers").attr(name); }

}  // namespace

bool IsReal(py::handle v) {
  return !IsBool(v) && (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v) ||
                        py::isinstance(v, NumbersClass("Real")));
}

bool IsInteger(py::handle v) {
  return !IsBool(v) && (py::isinstance<py::int_>(v) || py::isinstance(v, NumbersClass("Integral")));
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
  value = py::int_(py::reinterpret_borrow<py::object>(v)).cast<long>();
}

void KwargsApplier::operator()(const Field& field, int& value) {
  long wide = value;
  (*this)(field, wide);
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
    throw InputError(std::string(field.name) + " is out of range");
  }
  value = static_cast<int>(wide);
}

void KwargsApplier::operator()(const Field& field, double& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (!IsReal(v)) WrongType(field, "a number", v);
  value = v.cast<double>();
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
  value = v.cast<std::string>();
}

void KwargsApplier::operator()(const Field& field, std::vector<std::string>& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (py::isinstance<py::str>(v)) {  // one name for a list of one
    value = {v.cast<std::string>()};
    return;
  }
  if (!py::isinstance<py::sequence>(v)) WrongType(field, "a list of strings", v);
  value.clear();
  for (py::handle item : v) {
    if (!py::isinstance<py::str>(item)) WrongType(field, "a list of strings", item);
    value.push_back(item.cast<std::string>());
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
  value = v.cast<double>();
}

void KwargsApplier::operator()(const Field& field, NumberByName& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (IsReal(v)) {
    value.all = v.cast<double>();
    value.by_name.clear();
    return;
  }
  if (!py::isinstance<py::dict>(v)) WrongType(field, "a number or a dict {state: number}", v);
  value.by_name.clear();
  for (auto [key, number] : v.cast<py::dict>()) {
    if (!py::isinstance<py::str>(key) || !IsReal(number)) {
      WrongType(field, "a number or a dict {state: number}", number);
    }
    value.by_name.emplace_back(key.cast<std::string>(), number.cast<double>());
  }
}

void KwargsApplier::CheckAllUsed() const {
  for (auto [key, value] : kwargs_) {
    const std::string name = py::str(key).cast<std::string>();
    if (std::find(used_.begin(), used_.end(), name) != used_.end()) continue;
    std::string known;
    for (const std::string& k : known_) known += (known.empty() ? "" : ", ") + k;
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
  Add(field, "list[str]", items);
}

void FieldLister::operator()(const Field& field, const std::optional<double>& value) {
  Add(field, "float | None", value ? py::object(py::float_(*value)) : py::object(py::none()));
}

void FieldLister::operator()(const Field& field, const NumberByName& value) {
  Add(field, "float | dict[str, float]", py::float_(value.all));
}

void FieldLister::Add(const Field& field, const char* type, py::object default_value) {
  py::dict d;
  d["name"] = std::string(field.name);
  d["type"] = type;
  d["default"] = std::move(default_value);
  d["bounds"] = BoundsText(field);
  d["unit"] = field.noun == "time" ? "the model's time unit" : "";
  d["required"] = field.required;
  d["form"] = std::string(field.type_name);  // the text a list's items take, if it says
  d["flag"] = CommandLineFlag(field);          // how the descriptions name it: "--param"
  d["doc"] = std::string(field.doc);
  fields.append(d);
}

}  // namespace nsprc::python
