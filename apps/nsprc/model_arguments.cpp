#include "model_arguments.h"

#include "nsprc/model/errors.h"

namespace nsprc::cli {

void ModelArguments::AddTo(CLI::App& command, const char* default_model) {
  std::string names;
  for (const auto& m : CatalogueModels()) names += (names.empty() ? "" : ", ") + m.name;
  auto* option = command.add_option("model", model,
                                    "Model name (" + names + "), or a model or network file (.toml)");
  if (default_model != nullptr) {
    model = default_model;
    option->capture_default_str();
  } else {
    option->required();
  }
  params_option = command.add_option("--params", params_file,
                     "JSON file of parameter values, e.g. {\"gfb\": 0.2, \"friction\": \"omega\"}");
  command.add_option("--set", sets, "Set a parameter or choice, e.g. --set gfb=0.2 (repeatable)")
      ->type_name("NAME=VALUE");
}

ModelRequest ModelArguments::Request() const {
  if (params_option != nullptr && params_option->count() > 0 && params_file.empty()) {
    throw InputError("--params needs a file name, got ''");
  }
  ModelRequest request{model, params_file, {}};
  for (const auto& text : sets) request.settings.push_back(ParseSetting(text, "--set"));
  return request;
}

void OutArgument::AddTo(CLI::App& command, const std::string& default_text) {
  option = command.add_option("--out", dir, "Output folder (default: " + default_text + ")");
}

std::string OutArgument::DirOr(const std::string& default_dir) const {
  if (option != nullptr && option->count() > 0 && dir.empty()) {
    throw InputError("--out needs a folder name, got ''");
  }
  return dir.empty() ? default_dir : dir;
}

}  // namespace nsprc::cli
