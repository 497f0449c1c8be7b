#include "nsprc/model_file/network_file_reader.h"

#include <algorithm>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model/network.h"
#include "nsprc/model_file/internal/toml_reader.h"

namespace nsprc::model_file {
namespace {

// Far more instances and terms than a network of joints has; each instance is a model built
// twice (alone and in the network), so the count bounds the time a file can take.
constexpr size_t kMaxInstances = 256;
constexpr size_t kMaxCouplings = 4096;

class NetworkReader : TomlReader {
 public:
  NetworkReader(std::string_view text, std::string file, const ModelPartsSource& read_model)
      : TomlReader(text, std::move(file)), read_model_(read_model) {}

  NetworkParts Read() {
    const toml::table root = Parse();
    CheckFormat(root, kNetworkFormatVersion);
    CheckKeys(root, {"format", "name", "title", "t_end", "definitions", "instances",
                     "parameters", "coupling", "phase", "plot"});
    ModelSpec& spec = parts_.spec;
    spec.name = RequiredString(root, "name", root);
    CheckModelName(*root.get("name"), spec.name);
    spec.title = OptionalString(root, "title", spec.name);
    ReadInstances(RequiredTable(root, "instances", root));
    spec.default_t_end = 0.0;
    for (const InstanceParts& i : parts_.instances) {
      spec.default_t_end = std::max(spec.default_t_end, i.parts.spec.default_t_end);
    }
    spec.default_t_end = TEnd(root, spec.default_t_end);
    if (const toml::node* parameters = root.get("parameters")) {
      ReadParameters(*parameters, spec);
      CheckReservedParameter(*parameters->as_table());
    }
    if (const toml::node* definitions = root.get("definitions")) {
      parts_.definitions = Source(*definitions);
    } else {
      parts_.definitions = PlaceOf(root.source().begin);
    }
    ReadCouplings(root);
    ReadPhase(root);
    ReadPlot(root);
    return std::move(parts_);
  }

 private:
  // The network adds coupling_scale to its own parameters: a file cannot define it too.
  void CheckReservedParameter(const toml::table& parameters) const {
    for (const auto& [key, value] : parameters) {
      if (key.str() != kCouplingScale) continue;
      FailAtKey(key, QuoteInput(key.str()) + " is already defined: it is the network's own "
                                       "parameter that multiplies every coupling term (default "
                                       "1: set it with --set coupling_scale=VALUE)");
    }
  }

  void ReadInstances(const toml::table& instances) {
    if (instances.empty()) Fail(instances, "a network needs at least one instance");
    for (const auto& [key, value] : InFileOrder(instances)) {
      if (parts_.instances.size() == kMaxInstances) Fail(*value, "a network has at most 256 instances");
      const toml::table* t = value->as_table();
      if (t == nullptr) {
        Fail(*value, "an instance is a table: [instances.hip] model = \"sns-hip\"");
      }
      CheckKeys(*t, {"model", "parameters", "choices", "init"});
      InstanceParts instance;
      instance.name = std::string(key->str());
      CheckName(*value, instance.name, /*dashes=*/false);
      const toml::node& model = RequiredNode(*t, "model", *value);
      if (!model.is_string()) Fail(model, "'model' must be a string: a built-in name or a file");
      try {
        instance.parts = read_model_(model.as_string()->get(), file());
      } catch (const InputError& e) {
        Fail(model, "instance " + QuoteInput(instance.name) + ": " + e.what());
      }
      instance.model = instance.parts.spec.name;
      SetParameters(*t, instance);
      SetChoices(*t, instance);
      SetInitialState(*t, instance);
      parts_.instances.push_back(std::move(instance));
    }
  }

  void SetParameters(const toml::table& t, InstanceParts& instance) const {
    const toml::table* table = OptionalTable(t, "parameters", "{ NAME = VALUE, ... }");
    if (table == nullptr) return;
    std::vector<ParameterInfo>& parameters = instance.parts.spec.parameters;
    for (const auto& [key, value] : InFileOrder(*table)) {
      const std::string name(key->str());
      const int i = instance.parts.spec.ParameterIndex(name);
      if (i < 0) {
        std::vector<std::string> names;
        for (const ParameterInfo& p : parameters) names.push_back(p.name);
        FailAtKey(*key, QuoteInput(name) + " is not a parameter of " + QuoteInput(instance.model) +
                            DidYouMean(name, names));
      }
      if (!value->is_number()) Fail(*value, "a parameter's value is a number");
      const double v = value->value<double>().value_or(0.0);
      ParameterInfo& p = parameters[i];
      const bool ok = std::isfinite(v) && (p.domain != ParameterDomain::kPositive || v > 0) &&
                      (p.domain != ParameterDomain::kNonNegative || v >= 0);
      if (!ok) {
        Fail(*value, QuoteInput(name) + " must be a finite" +
                         (p.domain == ParameterDomain::kPositive      ? " positive"
                          : p.domain == ParameterDomain::kNonNegative ? " nonnegative"
                                                                      : "") +
                         " number");
      }
      p.value = v;
    }
  }

  void SetChoices(const toml::table& t, InstanceParts& instance) const {
    const toml::table* table = OptionalTable(t, "choices", "{ NAME = \"VALUE\", ... }");
    if (table == nullptr) return;
    for (const auto& [key, value] : InFileOrder(*table)) {
      const std::string name(key->str());
      const int c = instance.parts.spec.ChoiceIndex(name);
      if (c < 0) {
        std::vector<std::string> names;
        for (const ChoiceInfo& info : instance.parts.spec.choices) names.push_back(info.name);
        FailAtKey(*key, QuoteInput(name) + " is not a choice of " + QuoteInput(instance.model) +
                            DidYouMean(name, names));
      }
      ChoiceInfo& choice = instance.parts.spec.choices[c];
      const std::string chosen = value->is_string() ? value->as_string()->get() : std::string();
      const auto it = std::find(choice.values.begin(), choice.values.end(), chosen);
      if (it == choice.values.end()) {
        std::string list;
        for (const std::string& v : choice.values) list += (list.empty() ? "" : ", ") + v;
        Fail(*value, "choice " + QuoteInput(name) + " is one of " + list);
      }
      choice.value = static_cast<int>(it - choice.values.begin());
    }
  }

  // init = { U1 = 5, h1 = "1/1.5" }: numbers or expressions of the instance's parameters.
  void SetInitialState(const toml::table& t, InstanceParts& instance) const {
    const toml::table* table = OptionalTable(t, "init", "{ STATE = VALUE, ... }");
    if (table == nullptr) return;
    for (const auto& [key, value] : InFileOrder(*table)) {
      const std::string name(key->str());
      const int i = instance.parts.spec.StateIndex(name);
      if (i < 0) {
        std::vector<std::string> names;
        for (const StateInfo& s : instance.parts.spec.states) names.push_back(s.name);
        FailAtKey(*key, QuoteInput(name) + " is not a state of " + QuoteInput(instance.model) +
                            DidYouMean(name, names));
      }
      instance.parts.init[i] = NumberOrExpression(*value, "the initial value of " + QuoteInput(name));
    }
  }

  void ReadCouplings(const toml::table& root) {
    const toml::node* node = root.get("coupling");
    if (node == nullptr) return;
    const toml::array* terms = node->as_array();
    if (terms == nullptr) {
      Fail(*node, "'coupling' is an array of tables: [[coupling]] name = ..., target = ..., "
                  "term = ...");
    }
    for (const toml::node& entry : *terms) {
      if (parts_.couplings.size() == kMaxCouplings) Fail(entry, "a network has at most 4096 coupling terms");
      const toml::table* t = entry.as_table();
      if (t == nullptr) Fail(entry, "each coupling is a table: name, target, term, doc");
      CheckKeys(*t, {"name", "target", "term", "doc"});
      CouplingParts c;
      c.name = RequiredString(*t, "name", entry);
      CheckName(*t->get("name"), c.name, /*dashes=*/true);
      for (const CouplingParts& other : parts_.couplings) {
        if (other.name == c.name) Fail(*t->get("name"), "two couplings are named " + QuoteInput(c.name));
      }
      c.doc = OptionalString(*t, "doc", "");
      c.target = RequiredString(*t, "target", entry);
      c.target_place = Source(*t->get("target"));
      c.term = Source(RequiredNode(*t, "term", entry));
      parts_.couplings.push_back(std::move(c));
    }
  }

  void ReadPhase(const toml::table& root) {
    const toml::table* phase = OptionalTable(root, "phase", "instance = \"NAME\"");
    if (phase == nullptr) return;
    CheckKeys(*phase, {"instance"});
    const std::string name = RequiredString(*phase, "instance", *phase);
    std::vector<std::string> names;
    for (size_t i = 0; i < parts_.instances.size(); ++i) {
      if (parts_.instances[i].name == name) {
        parts_.phase_instance = static_cast<int>(i);
        return;
      }
      names.push_back(parts_.instances[i].name);
    }
    Fail(*phase->get("instance"), QuoteInput(name) + " is not an instance" + DidYouMean(name, names));
  }

  void ReadPlot(const toml::table& root) {
    const toml::table* plot = OptionalTable(root, "plot", "panels = [[\"hip.theta\", \"knee.theta\"]]");
    if (plot == nullptr) return;
    CheckKeys(*plot, {"panels"});
    const toml::node* panels = plot->get("panels");
    if (panels == nullptr) return;
    const toml::array* list = panels->as_array();
    if (list == nullptr) Fail(*panels, "'panels' must be an array of arrays of state names");
    for (const toml::node& panel : *list) {
      const toml::array* names = panel.as_array();
      if (names == nullptr || names->empty()) Fail(panel, "each panel is a non-empty array of state names");
      std::vector<std::string> states;
      for (const toml::node& n : *names) {
        if (!n.is_string()) Fail(n, "a panel lists states by name: INSTANCE.STATE");
        const std::string& name = n.as_string()->get();
        if (!IsState(name)) {
          std::vector<std::string> known;
          for (const InstanceParts& i : parts_.instances) {
            for (const StateInfo& state : i.parts.spec.states) known.push_back(i.name + "." + state.name);
          }
          Fail(n, QuoteInput(name) + " is not a state (INSTANCE.STATE)" + DidYouMean(name, known));
        }
        states.push_back(name);
      }
      parts_.spec.plot_panels.push_back(std::move(states));
    }
  }

  bool IsState(const std::string& name) const {
    const size_t dot = name.find('.');
    if (dot == std::string::npos) return false;
    for (const InstanceParts& i : parts_.instances) {
      if (i.name == name.substr(0, dot)) return i.parts.spec.StateIndex(name.substr(dot + 1)) >= 0;
    }
    return false;
  }

  const ModelPartsSource& read_model_;
  NetworkParts parts_;
};

}  // namespace

NetworkParts ReadNetworkParts(std::string_view text, const std::string& file,
                              const ModelPartsSource& read_model) {
  return NetworkReader(text, file, read_model).Read();
}

std::string FileFormat(std::string_view text, const std::string& file) {
  const toml::table root = TomlReader(text, file).Parse();
  const toml::node* format = root.get("format");
  return format != nullptr && format->is_string() ? format->as_string()->get() : std::string();
}

}  // namespace nsprc::model_file
