#include "nsprc/io/internal/summary_json.h"

#include <type_traits>
#include <variant>

namespace nsprc {

nlohmann::ordered_json SummaryHeader(const HybridModel& model, const Provenance& provenance,
                                     const std::string& command) {
  const ModelSpec& spec = model.spec();
  nlohmann::ordered_json out;
  out["provenance"] = {{"tool", provenance.tool},
                       {"version", provenance.version},
                       {"command", provenance.command},
                       {"created_utc", provenance.created_utc}};
  out["result"] = command;
  out["model"] = spec.name;
  if (!spec.source_file.empty()) out["model_file"] = spec.source_file;
  if (!spec.definition_digest.empty()) out["model_digest"] = spec.definition_digest;
  out["title"] = spec.title;
  out["time_unit"] = spec.time_unit;
  nlohmann::ordered_json parameters = nlohmann::ordered_json::object();
  for (int i = 0; i < model.num_parameters(); ++i) {
    const ParameterInfo& p = spec.parameters[i];
    parameters[p.name] = {{"value", model.parameters()[i]}, {"unit", p.unit}};
  }
  out["parameters"] = parameters;
  nlohmann::ordered_json choices = nlohmann::ordered_json::object();
  for (const auto& c : spec.choices) choices[c.name] = model.choice(c.name);
  out["choices"] = choices;
  // The model's own absolute tolerances, which "accuracy" (the options') does not show.
  nlohmann::ordered_json state_atol = nlohmann::ordered_json::object();
  for (const StateInfo& s : spec.states) {
    if (s.atol > 0) state_atol[s.name] = s.atol;
  }
  if (!state_atol.empty()) out["state_atol"] = state_atol;
  out["options"] = OptionsJson(provenance.options);
  return out;
}

nlohmann::ordered_json OptionsJson(const OptionList& options) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const OptionEntry& entry : options) {
    std::visit(
        [&](const auto& value) {
          using T = std::decay_t<decltype(value)>;
          if constexpr (std::is_same_v<T, std::monostate>) {
            out[entry.name] = nullptr;
          } else {
            out[entry.name] = value;
          }
        },
        entry.value);
  }
  return out;
}

nlohmann::ordered_json StateObject(const ModelSpec& spec, const Vector& x) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (size_t k = 0; k < spec.states.size(); ++k) out[spec.states[k].name] = x[k];
  return out;
}

}  // namespace nsprc
