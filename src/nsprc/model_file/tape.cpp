#include "nsprc/model_file/tape.h"

#include <algorithm>
#include <cstdint>
#include <unordered_map>

namespace nsprc::model_file {

namespace {

// Runs of operations (sorted by depth, kind and passive operand) of one depth, kind and passive
// operand: a group each.
template <class PassiveOf>
std::vector<OperationGroup> Grouped(const std::vector<Operation>& sorted,
                                    const std::vector<int>& depth, PassiveOf&& passive_of) {
  std::vector<OperationGroup> groups;
  for (size_t k = 0; k < sorted.size(); ++k) {
    const int at = static_cast<int>(k);
    const Operation& in = sorted[k];
    if (groups.empty() || groups.back().op != in.op || groups.back().passive != passive_of(in) ||
        depth[sorted[groups.back().begin].dst] != depth[in.dst]) {
      groups.push_back({in.op, at, at, passive_of(in)});
    }
    groups.back().end = at + 1;
  }
  return groups;
}

}  // namespace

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
      in.choice_count = static_cast<int>(n.choices.size());
      for (int v : n.choices) tape.choice_registers.push_back(reg(v));
    }
    register_of[id] = static_cast<int>(tape.code.size());
    tape.code.push_back(in);
  }
  for (int id : outputs) tape.outputs.push_back(register_of.at(id));
  tape.Compact();
  return tape;
}

void Tape::Compact() {
  state_loads.clear();
  parameter_loads.clear();
  constants.clear();
  operations.clear();
  groups.clear();
  exponents.clear();
  // Depth: loads 0, an operation one more than its deepest operand.
  std::vector<int> depth(code.size(), 0);
  for (size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    int& d = depth[i];
    for (int operand : {in.a, in.b, in.c}) {
      if (operand >= 0) d = std::max(d, depth[operand] + 1);
    }
    for (int v = 0; v < in.choice_count; ++v) {
      d = std::max(d, depth[choice_registers[in.first_choice + v]] + 1);
    }
  }
  for (size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    const int dst = static_cast<int>(i);
    switch (in.op) {
      case Op::kConst: constants.emplace_back(dst, in.value); break;
      case Op::kState: state_loads.push_back({dst, in.index}); break;
      case Op::kParam: parameter_loads.push_back({dst, in.index}); break;
      case Op::kPowConst:
        operations.push_back({in.op, dst, in.a, -1, -1, static_cast<int>(exponents.size())});
        exponents.push_back(in.value);
        break;
      case Op::kSide:
        operations.push_back({in.op, dst, in.a, in.b, in.value > 0 ? 1 : -1, in.index});
        break;
      case Op::kChoice:
        operations.push_back({in.op, dst, -1, -1, in.first_choice, in.index});
        break;
      default: operations.push_back({in.op, dst, in.a, in.b, in.c, in.index}); break;
    }
  }
  std::stable_sort(operations.begin(), operations.end(), [&](const Operation& u, const Operation& v) {
    if (depth[u.dst] != depth[v.dst]) return depth[u.dst] < depth[v.dst];
    return u.op < v.op;
  });
  groups = Grouped(operations, depth, [](const Operation&) { return Passive::kNone; });
  SplitForStateDirections(depth);
}

void Tape::SplitForStateDirections(const std::vector<int>& depth) {
  // A register is passive when it depends on no state: on constants and parameters only.
  passive.assign(code.size(), 1);
  for (size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    if (in.op == Op::kState) passive[i] = 0;
    for (int operand : {in.a, in.b, in.c}) {
      if (operand >= 0 && !passive[operand]) passive[i] = 0;
    }
    for (int v = 0; v < in.choice_count; ++v) {
      if (!passive[choice_registers[in.first_choice + v]]) passive[i] = 0;
    }
  }
  auto arithmetic = [](Op op) {
    return op == Op::kAdd || op == Op::kSub || op == Op::kMul || op == Op::kDiv;
  };
  auto passive_of = [&](const Operation& in) {
    if (!arithmetic(in.op)) return Passive::kNone;
    if (passive[in.a]) return Passive::kA;
    if (passive[in.b]) return Passive::kB;
    return Passive::kNone;
  };
  passive_operations.clear();
  active_operations.clear();
  std::vector<char> is_lifted(code.size(), 0);
  auto lift = [&](int r) {
    if (r >= 0 && passive[r]) is_lifted[r] = 1;
  };
  for (Operation in : operations) {  // already by depth, then kind
    if (passive[in.dst]) {
      passive_operations.push_back(in);
      continue;
    }
    // A sum or product with its passive operand first takes it second (the same rounding).
    if ((in.op == Op::kAdd || in.op == Op::kMul) && passive[in.a]) std::swap(in.a, in.b);
    active_operations.push_back(in);
    if (passive_of(in) != Passive::kNone) continue;  // reads the value
    lift(in.a);
    lift(in.b);
    if (in.op == Op::kIfValue) lift(in.c);
    if (in.op == Op::kChoice) {
      for (int v = 0; v < code[in.dst].choice_count; ++v) {
        lift(choice_registers[in.c + v]);
      }
    }
  }
  // Within a depth and kind, the operations of one passive operand together.
  std::stable_sort(active_operations.begin(), active_operations.end(),
                   [&](const Operation& u, const Operation& v) {
                     if (depth[u.dst] != depth[v.dst]) return depth[u.dst] < depth[v.dst];
                     if (u.op != v.op) return u.op < v.op;
                     return passive_of(u) < passive_of(v);
                   });
  lifted.clear();
  for (size_t i = 0; i < code.size(); ++i) {
    if (is_lifted[i]) lifted.push_back(static_cast<int>(i));
  }
  passive_groups =
      Grouped(passive_operations, depth, [](const Operation&) { return Passive::kNone; });
  active_groups = Grouped(active_operations, depth, passive_of);
}

std::vector<std::vector<int>> Tape::OutputStates(int num_states) const {
  // One bit set of states per register, the union of its operands' (every branch's).
  const size_t words = (static_cast<size_t>(num_states) + 63) / 64;
  std::vector<std::uint64_t> bits(code.size() * words, 0);
  auto merge = [&](size_t into, int from) {
    if (from < 0) return;
    for (size_t w = 0; w < words; ++w) bits[into * words + w] |= bits[from * words + w];
  };
  for (size_t i = 0; i < code.size(); ++i) {
    const Instruction& in = code[i];
    if (in.op == Op::kState) bits[i * words + in.index / 64] |= std::uint64_t{1} << (in.index % 64);
    merge(i, in.a);
    merge(i, in.b);
    merge(i, in.c);
    for (int v = 0; v < in.choice_count; ++v) merge(i, choice_registers[in.first_choice + v]);
  }
  std::vector<std::vector<int>> out;
  for (int reg : outputs) {
    std::vector<int> states;
    for (int s = 0; s < num_states; ++s) {
      if (bits[reg * words + s / 64] >> (s % 64) & 1) states.push_back(s);
    }
    out.push_back(std::move(states));
  }
  return out;
}

}  // namespace nsprc::model_file
