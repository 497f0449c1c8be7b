#include "options.h"

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc::python {
namespace {

[[noreturn]] void WrongType(const Field& field, const char* expected, py::handle value) {
  throw InputError(std::string(field.name) + " must be " + expected + ", got " +
                   QuoteInput(py::str(py::type::of(value).attr("__name__")).cast<std::string>()));
}

bool IsNumber(py::handle v) {
  return (py::isinstance<py::int_>(v) || py::isinstance<py::float_>(v)) &&
         !py::isinstance<py::bool_>(v);
}

}  // namespace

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
  if (!py::isinstance<py::int_>(v) || py::isinstance<py::bool_>(v)) WrongType(field, "an integer", v);
  value = v.cast<long>();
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
  if (!IsNumber(v)) WrongType(field, "a number", v);
  value = v.cast<double>();
}

void KwargsApplier::operator()(const Field& field, bool& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (!py::isinstance<py::bool_>(v)) WrongType(field, "True or False", v);
  value = v.cast<bool>();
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
  if (!IsNumber(v)) WrongType(field, "a number or None", v);
  value = v.cast<double>();
}

void KwargsApplier::operator()(const Field& field, NumberByName& value) {
  const py::handle v = Take(field);
  if (!v) return;
  if (IsNumber(v)) {
    value.all = v.cast<double>();
    value.by_name.clear();
    return;
  }
  if (!py::isinstance<py::dict>(v)) WrongType(field, "a number or a dict {state: number}", v);
  value.by_name.clear();
  for (auto [key, number] : v.cast<py::dict>()) {
    if (!py::isinstance<py::str>(key) || !IsNumber(number)) {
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

std::string DocWriter::Default(double v) { return FormatNumber(v); }
std::string DocWriter::Default(const std::optional<double>& v) {
  return v ? FormatNumber(*v) : "None";
}
std::string DocWriter::Default(const NumberByName& v) { return FormatNumber(v.all); }

void DocWriter::Line(const Field& field, const std::string& default_text) {
  text += "    ";
  text += field.name;
  text += ": ";
  text += field.doc;
  text += " (default ";
  text += default_text;
  text += ")\n";
}

}  // namespace nsprc::python
