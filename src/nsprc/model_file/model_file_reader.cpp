#include "nsprc/model_file/model_file_reader.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/internal/toml_reader.h"
#include "nsprc/model_file/model_builder.h"

namespace nsprc::model_file {
namespace {

// Beyond the limits the fuzzed reader holds a file to (as kMaxSurfaces): no model needs more.
constexpr size_t kMaxWalls = 1000;

class Reader : TomlReader {
 public:
  Reader(std::string_view text, std::string file) : TomlReader(text, std::move(file)) {}

  ModelParts Read() {
    const toml::table root = Parse();
    CheckFormat(root, kFormatVersion);
    CheckKeys(root, {"format", "name", "title", "time_unit", "t_end", "state", "parameters",
                     "choices", "dynamics", "surfaces", "walls", "resets", "phase", "plot"});
    ModelSpec& spec = parts_.spec;
    spec.name = RequiredString(root, "name", root);
    CheckModelName(*root.get("name"), spec.name);
    spec.title = OptionalString(root, "title", spec.name);
    spec.time_unit = OptionalString(root, "time_unit", "1");
    spec.default_t_end = TEnd(root, 100.0);
    ReadStates(root);
    if (const toml::node* parameters = root.get("parameters")) ReadParameters(*parameters, spec);
    ReadChoices(root);
    const toml::table& dynamics = RequiredTable(root, "dynamics", root);
    CheckKeys(dynamics, {"equations"});
    parts_.equations = Source(RequiredNode(dynamics, "equations", dynamics));
    ReadSurfaces(root);
    ReadWalls(root);
    ReadResets(root);
    ReadPhase(root);
    ReadPlot(root);
    return std::move(parts_);
  }

 private:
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
      if (const std::string why = WhyReserved(s.name); !why.empty()) Fail(*t->get("name"), why);
      if (parts_.spec.StateIndex(s.name) >= 0) Fail(*t->get("name"), "state " + QuoteInput(s.name) + " is declared twice");
      s.unit = OptionalString(*t, "unit", "1");
      s.description = OptionalString(*t, "doc", "");
      s.display_unit = OptionalString(*t, "display_unit", "");
      s.display_scale = OptionalNumber(*t, "display_scale", 1.0);
      // A plot of time per state unit (the iPRC's) divides by it.
      if (s.display_scale == 0) Fail(*t->get("display_scale"), "display_scale must not be 0");
      s.atol = OptionalNumber(*t, "atol", 0.0);
      if (const toml::node* atol = t->get("atol"); atol != nullptr && !(s.atol > 0 && s.atol < 1)) {
        Fail(*atol, "atol must be in (0, 1)");
      }
      const toml::node* init = t->get("init");
      parts_.init.push_back(init == nullptr ? SourceText{}
                                            : NumberOrExpression(*init, "the initial value of " +
                                                                            QuoteInput(s.name)));
      parts_.spec.states.push_back(std::move(s));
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
      if (const std::string why = WhyReserved(c.name); !why.empty()) FailAtKey(*key, why);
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
      parts_.surface_doc_places.push_back(PlaceOf(key->source().begin));
    }
  }

  void ReadWalls(const toml::table& root) {
    const toml::node* node = root.get("walls");
    if (node == nullptr) return;
    const toml::array* walls = node->as_array();
    if (walls == nullptr) Fail(*node, "'walls' must be an array: [{ name = ..., c = ... }]");
    for (const toml::node& entry : *walls) {
      if (parts_.spec.walls.size() == kMaxWalls) {
        Fail(entry, "a model has at most " + std::to_string(kMaxWalls) + " walls");
      }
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

  // "rising" (+1) or "falling" (-1), the key's default "rising".
  int Direction(const toml::table& t) {
    const std::string direction = OptionalString(t, "direction", "rising");
    if (direction == "rising") return +1;
    if (direction == "falling") return -1;
    Fail(*t.get("direction"), "direction must be \"rising\" or \"falling\", got " +
                                  QuoteInput(direction));
  }

  void ReadResets(const toml::table& root) {
    const toml::node* node = root.get("resets");
    if (node == nullptr) return;
    const toml::array* resets = node->as_array();
    if (resets == nullptr) {
      Fail(*node, "'resets' must be an array: [[resets]] name = ..., guard = ..., set = ...");
    }
    for (const toml::node& entry : *resets) {
      const toml::table* t = entry.as_table();
      if (t == nullptr) {
        Fail(entry, "each reset is a table { name = \"spike\", guard = \"v - theta\", set = \"v = v_r\" }");
      }
      CheckKeys(*t, {"name", "guard", "direction", "set", "doc"});
      ResetParts r;
      r.name = RequiredString(*t, "name", entry);
      CheckName(*t->get("name"), r.name, /*dashes=*/true);
      for (const ResetParts& other : parts_.resets) {
        if (other.name == r.name) Fail(*t->get("name"), "two resets are named " + QuoteInput(r.name));
      }
      r.doc = OptionalString(*t, "doc", "");
      r.guard = Source(RequiredNode(*t, "guard", entry));
      r.direction = Direction(*t);
      r.set = Source(RequiredNode(*t, "set", entry));
      parts_.resets.push_back(std::move(r));
    }
  }

  void ReadPhase(const toml::table& root) {
    const toml::table& phase = RequiredTable(root, "phase", root);
    CheckKeys(phase, {"surface", "direction", "liftoff", "reset", "sliding_exit"});
    parts_.phase_place = PlaceOf(phase.source().begin);
    const toml::node* surface = phase.get("surface");
    const toml::node* liftoff = phase.get("liftoff");
    const toml::node* reset = phase.get("reset");
    const toml::node* exit = phase.get("sliding_exit");
    if ((surface != nullptr) + (liftoff != nullptr) + (reset != nullptr) + (exit != nullptr) != 1) {
      Fail(phase, "[phase] needs one of surface = \"EXPR\" (with direction), liftoff = \"WALL\", "
                  "reset = \"RESET\" or sliding_exit = \"SURFACE\" (with direction)");
    }
    if (exit != nullptr) {
      parts_.phase_sliding_exit = RequiredString(phase, "sliding_exit", phase);
      if (parts_.phase_sliding_exit.empty()) Fail(*exit, "sliding_exit must name a surface");
      if (phase.get("direction") == nullptr) {
        Fail(*exit, "sliding_exit needs direction = \"rising\" (leaving into the surface's positive "
                    "side, where its comparison is true) or \"falling\"");
      }
      parts_.phase_direction = Direction(phase);
      return;
    }
    if (reset != nullptr) {
      if (phase.get("direction") != nullptr) {
        Fail(*phase.get("direction"), "a reset's direction is its guard's");
      }
      parts_.phase_reset = RequiredString(phase, "reset", phase);
      if (parts_.phase_reset.empty()) Fail(*reset, "reset must name a reset");
      return;
    }
    if (liftoff != nullptr) {
      if (phase.get("direction") != nullptr) Fail(*phase.get("direction"), "a liftoff has no direction");
      parts_.phase_liftoff = RequiredString(phase, "liftoff", phase);
      // Empty, it would read as no liftoff, and the phase as a surface never given.
      if (parts_.phase_liftoff.empty()) Fail(*liftoff, "liftoff must name a wall");
      return;
    }
    parts_.phase_surface = Source(*surface);
    parts_.phase_direction = Direction(phase);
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
        if (!n.is_string()) Fail(n, "a panel lists states by name");
        const std::string& name = n.as_string()->get();
        if (parts_.spec.StateIndex(name) < 0) {
          std::vector<std::string> known;
          for (const StateInfo& state : parts_.spec.states) known.push_back(state.name);
          Fail(n, QuoteInput(name) + " is not a state" + DidYouMean(name, known));
        }
        states.push_back(name);
      }
      parts_.spec.plot_panels.push_back(std::move(states));
    }
  }

  ModelParts parts_;
};

}  // namespace

ModelParts ReadModelParts(std::string_view text, const std::string& file) {
  return Reader(text, file).Read();
}

std::string RunLengthProblem(double t_end) {
  if (t_end > kLongestTEnd) {
    return "beyond " + FormatNumber(kLongestTEnd) +
           ", the longest run a model file takes: measure time in a longer unit";
  }
  if (t_end < kShortestTEnd) {
    return "below " + FormatNumber(kShortestTEnd) +
           ", the shortest run a model file takes: measure time in a shorter unit";
  }
  return "";
}

}  // namespace nsprc::model_file
