#include "nsprc/model_file/expression_graph.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_set>

namespace nsprc::model_file {
namespace {

double Apply(Op op, double a) {
  switch (op) {
    case Op::kNeg: return -a;
    case Op::kExp: return std::exp(a);
    case Op::kLog: return std::log(a);
    case Op::kLog10: return std::log10(a);
    case Op::kSqrt: return std::sqrt(a);
    case Op::kSin: return std::sin(a);
    case Op::kCos: return std::cos(a);
    case Op::kTan: return std::tan(a);
    case Op::kAsin: return std::asin(a);
    case Op::kAcos: return std::acos(a);
    case Op::kAtan: return std::atan(a);
    case Op::kSinh: return std::sinh(a);
    case Op::kCosh: return std::cosh(a);
    case Op::kTanh: return std::tanh(a);
    case Op::kAbsValue: return std::abs(a);
    default: return a;
  }
}

double Apply(Op op, double a, double b) {
  switch (op) {
    case Op::kAdd: return a + b;
    case Op::kSub: return a - b;
    case Op::kMul: return a * b;
    case Op::kDiv: return a / b;
    case Op::kPow: return std::pow(a, b);
    case Op::kAtan2: return std::atan2(a, b);
    default: return a;
  }
}

}  // namespace

std::vector<int> Graph::Reached(const std::vector<int>& roots, bool side_dependent_only) const {
  // Without recursion (graphs can be deep) and without a pass over the whole graph (a model has
  // a tape per surface, and rewrites run per surface too: such passes were quadratic).
  std::vector<int> order;
  std::unordered_set<int> seen;
  std::vector<int> stack;
  auto visit = [&](int id, bool is_root) {
    if (id < 0 || (!is_root && side_dependent_only && !nodes_[id].side_dependent)) return;
    if (!seen.insert(id).second) return;
    order.push_back(id);
    stack.push_back(id);
  };
  for (int id : roots) visit(id, true);
  while (!stack.empty()) {
    const Node& n = nodes_[stack.back()];
    stack.pop_back();
    visit(n.a, false);
    visit(n.b, false);
    visit(n.c, false);
    for (int v : n.choices) visit(v, false);
  }
  std::sort(order.begin(), order.end());
  return order;
}

size_t Graph::KeyHash::operator()(const Key& k) const {
  size_t h = static_cast<size_t>(k.op);
  for (uint64_t v : {uint64_t(uint32_t(k.a)), uint64_t(uint32_t(k.b)), uint64_t(uint32_t(k.c)),
                     uint64_t(uint32_t(k.index)), k.value_bits}) {
    h ^= std::hash<uint64_t>()(v) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  }
  for (int v : k.choices) h ^= std::hash<int>()(v) + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  return h;
}

int Graph::Add(Node node) {
  Key key{node.op, node.a, node.b, node.c, node.index, std::bit_cast<uint64_t>(node.value),
          node.choices};
  if (auto it = ids_.find(key); it != ids_.end()) return it->second;
  for (int arg : {node.a, node.b, node.c}) {
    if (arg < 0) continue;
    node.state_dependent |= nodes_[arg].state_dependent;
    node.side_dependent |= nodes_[arg].side_dependent;
  }
  for (int v : node.choices) {
    node.state_dependent |= nodes_[v].state_dependent;
    node.side_dependent |= nodes_[v].side_dependent;
  }
  if (node.op == Op::kState) node.state_dependent = true;
  if (node.op == Op::kSide) node.side_dependent = true;
  const int id = size();
  nodes_.push_back(std::move(node));
  ids_.emplace(std::move(key), id);
  return id;
}

int Graph::Const(double value) {
  Node n;
  n.op = Op::kConst;
  n.value = value == 0.0 ? 0.0 : value;  // -0 and 0 are one constant
  return Add(std::move(n));
}

int Graph::State(int i) {
  Node n;
  n.op = Op::kState;
  n.index = i;
  return Add(std::move(n));
}

int Graph::Param(int i) {
  Node n;
  n.op = Op::kParam;
  n.index = i;
  return Add(std::move(n));
}

int Graph::Unary(Op op, int a) {
  if (IsConst(a)) return Const(Apply(op, ConstValue(a)));
  if (op == Op::kNeg) return Negate(a);
  Node n;
  n.op = op;
  n.a = a;
  return Add(std::move(n));
}

int Graph::Negate(int a) {
  if (IsConst(a)) return Const(-ConstValue(a));
  const Node& n = nodes_[a];
  if (n.op == Op::kNeg) return n.a;
  if (n.op == Op::kSub) return Binary(Op::kSub, n.b, n.a);
  Node neg;
  neg.op = Op::kNeg;
  neg.a = a;
  return Add(std::move(neg));
}

int Graph::Binary(Op op, int a, int b) {
  if (IsConst(a) && IsConst(b)) return Const(Apply(op, ConstValue(a), ConstValue(b)));
  auto is = [&](int id, double v) { return IsConst(id) && ConstValue(id) == v; };
  switch (op) {
    case Op::kAdd:
      if (is(a, 0)) return b;
      if (is(b, 0)) return a;
      break;
    case Op::kSub:
      if (is(b, 0)) return a;
      if (is(a, 0)) return Negate(b);
      if (a == b) return Const(0.0);
      break;
    case Op::kMul:
      if (is(a, 1)) return b;
      if (is(b, 1)) return a;
      if (is(a, 0) || is(b, 0)) return Const(0.0);
      if (is(a, -1)) return Negate(b);
      if (is(b, -1)) return Negate(a);
      break;
    case Op::kDiv:
      if (is(b, 1)) return a;
      break;
    case Op::kPow:
      if (IsConst(b)) return PowConst(a, ConstValue(b));
      break;
    default:
      break;
  }
  Node n;
  n.op = op;
  n.a = a;
  n.b = b;
  return Add(std::move(n));
}

int Graph::PowConst(int a, double exponent) {
  if (IsConst(a)) return Const(std::pow(ConstValue(a), exponent));
  if (exponent == 1.0) return a;
  if (exponent == 0.0) return Const(1.0);
  Node n;
  n.op = Op::kPowConst;
  n.a = a;
  n.value = exponent;
  return Add(std::move(n));
}

int Graph::Side(int surface, int sense, int if_above, int otherwise) {
  if (if_above == otherwise) return if_above;
  Node n;
  n.op = Op::kSide;
  n.index = surface;
  n.value = sense > 0 ? 1.0 : -1.0;
  n.a = if_above;
  n.b = otherwise;
  return Add(std::move(n));
}

int Graph::IfValue(int condition, int then, int otherwise) {
  if (IsConst(condition)) return ConstValue(condition) >= 0 ? then : otherwise;
  if (then == otherwise) return then;
  Node n;
  n.op = Op::kIfValue;
  n.a = condition;
  n.b = then;
  n.c = otherwise;
  return Add(std::move(n));
}

int Graph::Choice(int choice, std::vector<int> values) {
  if (std::all_of(values.begin(), values.end(), [&](int v) { return v == values[0]; })) {
    return values[0];
  }
  Node n;
  n.op = Op::kChoice;
  n.index = choice;
  n.choices = std::move(values);
  return Add(std::move(n));
}

int Graph::Specialize(int root, int surface, int side) {
  const uint64_t tag = (uint64_t(uint32_t(surface)) << 1) | (side > 0 ? 1u : 0u);
  return Rewrite(root, tag, [&](const Node& n, int above, int below) {
    if (n.index != surface) return Side(n.index, static_cast<int>(n.value), above, below);
    return side * n.value > 0 ? above : below;
  });
}

int Graph::RenameSurface(int root, int from, int to) {
  // Tags of renames have the top bit set, apart from the specialisations' (below 2^33), and
  // `from` and `to` in 31 and 32 bits of their own (shifted further, `from` lost its high bits
  // and renames of different surfaces shared their memo).
  const uint64_t tag =
      uint64_t{1} << 63 | uint64_t(uint32_t(from)) << 32 | uint64_t(uint32_t(to));
  return Rewrite(root, tag, [&](const Node& n, int above, int below) {
    return Side(n.index == from ? to : n.index, static_cast<int>(n.value), above, below);
  });
}

int Graph::Rewrite(int root, uint64_t tag,
                   const std::function<int(const Node&, int above, int below)>& side) {
  if (!nodes_[root].side_dependent) return root;
  std::unordered_map<int, int> renamed;
  auto mapped = [&](int id) {
    if (id < 0) return id;
    auto it = renamed.find(id);
    return it == renamed.end() ? id : it->second;
  };
  auto& memo = rewritten_[tag];
  for (int id : Reached({root}, /*side_dependent_only=*/true)) {
    if (auto it = memo.find(id); it != memo.end()) {
      renamed[id] = it->second;
      continue;
    }
    const Node n = nodes_[id];  // a copy: building may grow nodes_
    int out = id;
    switch (n.op) {
      case Op::kSide: out = side(n, mapped(n.a), mapped(n.b)); break;
      case Op::kIfValue: out = IfValue(mapped(n.a), mapped(n.b), mapped(n.c)); break;
      case Op::kChoice: {
        std::vector<int> values;
        for (int v : n.choices) values.push_back(mapped(v));
        out = Choice(n.index, std::move(values));
        break;
      }
      case Op::kPowConst: out = PowConst(mapped(n.a), n.value); break;
      default:
        out = n.b >= 0 ? Binary(n.op, mapped(n.a), mapped(n.b)) : Unary(n.op, mapped(n.a));
        break;
    }
    memo.emplace(id, out);
    renamed[id] = out;
  }
  return mapped(root);
}

std::vector<int> Graph::SidesRead(int root) const {
  std::vector<int> surfaces;
  if (!nodes_[root].side_dependent) return surfaces;
  for (int id : Reached({root}, /*side_dependent_only=*/true)) {
    if (nodes_[id].op == Op::kSide) surfaces.push_back(nodes_[id].index);
  }
  std::sort(surfaces.begin(), surfaces.end());
  surfaces.erase(std::unique(surfaces.begin(), surfaces.end()), surfaces.end());
  return surfaces;
}

bool Graph::IsAffine(int root, int* bad) const {
  std::unordered_map<int, bool> affine;
  for (int id : Reached({root}, /*side_dependent_only=*/false)) {
    const Node& n = nodes_[id];
    bool ok = true;
    auto free = [&](int i) { return !nodes_[i].state_dependent; };
    if (!n.state_dependent || n.op == Op::kState) {
      ok = true;
    } else if (n.op == Op::kAdd || n.op == Op::kSub) {
      ok = affine[n.a] && affine[n.b];
    } else if (n.op == Op::kNeg) {
      ok = affine[n.a];
    } else if (n.op == Op::kMul) {
      ok = (free(n.a) && affine[n.b]) || (free(n.b) && affine[n.a]);
    } else if (n.op == Op::kDiv) {
      ok = free(n.b) && affine[n.a];
    } else if (n.op == Op::kChoice) {
      for (int v : n.choices) ok = ok && affine[v];
    } else {
      ok = false;
    }
    if (!ok && bad != nullptr && (*bad < 0)) *bad = id;
    affine[id] = ok;
  }
  return affine[root];
}

}  // namespace nsprc::model_file
