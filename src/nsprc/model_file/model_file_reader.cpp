#include "nsprc/model_file/model_file_reader.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <toml++/toml.h>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc::model_file {
namespace {

constexpr size_t kMaxWalls = 64;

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

class Reader {
 public:
  Reader(std::string_view text, std::string file) : text_(text), file_(std::move(file)) {}

  ModelParts Read() {
    toml::table root;
    try {
      root = toml::parse(text_, file_);
    } catch (const toml::parse_error& e) {
      throw InputError(Where(e.source().begin) + ": " + ShortDescription(e.description()));
    }
    CheckKeys(root, {"format", "name", "title", "time_unit", "t_end", "state", "parameters",
                     "choices", "dynamics", "surfaces", "walls", "phase", "plot"});
    const std::string format = RequiredString(root, "format", root);
    if (format != kFormatVersion) {
      Fail(*root.get("format"), "format must be \"" + std::string(kFormatVersion) + "\", got " +
                                    QuoteInput(format));
    }
    ModelSpec& spec = parts_.spec;
    spec.name = RequiredString(root, "name", root);
    CheckName(*root.get("name"), spec.name, /*dashes=*/true);
    spec.title = OptionalString(root, "title", spec.name);
    spec.time_unit = OptionalString(root, "time_unit", "1");
    spec.default_t_end = OptionalNumber(root, "t_end", 100.0);
    if (!(spec.default_t_end > 0)) Fail(*root.get("t_end"), "t_end must be a positive number");
    ReadStates(root);
    ReadParameters(root);
    ReadChoices(root);
    const toml::table& dynamics = RequiredTable(root, "dynamics", root);
    CheckKeys(dynamics, {"equations"});
    parts_.equations = Source(RequiredNode(dynamics, "equations", dynamics));
    ReadSurfaces(root);
    ReadWalls(root);
    ReadPhase(root);
    ReadPlot(root);
    return std::move(parts_);
  }

 private:
  // --- positions and errors ---

  std::string Where(const toml::source_position& p) const {
    return file_ + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
  }
  [[noreturn]] void Fail(const toml::node& node, const std::string& message) const {
    throw InputError(Where(node.source().begin) + ": " + message);
  }
  [[noreturn]] void FailAtKey(const toml::key& key, const std::string& message) const {
    throw InputError(Where(key.source().begin) + ": " + message);
  }

  // Offset in the file of a (line, column) position.
  size_t OffsetOf(const toml::source_position& p) const {
    size_t offset = 0;
    for (uint32_t line = 1; line < p.line && offset < text_.size(); ++offset) {
      if (text_[offset] == '\n') ++line;
    }
    return std::min(offset + p.column - 1, text_.size());
  }

  // A string value as a source text: where its first character sits in the file, past the
  // quotes (and the line break that may follow opening triple quotes).
  SourceText Source(const toml::node& node) const {
    const auto* value = node.as_string();
    if (value == nullptr) Fail(node, "expected a string");
    SourceText s;
    s.text = value->get();
    s.file = file_;
    const toml::source_position begin = node.source().begin;
    s.first_line = static_cast<int>(begin.line);
    s.first_column = static_cast<int>(begin.column);
    const size_t at = OffsetOf(begin);
    const std::string_view rest = text_.substr(at);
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

  // A number or a string expression, as source text ("init = 0.5" reads as the text "0.5").
  SourceText NumberOrExpression(const toml::node& node) const {
    if (node.is_number()) {
      SourceText s;
      s.text = FormatNumber(node.value<double>().value_or(0.0));
      s.file = file_;
      s.first_line = static_cast<int>(node.source().begin.line);
      s.first_column = static_cast<int>(node.source().begin.column);
      return s;
    }
    if (!node.is_string()) Fail(node, "expected a number or an expression in a string");
    return Source(node);
  }

  void CheckKeys(const toml::table& table, std::initializer_list<const char*> known) const {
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

  const toml::node& RequiredNode(const toml::table& t, const char* key,
                                 const toml::node& where) const {
    const toml::node* node = t.get(key);
    if (node == nullptr) Fail(where, std::string("missing key '") + key + "'");
    return *node;
  }
  std::string RequiredString(const toml::table& t, const char* key, const toml::node& where) const {
    const toml::node& node = RequiredNode(t, key, where);
    if (!node.is_string()) Fail(node, std::string("'") + key + "' must be a string");
    return node.as_string()->get();
  }
  std::string OptionalString(const toml::table& t, const char* key, std::string fallback) const {
    const toml::node* node = t.get(key);
    if (node == nullptr) return fallback;
    if (!node->is_string()) Fail(*node, std::string("'") + key + "' must be a string");
    return node->as_string()->get();
  }
  double OptionalNumber(const toml::table& t, const char* key, double fallback) const {
    const toml::node* node = t.get(key);
    if (node == nullptr) return fallback;
    if (!node->is_number()) Fail(*node, std::string("'") + key + "' must be a number");
    const double v = node->value<double>().value_or(fallback);
    if (!std::isfinite(v)) Fail(*node, std::string("'") + key + "' must be finite");
    return v;
  }
  const toml::table& RequiredTable(const toml::table& t, const char* key,
                                   const toml::node& where) const {
    const toml::node& node = RequiredNode(t, key, where);
    if (!node.is_table()) Fail(node, std::string("'") + key + "' must be a table");
    return *node.as_table();
  }

  void CheckName(const toml::node& node, const std::string& name, bool dashes) const {
    bool ok = !name.empty() && (std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_');
    for (char c : name) {
      ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || (dashes && c == '-'));
    }
    if (!ok) {
      Fail(node, QuoteInput(name) + " is not a name (letters, digits" +
                     (dashes ? std::string(", - and _") : std::string(" and _")) +
                     ", starting with a letter)");
    }
  }

  // Table entries in file order (toml++ iterates tables by key).
  template <class Table>
  static std::vector<std::pair<const toml::key*, const toml::node*>> InFileOrder(const Table& t) {
    std::vector<std::pair<const toml::key*, const toml::node*>> entries;
    for (auto&& [key, value] : t) entries.emplace_back(&key, &value);
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
      const auto& pa = a.first->source().begin;
      const auto& pb = b.first->source().begin;
      return pa.line != pb.line ? pa.line < pb.line : pa.column < pb.column;
    });
    return entries;
  }

  // --- sections ---

  void ReadStates(const toml::table& root) {
    const toml::node& node = RequiredNode(root, "state", root);
    const toml::array* states = node.as_array();
    if (states == nullptr || states->empty()) {
      Fail(node, "'state' must be a non-empty array of tables: state = [{ name = \"x\" }, ...]");
    }
    for (const toml::node& entry : *states) {
      const toml::table* t = entry.as_table();
      if (t == nullptr) Fail(entry, "each state must be a table: { name = \"x\", init = \"0\" }");
      CheckKeys(*t, {"name", "init", "unit", "doc", "display_unit", "display_scale", "atol"});
      StateInfo s;
      s.name = RequiredString(*t, "name", entry);
      CheckName(*t->get("name"), s.name, false);
      if (parts_.spec.StateIndex(s.name) >= 0) Fail(*t->get("name"), "state " + QuoteInput(s.name) + " is declared twice");
      s.unit = OptionalString(*t, "unit", "1");
      s.description = OptionalString(*t, "doc", "");
      s.display_unit = OptionalString(*t, "display_unit", "");
      s.display_scale = OptionalNumber(*t, "display_scale", 1.0);
      s.atol = OptionalNumber(*t, "atol", 0.0);
      if (const toml::node* atol = t->get("atol"); atol != nullptr && !(s.atol > 0 && s.atol < 1)) {
        Fail(*atol, "atol must be in (0, 1)");
      }
      const toml::node* init = t->get("init");
      parts_.init.push_back(init == nullptr ? SourceText{} : NumberOrExpression(*init));
      parts_.spec.states.push_back(std::move(s));
    }
  }

  void ReadParameters(const toml::table& root) {
    const toml::node* node = root.get("parameters");
    if (node == nullptr) return;
    if (!node->is_table()) Fail(*node, "'parameters' must be a table");
    for (const auto& [key, value] : InFileOrder(*node->as_table())) {
      ParameterInfo p;
      p.name = std::string(key->str());
      if (parts_.spec.StateIndex(p.name) >= 0) FailAtKey(*key, QuoteInput(p.name) + " is already a state");
      CheckName(*value, p.name, false);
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
      parts_.spec.parameters.push_back(std::move(p));
    }
  }

  void ReadChoices(const toml::table& root) {
    const toml::node* node = root.get("choices");
    if (node == nullptr) return;
    if (!node->is_table()) Fail(*node, "'choices' must be a table of choices");
    for (const auto& [key, value] : InFileOrder(*node->as_table())) {
      const toml::table* t = value->as_table();
      if (t == nullptr) Fail(*value, "a choice is a table: values, default, doc, equations");
      CheckKeys(*t, {"values", "default", "doc", "equations"});
      ChoiceInfo c;
      c.name = std::string(key->str());
      CheckName(*value, c.name, false);
      // A model's states, parameters and choices share one namespace (--set NAME=VALUE).
      if (parts_.spec.StateIndex(c.name) >= 0 || parts_.spec.ParameterIndex(c.name) >= 0) {
        FailAtKey(*key, "choice " + QuoteInput(c.name) + " has the name of a state or parameter");
      }
      const toml::node& values = RequiredNode(*t, "values", *value);
      const toml::array* list = values.as_array();
      if (list == nullptr || list->size() < 2) Fail(values, "'values' must list at least two names");
      for (const toml::node& v : *list) {
        if (!v.is_string()) Fail(v, "a choice's values are strings");
        const std::string name = v.as_string()->get();
        CheckName(v, name, true);
        // --set NAME=VALUE picks a value by its name.
        if (std::find(c.values.begin(), c.values.end(), name) != c.values.end()) {
          Fail(v, "value " + QuoteInput(name) + " is listed twice");
        }
        c.values.push_back(name);
      }
      const std::string chosen = OptionalString(*t, "default", c.values[0]);
      const auto it = std::find(c.values.begin(), c.values.end(), chosen);
      if (it == c.values.end()) Fail(*t->get("default"), "the default is not one of the values");
      c.value = static_cast<int>(it - c.values.begin());
      c.description = OptionalString(*t, "doc", "");
      const toml::table& equations = RequiredTable(*t, "equations", *value);
      std::vector<SourceText> sources;
      for (const std::string& v : c.values) {
        const toml::node* e = equations.get(v);
        if (e == nullptr) Fail(equations, "no equations for the value " + QuoteInput(v));
        sources.push_back(Source(*e));
      }
      for (auto&& [k, e] : equations) {
        if (std::find(c.values.begin(), c.values.end(), k.str()) == c.values.end()) {
          FailAtKey(k, QuoteInput(k.str()) + " is not a value of choice " + QuoteInput(c.name));
        }
      }
      parts_.choice_equations.push_back(std::move(sources));
      parts_.spec.choices.push_back(std::move(c));
    }
  }

  void ReadSurfaces(const toml::table& root) {
    const toml::node* node = root.get("surfaces");
    if (node == nullptr) return;
    if (!node->is_table()) Fail(*node, "'surfaces' must be a table: NAME = \"what it is\"");
    for (const auto& [key, value] : InFileOrder(*node->as_table())) {
      if (!value->is_string()) Fail(*value, "a surface's doc is a string");
      parts_.surface_docs.emplace_back(std::string(key->str()), value->as_string()->get());
      SourceText place;
      place.file = file_;
      place.first_line = static_cast<int>(key->source().begin.line);
      place.first_column = static_cast<int>(key->source().begin.column);
      parts_.surface_doc_places.push_back(place);
    }
  }

  void ReadWalls(const toml::table& root) {
    const toml::node* node = root.get("walls");
    if (node == nullptr) return;
    const toml::array* walls = node->as_array();
    if (walls == nullptr) Fail(*node, "'walls' must be an array: [{ name = ..., c = ... }]");
    for (const toml::node& entry : *walls) {
      // A state slides on a set of walls kept as the bits of a 64-bit mask.
      if (parts_.spec.walls.size() == kMaxWalls) Fail(entry, "a model has at most 64 walls");
      const toml::table* t = entry.as_table();
      if (t == nullptr) Fail(entry, "each wall is a table { name = \"I <= I_max\", c = \"I_max - I\" }");
      CheckKeys(*t, {"name", "c", "doc"});
      WallInfo w;
      w.name = RequiredString(*t, "name", entry);
      w.description = OptionalString(*t, "doc", "");
      for (const WallInfo& other : parts_.spec.walls) {
        if (other.name == w.name) Fail(*t->get("name"), "two walls are named " + QuoteInput(w.name));
      }
      parts_.wall_c.push_back(Source(RequiredNode(*t, "c", entry)));
      parts_.spec.walls.push_back(std::move(w));
    }
  }

  void ReadPhase(const toml::table& root) {
    const toml::table& phase = RequiredTable(root, "phase", root);
    CheckKeys(phase, {"surface", "direction", "liftoff"});
    parts_.phase_place.file = file_;
    parts_.phase_place.first_line = static_cast<int>(phase.source().begin.line);
    parts_.phase_place.first_column = static_cast<int>(phase.source().begin.column);
    const toml::node* surface = phase.get("surface");
    const toml::node* liftoff = phase.get("liftoff");
    if ((surface == nullptr) == (liftoff == nullptr)) {
      Fail(phase, "[phase] needs either surface = \"EXPR\" (with direction) or liftoff = \"WALL\"");
    }
    if (liftoff != nullptr) {
      if (phase.get("direction") != nullptr) Fail(*phase.get("direction"), "a liftoff has no direction");
      parts_.phase_liftoff = RequiredString(phase, "liftoff", phase);
      // Empty, it would read as no liftoff, and the phase as a surface never given.
      if (parts_.phase_liftoff.empty()) Fail(*liftoff, "liftoff must name a wall");
      return;
    }
    parts_.phase_surface = Source(*surface);
    const std::string direction = OptionalString(phase, "direction", "rising");
    if (direction == "rising") {
      parts_.phase_direction = +1;
    } else if (direction == "falling") {
      parts_.phase_direction = -1;
    } else {
      Fail(*phase.get("direction"), "direction must be \"rising\" or \"falling\", got " +
                                        QuoteInput(direction));
    }
  }

  void ReadPlot(const toml::table& root) {
    const toml::node* node = root.get("plot");
    if (node == nullptr) return;
    if (!node->is_table()) Fail(*node, "'plot' must be a table: panels = [[\"x\", \"y\"]]");
    CheckKeys(*node->as_table(), {"panels"});
    const toml::node* panels = node->as_table()->get("panels");
    if (panels == nullptr) return;
    const toml::array* list = panels->as_array();
    if (list == nullptr) Fail(*panels, "'panels' must be an array of arrays of state names");
    for (const toml::node& panel : *list) {
      const toml::array* names = panel.as_array();
      if (names == nullptr || names->empty()) Fail(panel, "each panel is a non-empty array of state names");
      std::vector<std::string> states;
      for (const toml::node& n : *names) {
        if (!n.is_string() || parts_.spec.StateIndex(n.as_string()->get()) < 0) {
          Fail(n, "a panel lists states by name");
        }
        states.push_back(n.as_string()->get());
      }
      parts_.spec.plot_panels.push_back(std::move(states));
    }
  }

  std::string_view text_;
  std::string file_;
  ModelParts parts_;
};

}  // namespace

ModelParts ReadModelParts(std::string_view text, const std::string& file) {
  return Reader(text, file).Read();
}

}  // namespace nsprc::model_file
