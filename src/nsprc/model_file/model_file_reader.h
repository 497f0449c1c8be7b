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

// The run lengths (t_end) a model or network file takes, in its time unit. The cycle search's
// smallest step is 1e-12 of t_end (Accuracy::MinStep of its horizon, 10 t_end): a whole unit at
// 1e12, and far beyond either end the integrator's step estimates leave double range.
inline constexpr double kShortestTEnd = 1e-12;
inline constexpr double kLongestTEnd = 1e12;

// What is wrong with a positive `t_end` as a file's run length ("beyond 1e12, ..."), or "".
std::string RunLengthProblem(double t_end);

}  // namespace nsprc::model_file
