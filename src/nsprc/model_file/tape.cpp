#include "nsprc/model_file/tape.h"

#include <algorithm>
#include <unordered_map>

namespace nsprc::model_file {

Tape Tape::Of(const Graph& graph, const std::vector<int>& outputs) {
  // The nodes the outputs reach, found without recursion (graphs can be deep).
  std::vector<bool> needed(graph.size(), false);
  std::vector<int> stack(outputs.begin(), outputs.end());
  for (int id : outputs) needed[id] = true;
  while (!stack.empty()) {
    const Node& n = graph[stack.back()];
    stack.pop_back();
    auto visit = [&](int child) {
      if (child < 0 || needed[child]) return;
      needed[child] = true;
      stack.push_back(child);
    };
    visit(n.a);
    visit(n.b);
    visit(n.c);
    for (int v : n.choices) visit(v);
  }
  Tape tape;
  std::unordered_map<int, int> register_of;
  for (int id = 0; id < graph.size(); ++id) {
    if (!needed[id]) continue;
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
