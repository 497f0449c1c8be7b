#include "nsprc/io/parameter_file.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <iterator>
#include <string>

#include "nsprc/io/internal/json_text.h"
#include "nsprc/model/errors.h"

namespace nsprc {

void ApplyParameterFile(HybridModel& model, const std::filesystem::path& path) {
  const std::string where = "parameter file '" + path.string() + "'";
  const std::string text = ReadInputFile(path, where);
  ApplyParameterText(model, text, where);
}

void ApplyParameterText(HybridModel& model, const std::string& text, const std::string& where) {
  const nlohmann::json document = ParseJsonText(text, where);
  if (!document.is_object()) throw InputError(where + " must hold a JSON object of name: value");
  for (const auto& [name, value] : document.items()) {
    CheckNameLength(name, where);
    try {
      const bool is_choice = model.spec().ChoiceIndex(name) >= 0;
      if (is_choice && value.is_string()) {
        CheckNameLength(value.get_ref<const std::string&>(), "choice '" + name + "'");
        model.SetChoice(name, value.get<std::string>());
      } else if (is_choice) {
        throw InputError("choice '" + name + "' must be a string, got " + JsonExcerpt(value));
      } else if (model.spec().ParameterIndex(name) < 0 || value.is_number()) {
        model.SetParameter(name, value.is_number() ? value.get<double>() : 0.0);  // names unknowns
      } else {
        throw InputError("parameter '" + name + "' must be a number, got " + JsonExcerpt(value));
      }
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
  }
}

std::string ParametersJson(const HybridModel& model, int indent) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  const auto& spec = model.spec();
  for (int i = 0; i < model.num_parameters(); ++i) {
    out[spec.parameters[i].name] = model.parameters()[i];
  }
  for (const auto& c : spec.choices) out[c.name] = model.choice(c.name);
  return out.dump(indent);
}

}  // namespace nsprc
