#include "nsprc/api/internal/recorded_model.h"

#include "nsprc/api/model_catalogue.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {

std::unique_ptr<HybridModel> LoadRecordedModel(const RunInputs& inputs, const std::string& source) {
  ModelRequest request{inputs.model, "", {}};
  for (const auto& [name, value] : inputs.parameters) {
    request.settings.emplace_back(name, FormatNumber(value));
  }
  for (const auto& [name, value] : inputs.choices) request.settings.emplace_back(name, value);
  try {
    return LoadModel(request);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

}  // namespace nsprc
