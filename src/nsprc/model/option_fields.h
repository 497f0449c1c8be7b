#pragma once

// Options listed once. Every options struct has one field list, a static member template
//
//   template <class Self, class Visitor> static void Fields(Self& self, Visitor& visit) {
//     visit({"phases", "Equally spaced output phases", AtLeast(1)}, self.phases);
//   }
//
// (Self is the struct, const or not). Visitors walk that list to validate the fields (here), to
// write and read them as JSON (io), to bind command-line flags (the CLI) and Python keywords
// (python/); so a field's name, doc, default (the struct's initialiser) and bounds are written
// in one place only.

#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace nsprc {

// The range a numeric field must lie in; numbers must also be finite.
struct Bounds {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  bool max_exclusive = false;
};
inline Bounds AtLeast(double min) { return {.min = min}; }
inline Bounds Positive() { return {.min = 0, .min_exclusive = true}; }
inline Bounds NonNegative() { return {.min = 0}; }
inline Bounds Between(double min, double max) { return {.min = min, .max = max}; }
inline Bounds OpenInterval(double min, double max) {
  return {.min = min, .max = max, .min_exclusive = true, .max_exclusive = true};
}

// Output phases: at least 1, at most 100000 (beyond, the tables run to hundreds of MB while the
// curve is already resolved, and both sides of every event are sampled anyway).
inline Bounds PhaseCount() { return Between(1, 1e5); }

// A number for every item of a list (every state of a model, say) with overrides of single
// items by name. As text, one entry per value: "1e-10" sets `all`, "NAME=VALUE" one item, as
// in `--atol 1e-10 --atol Ca=1e-16`; each at most once (a repeat is refused, as a repeated --set
// is).
struct NumberByName {
  NumberByName(double all = 0.0) : all(all) {}  // NOLINT: a plain number means all items
  double all;
  std::vector<std::pair<std::string, double>> by_name;  // a name at most once

  // The override for `name`, or nullptr.
  const double* Find(std::string_view name) const;
  // The entries as text, `all` first: {"1e-10", "Ca=1e-16"}.
  std::vector<std::string> Texts() const;
};

// One entry of a field list.
struct Field {
  std::string_view name;  // JSON key and Python attribute, lower_snake: "event_window"
  std::string_view doc;   // one line, for --help and docstrings
  Bounds bounds = {};
  // The command-line flag when it is not "--" + name with '-' for '_' ("--param" for "params").
  std::string_view flag = {};
  std::string_view type_name = {};  // what --help shows for the value, e.g. "NAME=START:STOP:COUNT"
  std::string_view noun = "number";  // in messages: "must be a positive finite time"
  bool required = false;             // a list that must not be empty
  bool nonempty = false;             // a text that, given, must not be empty (--shard "")
  // The field of the same list without which this one has no use ("check" for the strengths a
  // check runs at): this one given (away from its default) while that one is not is refused, as
  // it would silently be ignored.
  std::string_view needs = {};
};

// How a front end names options in its messages: "event_window" (the library, Python) or
// "--event-window" (the command line). Set once by the front end, before any run.
enum class OptionNaming { kPlain, kCommandLine };
void SetOptionNaming(OptionNaming naming);
// The option as the user typed it, in the front end's naming.
std::string OptionName(const Field& field);
std::string OptionName(std::string_view name);
std::string CommandLineFlag(const Field& field);  // "--event-window"

// Throws InputError naming the option when a value is outside its bounds or not finite, or when a
// NumberByName overrides a name twice.
class FieldValidator {
 public:
  void operator()(const Field& field, int value) const;
  void operator()(const Field& field, long value) const;
  void operator()(const Field& field, double value) const;
  void operator()(const Field& field, const std::optional<double>& value) const;
  void operator()(const Field&, bool) const {}
  void operator()(const Field&, const std::string&) const {}
  void operator()(const Field& field, const std::vector<std::string>& value) const;
  void operator()(const Field& field, const std::vector<double>& value) const;  // each in bounds
  void operator()(const Field& field, const NumberByName& value) const;
};

// Sets `value` from text entries (NumberByName::Texts(), or flags as typed): a plain number sets
// `all` (which otherwise keeps its value), the NAME=VALUE entries replace the overrides. Throws
// InputError naming the option and the entry, or the plain numbers when there are two.
void ReadNumberByName(const Field& field, const std::vector<std::string>& texts,
                      NumberByName& value);

// A field's value as data, for writing summaries and reading them back (std::monostate: an
// optional field left unset, written as null).
using OptionValue = std::variant<std::monostate, bool, long, double, std::string,
                                 std::vector<std::string>, std::vector<double>>;
struct OptionEntry {
  std::string name;
  OptionValue value;
};
using OptionList = std::vector<OptionEntry>;

// Collects the fields of one or more options structs, in list order.
class OptionCollector {
 public:
  void operator()(const Field& field, int value) { Add(field, static_cast<long>(value)); }
  void operator()(const Field& field, long value) { Add(field, value); }
  void operator()(const Field& field, double value) { Add(field, value); }
  void operator()(const Field& field, bool value) { Add(field, value); }
  void operator()(const Field& field, const std::string& value) { Add(field, value); }
  void operator()(const Field& field, const std::vector<std::string>& value) { Add(field, value); }
  void operator()(const Field& field, const std::vector<double>& value) { Add(field, value); }
  void operator()(const Field& field, const std::optional<double>& value) {
    if (value) Add(field, *value); else Add(field, std::monostate{});
  }
  // A plain number when nothing is overridden, else the texts.
  void operator()(const Field& field, const NumberByName& value) {
    if (value.by_name.empty()) Add(field, value.all); else Add(field, value.Texts());
  }
  OptionList list;

 private:
  void Add(const Field& field, OptionValue value) {
    list.push_back({std::string(field.name), std::move(value)});
  }
};

template <class Options>
OptionList CollectOptions(const Options& options) {
  OptionCollector collector;
  Options::Fields(options, collector);
  return collector.list;
}

// The fields of a list, in list order.
struct FieldEntries {
  template <class T>
  void operator()(const Field& field, const T&) { fields.push_back(field); }
  std::vector<Field> fields;
};

// Throws InputError naming both options when a field with Field::needs has a value other than
// its default while the field it needs has its default; `values` and `defaults` are the fields'
// values in the same order. A needed field that is not in the list is not checked here (a
// nested list is checked again as part of the list that holds both).
void CheckNeededFields(const std::vector<Field>& fields, const OptionList& values,
                       const OptionList& defaults);

// Every field in its bounds, and none given without the field it needs.
template <class Options>
void ValidateFields(const Options& options) {
  FieldValidator validator;
  Options::Fields(options, validator);
  FieldEntries entries;
  Options::Fields(options, entries);
  CheckNeededFields(entries.fields, CollectOptions(options), CollectOptions(Options{}));
}

// Sets the fields named in `list` (fields it does not name keep their values); throws InputError
// naming `source` and the entry for an unknown name or a value of the wrong type.
class OptionApplier {
 public:
  OptionApplier(const OptionList& list, std::string source);
  void operator()(const Field& field, int& value);
  void operator()(const Field& field, long& value);
  void operator()(const Field& field, double& value);
  void operator()(const Field& field, bool& value);
  void operator()(const Field& field, std::string& value);
  void operator()(const Field& field, std::vector<std::string>& value);
  void operator()(const Field& field, std::vector<double>& value);
  void operator()(const Field& field, std::optional<double>& value);
  void operator()(const Field& field, NumberByName& value);  // a number or texts
  // Throws InputError if an entry of the list named no field.
  void CheckAllUsed() const;

 private:
  const OptionValue* Find(const Field& field);
  [[noreturn]] void WrongType(const Field& field, const char* expected) const;

  const OptionList& list_;
  std::string source_;
  std::vector<bool> used_;
};

template <class Options>
void ApplyOptions(const OptionList& list, const std::string& source, Options& options) {
  OptionApplier applier(list, source);
  Options::Fields(options, applier);
  applier.CheckAllUsed();
}

}  // namespace nsprc
