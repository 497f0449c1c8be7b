#include "nsprc/api/model_catalogue.h"

#include <algorithm>
#include <filesystem>

#include "models/registry.h"
#include "models/sns_chain/sns_chain.h"
#include "nsprc/io/parameter_file.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/file_model.h"

namespace nsprc {

std::vector<CatalogueEntry> CatalogueModels() {
  std::vector<CatalogueEntry> entries;
  for (const BuiltinModel& m : BuiltinModels()) entries.push_back({m.name, m.title});
  entries.push_back({"sns-chain-N", "N sns-hip joints in a chain of angle-gated pathways (N = 1 to " +
                                        std::to_string(kLargestSnsChain) + "), for scaling"});
  return entries;
}

std::unique_ptr<HybridModel> MakeModel(std::string_view name_or_path) {
  const std::string name(name_or_path);
  if (IsModelFilePath(name)) {
    try {
      return LoadModelFile(name);
    } catch (const InputError& e) {
      // A missing file whose name is a built-in model's: say so.
      const std::string stem = std::filesystem::path(name).stem().string();
      std::error_code error;
      const bool builtin = std::any_of(BuiltinModels().begin(), BuiltinModels().end(),
                                       [&](const BuiltinModel& m) { return m.name == stem; });
      if (std::filesystem::exists(name, error) || !builtin) throw;
      throw InputError(std::string(e.what()) + " (" + QuoteInput(stem) +
                       " is a built-in model: write it without a path)");
    }
  }
  if (const std::optional<int> joints = SnsChainJoints(name)) {
    return ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(*joints), name));
  }
  if (name.starts_with("sns-chain-")) {
    throw InputError("unknown model " + QuoteInput(name) + ": sns-chain-N takes N from 1 to " +
                     std::to_string(kLargestSnsChain));
  }
  try {
    return MakeBuiltinModel(name);
  } catch (const InputError& e) {
    std::error_code error;
    if (!std::filesystem::exists(name, error)) throw;
    // A file named like a model: say how to read it.
    throw InputError(std::string(e.what()) + "; to read the file " + QuoteInput(name) +
                     ", write ./" + name);
  }
}

std::unique_ptr<HybridModel> LoadModel(const ModelRequest& request) {
  auto model = MakeModel(request.model);
  if (!request.parameter_file.empty()) ApplyParameterFile(*model, request.parameter_file);
  for (size_t i = 0; i < request.settings.size(); ++i) {
    const auto& [name, value] = request.settings[i];
    for (size_t j = 0; j < i; ++j) {
      // Given twice, it would silently take the last value.
      if (request.settings[j].first == name) {
        throw InputError(QuoteInput(name) + " is set twice (to " +
                         QuoteInput(request.settings[j].second) + " and to " + QuoteInput(value) +
                         "): give it once");
      }
    }
    model->SetFromText(name, value);
  }
  return model;
}

std::pair<std::string, std::string> ParseSetting(const std::string& text,
                                                 const std::string& option) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError(option + " expects NAME=VALUE, got " + QuoteInput(text));
  }
  return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace nsprc
