#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "nsprc/model/option_fields.h"

namespace nsprc {

// What a summary.json says a run was given: enough to repeat it (nsprc rerun).
struct RunInputs {
  std::string result;  // the analysis: "iprc", "compare", ...
  std::string model;  // a built-in model's name, or the path of the model file
  std::string model_digest;  // ModelSpec::definition_digest of the model run (empty: none kept)
  std::vector<std::pair<std::string, double>> parameters;   // every parameter's value
  std::vector<std::pair<std::string, std::string>> choices;  // every choice's value
  OptionList options;
};

// Reads the inputs of a summary.json written by nsprc. Throws InputError naming the file and what
// is missing or malformed.
RunInputs ReadRunInputs(const std::filesystem::path& path);

// The same for a summary's text; `where` names its origin in messages (e.g. "file 's.json'").
RunInputs RunInputsFromText(const std::string& text, const std::string& where);

}  // namespace nsprc
