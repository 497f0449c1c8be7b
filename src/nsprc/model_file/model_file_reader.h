#pragma once

// Reads a model file's TOML (docs/model-files.md) into ModelParts: the metadata into a ModelSpec,
// the expressions as source texts that know their place in the file. Unknown keys, wrong types
// and missing keys are InputErrors naming file:line:column.

#include <string>
#include <string_view>

#include "nsprc/model_file/model_builder.h"

namespace nsprc::model_file {

inline constexpr const char* kFormatVersion = "nsprc-model 1";

ModelParts ReadModelParts(std::string_view text, const std::string& file);

}  // namespace nsprc::model_file
