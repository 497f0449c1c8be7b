#include "model_arguments.h"

#include "models/registry.h"
#include "nsprc/io/parameter_file.h"
#include "nsprc/model/errors.h"

namespace nsprc::cli {

void ModelArguments::AddTo(CLI::App& command) {
  std::string names;
  for (const auto& m : BuiltinModels()) names += (names.empty() ? "" : ", ") + m.name;
  command.add_option("model", model, "Model name (" + names + ")")->required();
  command.add_option("--params", params_file,
                     "JSON file of parameter values, e.g. {\"gfb\": 0.2, \"friction\": \"omega\"}");
  command.add_option("--set", sets, "Set a parameter or choice, e.g. --set gfb=0.2 (repeatable)")
      ->type_name("NAME=VALUE");
}

std::unique_ptr<HybridModel> ModelArguments::Build() const {
  auto instance = MakeModel(model);
  if (!params_file.empty()) ApplyParameterFile(*instance, params_file);
  for (const auto& assignment : sets) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError("--set expects NAME=VALUE, got '" + assignment + "'");
    }
    instance->SetFromText(assignment.substr(0, eq), assignment.substr(eq + 1));
  }
  return instance;
}

void AccuracyArguments::AddTo(CLI::App& command) {
  command.add_option("--rtol", accuracy.rtol, "Relative tolerance of the integrator")
      ->capture_default_str();
  command.add_option("--atol", accuracy.atol, "Absolute tolerance of the integrator")
      ->capture_default_str();
}

std::string DefaultOutputDir(const std::string& model) { return "nsprc-out/" + model; }

}  // namespace nsprc::cli
