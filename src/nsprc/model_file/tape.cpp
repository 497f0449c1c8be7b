#include "nsprc/model_file/tape.h"

#include <algorithm>
#include <unordered_map>

namespace nsprc::model_file {

Tape Tape::Of(const Graph& graph, const std::vector<int>& outputs) {
  // The nodes the outputs reach, found without recursion (graphs can be deep) and without a pass
  // over the whole graph: a model has a tape per surface, and such passes were quadratic in the
  // number of surfaces. Ascending ids are an evaluation order.
  std::unordered_map<int, int> register_of;  // of each reached node, once placed
  std::vector<int> reached;
  std::vector<int> stack;
  auto visit = [&](int id) {
    if (id < 0 || !register_of.emplace(id, -1).second) return;
    reached.push_back(id);
    stack.push_back(id);
  };
  for (int id : outputs) visit(id);
  while (!stack.empty()) {
    const Node& n = graph[stack.back()];
    stack.pop_back();
    visit(n.a);
    visit(n.b);
    visit(n.c);
    for (int v : n.choices) visit(v);
  }
  std::sort(reached.begin(), reached.end());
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
