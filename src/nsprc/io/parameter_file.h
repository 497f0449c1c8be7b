#pragma once

#include <filesystem>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// Applies a JSON parameter file to the model: an object mapping parameter names to numbers and
// choice names to strings, e.g. {"gfb": 0.2, "friction": "omega"}. Throws InputError naming the
// file and the problem (missing file, malformed JSON, unknown name, wrong type, bad value).
void ApplyParameterFile(HybridModel& model, const std::filesystem::path& path);

// The model's current parameters and choices as such a JSON object (for summaries).
std::string ParametersJson(const HybridModel& model, int indent = 2);

}  // namespace nsprc
