#include "nsprc/model_file/internal/toml_reader.h"

#include <algorithm>
#include <cmath>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/model_builder.h"
#include "nsprc/model_file/model_file_reader.h"

namespace nsprc::model_file {
namespace {

// toml++'s description of a parse error, cut: it quotes keys, which can be as long as the file.
std::string ShortDescription(std::string_view description) {
  constexpr size_t kLongest = 200;
  if (description.size() <= kLongest) return std::string(description);
  size_t cut = kLongest - 3;
  // Not inside a character: UTF-8 continuation bytes are 10xxxxxx.
  while (cut > 0 && (static_cast<unsigned char>(description[cut]) & 0xc0) == 0x80) --cut;
  std::string text(description.substr(0, cut));
  text += "...";
  return text;
}

}  // namespace

toml::table TomlReader::Parse() const {
  try {
    return toml::parse(text_, file_);
  } catch (const toml::parse_error& e) {
    // A bare key beyond ASCII (a parameter named α): toml++ only says what it saw.
    const std::string_view description = e.description();
    const size_t saw = description.rfind("saw '");
    const bool non_ascii = saw != std::string_view::npos && saw + 5 < description.size() &&
                           static_cast<unsigned char>(description[saw + 5]) >= 0x80;
    throw InputError(Where(e.source().begin) + ": " + ShortDescription(description) +
                     (non_ascii ? " (names are ASCII letters, digits and _)" : ""));
  }
}

std::string TomlReader::Where(const toml::source_position& p) const {
  return file_ + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
}

void TomlReader::Fail(const toml::node& node, const std::string& message) const {
  throw InputError(Where(node.source().begin) + ": " + message);
}

void TomlReader::FailAtKey(const toml::key& key, const std::string& message) const {
  throw InputError(Where(key.source().begin) + ": " + message);
}

size_t TomlReader::OffsetOf(const toml::source_position& p) const {
  size_t offset = 0;
  for (uint32_t line = 1; line < p.line && offset < text_.size(); ++offset) {
    if (text_[offset] == '\n') ++line;
  }
  return std::min(offset + p.column - 1, text_.size());
}

SourceText TomlReader::Source(const toml::node& node) const {
  const auto* value = node.as_string();
  if (value == nullptr) Fail(node, "expected a string");
  SourceText s = PlaceOf(node.source().begin);
  s.text = value->get();
  const std::string_view rest = text_.substr(OffsetOf(node.source().begin));
  if (rest.starts_with("\"\"\"") || rest.starts_with("'''")) {
    s.first_column += 3;
    const std::string_view after = rest.substr(3);
    if (after.starts_with("\n") || after.starts_with("\r\n")) {
      ++s.first_line;
      s.first_column = 1;
    }
  } else {
    s.first_column += 1;
  }
  return s;
}

SourceText TomlReader::NumberOrExpression(const toml::node& node, const std::string& what) const {
  if (node.is_number()) {
    const double value = node.value<double>().value_or(0.0);
    // As text, nan would read as an unknown name.
    if (!std::isfinite(value)) Fail(node, what + " is not finite");
    SourceText s = PlaceOf(node.source().begin);
    s.text = FormatNumber(value);
    return s;
  }
  if (!node.is_string()) Fail(node, "expected a number or an expression in a string");
  return Source(node);
}

SourceText TomlReader::PlaceOf(const toml::source_position& p) const {
  SourceText s;
  s.file = file_;
  s.first_line = static_cast<int>(p.line);
  s.first_column = static_cast<int>(p.column);
  return s;
}

void TomlReader::CheckKeys(const toml::table& table, std::initializer_list<const char*> known) const {
  for (auto&& entry : table) {
    // A reference, not a structured binding: clang 14 cannot capture bindings in a lambda.
    const toml::key& key = entry.first;
    const bool ok = std::any_of(known.begin(), known.end(),
                                [&](const char* k) { return key.str() == k; });
    if (ok) continue;
    std::string list;
    for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
    FailAtKey(key, "unknown key " + QuoteInput(key.str()) + " (known here: " + list + ")");
  }
}

const toml::node& TomlReader::RequiredNode(const toml::table& t, const char* key,
                                           const toml::node& where) const {
  const toml::node* node = t.get(key);
  if (node == nullptr) Fail(where, std::string("missing key '") + key + "'");
  return *node;
}

std::string TomlReader::RequiredString(const toml::table& t, const char* key,
                                       const toml::node& where) const {
  const toml::node& node = RequiredNode(t, key, where);
  if (!node.is_string()) Fail(node, std::string("'") + key + "' must be a string");
  return node.as_string()->get();
}

std::string TomlReader::OptionalString(const toml::table& t, const char* key,
                                       std::string fallback) const {
  const toml::node* node = t.get(key);
  if (node == nullptr) return fallback;
  if (!node->is_string()) Fail(*node, std::string("'") + key + "' must be a string");
  return node->as_string()->get();
}

double TomlReader::OptionalNumber(const toml::table& t, const char* key, double fallback) const {
  const toml::node* node = t.get(key);
  if (node == nullptr) return fallback;
  if (!node->is_number()) Fail(*node, std::string("'") + key + "' must be a number");
  const double v = node->value<double>().value_or(fallback);
  if (!std::isfinite(v)) Fail(*node, std::string("'") + key + "' must be finite");
  return v;
}

double TomlReader::TEnd(const toml::table& root, double fallback) const {
  const double t_end = OptionalNumber(root, "t_end", fallback);
  if (!(t_end > 0)) Fail(*root.get("t_end"), "t_end must be a positive number");
  const std::string problem = RunLengthProblem(t_end);
  if (!problem.empty()) Fail(*root.get("t_end"), "t_end = " + FormatNumber(t_end) + " is " + problem);
  return t_end;
}

const toml::table& TomlReader::RequiredTable(const toml::table& t, const char* key,
                                             const toml::node& where) const {
  const toml::node& node = RequiredNode(t, key, where);
  if (!node.is_table()) Fail(node, std::string("'") + key + "' must be a table");
  return *node.as_table();
}

const toml::table* TomlReader::OptionalTable(const toml::table& t, const char* key,
                                             const char* what) const {
  const toml::node* node = t.get(key);
  if (node == nullptr) return nullptr;
  if (!node->is_table()) Fail(*node, std::string("'") + key + "' must be a table: " + what);
  return node->as_table();
}

void TomlReader::CheckFormat(const toml::table& root, const char* expected) const {
  const std::string format = RequiredString(root, "format", root);
  if (format != expected) {
    Fail(*root.get("format"),
         "format must be \"" + std::string(expected) + "\", got " + QuoteInput(format));
  }
}

void TomlReader::CheckName(const toml::node& node, const std::string& name, bool dashes) const {
  bool ok = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
  for (char c : name) {
    ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || (dashes && c == '-'));
  }
  if (!ok) {
    Fail(node, QuoteInput(name) + " is not a name (ASCII letters, digits" +
                   (dashes ? std::string(", - and _") : std::string(" and _")) +
                   ", starting with a letter)");
  }
}

void TomlReader::CheckModelName(const toml::node& node, const std::string& name) const {
  // It names the default output folder and prefixes messages: a file system takes 255 bytes.
  if (name.size() > kLongestModelName) {
    Fail(node, "the name is " + std::to_string(name.size()) + " characters long, at most " +
                   std::to_string(kLongestModelName));
  }
  CheckName(node, name, /*dashes=*/true);
}

// A default outside the domain would run, while --set refuses the same value.
void TomlReader::CheckInDomain(const toml::node& node, const ParameterInfo& p) const {
  const char* domain = p.domain == ParameterDomain::kPositive && !(p.value > 0) ? "positive"
                       : p.domain == ParameterDomain::kNonNegative && !(p.value >= 0)
                           ? "non-negative"
                           : nullptr;
  if (domain == nullptr) return;
  Fail(node, "parameter " + QuoteInput(p.name) + " must be " + domain + " (its domain), got " +
                 FormatNumber(p.value));
}

void TomlReader::ReadParameters(const toml::node& node, ModelSpec& spec) const {
  if (!node.is_table()) Fail(node, "'parameters' must be a table");
  for (const auto& [key, value] : InFileOrder(*node.as_table())) {
    ParameterInfo p;
    p.name = std::string(key->str());
    if (spec.StateIndex(p.name) >= 0) FailAtKey(*key, QuoteInput(p.name) + " is already a state");
    CheckName(*value, p.name, false);
    if (const std::string why = WhyReserved(p.name); !why.empty()) FailAtKey(*key, why);
    if (value->is_number()) {
      p.value = value->value<double>().value_or(0.0);
    } else if (const toml::table* t = value->as_table()) {
      CheckKeys(*t, {"value", "unit", "domain", "doc"});
      const toml::node& v = RequiredNode(*t, "value", *value);
      if (!v.is_number()) Fail(v, "a parameter's value must be a number");
      p.value = v.value<double>().value_or(0.0);
      p.unit = OptionalString(*t, "unit", "1");
      p.description = OptionalString(*t, "doc", "");
      const std::string domain = OptionalString(*t, "domain", "any");
      if (domain == "positive") {
        p.domain = ParameterDomain::kPositive;
      } else if (domain == "nonnegative") {
        p.domain = ParameterDomain::kNonNegative;
      } else if (domain != "any") {
        Fail(*t->get("domain"), "domain must be \"any\", \"positive\" or \"nonnegative\", got " +
                                    QuoteInput(domain));
      }
    } else {
      Fail(*value, "a parameter is a number or a table { value = ..., unit = ..., doc = ... }");
    }
    if (p.unit.empty()) p.unit.assign(1, '1');
    if (!std::isfinite(p.value)) Fail(*value, "a parameter's value must be finite");
    CheckInDomain(value->is_table() ? *value->as_table()->get("value") : *value, p);
    spec.parameters.push_back(std::move(p));
  }
}

std::vector<std::pair<const toml::key*, const toml::node*>> TomlReader::InFileOrder(
    const toml::table& t) {
  std::vector<std::pair<const toml::key*, const toml::node*>> entries;
  for (auto&& [key, value] : t) entries.emplace_back(&key, &value);
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
    const auto& pa = a.first->source().begin;
    const auto& pb = b.first->source().begin;
    return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
  });
  return entries;
}

}  // namespace nsprc::model_file
