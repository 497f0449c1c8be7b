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

  // The text of node `id` at `depth`. Below kDeepest, and once what has been printed is longer
  // than the whole may be (it is cut to kLongest), nodes print as "...": a node may be shared by
  // many others, and printing it in full for each took time exponential in the depth. The parts
  // of a node are printed left to right, so that the text before the cut is the full text's.
  std::string Text(int id, int depth) {
    if (depth > kDeepest || printed_ > kLongest) return Counted("...");
    const Node& n = g_[id];
    auto child = [&](int c, int need) {
      std::string t = Text(c, depth + 1);
      if (Strength(g_[c].op) >= need) return t;
      std::string wrapped(1, '(');
      wrapped += t;
      wrapped += ')';
      return wrapped;
    };
    auto two = [&](std::string a, const char* between, std::string b) {
      a += between;
      a += b;
      return a;
    };
    switch (n.op) {
      case Op::kConst: return Counted(FormatNumber(n.value));
      case Op::kState: return Counted(spec_.states[n.index].name);
      case Op::kParam: return Counted(spec_.parameters[n.index].name);
      // A negative constant added or subtracted flips the sign: "v + 1", not "v - -1".
      case Op::kAdd: {
        std::string a = child(n.a, 1);
        if (NegativeConstant(n.b)) return two(std::move(a), " - ", Negated(n.b));
        return two(std::move(a), " + ", child(n.b, 1));
      }
      case Op::kSub: {
        std::string a = child(n.a, 1);
        if (NegativeConstant(n.b)) return two(std::move(a), " + ", Negated(n.b));
        return two(std::move(a), " - ", child(n.b, 2));
      }
      case Op::kMul: {
        std::string a = child(n.a, 2);
        return two(std::move(a), "*", child(n.b, 2));
      }
      case Op::kDiv: {
        std::string a = child(n.a, 2);
        return two(std::move(a), "/", child(n.b, 3));
      }
      case Op::kNeg: {
        std::string t(1, '-');  // appended: GCC 12 warns falsely on "-" + text
        t += child(n.a, 3);
        return t;
      }
      case Op::kPowConst: return two(child(n.a, 4), "^", FormatNumber(n.value));
      case Op::kPow: {
        std::string a = child(n.a, 4);
        return two(std::move(a), "^", child(n.b, 4));
      }
      case Op::kAtan2: {
        std::string t = "atan2(" + Text(n.a, depth + 1);
        t += ", ";
        t += Text(n.b, depth + 1);
        return t + ")";
      }
      case Op::kSide: {
        std::string t = "(if " + Counted(spec_.surfaces[n.index].name);
        t += n.value > 0 ? " is above then " : " is below then ";
        t += Text(n.a, depth + 1);
        t += " else ";
        t += Text(n.b, depth + 1);
        return t + ")";
      }
      case Op::kIfValue: {
        std::string t = "(if " + Text(n.a, depth + 1);
        t += " >= 0 then ";
        t += Text(n.b, depth + 1);
        t += " else ";
        t += Text(n.c, depth + 1);
        return t + ")";
      }
      case Op::kChoice: {
        const ChoiceInfo& c = spec_.choices[n.index];
        std::string t(1, '(');  // appended: GCC 12 warns falsely on "(" + text
        t += Counted(c.name);
        t += ": ";
        for (size_t v = 0; v < n.choices.size(); ++v) {
          if (v > 0) t += "; ";
          t += Counted(c.values[v]);
          t += " -> ";
          t += Text(n.choices[v], depth + 1);
        }
        return t + ")";
      }
      default: return std::string(FunctionName(n.op)) + "(" + Text(n.a, depth + 1) + ")";
    }
  }

 private:
  bool NegativeConstant(int id) const { return g_[id].op == Op::kConst && g_[id].value < 0; }
  std::string Negated(int id) { return Counted(FormatNumber(-g_[id].value)); }

  // `text`, counted as printed.
  std::string Counted(std::string text) {
    printed_ += text.size();
    return text;
  }

  const Graph& g_;
  const ModelSpec& spec_;
  size_t printed_ = 0;
};

}  // namespace

std::string GraphText(const Graph& graph, int node, const ModelSpec& spec) {
  std::string text = Printer(graph, spec).Text(node, 0);
  if (text.size() > kLongest) text = text.substr(0, kLongest - 3) + "...";
  return text;
}

}  // namespace nsprc::model_file
