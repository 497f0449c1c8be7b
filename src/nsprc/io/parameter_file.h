#pragma once

#include <filesystem>
#include <string>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// Applies a JSON parameter file to the model: an object mapping parameter names to numbers and
// choice names to strings, e.g. {"gfb": 0.2, "friction": "omega"}. Throws InputError naming the
// file and the problem (missing file, malformed JSON, unknown name, wrong type, bad value).
void ApplyParameterFile(HybridModel& model, const std::filesystem::path& path);

// The same for the file's text; `where` names its origin in messages (e.g. "parameter file 'p.json'").
void ApplyParameterText(HybridModel& model, const std::string& text, const std::string& where);

// The model's current parameters and choices as such a JSON object (for summaries).
std::string ParametersJson(const HybridModel& model, int indent = 2);

}  // namespace nsprc
