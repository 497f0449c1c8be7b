#pragma once

// The model's expressions as one graph of shared nodes (hash-consed: structurally equal
// expressions are the same node, so identical surfaces are found by comparing ids), folded where
// constant. Nodes are created after their arguments, so ids are in evaluation order.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

namespace nsprc::model_file {

enum class Op : uint8_t {
  kConst, kState, kParam,
  kAdd, kSub, kMul, kDiv, kNeg,
  kPowConst,  // a ^ value (a constant exponent)
  kPow,       // a ^ b = exp(b log a)
  kExp, kLog, kLog10, kSqrt, kSin, kCos, kTan, kAsin, kAcos, kAtan, kAtan2, kSinh, kCosh, kTanh,
  kSide,       // index: surface k, value: +1 or -1; a if side_k * value > 0, else b
  kIfValue,    // a >= 0 ? b : c, by value: conditions on parameters only, and smooth(...)
  kAbsValue,   // |a| by value (inside smooth(...))
  kChoice,     // index: choice c; choices[i]: the node of its value i
};

struct Node {
  Op op = Op::kConst;
  int a = -1, b = -1, c = -1;
  int index = -1;
  double value = 0.0;
  std::vector<int> choices;  // kChoice
  bool state_dependent = false;
  bool side_dependent = false;  // reads a surface's side, directly or below
};

class Graph {
 public:
  int Const(double value);
  int State(int i);
  int Param(int i);
  int Unary(Op op, int a);
  int Binary(Op op, int a, int b);
  int PowConst(int a, double exponent);
  int Side(int surface, int sense, int if_above, int otherwise);
  int IfValue(int condition, int then, int otherwise);
  int Choice(int choice, std::vector<int> values);

  // -a, written as b - a for a = a - b so that both orientations of a surface meet.
  int Negate(int a);
  // `node` with every kSide node of `surface` replaced by its branch on `side`.
  int Specialize(int node, int surface, int side);
  // `node` with every kSide node of surface `from` reading surface `to` instead.
  int RenameSurface(int node, int from, int to);
  // The nodes the roots reach (themselves included), ascending ids: an evaluation order. With
  // `side_dependent_only`, only through nodes that read a surface's side.
  std::vector<int> Reached(const std::vector<int>& roots, bool side_dependent_only) const;
  // The surfaces whose side `node` reads, ascending.
  std::vector<int> SidesRead(int node) const;
  // Whether `node` is affine in the states (exactly, by its structure); if not, `bad` is the
  // smallest non-affine term's node.
  bool IsAffine(int node, int* bad) const;

  const Node& operator[](int id) const { return nodes_[id]; }
  int size() const { return static_cast<int>(nodes_.size()); }
  bool IsConst(int id) const { return nodes_[id].op == Op::kConst; }
  double ConstValue(int id) const { return nodes_[id].value; }

 private:
  int Add(Node node);
  int Rewrite(int root, uint64_t tag, const std::function<int(const Node&, int, int)>& side);

  struct Key {
    Op op;
    int a, b, c, index;
    uint64_t value_bits;
    std::vector<int> choices;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    size_t operator()(const Key& k) const;
  };
  std::vector<Node> nodes_;
  std::unordered_map<Key, int, KeyHash> ids_;
  // Memos of Rewrite, by what it does (a tag) and then by node.
  std::unordered_map<uint64_t, std::unordered_map<int, int>> rewritten_;
};

}  // namespace nsprc::model_file
