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
  std::unique_ptr<HybridModel> model;
  try {
    model = LoadModel(request);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  // Its results came from the equations the file had then: an edited file would give others.
  const std::string& now = model->spec().definition_digest;
  if (!inputs.model_digest.empty() && now != inputs.model_digest) {
    throw InputError(source + ": the model " + QuoteInput(inputs.model) +
                     " has changed since this run (its definition's digest was " +
                     inputs.model_digest + ", it is " + (now.empty() ? "none" : now) +
                     " now): run it anew rather than repeat or merge it");
  }
  return model;
}

}  // namespace nsprc
