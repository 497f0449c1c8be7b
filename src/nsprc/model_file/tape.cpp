#include "nsprc/model_file/tape.h"

#include <unordered_map>

namespace nsprc::model_file {

Tape Tape::Of(const Graph& graph, const std::vector<int>& outputs) {
  std::unordered_map<int, int> register_of;  // node -> register: its place in evaluation order
  const std::vector<int> reached = graph.Reached(outputs, /*side_dependent_only=*/false);
  Tape tape;
  for (int id : reached) {
    const Node& n = graph[id];
    auto reg = [&](int node) { return node < 0 ? -1 : register_of.at(node); };
    Instruction in{n.op, reg(n.a), reg(n.b), reg(n.c), n.index, n.value, 0};
    if (n.op == Op::kChoice) {
      in.first_choice = static_cast<int>(tape.choice_registers.size());
      for (int v : n.choices) tape.choice_registers.push_back(reg(v));
    }
    register_of[id] = static_cast<int>(tape.code.size());
    tape.code.push_back(in);
  }
  for (int id : outputs) tape.outputs.push_back(register_of.at(id));
  return tape;
}

}  // namespace nsprc::model_file
