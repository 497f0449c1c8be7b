#include "model_arguments.h"

namespace nsprc::cli {

void ModelArguments::AddTo(CLI::App& command, const char* default_model) {
  std::string names;
  for (const auto& m : CatalogueModels()) names += (names.empty() ? "" : ", ") + m.name;
  auto* option = command.add_option("model", model, "Model name (" + names + ")");
  if (default_model != nullptr) {
    model = default_model;
    option->capture_default_str();
  } else {
    option->required();
  }
  command.add_option("--params", params_file,
                     "JSON file of parameter values, e.g. {\"gfb\": 0.2, \"friction\": \"omega\"}");
  command.add_option("--set", sets, "Set a parameter or choice, e.g. --set gfb=0.2 (repeatable)")
      ->type_name("NAME=VALUE");
}

ModelRequest ModelArguments::Request() const {
  ModelRequest request{model, params_file, {}};
  for (const auto& text : sets) request.settings.push_back(ParseSetting(text, "--set"));
  return request;
}

std::string OutputDir(const std::string& out, const std::string& model_name) {
  return out.empty() ? "nsprc-out/" + model_name : out;
}

}  // namespace nsprc::cli
