#include "nsprc/model_file/equation_parser.h"

#include <cctype>
#include <cmath>
#include <cstdio>

#include "nsprc/model/format.h"

namespace nsprc::model_file {
namespace {

struct Token {
  enum class Kind { kNumber, kName, kSymbol, kNewline, kEnd };
  Kind kind = Kind::kEnd;
  std::string text;
  double number = 0.0;
  size_t begin = 0;
  size_t end = 0;
};

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
// A dot inside a name reads an instance of a network: hip.theta.
bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; }

// Splits the text into tokens. A line break ends a statement only outside parentheses and not
// after an operator, so that long expressions can continue on the next line.
class Lexer {
 public:
  explicit Lexer(const SourceText& source) : source_(source), text_(source.text) {}

  std::vector<Token> Run() {
    std::vector<Token> tokens;
    int depth = 0;
    size_t i = 0;
    while (i < text_.size()) {
      const char c = text_[i];
      if (c == '#') {
        while (i < text_.size() && text_[i] != '\n') ++i;
        continue;
      }
      if (c == '\n') {
        if (depth == 0 && !tokens.empty() && !ContinuesAfter(tokens.back())) {
          tokens.push_back({Token::Kind::kNewline, "\n", 0.0, i, i + 1});
        }
        ++i;
        continue;
      }
      if (std::isspace(static_cast<unsigned char>(c))) {
        ++i;
        continue;
      }
      if (std::isdigit(static_cast<unsigned char>(c)) ||
          (c == '.' && i + 1 < text_.size() && std::isdigit(static_cast<unsigned char>(text_[i + 1])))) {
        tokens.push_back(Number(i));
        i = tokens.back().end;
        continue;
      }
      if (IsNameStart(c)) {
        size_t j = i;
        while (j < text_.size() && IsNameChar(text_[j])) ++j;
        tokens.push_back({Token::Kind::kName, text_.substr(i, j - i), 0.0, i, j});
        i = j;
        continue;
      }
      static const char* const kTwoChar[] = {"<=", ">=", "==", "!=", "**", "&&", "||"};
      std::string symbol(1, c);
      for (const char* two : kTwoChar) {
        if (text_.compare(i, 2, two) == 0) symbol = two;
      }
      if (symbol.size() == 1 && std::string_view("+-*/^(),<>='&|!").find(c) == std::string::npos) {
        // Beyond ASCII it is most likely part of a name (a Greek letter, a subscript).
        FailAt(source_, i,
               "unexpected character " + CharacterAt(i) +
                   (static_cast<unsigned char>(c) >= 0x80
                        ? std::string(" (names are ASCII letters, digits and _)")
                        : std::string()));
      }
      if (symbol == "(") ++depth;
      if (symbol == ")" && depth > 0) --depth;
      tokens.push_back({Token::Kind::kSymbol, symbol, 0.0, i, i + symbol.size()});
      i += symbol.size();
    }
    tokens.push_back({Token::Kind::kEnd, "", 0.0, text_.size(), text_.size()});
    return tokens;
  }

 private:
  static bool ContinuesAfter(const Token& t) {
    if (t.kind == Token::Kind::kNewline) return true;  // blank lines
    if (t.kind == Token::Kind::kName) return t.text == "and" || t.text == "or" || t.text == "not";
    return t.kind == Token::Kind::kSymbol && t.text != ")" && t.text != "'";
  }

  // The character at text_[i] for a message: quoted whole if it is UTF-8 beyond ASCII (its first
  // byte alone is not text), as U+XXXX if it is a control character (escapes can put those in).
  std::string CharacterAt(size_t i) const {
    const auto byte = static_cast<unsigned char>(text_[i]);
    if (byte < 0x20 || byte == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "U+%04X", byte);
      return code;
    }
    size_t j = i + 1;
    if (byte >= 0xc0) {
      while (j < text_.size() && (static_cast<unsigned char>(text_[j]) & 0xc0) == 0x80) ++j;
    }
    return QuoteInput(text_.substr(i, j - i));
  }

  Token Number(size_t i) const {
    size_t j = i;
    auto digits = [&] {
      while (j < text_.size() && std::isdigit(static_cast<unsigned char>(text_[j]))) ++j;
    };
    digits();
    if (j < text_.size() && text_[j] == '.') {
      ++j;
      digits();
    }
    if (j < text_.size() && (text_[j] == 'e' || text_[j] == 'E')) {
      size_t k = j + 1;
      if (k < text_.size() && (text_[k] == '+' || text_[k] == '-')) ++k;
      if (k < text_.size() && std::isdigit(static_cast<unsigned char>(text_[k]))) {
        j = k;
        digits();
      }
    }
    const std::string text = text_.substr(i, j - i);
    const ReadNumberResult read = ReadNumber(text[0] == '.' ? "0" + text : text);
    if (read.outcome != ReadNumberResult::kOk || !std::isfinite(read.value)) {
      FailAt(source_, i, "number " + QuoteInput(text) + " is out of the range of a double");
    }
    return {Token::Kind::kNumber, text, read.value, i, j};
  }

  const SourceText& source_;
  const std::string& text_;
};

class Parser {
 public:
  explicit Parser(const SourceText& source) : source_(source), tokens_(Lexer(source).Run()) {}

  std::vector<Statement> Statements() {
    std::vector<Statement> statements;
    while (true) {
      while (Peek().kind == Token::Kind::kNewline) ++at_;
      if (Peek().kind == Token::Kind::kEnd) break;
      statements.push_back(OneStatement());
      if (Peek().kind != Token::Kind::kNewline && Peek().kind != Token::Kind::kEnd) {
        Fail(Peek(), "expected the end of the statement");
      }
    }
    return statements;
  }

  Syntax WholeExpression() {
    while (Peek().kind == Token::Kind::kNewline) ++at_;
    Syntax e = Expression();
    while (Peek().kind == Token::Kind::kNewline) ++at_;
    if (Peek().kind != Token::Kind::kEnd) Fail(Peek(), "expected the end of the expression");
    return e;
  }

 private:
  const Token& Peek(int ahead = 0) const {
    const size_t i = std::min(at_ + ahead, tokens_.size() - 1);
    return tokens_[i];
  }
  bool IsSymbol(const char* s, int ahead = 0) const {
    return Peek(ahead).kind == Token::Kind::kSymbol && Peek(ahead).text == s;
  }
  bool IsWord(const char* s) const {
    return Peek().kind == Token::Kind::kName && Peek().text == s;
  }
  [[noreturn]] void Fail(const Token& t, const std::string& what) const {
    std::string found = t.kind == Token::Kind::kEnd       ? "the end of the text"
                        : t.kind == Token::Kind::kNewline ? "the end of the line"
                                                          : QuoteInput(t.text);
    FailAt(source_, t.begin, what + ", found " + found);
  }
  void Expect(const char* symbol, const char* what) {
    if (!IsSymbol(symbol)) Fail(Peek(), std::string("expected ") + what);
    ++at_;
  }

  Statement OneStatement() {
    const Token& first = Peek();
    if (first.kind != Token::Kind::kName) Fail(first, "expected a statement (x' = ..., NAME = ...)");
    Statement s;
    s.begin = first.begin;
    // dX/dt = ...
    if (first.text.size() > 1 && first.text[0] == 'd' && IsSymbol("/", 1) &&
        Peek(2).kind == Token::Kind::kName && Peek(2).text == "dt" && IsSymbol("=", 3)) {
      s.kind = Statement::Kind::kEquation;
      s.name = first.text.substr(1);
      at_ += 4;
    } else if (IsSymbol("'", 1)) {
      s.kind = Statement::Kind::kEquation;
      s.name = first.text;
      at_ += 2;
      Expect("=", "'=' after the derivative");
    } else if (IsSymbol("(", 1)) {
      s.kind = Statement::Kind::kFunction;
      s.name = first.text;
      at_ += 2;
      while (!IsSymbol(")")) {
        if (Peek().kind != Token::Kind::kName) Fail(Peek(), "expected an argument name");
        s.parameters.push_back(Peek().text);
        ++at_;
        if (!IsSymbol(")")) Expect(",", "',' or ')' in the argument list");
      }
      ++at_;
      Expect("=", "'=' after the argument list");
    } else {
      s.kind = Statement::Kind::kDefinition;
      s.name = first.text;
      ++at_;
      Expect("=", "'=' (statements are x' = ..., NAME = ... or NAME(a, b) = ...)");
    }
    s.body = Expression();
    return s;
  }

  // Guards every recursive rule: nesting deeper than kMaxNesting is an error, not a crash.
  struct Depth {
    Depth(Parser& p, const Token& at) : parser(p) {
      if (++parser.depth_ > kMaxNesting) parser.Fail(at, "expression nested too deeply");
    }
    ~Depth() { --parser.depth_; }
    Parser& parser;
  };

  // The arguments of a node, moved in: a braced list would copy them, and a long sum's left
  // operand is the whole sum so far (copying it made parsing quadratic in the number of terms).
  template <class... Operands>
  static std::vector<Syntax> Args(Operands&&... operands) {
    std::vector<Syntax> args;
    args.reserve(sizeof...(operands));
    (args.push_back(std::move(operands)), ...);
    return args;
  }

  Syntax Node(Syntax::Kind kind, std::string name, std::vector<Syntax> args, size_t begin,
              size_t end) {
    Syntax s;
    s.kind = kind;
    s.name = std::move(name);
    s.args = std::move(args);
    s.begin = begin;
    s.end = end;
    return s;
  }

  Syntax Expression() {
    Depth depth(*this, Peek());
    if (IsWord("if")) {
      const size_t begin = Peek().begin;
      ++at_;
      Syntax condition = Expression();
      if (!IsWord("then")) Fail(Peek(), "expected 'then'");
      ++at_;
      Syntax then = Expression();
      if (!IsWord("else")) Fail(Peek(), "expected 'else' (every if needs one)");
      ++at_;
      Syntax otherwise = Expression();
      const size_t end = otherwise.end;
      return Node(Syntax::Kind::kIf, "if",
                  Args(std::move(condition), std::move(then), std::move(otherwise)), begin, end);
    }
    return Or();
  }

  template <class Next>
  Syntax LeftAssociative(Next next, std::initializer_list<std::pair<const char*, const char*>> ops) {
    Syntax left = (this->*next)();
    while (true) {
      const char* name = nullptr;
      for (const auto& [token, op] : ops) {
        if (IsSymbol(token) || IsWord(token)) name = op;
      }
      if (name == nullptr) return left;
      ++at_;
      Depth depth(*this, Peek());
      Syntax right = (this->*next)();
      const size_t begin = left.begin;
      const size_t end = right.end;
      left = Node(Syntax::Kind::kBinary, name, Args(std::move(left), std::move(right)), begin, end);
    }
  }

  Syntax Or() { return LeftAssociative(&Parser::And, {{"or", "or"}, {"|", "or"}, {"||", "or"}}); }
  Syntax And() { return LeftAssociative(&Parser::Not, {{"and", "and"}, {"&", "and"}, {"&&", "and"}}); }

  Syntax Not() {
    if (IsWord("not") || IsSymbol("!")) {
      const size_t begin = Peek().begin;
      ++at_;
      Depth depth(*this, Peek());
      Syntax operand = Not();
      const size_t end = operand.end;
      return Node(Syntax::Kind::kUnary, "not", Args(std::move(operand)), begin, end);
    }
    return Comparison();
  }

  Syntax Comparison() {
    Syntax left = Sum();
    for (const char* op : {"<", "<=", ">", ">=", "==", "!="}) {
      if (!IsSymbol(op)) continue;
      if (op[0] == '=' || op[0] == '!') {
        Fail(Peek(), "'==' and '!=' hold on a set the flow crosses in no time: compare with <, <=, "
                     "> or >=");
      }
      ++at_;
      Syntax right = Sum();
      if (IsSymbol("<") || IsSymbol("<=") || IsSymbol(">") || IsSymbol(">=")) {
        Fail(Peek(), "comparisons do not chain: write a < b and b < c");
      }
      const size_t begin = left.begin;
      const size_t end = right.end;
      return Node(Syntax::Kind::kBinary, op, Args(std::move(left), std::move(right)), begin, end);
    }
    return left;
  }

  Syntax Sum() { return LeftAssociative(&Parser::Product, {{"+", "+"}, {"-", "-"}}); }
  Syntax Product() { return LeftAssociative(&Parser::Unary, {{"*", "*"}, {"/", "/"}}); }

  Syntax Unary() {
    if (IsSymbol("-") || IsSymbol("+")) {
      const bool negate = IsSymbol("-");
      const size_t begin = Peek().begin;
      ++at_;
      Depth depth(*this, Peek());
      Syntax operand = Unary();
      if (!negate) return operand;
      const size_t end = operand.end;
      return Node(Syntax::Kind::kUnary, "-", Args(std::move(operand)), begin, end);
    }
    return Power();
  }

  // a ^ b ^ c = a ^ (b ^ c); -a ^ 2 = -(a ^ 2); a ^ -b is allowed.
  Syntax Power() {
    Syntax base = Primary();
    if (!IsSymbol("^") && !IsSymbol("**")) return base;
    ++at_;
    Depth depth(*this, Peek());
    Syntax exponent = Unary();
    const size_t begin = base.begin;
    const size_t end = exponent.end;
    return Node(Syntax::Kind::kBinary, "^", Args(std::move(base), std::move(exponent)), begin, end);
  }

  Syntax Primary() {
    const Token& t = Peek();
    if (t.kind == Token::Kind::kNumber) {
      ++at_;
      Syntax s = Node(Syntax::Kind::kNumber, t.text, {}, t.begin, t.end);
      s.number = t.number;
      return s;
    }
    if (IsSymbol("(")) {
      ++at_;
      Syntax inner = Expression();
      if (!IsSymbol(")")) Fail(Peek(), "expected ')'");
      // The text of a parenthesised operand keeps its parentheses: surfaces are named by their
      // text, and "(1 + a)/2" cut to "1 + a)/2" would be a wrong name.
      inner.begin = t.begin;
      inner.end = Peek().end;
      ++at_;
      return inner;
    }
    if (t.kind == Token::Kind::kName) {
      for (const char* word : {"then", "else", "and", "or"}) {
        if (t.text == word) Fail(t, "expected a value");
      }
      if (t.text == "if") return Expression();
      ++at_;
      if (!IsSymbol("(")) return Node(Syntax::Kind::kName, t.text, {}, t.begin, t.end);
      ++at_;
      std::vector<Syntax> args;
      while (!IsSymbol(")")) {
        args.push_back(Expression());
        if (!IsSymbol(")")) Expect(",", "',' or ')' in the arguments");
      }
      const size_t end = Peek().end;
      ++at_;
      return Node(Syntax::Kind::kCall, t.text, std::move(args), t.begin, end);
    }
    Fail(t, "expected a value");
  }

  const SourceText& source_;
  std::vector<Token> tokens_;
  size_t at_ = 0;
  int depth_ = 0;
};

}  // namespace

Syntax::~Syntax() {
  std::vector<Syntax> pending = std::move(args);
  while (!pending.empty()) {
    Syntax last = std::move(pending.back());
    pending.pop_back();
    for (Syntax& arg : last.args) pending.push_back(std::move(arg));
    last.args.clear();  // its arguments are moved out: releasing it recurses no further
  }
}

std::vector<Statement> ParseEquations(const SourceText& source) {
  return Parser(source).Statements();
}

Syntax ParseExpression(const SourceText& source) { return Parser(source).WholeExpression(); }

}  // namespace nsprc::model_file
