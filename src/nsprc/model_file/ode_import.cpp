#include "nsprc/model_file/ode_import.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <system_error>
#include <tuple>
#include <utility>

#include "nsprc/model/errors.h"
#include "nsprc/model_file/internal/ode_expression.h"
#include "nsprc/model_file/internal/ode_lexer.h"
#include "nsprc/model_file/internal/toml_text.h"
#include "nsprc/model_file/model_file_reader.h"

namespace nsprc {
namespace {

using ode::Describe;
using ode::Expression;
using ode::Lexer;
using ode::LogicalLine;
using ode::Pos;
using ode::Quote;
using ode::Reference;
using ode::Symbol;
using ode::SymbolKind;
using ode::Token;
using ode::TokenKind;
using ode::ToLower;

constexpr double kXppTotal = 20;  // XPPAUT's default integration length
constexpr size_t kMaxCycleNames = 8;

// Where a right-hand side starts: a logical line and an offset in its text.
struct Source {
  size_t line = 0;
  size_t offset = 0;
};

enum class DefinitionKind { kFixed, kAux, kNumber, kDerived, kFunction };

struct Definition {
  DefinitionKind kind = DefinitionKind::kFixed;
  std::string name;
  Pos pos;
  std::vector<std::string> arguments;  // a function's
  Source source;                       // the right-hand side (none for a number)
  std::string text;                    // the right-hand side in nsprc (a number's value)
  std::vector<Reference> references;
};

struct Equation {
  std::string name;
  Pos pos;
  Source source;
  std::string text;
};

struct Parameter {
  std::string name;
  double value = 0;
};

struct InitialValue {
  std::string name;  // as written
  Pos pos;
  std::string text;  // a number, or the translated expression
  double value = 0;  // of a number
  bool expression = false;
  bool primary = true;
  Source source;  // of an expression
};

// global SIGN CONDITION {STATE=EXPR;...}: a reset where CONDITION crosses zero (SIGN 1: rising,
// -1: falling). Its expressions are pieces of the line, each read as a line of its own.
struct Reset {
  Pos pos;
  int direction = 1;
  Source guard_source;
  const LogicalLine* guard_line = nullptr;
  std::string guard;
  struct Assignment {
    std::string state;  // as written
    Pos pos;
    Source source;
    const LogicalLine* line = nullptr;
    std::string text;
    std::vector<Reference> references;  // definitions and functions it uses
  };
  std::vector<Assignment> assignments;
};

enum class Command { kParameters, kNumber, kInit, kAux, kGlobal, kDone, kIgnored, kRefused };

struct CommandWord {
  std::string_view word;  // any non-empty prefix of it is the command (XPPAUT abbreviates)
  Command command;
  std::string_view problem = {};  // why it is refused or ignored
};

constexpr std::string_view kNoBoundary = "boundary conditions ('bdry') are not supported";
constexpr std::array kCommands = {
    CommandWord{"parameters", Command::kParameters},
    CommandWord{"params", Command::kParameters},
    CommandWord{"number", Command::kNumber},
    CommandWord{"numbers", Command::kNumber},
    CommandWord{"initial", Command::kInit},
    CommandWord{"auxiliary", Command::kAux},
    CommandWord{"done", Command::kDone},
    CommandWord{"markov", Command::kRefused, "Markov variables ('markov') are not supported"},
    CommandWord{"wiener", Command::kRefused,
                "noise ('wiener') is not supported: nsprc models are deterministic"},
    CommandWord{"table", Command::kRefused, "tables ('table') are not supported"},
    CommandWord{"bndry", Command::kRefused, kNoBoundary},
    CommandWord{"bdry", Command::kRefused, kNoBoundary},
    CommandWord{"boundary", Command::kRefused, kNoBoundary},
    CommandWord{"global", Command::kGlobal},
    CommandWord{"volterra", Command::kRefused, "Volterra equations ('volt') are not supported"},
    CommandWord{"special", Command::kRefused,
                "'special' (network and convolution functions) is not supported"},
    CommandWord{"set", Command::kRefused, "named sets of values ('set') are not supported"},
    CommandWord{"export", Command::kRefused, "exported C functions ('export') are not supported"},
    CommandWord{"options", Command::kIgnored, "an options file of XPPAUT's numerics and plots"},
    CommandWord{"only", Command::kIgnored, "the outputs of XPPAUT's silent mode"},
};

const CommandWord* FindCommand(const std::string& lower) {
  for (const auto& c : kCommands) {
    if (lower.size() <= c.word.size() && c.word.substr(0, lower.size()) == lower) return &c;
  }
  return nullptr;
}

const char* KindName(SymbolKind kind) {
  switch (kind) {
    case SymbolKind::kState:
      return "a state";
    case SymbolKind::kParameter:
      return "a parameter";
    case SymbolKind::kDefinition:
      return "a definition";
    case SymbolKind::kFunction:
      return "a function";
  }
  return "";
}

bool IsValidModelName(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(),
                                      [](char c) { return ode::IsNameChar(c) || c == '-'; });
}

// A number written in full, or nothing (a sign may lead; no blanks).
bool ParseNumber(std::string_view text, double* value) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

std::string Line(Pos pos) { return "line " + std::to_string(pos.line); }

class Importer {
 public:
  Importer(std::string_view text, const std::string& file_name, const std::string& model_name)
      : reporter_(file_name),
        file_name_(file_name),
        model_name_(model_name),
        lines_(ode::SplitLogicalLines(text)) {}

  OdeImport Run() {
    if (!IsValidModelName(model_name_)) {
      throw InputError("invalid model name " + Quote(model_name_) +
                       ": use letters, digits, '-' and '_'");
    }
    ReadStatements();
    if (equations_.empty()) Fail({1, 1}, "no differential equations (x'=... or dx/dt=...)");
    CheckInitialValues();
    CheckResets();
    TranslateExpressions();
    SequenceAssignments();
    CheckCycles();
    AddClosingNotes();
    OdeImport out;
    out.toml = Toml();
    out.notes = notes_;
    out.origins = Origins(out.toml);
    return out;
  }

 private:
  [[noreturn]] void Fail(Pos pos, const std::string& problem) const {
    reporter_.Fail(pos, problem);
  }
  void Note(Pos pos, const std::string& text) {
    notes_.push_back(reporter_.Where(pos) + ": " + text);
  }

  // ---- statements (first pass: what is declared where) ----

  void ReadStatements() {
    for (size_t i = 0; i < lines_.size(); ++i) {
      if (!ReadLine(i)) return;  // done
    }
  }

  // Returns false at "done".
  bool ReadLine(size_t index) {
    const LogicalLine& line = lines_[index];
    size_t i = 0;
    while (i < line.text.size() && ode::IsBlank(line.text[i])) ++i;
    if (i == line.text.size()) return true;
    switch (line.text[i]) {
      case '#':
        if (ToLower(std::string_view(line.text).substr(i + 1, 7)) == "include") {
          Fail(line.pos[i],
               "include files ('#include') are not supported: paste the file in place");
        }
        return true;
      case '"':  // a comment XPPAUT shows in a window
        return true;
      case '@':
        ReadOptions(line, i + 1);
        return true;
      case '%':
        Fail(line.pos[i], "array blocks ('%[1..n]') are not supported");
      default:
        return ReadStatement(index, i);
    }
  }

  // A statement made of tokens, from line[index] at `offset`; false at "done".
  bool ReadStatement(size_t index, size_t offset) {
    Lexer lexer(lines_[index], reporter_, offset);
    if (lexer.Peek().Is("!")) {
      lexer.Next();
      ReadNamedExpression(lexer, index, DefinitionKind::kDerived, "'!'");
      return true;
    }
    const Token first = lexer.Next();
    if (first.kind == TokenKind::kNumber && first.text == "0" && lexer.Peek().Is("=")) {
      Fail(first.pos, "algebraic equations ('0=...') are not supported");
    }
    if (first.kind != TokenKind::kName) {
      Fail(first.pos, "expected a statement, found " + Describe(first));
    }
    // As in XPPAUT, a first word followed by something other than = ' ( / is a keyword.
    const char next = lexer.NextChar();
    if (next == '=' || next == '\'' || next == '(' || next == '[' || next == '/') {
      ReadEquation(lexer, first, index);
      return true;
    }
    return ReadCommand(lexer, first, index);
  }

  // x'=..., dx/dt=..., x(0)=..., f(a,b)=..., name=...
  void ReadEquation(Lexer& lexer, const Token& name, size_t index) {
    const Token& next = lexer.Peek();
    if (next.Is("'")) {
      lexer.Next();
      ExpectEquals(lexer, Quote(name.text + "'"));
      AddEquation(name, {index, lexer.offset()});
    } else if (next.Is("/")) {
      ReadDerivative(lexer, name, index);
    } else if (next.Is("(")) {
      ReadParenthesized(lexer, name, index);
    } else {
      ExpectEquals(lexer, Quote(name.text));
      Declare(name, SymbolKind::kDefinition);
      definitions_.push_back(
          {DefinitionKind::kFixed, name.text, name.pos, {}, {index, lexer.offset()}});
    }
  }

  void ReadDerivative(Lexer& lexer, const Token& name, size_t index) {
    lexer.Next();  // '/'
    const Token dt = lexer.Next();
    if (name.text.size() < 2 || ToLower(name.text.substr(0, 1)) != "d" || !dt.IsName("dt")) {
      Fail(name.pos, "expected dX/dt=... or a definition NAME=...");
    }
    ExpectEquals(lexer, Quote(name.text + "/" + dt.text));
    Token state = name;
    state.text = name.text.substr(1);
    state.pos = lexer.PosAt(name.offset + 1);
    AddEquation(state, {index, lexer.offset()});
  }

  // x(0)=... (an initial value) or f(a,b)=... (a function); x(t)=... and x(t+1)=... are refused.
  void ReadParenthesized(Lexer& lexer, const Token& name, size_t index) {
    lexer.Next();  // '('
    const Token& inside = lexer.Peek();
    if (inside.kind == TokenKind::kNumber && inside.text == "0") {
      lexer.Next();
      lexer.Expect(")", "expected ')' after " + Quote(name.text + "(0"));
      ExpectEquals(lexer, Quote(name.text + "(0)"));
      InitialValue init{name.text, name.pos};
      if (!ReadsOnlyNumber(lexer, &init)) {
        init.expression = true;
        init.source = {index, lexer.offset()};
      }
      inits_.push_back(std::move(init));
      return;
    }
    if (inside.IsName("t")) {
      const Token t = lexer.Next();
      if (lexer.Peek().Is("+")) {
        Fail(t.pos,
             "difference equations (" + Quote(name.text + "(t+1)=...") + ") are not supported");
      }
      Fail(t.pos, Quote(name.text + "(t)=...") +
                      " (a Volterra equation or a function of time) is not supported: nsprc "
                      "models are autonomous");
    }
    std::vector<std::string> arguments = ReadArguments(lexer, name);
    ExpectEquals(lexer, Quote(name.text + "(...)"));
    Declare(name, SymbolKind::kFunction, static_cast<int>(arguments.size()));
    definitions_.push_back({DefinitionKind::kFunction,
                            name.text,
                            name.pos,
                            std::move(arguments),
                            {index, lexer.offset()}});
  }

  std::vector<std::string> ReadArguments(Lexer& lexer, const Token& function) {
    std::vector<std::string> arguments;
    for (;;) {
      const Token argument = lexer.Next();
      if (argument.kind != TokenKind::kName) {
        Fail(argument.pos, "expected the name of an argument, found " + Describe(argument));
      }
      CheckName(argument);
      for (const auto& other : arguments) {
        if (ToLower(other) == ToLower(argument.text)) {
          Fail(argument.pos, "argument " + Quote(argument.text) + " appears twice");
        }
      }
      arguments.push_back(argument.text);
      const Token separator = lexer.Next();
      if (separator.Is(")")) return arguments;
      if (!separator.Is(",")) {
        Fail(separator.pos, "expected ',' or ')' in the arguments of " + Quote(function.text) +
                                ", found " + Describe(separator));
      }
    }
  }

  bool ReadCommand(Lexer& lexer, const Token& word, size_t index) {
    const CommandWord* command = FindCommand(ToLower(word.text));
    if (command == nullptr) Fail(word.pos, "unknown statement " + Quote(word.text));
    switch (command->command) {
      case Command::kParameters:
      case Command::kNumber:
      case Command::kInit:
        ReadList(lexer, command->command, word);
        return true;
      case Command::kAux:
        ReadNamedExpression(lexer, index, DefinitionKind::kAux, Quote(word.text));
        return true;
      case Command::kGlobal:
        ReadGlobal(lexer, word, index);
        return true;
      case Command::kDone:
        return false;
      case Command::kIgnored:
        Note(word.pos, Quote(word.text) + " ignored (" + std::string(command->problem) + ")");
        return true;
      case Command::kRefused:
        break;
    }
    Fail(word.pos, std::string(command->problem));
  }

  // The characters [begin, end) of `line` as a line of their own, each keeping its place.
  const LogicalLine* Piece(const LogicalLine& line, size_t begin, size_t end) {
    LogicalLine piece;
    piece.text = line.text.substr(begin, end - begin);
    piece.pos.assign(line.pos.begin() + begin, line.pos.begin() + end + 1);
    pieces_.push_back(std::move(piece));
    return &pieces_.back();
  }

  // global SIGN CONDITION {STATE=EXPR;STATE=EXPR}
  void ReadGlobal(Lexer& lexer, const Token& word, size_t index) {
    const LogicalLine& line = lines_[index];
    Reset reset;
    reset.pos = word.pos;
    Token sign = lexer.Next();
    const bool negative = sign.Is("-");
    if (negative) sign = lexer.Next();
    if (sign.kind != TokenKind::kNumber || (sign.text != "1" && sign.text != "0")) {
      Fail(sign.pos, "expected the direction of 'global', 1 (rising) or -1 (falling), found " +
                         Describe(sign));
    }
    if (sign.text == "0") {
      Fail(sign.pos, "'global 0' (a reset at crossings both ways) is not supported: give 1 "
                     "(rising) or -1 (falling)");
    }
    reset.direction = negative ? -1 : 1;
    size_t start = lexer.offset();
    while (start < line.text.size() && ode::IsBlank(line.text[start])) ++start;
    // The condition may be braced too: global 1 {v-vth} {v=0}.
    size_t guard_end = std::string::npos;
    if (start < line.text.size() && line.text[start] == '{') {
      guard_end = line.text.find('}', start);
      if (guard_end == std::string::npos) Fail(line.pos[start], "'{' of 'global' is never closed");
      ++start;
    }
    const size_t open = line.text.find('{', guard_end == std::string::npos ? start : guard_end);
    if (open == std::string::npos) {
      Fail(word.pos, "expected 'global SIGN CONDITION {STATE=EXPR;...}'");
    }
    const size_t close = line.text.find('}', open);
    if (close == std::string::npos) Fail(line.pos[open], "'{' of 'global' is never closed");
    for (size_t i = close + 1; i < line.text.size() && line.text[i] != '#'; ++i) {
      if (!ode::IsBlank(line.text[i])) Fail(line.pos[i], "unexpected text after 'global {...}'");
    }
    if (guard_end != std::string::npos) {
      for (size_t i = guard_end + 1; i < open; ++i) {
        if (!ode::IsBlank(line.text[i])) {
          Fail(line.pos[i], "unexpected text between the braced condition and the assignments");
        }
      }
    }
    reset.guard_source = {index, start};
    reset.guard_line = Piece(line, start, guard_end == std::string::npos ? open : guard_end);
    for (size_t begin = open + 1; begin < close;) {
      size_t end = line.text.find(';', begin);
      if (end == std::string::npos || end > close) end = close;
      const size_t equals = line.text.find('=', begin);
      size_t name_begin = begin;
      while (name_begin < end && ode::IsBlank(line.text[name_begin])) ++name_begin;
      if (name_begin == end) {  // an empty assignment, as in {v=0;}
        begin = end + 1;
        continue;
      }
      if (equals == std::string::npos || equals > end) {
        Fail(line.pos[name_begin], "each assignment of 'global' is STATE=EXPR");
      }
      size_t name_end = equals;
      while (name_end > name_begin && ode::IsBlank(line.text[name_end - 1])) --name_end;
      reset.assignments.push_back({line.text.substr(name_begin, name_end - name_begin),
                                   line.pos[name_begin], Source{index, equals + 1},
                                   Piece(line, equals + 1, end), ""});
      begin = end + 1;
    }
    if (reset.assignments.empty()) Fail(line.pos[open], "'global' assigns nothing");
    resets_.push_back(std::move(reset));
  }

  // A global's assignments set states: each is one, once.
  void CheckResets() {
    for (Reset& r : resets_) {
      std::vector<std::string> seen;
      for (Reset::Assignment& a : r.assignments) {
        const auto equation = std::find_if(equations_.begin(), equations_.end(), [&](const Equation& e) {
          return ToLower(e.name) == ToLower(a.state);
        });
        if (equation == equations_.end()) {
          Fail(a.pos, "'global' sets " + Quote(a.state) + ", which is not a state");
        }
        a.state = equation->name;
        if (std::find(seen.begin(), seen.end(), a.state) != seen.end()) {
          Fail(a.pos, "'global' sets " + Quote(a.state) + " twice");
        }
        seen.push_back(a.state);
      }
    }
  }

  // par a=1, b=2 / number c=3 / init x=1 y=2: commas or blanks between items.
  void ReadList(Lexer& lexer, Command command, const Token& word) {
    for (;;) {
      while (lexer.Peek().Is(",")) lexer.Next();
      if (lexer.Peek().kind == TokenKind::kEnd) return;
      const Token name = lexer.Next();
      if (name.kind != TokenKind::kName) {
        Fail(name.pos,
             "expected a name in the " + Quote(word.text) + " list, found " + Describe(name));
      }
      double value = 0;
      std::string text = "0";
      if (lexer.Peek().Is("=")) {
        lexer.Next();
        text = ReadValue(lexer, &value);
      } else if (command == Command::kParameters) {
        Note(name.pos, "parameter " + Quote(name.text) + " has no value: 0 (XPPAUT's default)");
      } else {
        Fail(lexer.Peek().pos, "expected '=' and a value after " + Quote(name.text) + ", found " +
                                   Describe(lexer.Peek()));
      }
      AddListItem(command, name, text, value);
    }
  }

  void AddListItem(Command command, const Token& name, const std::string& text, double value) {
    if (command == Command::kParameters) {
      Declare(name, SymbolKind::kParameter);
      parameters_.push_back({name.text, value});
    } else if (command == Command::kNumber) {
      Declare(name, SymbolKind::kDefinition);
      definitions_.push_back({DefinitionKind::kNumber, name.text, name.pos, {}, {}, text});
    } else {
      inits_.push_back({name.text, name.pos, text, value});
    }
  }

  // Reads a number, perhaps signed: its text as nsprc writes it and its value. False if there is
  // none or it is out of range; `number` is then the token found instead.
  static bool ReadSignedNumber(Lexer& lexer, std::string* text, double* value, Token* number) {
    std::string sign;
    if (lexer.Peek().Is("-") || lexer.Peek().Is("+")) sign = lexer.Next().text == "-" ? "-" : "";
    *number = lexer.Next();
    if (number->kind != TokenKind::kNumber || !ParseNumber(number->text, value)) return false;
    if (sign == "-") *value = -*value;
    *text = sign + ode::NormalizeNumber(number->text);
    return true;
  }

  // A list's value: XPPAUT's lists take numbers only.
  std::string ReadValue(Lexer& lexer, double* value) const {
    std::string text;
    Token number;
    if (!ReadSignedNumber(lexer, &text, value, &number)) {
      if (number.kind != TokenKind::kNumber)
        Fail(number.pos, "expected a number, found " + Describe(number));
      Fail(number.pos, "number " + Quote(number.text) + " is out of range");
    }
    return text;
  }

  // Whether the rest of the line is a number, perhaps signed, which `init` then holds.
  static bool ReadsOnlyNumber(const Lexer& lexer, InitialValue* init) {
    Lexer probe = lexer;
    Token number;
    return ReadSignedNumber(probe, &init->text, &init->value, &number) &&
           probe.Peek().kind == TokenKind::kEnd;
  }

  // aux name=... and !name=...
  void ReadNamedExpression(Lexer& lexer, size_t index, DefinitionKind kind,
                           const std::string& after) {
    const Token name = lexer.Next();
    if (name.kind != TokenKind::kName)
      Fail(name.pos, "expected a name after " + after + ", found " + Describe(name));
    ExpectEquals(lexer, Quote(name.text));
    Declare(name, SymbolKind::kDefinition);
    definitions_.push_back({kind, name.text, name.pos, {}, {index, lexer.offset()}});
  }

  // @ total=500, dt=.1: total is t_end, the other options are XPPAUT's numerics and plots.
  void ReadOptions(const LogicalLine& line, size_t i) {
    const std::string& s = line.text;
    for (;;) {
      while (i < s.size() && (ode::IsBlank(s[i]) || s[i] == ',')) ++i;
      if (i >= s.size() || s[i] == '#') return;
      const size_t name_start = i;
      while (i < s.size() && ode::IsNameChar(s[i])) ++i;
      if (i == name_start) Fail(line.pos[i], "expected an option NAME=VALUE after '@'");
      const std::string name = s.substr(name_start, i - name_start);
      while (i < s.size() && ode::IsBlank(s[i])) ++i;
      if (i >= s.size() || s[i] != '=')
        Fail(line.pos[i], "expected '=' after option " + Quote(name));
      ++i;
      while (i < s.size() && ode::IsBlank(s[i])) ++i;
      const size_t value_start = i;
      while (i < s.size() && !ode::IsBlank(s[i]) && s[i] != ',') ++i;
      if (i == value_start) Fail(line.pos[i], "missing value of option " + Quote(name));
      const std::string value = s.substr(value_start, i - value_start);
      if (ToLower(name) == "total") {
        SetTotal(value, line.pos[value_start]);
      } else {
        std::string option = name;
        option += '=';
        option += value;
        ignored_options_.push_back(std::move(option));
      }
    }
  }

  void SetTotal(const std::string& value, Pos pos) {
    double total = 0;
    if (!ParseNumber(value, &total) || total <= 0) {
      Fail(pos, "total must be a positive number, found " + Quote(value));
    }
    // It becomes t_end: a file the reader would refuse is not written.
    const std::string problem = model_file::RunLengthProblem(total);
    if (!problem.empty()) Fail(pos, "total = " + value + " is " + problem);
    if (has_total_) {
      Note(pos, "second total (the first is at " + Line(total_pos_) + "): this one is used");
    }
    t_end_ = total;
    has_total_ = true;
    total_pos_ = pos;
  }

  void ExpectEquals(Lexer& lexer, const std::string& after) {
    if (!lexer.Peek().Is("=")) {
      Fail(lexer.Peek().pos, "expected '=' after " + after + ", found " + Describe(lexer.Peek()));
    }
    lexer.Next();
  }

  void AddEquation(const Token& state, Source source) {
    Declare(state, SymbolKind::kState);
    equations_.push_back({state.text, state.pos, source});
  }

  // A name must suit nsprc and mean nothing else in either language.
  void CheckName(const Token& name) const {
    if (ToLower(name.text) == "t") {
      Fail(name.pos, "'t' is time in XPPAUT and cannot be declared: nsprc models are autonomous");
    }
    if (name.text.front() == '_') {
      Fail(name.pos, Quote(name.text) + " is not a valid name: names start with a letter");
    }
    if (ode::IsReservedName(name.text)) {
      Fail(name.pos, Quote(name.text) + " is reserved (a function or keyword of XPPAUT or nsprc)");
    }
  }

  void Declare(const Token& name, SymbolKind kind, int arity = 0) {
    CheckName(name);
    const Symbol* existing = symbols_.Add({name.text, kind, arity, name.pos});
    if (existing == nullptr) return;
    if (existing->name != name.text) {
      Fail(name.pos, Quote(name.text) + " and " + Quote(existing->name) + " (" +
                         Line(existing->pos) +
                         ") differ only in case: XPPAUT reads them as one name");
    }
    if (kind == SymbolKind::kState && existing->kind == SymbolKind::kState) {
      Fail(name.pos, "second equation for " + Quote(name.text) + " (the first is at " +
                         Line(existing->pos) + ")");
    }
    Fail(name.pos, Quote(name.text) + " is already declared at " + Line(existing->pos) + " (as " +
                       KindName(existing->kind) + ")");
  }

  // ---- checks and expressions (second pass) ----

  void CheckInitialValues() {
    std::map<std::string, size_t> last;
    for (size_t i = 0; i < inits_.size(); ++i) {
      const InitialValue& init = inits_[i];
      const Symbol* symbol = symbols_.Find(init.name);
      if (symbol == nullptr) {
        Fail(init.pos, "initial value for " + Quote(init.name) + ", which has no equation (write " +
                           init.name + "'=...)");
      }
      if (symbol->kind != SymbolKind::kState) {
        Fail(init.pos, "initial value for " + Quote(init.name) + ", which is " +
                           KindName(symbol->kind) + ", not a state");
      }
      const auto [it, first] = last.emplace(ToLower(init.name), i);
      if (!first) {
        Note(init.pos, "second initial value for " + Quote(init.name) + " (the first is at " +
                           Line(inits_[it->second].pos) + "): this one is used");
        it->second = i;
      }
    }
    init_of_ = std::move(last);
  }

  // One right-hand side to translate.
  struct Job {
    Source source;
    ode::Scope scope;
    std::string* text;
    bool* primary;                       // or null
    std::vector<Reference>* references;  // or null
    const LogicalLine* line = nullptr;   // a piece of source.line's, or null: the whole line
  };

  // In the order of the file, so that the first problem in it is the one reported.
  void TranslateExpressions() {
    std::vector<Job> jobs;
    for (auto& d : definitions_) {
      if (d.kind == DefinitionKind::kNumber) continue;
      const auto* arguments = d.kind == DefinitionKind::kFunction ? &d.arguments : nullptr;
      jobs.push_back({d.source, {&symbols_, arguments, {}}, &d.text, nullptr, &d.references});
    }
    for (auto& e : equations_)
      jobs.push_back({e.source, {&symbols_, nullptr, {}}, &e.text, nullptr, nullptr});
    for (auto& r : resets_) {
      jobs.push_back({r.guard_source, {&symbols_, nullptr, {}}, &r.guard, nullptr, nullptr,
                      r.guard_line});
      for (auto& a : r.assignments) {
        jobs.push_back({a.source, {&symbols_, nullptr, {}}, &a.text, nullptr, &a.references, a.line});
      }
    }
    for (auto& init : inits_) {
      if (!init.expression) continue;
      const std::string what = "the initial value of " + Quote(init.name);
      jobs.push_back({init.source, {&symbols_, nullptr, what}, &init.text, &init.primary, nullptr});
    }
    std::sort(jobs.begin(), jobs.end(), [](const Job& a, const Job& b) {
      return std::tie(a.source.line, a.source.offset) < std::tie(b.source.line, b.source.offset);
    });
    for (const Job& job : jobs) Translate(job);
  }

  void Translate(const Job& job) {
    Lexer lexer(job.line ? *job.line : lines_[job.source.line], reporter_,
                job.line ? 0 : job.source.offset);
    Expression expression = ode::TranslateExpression(lexer, job.scope, reporter_);
    *job.text = std::move(expression.text);
    if (job.primary != nullptr) *job.primary = expression.primary;
    if (job.references != nullptr) *job.references = std::move(expression.references);
    for (auto& note : expression.notes) notes_.push_back(std::move(note));
  }

  // XPPAUT applies a global's assignments one after the other, each seeing the states the ones
  // before it set ({v=0; w=w+v} adds 0); nsprc's reset reads every state from before it. So a
  // state an earlier assignment set is replaced, in the later ones, by that assignment's
  // expression (itself already so replaced).
  void SequenceAssignments() {
    std::map<std::string, const Definition*> by_name;
    for (const Definition& d : definitions_) by_name[ToLower(d.name)] = &d;
    for (Reset& r : resets_) {
      for (size_t j = 1; j < r.assignments.size(); ++j) {
        RefuseReadThrough(r, j, by_name);
        std::string& text = r.assignments[j].text;
        const std::string before = text;
        for (size_t i = 0; i < j; ++i) {
          text = ReplaceName(text, r.assignments[i].state, "(" + r.assignments[i].text + ")");
        }
        if (text != before) {
          Note(r.assignments[j].pos, Quote(r.assignments[j].state) +
                                         " is set after the assignments before it, as XPPAUT "
                                         "does: " + r.assignments[j].state + " = " + text);
        }
      }
    }
  }

  // A later assignment that reads a state an earlier one set through a definition or function
  // (u = g(1) with g(x) = x + v after v = 0) would need that state replaced inside it, where the
  // other uses of g read the state before the reset: refused, naming the use.
  // `by_name`: the definitions and functions by their lower-case names.
  void RefuseReadThrough(const Reset& r, size_t j,
                         const std::map<std::string, const Definition*>& by_name) const {
    for (const Reference& use : r.assignments[j].references) {
      // The definitions `use` reaches, itself included.
      std::vector<const Definition*> reached;
      std::set<const Definition*> seen;
      const auto reach = [&](const std::string& name) {
        const auto it = by_name.find(ToLower(name));
        if (it != by_name.end() && seen.insert(it->second).second) reached.push_back(it->second);
      };
      reach(use.name);
      for (size_t k = 0; k < reached.size(); ++k) {
        for (const Reference& next : reached[k]->references) reach(next.name);
      }
      for (const Definition* d : reached) {
        for (size_t i = 0; i < j; ++i) {
          const std::string& state = r.assignments[i].state;
          const bool argument =
              std::find(d->arguments.begin(), d->arguments.end(), state) != d->arguments.end();
          if (argument || !HasName(d->text, state)) continue;
          Fail(use.pos, Quote(r.assignments[j].state) + " = ... reads " + Quote(state) +
                            " through " + Quote(d->name) + ", and " + Quote(state) +
                            " is set before it in this reset: XPPAUT would read the new value " +
                            "there; write that value into the assignment in place of " +
                            Quote(use.name));
        }
      }
    }
  }

  // Whether `text` has the whole name `name` (not part of a longer name or of a number).
  static bool HasName(const std::string& text, const std::string& name) {
    return ReplaceName(text, name, "") != text;
  }

  // `text` with every whole name `name` (not part of a longer name or of a number) replaced.
  static std::string ReplaceName(const std::string& text, const std::string& name,
                                 const std::string& with) {
    std::string out;
    for (size_t i = 0; i < text.size();) {
      const bool starts = (std::isalpha(static_cast<unsigned char>(text[i])) || text[i] == '_') &&
                          (i == 0 || !(ode::IsNameChar(text[i - 1]) || text[i - 1] == '.'));
      if (!starts) {
        out += text[i++];
        continue;
      }
      size_t end = i;
      while (end < text.size() && ode::IsNameChar(text[end])) ++end;
      const std::string word = text.substr(i, end - i);
      out += word == name ? with : word;
      i = end;
    }
    return out;
  }

  // Definitions and functions in nsprc may come in any order but not in a cycle.
  void CheckCycles() const {
    std::map<std::string, size_t> index;
    for (size_t i = 0; i < definitions_.size(); ++i) index[ToLower(definitions_[i].name)] = i;
    std::vector<int> colour(definitions_.size(), 0);  // 0 new, 1 on the path, 2 done
    std::vector<std::pair<size_t, size_t>> path;      // definition, next reference to follow
    for (size_t start = 0; start < definitions_.size(); ++start) {
      if (colour[start] != 0) continue;
      colour[start] = 1;
      path.push_back({start, 0});
      while (!path.empty()) {
        const size_t node = path.back().first;
        const auto& references = definitions_[node].references;
        if (path.back().second == references.size()) {
          colour[node] = 2;
          path.pop_back();
          continue;
        }
        const Reference& reference = references[path.back().second++];
        const auto it = index.find(ToLower(reference.name));
        if (it == index.end()) continue;
        if (colour[it->second] == 1) FailCycle(path, it->second, reference);
        if (colour[it->second] == 0) {
          colour[it->second] = 1;
          path.push_back({it->second, 0});
        }
      }
    }
  }

  [[noreturn]] void FailCycle(const std::vector<std::pair<size_t, size_t>>& path, size_t target,
                              const Reference& reference) const {
    size_t first = 0;
    while (path[first].first != target) ++first;
    std::string cycle;
    for (size_t k = first, shown = 0; k < path.size(); ++k, ++shown) {
      if (shown == kMaxCycleNames) {
        cycle += "... -> ";
        break;
      }
      cycle += Quote(definitions_[path[k].first].name);
      cycle += " -> ";
    }
    cycle += Quote(definitions_[target].name);
    Fail(reference.pos, "definitions form a cycle: " + cycle);
  }

  void AddClosingNotes() {
    for (const auto& e : equations_) {
      if (init_of_.count(ToLower(e.name)) == 0) {
        Note(e.pos, "state " + Quote(e.name) + " has no initial value: 0 (XPPAUT's default)");
      }
    }
    for (const auto& d : definitions_) {
      if (d.kind == DefinitionKind::kAux) {
        Note(d.pos, "aux " + Quote(d.name) +
                        " is written as a definition: nsprc does not write aux outputs");
      }
    }
    if (!has_total_)
      notes_.push_back("no '@ total': t_end = " + toml_text::Number(kXppTotal) +
                       " (XPPAUT's default)");
    if (!ignored_options_.empty()) {
      std::string list;
      for (const auto& option : ignored_options_) {
        if (!list.empty()) list += ", ";
        list += option;
      }
      notes_.push_back("XPPAUT options ignored (nsprc sets its own numerics and plots): " + list);
    }
    if (!resets_.empty()) {
      notes_.push_back("[phase] chosen by the importer (XPPAUT files have none): just after the "
                       "first reset, " + Quote(ResetName(0)));
      return;
    }
    notes_.push_back("[phase] chosen by the importer (XPPAUT files have none): surface " +
                     Quote(PhaseSurface()) +
                     ", direction rising; check that the cycle crosses it "
                     "that way");
  }

  // ---- the model file ----

  const InitialValue* InitOf(const std::string& state) const {
    const auto it = init_of_.find(ToLower(state));
    return it == init_of_.end() ? nullptr : &inits_[it->second];
  }

  // The first state minus its initial value: zero where the orbit starts.
  std::string PhaseSurface() const {
    const std::string& state = equations_.front().name;
    const InitialValue* init = InitOf(state);
    if (init == nullptr || (!init->expression && init->value == 0)) return state;
    if (init->expression)
      return state + " - " + (init->primary ? init->text : "(" + init->text + ")");
    if (init->text.front() == '-') return state + " + " + init->text.substr(1);
    return state + " - " + init->text;
  }

  std::string BaseName() const { return std::filesystem::path(file_name_).filename().string(); }
  std::string Title() const { return BaseName() + " (imported from XPPAUT)"; }

  // Where the lines of the model file appended from now on come from ({0, 0}: no statement).
  void From(const std::string& out, Pos pos) { marks_.emplace_back(out.size(), pos); }
  void FromNone(const std::string& out) { From(out, Pos{0, 0}); }
  Pos PosOf(Source source) const {
    const LogicalLine& line = lines_[source.line];
    return source.offset < line.pos.size() ? line.pos[source.offset] : line.pos.back();
  }

  // Per line of `toml`, "FILE:LINE:COLUMN" of the statement it came from, or "".
  std::vector<std::string> Origins(const std::string& toml) const {
    std::vector<std::string> origins;
    size_t mark = 0;
    Pos from{0, 0};
    for (size_t start = 0; start < toml.size();) {
      while (mark < marks_.size() && marks_[mark].first <= start) from = marks_[mark++].second;
      origins.push_back(from.line > 0 ? reporter_.Where(from) : std::string());
      const size_t end = toml.find('\n', start);
      if (end == std::string::npos) break;
      start = end + 1;
    }
    return origins;
  }

  std::string Toml() {
    std::string out =
        toml_text::Comment("Imported from the XPPAUT file " + BaseName() + " by nsprc import-ode.");
    for (const auto& note : notes_) out += toml_text::Comment("note: " + note);
    out += "\nformat = \"nsprc-model 1\"\n";
    out += "name = " + toml_text::String(model_name_) + "\n";
    out += "title = " + toml_text::String(Title()) + "\n";
    out += "time_unit = \"1\"\n";
    out += "t_end = " + toml_text::Number(t_end_) + "\n";
    AppendStates(out);
    AppendParameters(out);
    AppendDynamics(out);
    AppendResets(out);
    AppendPhase(out);
    return out;
  }

  static std::string ResetName(size_t i) { return "global_" + std::to_string(i + 1); }

  void AppendResets(std::string& out) {
    for (size_t i = 0; i < resets_.size(); ++i) {
      const Reset& r = resets_[i];
      std::string set;
      for (const auto& a : r.assignments) set += (set.empty() ? "" : "\n") + a.state + " = " + a.text;
      out += "\n";
      From(out, r.pos);
      out += "[[resets]]\nname = " + toml_text::String(ResetName(i)) + "\n";
      From(out, PosOf(r.guard_source));
      out += "guard = " + toml_text::String(r.guard) + "\n";
      From(out, r.pos);
      out += "direction = " + toml_text::String(r.direction > 0 ? "rising" : "falling") + "\n";
      From(out, r.assignments.front().pos);
      out += "set = " + toml_text::String(set) + "\n";
      FromNone(out);
    }
  }

  void AppendStates(std::string& out) {
    out += "\nstate = [\n";
    for (const auto& e : equations_) {
      const InitialValue* init = InitOf(e.name);
      From(out, init ? init->pos : e.pos);
      out += "  { name = " + toml_text::String(e.name) +
             ", init = " + toml_text::String(init ? init->text : "0") + " },\n";
    }
    FromNone(out);
    out += "]\n";
  }

  void AppendParameters(std::string& out) const {
    if (parameters_.empty()) return;
    out += "\n[parameters]\n";
    for (const auto& p : parameters_)
      out += p.name + " = { value = " + toml_text::Number(p.value) + " }\n";
  }

  // One line per definition and equation, each from its statement.
  void AppendDynamics(std::string& out) {
    out += "\n[dynamics]\nequations = \"\"\"\n";
    for (const auto& d : definitions_) {
      From(out, d.pos);
      out += toml_text::MultilineBody(DefinitionLine(d));
    }
    for (const auto& e : equations_) {
      From(out, e.pos);
      out += toml_text::MultilineBody(e.name + "' = " + e.text + "\n");
    }
    FromNone(out);
    out += "\"\"\"\n";
  }

  static std::string DefinitionLine(const Definition& d) {
    std::string head = d.name;
    if (d.kind == DefinitionKind::kFunction) {
      head += '(';
      for (size_t i = 0; i < d.arguments.size(); ++i) {
        if (i > 0) head += ", ";
        head += d.arguments[i];
      }
      head += ')';
    }
    std::string line = head + " = " + d.text;
    if (d.kind == DefinitionKind::kAux) line += "  # aux in XPPAUT: not written by nsprc";
    return line + "\n";
  }

  void AppendPhase(std::string& out) const {
    out += "\n";
    if (!resets_.empty()) {
      out += toml_text::Comment("Chosen by the importer: phase zero just after the first reset.");
      out += "[phase]\nreset = " + toml_text::String(ResetName(0)) + "\n";
      return;
    }
    out += toml_text::Comment(
        "Chosen by the importer (XPPAUT files have no phase reference): check it.");
    out += "[phase]\nsurface = " + toml_text::String(PhaseSurface()) + "\ndirection = \"rising\"\n";
  }

  ode::Reporter reporter_;
  std::string file_name_;
  std::string model_name_;
  std::vector<LogicalLine> lines_;
  ode::SymbolTable symbols_;
  std::vector<Definition> definitions_;
  std::vector<Equation> equations_;
  std::vector<Parameter> parameters_;
  std::vector<InitialValue> inits_;
  std::vector<Reset> resets_;
  std::deque<LogicalLine> pieces_;  // the globals' expressions (a deque: they must not move)
  std::map<std::string, size_t> init_of_;  // state (lower case) -> the initial value used
  std::vector<std::string> ignored_options_;
  std::vector<std::string> notes_;
  std::vector<std::pair<size_t, Pos>> marks_;  // offsets in the model file, and their statements
  double t_end_ = kXppTotal;
  bool has_total_ = false;
  Pos total_pos_;
};

}  // namespace

OdeImport ImportOde(std::string_view text, const std::string& file_name,
                    const std::string& model_name) {
  // A UTF-8 byte order mark, as some editors write: not part of the text.
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return Importer(text, file_name, model_name).Run();
}

namespace {

std::string ReadOdeFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + " is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + " cannot be read");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw InputError(path + " cannot be read");
  return text;
}

std::string DefaultModelName(const std::string& path) {
  std::string name = std::filesystem::path(path).stem().string();
  for (char& c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) c = '_';
  }
  return name.empty() ? "model" : name;
}

}  // namespace

std::string AtOdeStatement(const OdeImport& import, const std::string& converted,
                           const std::string& message) {
  const std::string prefix = converted + ":";
  if (!message.starts_with(prefix)) return message;
  size_t line = 0;
  const char* begin = message.data() + prefix.size();
  const char* end = message.data() + message.size();
  const auto [after, ec] = std::from_chars(begin, end, line);
  if (ec != std::errc() || after == end || *after != ':' || line == 0 ||
      line > import.origins.size() || import.origins[line - 1].empty()) {
    return message;
  }
  // Past the column: "LINE:COLUMN: problem".
  const size_t problem = message.find(": ", static_cast<size_t>(after - message.data()));
  if (problem == std::string::npos) return message;
  return import.origins[line - 1] + message.substr(problem);
}

OdeImport ImportOdeFile(const std::string& path, const std::string& model_name) {
  return ImportOde(ReadOdeFile(path), path, model_name.empty() ? DefaultModelName(path) : model_name);
}

}  // namespace nsprc
