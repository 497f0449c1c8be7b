#include "nsprc/model_file/graph_text.h"

#include "nsprc/model/format.h"

namespace nsprc::model_file {
namespace {

constexpr int kDeepest = 12;     // nodes below this depth print as "..."
constexpr size_t kLongest = 160;  // characters

const char* FunctionName(Op op) {
  switch (op) {
    case Op::kExp: return "exp";
    case Op::kLog: return "log";
    case Op::kLog10: return "log10";
    case Op::kSqrt: return "sqrt";
    case Op::kSin: return "sin";
    case Op::kCos: return "cos";
    case Op::kTan: return "tan";
    case Op::kAsin: return "asin";
    case Op::kAcos: return "acos";
    case Op::kAtan: return "atan";
    case Op::kAtan2: return "atan2";
    case Op::kSinh: return "sinh";
    case Op::kCosh: return "cosh";
    case Op::kTanh: return "tanh";
    case Op::kAbsValue: return "abs";
    default: return "?";
  }
}

// Binding strength, for parentheses: sums 1, products 2, powers and negation 3, atoms 4.
int Strength(Op op) {
  switch (op) {
    case Op::kAdd: case Op::kSub: return 1;
    case Op::kMul: case Op::kDiv: return 2;
    case Op::kNeg: case Op::kPowConst: case Op::kPow: return 3;
    default: return 4;
  }
}

class Printer {
 public:
  Printer(const Graph& g, const ModelSpec& spec) : g_(g), spec_(spec) {}

  std::string Text(int id, int depth) {
    if (depth > kDeepest) return "...";
    const Node& n = g_[id];
    auto child = [&](int c, int need) {
      std::string t = Text(c, depth + 1);
      if (Strength(g_[c].op) >= need) return t;
      std::string wrapped(1, '(');
      wrapped += t;
      wrapped += ')';
      return wrapped;
    };
    switch (n.op) {
      case Op::kConst: return FormatNumber(n.value);
      case Op::kState: return spec_.states[n.index].name;
      case Op::kParam: return spec_.parameters[n.index].name;
      case Op::kAdd: return child(n.a, 1) + " + " + child(n.b, 1);
      case Op::kSub: return child(n.a, 1) + " - " + child(n.b, 2);
      case Op::kMul: return child(n.a, 2) + "*" + child(n.b, 2);
      case Op::kDiv: return child(n.a, 2) + "/" + child(n.b, 3);
      case Op::kNeg: {
        std::string t(1, '-');  // appended: GCC 12 warns falsely on "-" + text
        t += child(n.a, 3);
        return t;
      }
      case Op::kPowConst: return child(n.a, 4) + "^" + FormatNumber(n.value);
      case Op::kPow: return child(n.a, 4) + "^" + child(n.b, 4);
      case Op::kAtan2: return "atan2(" + Text(n.a, depth + 1) + ", " + Text(n.b, depth + 1) + ")";
      case Op::kSide: {
        const std::string side = n.value > 0 ? "above" : "below";
        return "(if " + spec_.surfaces[n.index].name + " is " + side + " then " +
               Text(n.a, depth + 1) + " else " + Text(n.b, depth + 1) + ")";
      }
      case Op::kIfValue:
        return "(if " + Text(n.a, depth + 1) + " >= 0 then " + Text(n.b, depth + 1) + " else " +
               Text(n.c, depth + 1) + ")";
      case Op::kChoice: {
        const ChoiceInfo& c = spec_.choices[n.index];
        std::string t = "(" + c.name + ": ";
        for (size_t v = 0; v < n.choices.size(); ++v) {
          t += (v ? "; " : "") + c.values[v] + " -> " + Text(n.choices[v], depth + 1);
        }
        return t + ")";
      }
      default: return std::string(FunctionName(n.op)) + "(" + Text(n.a, depth + 1) + ")";
    }
  }

 private:
  const Graph& g_;
  const ModelSpec& spec_;
};

}  // namespace

std::string GraphText(const Graph& graph, int node, const ModelSpec& spec) {
  std::string text = Printer(graph, spec).Text(node, 0);
  if (text.size() > kLongest) text = text.substr(0, kLongest - 3) + "...";
  return text;
}

}  // namespace nsprc::model_file
