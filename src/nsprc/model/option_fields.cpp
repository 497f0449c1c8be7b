#include "nsprc/model/option_fields.h"

#include <algorithm>
#include <atomic>
#include <cmath>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

// Set once by the front end before any run; atomic only so that worker threads read it safely.
std::atomic<OptionNaming> naming{OptionNaming::kPlain};

std::string RangeText(const Bounds& b, std::string_view noun) {
  const std::string finite = "finite " + std::string(noun);
  const bool has_min = std::isfinite(b.min);
  const bool has_max = std::isfinite(b.max);
  if (has_min && has_max) {
    return "a " + finite + " in " + (b.min_exclusive ? "(" : "[") +
           FormatNumber(b.min) + ", " + FormatNumber(b.max) + (b.max_exclusive ? ")" : "]");
  }
  if (has_min) {
    if (b.min == 0) return b.min_exclusive ? "a positive " + finite : "a " + finite + " >= 0";
    return "a " + finite + (b.min_exclusive ? " > " : " >= ") + FormatNumber(b.min);
  }
  if (has_max) {
    return "a " + finite + (b.max_exclusive ? " < " : " <= ") + FormatNumber(b.max);
  }
  return "a " + finite;
}

bool InBounds(const Bounds& b, double value) {
  if (!std::isfinite(value)) return false;
  if (b.min_exclusive ? !(value > b.min) : !(value >= b.min)) return false;
  if (b.max_exclusive ? !(value < b.max) : !(value <= b.max)) return false;
  return true;
}

// An integer field's bound as it is typed: 100000, not 1e+05.
std::string WholeNumber(double value) { return std::to_string(static_cast<long>(value)); }

void CheckInteger(const Field& field, long value) {
  if (InBounds(field.bounds, static_cast<double>(value))) return;
  const Bounds& b = field.bounds;
  std::string range;
  if (std::isfinite(b.min) && !std::isfinite(b.max) && !b.min_exclusive) {
    range = "at least " + WholeNumber(b.min);
  } else if (std::isfinite(b.min) && std::isfinite(b.max) && !b.min_exclusive &&
             !b.max_exclusive) {
    range = "at least " + WholeNumber(b.min) + " and at most " + WholeNumber(b.max);
  } else {
    range = RangeText(b, field.noun);
  }
  throw InputError(OptionName(field) + " must be " + range + ", got " + std::to_string(value));
}

const char* TypeName(const OptionValue& value) {
  switch (value.index()) {
    case 0: return "null";
    case 1: return "a boolean";
    case 2: return "an integer";
    case 3: return "a number";
    case 4: return "a string";
    case 5: return "a list of strings";
    default: return "a list of numbers";
  }
}

}  // namespace

const double* NumberByName::Find(std::string_view name) const {
  for (auto it = by_name.rbegin(); it != by_name.rend(); ++it) {
    if (it->first == name) return &it->second;
  }
  return nullptr;
}

std::vector<std::string> NumberByName::Texts() const {
  std::vector<std::string> texts{FormatNumber(all)};
  for (const auto& [name, value] : by_name) texts.push_back(name + "=" + FormatNumber(value));
  return texts;
}

void ReadNumberByName(const Field& field, const std::vector<std::string>& texts,
                      NumberByName& value) {
  value.by_name.clear();
  const std::string* plain = nullptr;  // the number for all items, if one was given
  for (const std::string& text : texts) {
    const size_t eq = text.find('=');
    const std::string_view entry = text;
    const ReadNumberResult read =
        ReadNumber(eq == std::string::npos ? entry : entry.substr(eq + 1));
    if (eq == 0 || read.outcome != ReadNumberResult::kOk) {
      throw InputError(OptionName(field) + " expects " + std::string(field.type_name) + ", got " +
                       QuoteInput(text));
    }
    if (eq == std::string::npos) {
      // Given twice, it would silently take the last number.
      if (plain != nullptr) {
        throw InputError(OptionName(field) + " is given twice (" + QuoteInput(*plain) +
                         " and " + QuoteInput(text) + "): give it once");
      }
      plain = &text;
      value.all = read.value;
    } else {
      value.by_name.emplace_back(text.substr(0, eq), read.value);
    }
  }
}

void SetOptionNaming(OptionNaming value) { naming = value; }

std::string CommandLineFlag(const Field& field) {
  if (!field.flag.empty()) return std::string(field.flag);
  std::string flag = "--" + std::string(field.name);
  for (char& c : flag) {
    if (c == '_') c = '-';
  }
  return flag;
}

std::string OptionName(const Field& field) {
  return naming == OptionNaming::kCommandLine ? CommandLineFlag(field) : std::string(field.name);
}

std::string OptionName(std::string_view name) { return OptionName(Field{.name = name}); }

void FieldValidator::operator()(const Field& field, int value) const { CheckInteger(field, value); }
void FieldValidator::operator()(const Field& field, long value) const { CheckInteger(field, value); }

void FieldValidator::operator()(const Field& field, double value) const {
  if (InBounds(field.bounds, value)) return;
  throw InputError(OptionName(field) + " must be " + RangeText(field.bounds, field.noun) + ", got " +
                   FormatNumber(value));
}

void FieldValidator::operator()(const Field& field, const std::optional<double>& value) const {
  if (value) (*this)(field, *value);
}

void FieldValidator::operator()(const Field& field, const std::vector<std::string>& value) const {
  if (field.required && value.empty()) throw InputError(OptionName(field) + " is required");
}

void FieldValidator::operator()(const Field& field, const std::vector<double>& value) const {
  if (field.required && value.empty()) throw InputError(OptionName(field) + " is required");
  for (double v : value) (*this)(field, v);
}

void FieldValidator::operator()(const Field& field, const NumberByName& value) const {
  (*this)(field, value.all);
  for (auto it = value.by_name.begin(); it != value.by_name.end(); ++it) {
    // Named, not a structured binding: clang before 16 cannot capture one in a lambda.
    const std::string& name = it->first;
    const double number = it->second;
    if (name.empty()) throw InputError(OptionName(field) + ": an override without a name");
    // Given twice, it would silently take the last value (as a repeated --set would).
    const auto earlier = std::find_if(value.by_name.begin(), it,
                                      [&](const auto& entry) { return entry.first == name; });
    if (earlier != it) {
      throw InputError(OptionName(field) + " " + QuoteInput(name) + " is given twice (" +
                       FormatNumber(earlier->second) + " and " + FormatNumber(number) +
                       "): give it once");
    }
    if (InBounds(field.bounds, number)) continue;
    throw InputError(OptionName(field) + " " + QuoteInput(name) + " must be " +
                     RangeText(field.bounds, field.noun) + ", got " + FormatNumber(number));
  }
}

void CheckNeededFields(const std::vector<Field>& fields, const OptionList& values,
                       const OptionList& defaults) {
  const auto given = [&](size_t i) { return values[i].value != defaults[i].value; };
  for (size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].needs.empty() || !given(i)) continue;
    for (size_t j = 0; j < fields.size(); ++j) {
      if (fields[j].name != fields[i].needs || given(j)) continue;
      throw InputError(OptionName(fields[i]) + " has no use without " + OptionName(fields[j]) +
                       ": add " + OptionName(fields[j]) + ", or leave " + OptionName(fields[i]) +
                       " out");
    }
  }
}

OptionApplier::OptionApplier(const OptionList& list, std::string source)
    : list_(list), source_(std::move(source)), used_(list.size(), false) {}

const OptionValue* OptionApplier::Find(const Field& field) {
  for (size_t i = 0; i < list_.size(); ++i) {
    if (list_[i].name == field.name) {
      used_[i] = true;
      return &list_[i].value;
    }
  }
  return nullptr;
}

void OptionApplier::WrongType(const Field& field, const char* expected) const {
  for (const OptionEntry& entry : list_) {
    if (entry.name != field.name) continue;
    throw InputError(source_ + ": option '" + entry.name + "' must be " + expected + ", got " +
                     TypeName(entry.value));
  }
  throw InputError(source_ + ": option '" + std::string(field.name) + "' must be " + expected);
}

void OptionApplier::operator()(const Field& field, long& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (const long* x = std::get_if<long>(v)) {
    value = *x;
    return;
  }
  WrongType(field, "an integer");
}

void OptionApplier::operator()(const Field& field, int& value) {
  long wide = value;
  (*this)(field, wide);
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
    throw InputError(source_ + ": option '" + std::string(field.name) + "' is out of range");
  }
  value = static_cast<int>(wide);
}

void OptionApplier::operator()(const Field& field, double& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (const double* x = std::get_if<double>(v)) {
    value = *x;
  } else if (const long* i = std::get_if<long>(v)) {
    value = static_cast<double>(*i);  // JSON writes 2.0 as 2
  } else {
    WrongType(field, "a number");
  }
}

void OptionApplier::operator()(const Field& field, bool& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (const bool* x = std::get_if<bool>(v)) {
    value = *x;
    return;
  }
  WrongType(field, "true or false");
}

void OptionApplier::operator()(const Field& field, std::string& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (const std::string* x = std::get_if<std::string>(v)) {
    value = *x;
    return;
  }
  WrongType(field, "a string");
}

void OptionApplier::operator()(const Field& field, std::vector<std::string>& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (const auto* x = std::get_if<std::vector<std::string>>(v)) {
    value = *x;
    return;
  }
  WrongType(field, "a list of strings");
}

void OptionApplier::operator()(const Field& field, std::vector<double>& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (const auto* x = std::get_if<std::vector<double>>(v)) {
    value = *x;
    return;
  }
  // JSON's [] reads as an empty list of strings.
  if (const auto* x = std::get_if<std::vector<std::string>>(v); x && x->empty()) {
    value.clear();
    return;
  }
  WrongType(field, "a list of numbers");
}

void OptionApplier::operator()(const Field& field, std::optional<double>& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (std::holds_alternative<std::monostate>(*v)) {
    value.reset();
    return;
  }
  double x = 0.0;
  (*this)(field, x);
  value = x;
}

void OptionApplier::operator()(const Field& field, NumberByName& value) {
  const OptionValue* v = Find(field);
  if (v == nullptr) return;
  if (const auto* texts = std::get_if<std::vector<std::string>>(v)) {
    ReadNumberByName(field, *texts, value);
    return;
  }
  value.by_name.clear();
  (*this)(field, value.all);
}

void OptionApplier::CheckAllUsed() const {
  for (size_t i = 0; i < list_.size(); ++i) {
    if (!used_[i]) throw InputError(source_ + ": unknown option " + QuoteInput(list_[i].name));
  }
}

}  // namespace nsprc
