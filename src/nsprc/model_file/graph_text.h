#pragma once

// A node of the expression graph as text, with the model's names, for `nsprc check` and error
// messages: "theta - 0.174533", "U1 - R". Long expressions are cut.

#include <string>

#include "nsprc/model/model_spec.h"
#include "nsprc/model_file/expression_graph.h"

namespace nsprc::model_file {

std::string GraphText(const Graph& graph, int node, const ModelSpec& spec);

}  // namespace nsprc::model_file
