#include "nsprc/model_file/internal/ode_expression.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <system_error>

#include "nsprc/model_file/model_builder.h"

namespace nsprc::ode {
namespace {

// Recursion of the parser (parentheses, calls, prefix operators) and of the printer (operations
// inside one another; a chain a + b + c is printed in a loop, so it counts as one level): far
// beyond what models need, well within the stack.
constexpr int kMaxNesting = 200;
constexpr int kMaxTreeDepth = 2000;

struct Builtin {
  std::string_view xpp;    // lower case
  std::string_view nsprc;  // what it is called in nsprc
  size_t arity;
};

constexpr std::array kBuiltins = {
    Builtin{"sin", "sin", 1},     Builtin{"cos", "cos", 1},   Builtin{"tan", "tan", 1},
    Builtin{"asin", "asin", 1},   Builtin{"acos", "acos", 1}, Builtin{"atan", "atan", 1},
    Builtin{"sinh", "sinh", 1},   Builtin{"cosh", "cosh", 1}, Builtin{"tanh", "tanh", 1},
    Builtin{"exp", "exp", 1},     Builtin{"ln", "log", 1},    Builtin{"log", "log", 1},
    Builtin{"log10", "log10", 1}, Builtin{"sqrt", "sqrt", 1}, Builtin{"abs", "abs", 1},
    Builtin{"heav", "heav", 1},   Builtin{"sign", "sign", 1}, Builtin{"atan2", "atan2", 2},
    Builtin{"max", "max", 2},     Builtin{"min", "min", 2},
};

struct Unsupported {
  std::string_view xpp;  // lower case
  std::string_view problem;
};

constexpr std::array kUnsupported = {
    Unsupported{"delay", "delay equations ('delay') are not supported"},
    Unsupported{"del_shft", "delay equations ('del_shft') are not supported"},
    Unsupported{"sum", "'sum(...)of(...)' is not supported"},
    Unsupported{"of", "'sum(...)of(...)' is not supported"},
    Unsupported{"ran", "random numbers ('ran') are not supported: nsprc models are deterministic"},
    Unsupported{"normal",
                "random numbers ('normal') are not supported: nsprc models are deterministic"},
    Unsupported{"poisson",
                "random numbers ('poisson') are not supported: nsprc models are deterministic"},
    Unsupported{"flr",
                "'flr' is not supported: it jumps at every integer, not on a few "
                "switching surfaces"},
    Unsupported{"mod",
                "'mod' is not supported: it jumps once a period, not on a few switching "
                "surfaces"},
    Unsupported{"shift", "'shift' (indexing into pseudo-arrays) is not supported"},
    Unsupported{"ishift", "'ishift' (indexing into pseudo-arrays) is not supported"},
    Unsupported{"int", "Volterra integrals ('int') are not supported"},
    Unsupported{"besselj", "'besselj' has no nsprc equivalent"},
    Unsupported{"bessely", "'bessely' has no nsprc equivalent"},
    Unsupported{"besseli", "'besseli' has no nsprc equivalent"},
    Unsupported{"erf", "'erf' has no nsprc equivalent"},
    Unsupported{"erfc", "'erfc' has no nsprc equivalent"},
    Unsupported{"lgamma", "'lgamma' has no nsprc equivalent"},
    Unsupported{"hom_bcs", "'hom_bcs' has no nsprc equivalent"},
};

const Builtin* FindBuiltin(std::string_view lower) {
  for (const auto& b : kBuiltins) {
    if (b.xpp == lower) return &b;
  }
  return nullptr;
}

const Unsupported* FindUnsupported(std::string_view lower) {
  for (const auto& u : kUnsupported) {
    if (u.xpp == lower) return &u;
  }
  return nullptr;
}

// XPPAUT's positional function arguments arg1 ... arg20.
bool IsPositionalArgument(std::string_view lower) {
  if (lower.size() < 4 || lower.substr(0, 3) != "arg") return false;
  return std::all_of(lower.begin() + 3, lower.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// XPPAUT's priorities (its parser's table): + - | bind alike, as do * / &, and ^ ** and the
// comparisons bind tighter than both; all are left-associative. 0: not a binary operator.
int XppLevel(const Token& token) {
  if (token.kind != TokenKind::kSymbol) return 0;
  const std::string& op = token.text;
  if (op == "+" || op == "-" || op == "|") return 4;
  if (op == "*" || op == "/" || op == "&") return 6;
  if (op == "^" || op == "**" || op == "<" || op == ">" || op == "<=" || op == ">=" || op == "==" ||
      op == "!=") {
    return 7;
  }
  return 0;
}

constexpr int kPrefixLevel = 6;  // unary minus and not, in XPPAUT's table

std::string NsprcOperator(const std::string& xpp) {
  if (xpp == "|") return "or";
  if (xpp == "&") return "and";
  if (xpp == "**") return "^";
  return xpp;
}

bool IsComparison(std::string_view op) {
  return op == "<" || op == ">" || op == "<=" || op == ">=";
}

enum class NodeKind { kNumber, kName, kCall, kNegate, kNot, kBinary, kIf };

struct Node {
  NodeKind kind = NodeKind::kNumber;
  std::string text;  // the number, name, function or nsprc operator
  std::vector<int> children;
  Pos pos;
  int depth = 1;
  bool parenthesized = false;  // written in parentheses in the .ode file
};

// How tightly a node binds when printed in nsprc (higher binds tighter). The printer puts an
// operand in parentheses when it binds less tightly than its place asks for, and wherever the
// reading could depend on a precedence that languages disagree on (unary minus against ^, a
// unary minus after a binary operator): the output then reads the same whatever the nsprc
// grammar's choices there.
constexpr int kPrimary = 100;
int Class(const Node& node) {
  switch (node.kind) {
    case NodeKind::kNumber:
    case NodeKind::kName:
    case NodeKind::kCall:
      return kPrimary;
    case NodeKind::kNegate:
      return 80;
    case NodeKind::kNot:
      return 40;
    case NodeKind::kIf:
      return 10;
    case NodeKind::kBinary:
      break;
  }
  const std::string& op = node.text;
  if (op == "^") return 90;
  if (op == "*" || op == "/") return 70;
  if (op == "+" || op == "-") return 60;
  if (IsComparison(op)) return 50;
  if (op == "and") return 30;
  return 20;  // or
}

struct OperandClasses {
  int left;
  int right;
};

OperandClasses OperandsOf(const std::string& op) {
  if (op == "^") return {kPrimary, kPrimary};
  if (op == "*" || op == "/") return {70, 90};
  if (op == "+" || op == "-") return {60, 70};
  if (IsComparison(op)) return {60, 60};
  if (op == "and") return {30, 40};
  return {20, 30};  // or
}

// Whether a binary node's left operand `left` is printed without parentheses: the chain
// a + b + c, printed in a loop rather than recursively.
bool ContinuesChain(const Node& node, const Node& left) {
  return left.kind == NodeKind::kBinary && Class(left) >= OperandsOf(node.text).left;
}

class Parser {
 public:
  Parser(Lexer& lexer, const Scope& scope, const Reporter& reporter)
      : lexer_(lexer), scope_(scope), reporter_(reporter) {}

  Expression Translate() {
    const int root = ParseBinary(0);
    if (lexer_.Peek().kind != TokenKind::kEnd)
      Fail(lexer_.Peek().pos, "unexpected " + Describe(lexer_.Peek()));
    Print(root, 0, result_.text);
    result_.primary = Class(nodes_[root]) == kPrimary;
    return std::move(result_);
  }

 private:
  // Counts the parser's recursion; refuses input nested deeper than kMaxNesting.
  class Nesting {
   public:
    Nesting(Parser& parser, Pos pos) : parser_(parser) {
      if (++parser_.nesting_ > kMaxNesting) parser_.Fail(pos, "expression nested too deeply");
    }
    ~Nesting() { --parser_.nesting_; }
    Nesting(const Nesting&) = delete;
    Nesting& operator=(const Nesting&) = delete;

   private:
    Parser& parser_;
  };

  [[noreturn]] void Fail(Pos pos, const std::string& problem) const {
    reporter_.Fail(pos, problem);
  }

  int ParseBinary(int min_level) {
    Nesting nesting(*this, lexer_.Peek().pos);
    int left = ParsePrefix();
    for (;;) {
      const Token& op = lexer_.Peek();
      const int level = XppLevel(op);
      if (level == 0 || level < min_level) return left;
      if (op.Is("==") || op.Is("!=")) {
        Fail(op.pos, Quote(op.text) +
                         " is not supported: an equality holds on a set the flow "
                         "crosses in no time");
      }
      const Token taken = lexer_.Next();
      const int right = ParseBinary(level + 1);
      left = AddBinary(taken, left, right);
    }
  }

  // A unary minus or not binds its operand's ^ and comparisons (XPPAUT's priorities).
  int ParsePrefix() {
    Nesting nesting(*this, lexer_.Peek().pos);
    const Token& token = lexer_.Peek();
    if (token.Is("-") || token.IsName("not")) {
      const Token op = lexer_.Next();
      const int operand = ParseBinary(kPrefixLevel + 1);
      return AddUnary(op.Is("-") ? NodeKind::kNegate : NodeKind::kNot, op.pos, operand);
    }
    if (token.Is("+")) {
      lexer_.Next();
      return ParseBinary(kPrefixLevel + 1);
    }
    return ParsePrimary();
  }

  int ParsePrimary() {
    const Token token = lexer_.Next();
    switch (token.kind) {
      case TokenKind::kNumber:
        return AddNumber(token);
      case TokenKind::kName:
        return ParseName(token);
      case TokenKind::kEnd:
        Fail(token.pos, "expected an expression, found the end of the line");
      case TokenKind::kSymbol:
        break;
    }
    if (!token.Is("(")) Fail(token.pos, "unexpected " + Describe(token));
    const int inner = ParseBinary(0);
    ExpectClose();
    nodes_[inner].parenthesized = true;
    return inner;
  }

  void ExpectClose() {
    if (!lexer_.Peek().Is(")"))
      Fail(lexer_.Peek().pos, "expected ')', found " + Describe(lexer_.Peek()));
    lexer_.Next();
  }

  void ExpectOpen(const std::string& after) {
    if (!lexer_.Peek().Is("(")) {
      Fail(lexer_.Peek().pos, "expected '(' after " + after + ", found " + Describe(lexer_.Peek()));
    }
    lexer_.Next();
  }

  int ParseName(const Token& token) {
    const std::string lower = ToLower(token.text);
    if (lower == "if") return ParseIf(token);
    if (lower == "then" || lower == "else") {
      Fail(token.pos, "unexpected " + Quote(token.text) + " (XPPAUT writes if(c)then(a)else(b))");
    }
    if (lower == "t") Fail(token.pos, "time 't' is not supported: nsprc models are autonomous");
    if (const Unsupported* u = FindUnsupported(lower)) Fail(token.pos, std::string(u->problem));
    if (const Builtin* b = FindBuiltin(lower))
      return ParseCall(token, std::string(b->nsprc), b->arity);
    if (lower == "pi") return AddName(token, "pi");
    if (scope_.arguments != nullptr) {
      for (const auto& argument : *scope_.arguments) {
        if (ToLower(argument) == lower) return AddName(token, argument);
      }
    }
    const Symbol* symbol = scope_.symbols->Find(lower);
    if (symbol == nullptr) {
      if (IsPositionalArgument(lower)) {
        Fail(token.pos, "XPPAUT's positional arguments (" + Quote(token.text) +
                            ") are not supported: name the function's arguments");
      }
      Fail(token.pos, "unknown name " + Quote(token.text));
    }
    if (symbol->kind == SymbolKind::kFunction) {
      if (!scope_.parameters_only.empty()) FailNotParameter(token, *symbol);
      result_.references.push_back({symbol->name, token.pos});
      return ParseCall(token, symbol->name, static_cast<size_t>(symbol->arity));
    }
    return AddSymbol(token, *symbol);
  }

  int AddSymbol(const Token& token, const Symbol& symbol) {
    if (!scope_.parameters_only.empty() && symbol.kind != SymbolKind::kParameter) {
      FailNotParameter(token, symbol);
    }
    if (symbol.kind == SymbolKind::kDefinition)
      result_.references.push_back({symbol.name, token.pos});
    return AddName(token, symbol.name);
  }

  [[noreturn]] void FailNotParameter(const Token& token, const Symbol& symbol) const {
    const char* kind = symbol.kind == SymbolKind::kState      ? "a state"
                       : symbol.kind == SymbolKind::kFunction ? "a function"
                                                              : "a definition";
    Fail(token.pos, scope_.parameters_only + " may use only numbers and parameters: " +
                        Quote(symbol.name) + " is " + kind);
  }

  int ParseCall(const Token& name, const std::string& function, size_t arity) {
    if (!lexer_.Peek().Is("(")) {
      Fail(name.pos, Quote(name.text) + " is a function: call it with " +
                         (arity == 1 ? "its argument" : "its arguments"));
    }
    lexer_.Next();
    Nesting nesting(*this, name.pos);
    Node call{NodeKind::kCall, function, {}, name.pos};
    if (!lexer_.Peek().Is(")")) {
      call.children.push_back(ParseBinary(0));
      while (lexer_.Peek().Is(",")) {
        lexer_.Next();
        call.children.push_back(ParseBinary(0));
      }
    }
    ExpectClose();
    if (call.children.size() != arity) {
      Fail(name.pos, Quote(name.text) + " takes " + std::to_string(arity) +
                         (arity == 1 ? " argument, not " : " arguments, not ") +
                         std::to_string(call.children.size()));
    }
    return Add(std::move(call));
  }

  // XPPAUT's if(c)then(a)else(b), each part in parentheses.
  int ParseIf(const Token& token) {
    Nesting nesting(*this, token.pos);
    Node node{NodeKind::kIf, "if", {}, token.pos};
    ExpectOpen("'if'");
    node.children.push_back(ParseBinary(0));
    ExpectClose();
    ExpectKeyword("then", "if(...)");
    node.children.push_back(ParseBinary(0));
    ExpectClose();
    ExpectKeyword("else", "then(...)");
    node.children.push_back(ParseBinary(0));
    ExpectClose();
    return Add(std::move(node));
  }

  void ExpectKeyword(const char* keyword, const char* after) {
    if (!lexer_.Peek().IsName(keyword)) {
      Fail(lexer_.Peek().pos, std::string("expected '") + keyword + "' after " + after +
                                  ", found " + Describe(lexer_.Peek()));
    }
    lexer_.Next();
    ExpectOpen(std::string("'") + keyword + "'");
  }

  int AddNumber(const Token& token) {
    double value = 0;
    const char* first = token.text.data();
    const auto [ptr, ec] = std::from_chars(first, first + token.text.size(), value);
    if (ec == std::errc::result_out_of_range)
      Fail(token.pos, "number " + Quote(token.text) + " is out of range");
    return Add({NodeKind::kNumber, NormalizeNumber(token.text), {}, token.pos});
  }

  // A name that is not a function.
  int AddName(const Token& token, const std::string& name) {
    if (lexer_.Peek().Is("(")) Fail(token.pos, Quote(token.text) + " is not a function");
    return Add({NodeKind::kName, name, {}, token.pos});
  }

  int AddUnary(NodeKind kind, Pos pos, int operand) {
    if (kind == NodeKind::kNegate) NoteComparisonOperand(operand, "-");
    return Add({kind, kind == NodeKind::kNegate ? "-" : "not", {operand}, pos});
  }

  int AddBinary(const Token& op, int left, int right) {
    const std::string nsprc = NsprcOperator(op.text);
    if (nsprc == "+" || nsprc == "-" || nsprc == "*" || nsprc == "/" || nsprc == "^") {
      NoteComparisonOperand(left, nsprc);
      NoteComparisonOperand(right, nsprc);
    }
    return Add({NodeKind::kBinary, nsprc, {left, right}, op.pos});
  }

  // XPPAUT reads x - 1 > 0 as x - (1 > 0): converted faithfully, and pointed out, as that is
  // rarely what was meant.
  void NoteComparisonOperand(int operand, const std::string& op) {
    const Node& node = nodes_[operand];
    if (node.kind != NodeKind::kBinary || !IsComparison(node.text) || node.parenthesized) return;
    std::string text;
    Print(operand, kPrimary, text);
    result_.notes.push_back(reporter_.Where(node.pos) +
                            ": XPPAUT's comparisons bind tighter than arithmetic: this reads as " +
                            Quote(text) + " inside '" + op + "' (add parentheses if not meant)");
  }

  // node.depth: how deep the printer recurses into it.
  int Add(Node node) {
    for (size_t i = 0; i < node.children.size(); ++i) {
      const Node& child = nodes_[node.children[i]];
      const bool chain = i == 0 && node.kind == NodeKind::kBinary && ContinuesChain(node, child);
      node.depth = std::max(node.depth, child.depth + (chain ? 0 : 1));
    }
    if (node.depth > kMaxTreeDepth)
      Fail(node.pos, "expression nested too deeply: more than " + std::to_string(kMaxTreeDepth) +
                         " operations inside one another");
    nodes_.push_back(std::move(node));
    return static_cast<int>(nodes_.size()) - 1;
  }

  void Print(int index, int min_class, std::string& out) const {
    const Node& node = nodes_[index];
    const bool wrap = Class(node) < min_class;
    if (wrap) out += '(';
    PrintBare(node, out);
    if (wrap) out += ')';
  }

  void PrintBare(const Node& node, std::string& out) const {
    switch (node.kind) {
      case NodeKind::kNumber:
      case NodeKind::kName:
        out += node.text;
        return;
      case NodeKind::kCall:
        out += node.text;
        out += '(';
        for (size_t i = 0; i < node.children.size(); ++i) {
          if (i > 0) out += ", ";
          Print(node.children[i], 20, out);
        }
        out += ')';
        return;
      case NodeKind::kNegate:
        out += '-';
        Print(node.children[0], kPrimary, out);
        return;
      case NodeKind::kNot:
        out += "not ";
        Print(node.children[0], kPrimary, out);
        return;
      case NodeKind::kIf:
        out += "if ";
        Print(node.children[0], 20, out);
        out += " then ";
        Print(node.children[1], 20, out);
        out += " else ";
        Print(node.children[2], 10, out);
        return;
      case NodeKind::kBinary:
        PrintBinary(node, out);
        return;
    }
  }

  // A chain a + b + c + ... in a loop: a flat sum of thousands of terms does not recurse.
  void PrintBinary(const Node& node, std::string& out) const {
    std::vector<const Node*> chain = {&node};
    while (ContinuesChain(*chain.back(), nodes_[chain.back()->children[0]])) {
      chain.push_back(&nodes_[chain.back()->children[0]]);
    }
    Print(chain.back()->children[0], OperandsOf(chain.back()->text).left, out);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) PrintRightOperand(**it, out);
  }

  // The operator and right operand of a binary node.
  void PrintRightOperand(const Node& node, std::string& out) const {
    const OperandClasses classes = OperandsOf(node.text);
    const bool tight = node.text == "^" || node.text == "*" || node.text == "/";
    if (!tight) out += ' ';
    out += node.text;
    if (!tight) out += ' ';
    const int right = node.children[1];
    Print(right, nodes_[right].kind == NodeKind::kNegate ? kPrimary : classes.right, out);
  }

  Lexer& lexer_;
  const Scope& scope_;
  const Reporter& reporter_;
  std::vector<Node> nodes_;
  int nesting_ = 0;
  Expression result_;
};

}  // namespace

const Symbol* SymbolTable::Find(std::string_view name) const {
  const auto it = by_lower_.find(ToLower(name));
  return it == by_lower_.end() ? nullptr : &it->second;
}

const Symbol* SymbolTable::Add(const Symbol& symbol) {
  const auto [it, added] = by_lower_.emplace(ToLower(symbol.name), symbol);
  return added ? nullptr : &it->second;
}

Expression TranslateExpression(Lexer& lexer, const Scope& scope, const Reporter& reporter) {
  return Parser(lexer, scope, reporter).Translate();
}

bool IsReservedName(std::string_view name) {
  const std::string lower = ToLower(name);
  if (FindBuiltin(lower) != nullptr || FindUnsupported(lower) != nullptr) return true;
  if (IsPositionalArgument(lower)) return true;
  // The model file's reader refuses the same names (t among them).
  return !model_file::WhyReserved(lower).empty();
}

std::string NormalizeNumber(std::string_view text) {
  std::string out;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '.') {
      if (out.empty()) out += '0';
      out += '.';
      if (i + 1 >= text.size() || text[i + 1] < '0' || text[i + 1] > '9') out += '0';
    } else {
      out += c == 'E' ? 'e' : c;
    }
  }
  return out;
}

}  // namespace nsprc::ode
