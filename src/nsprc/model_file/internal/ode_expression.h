#pragma once

// XPPAUT expressions translated into the nsprc expression language: parsed with XPPAUT's
// operator priorities, names checked and written as declared, then printed with the parentheses
// that give the same reading in nsprc.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "nsprc/model_file/internal/ode_lexer.h"

namespace nsprc::ode {

enum class SymbolKind { kState, kParameter, kDefinition, kFunction };

struct Symbol {
  std::string name;  // as declared
  SymbolKind kind = SymbolKind::kDefinition;
  int arity = 0;  // of a function
  Pos pos;        // where it was declared
};

// XPPAUT names are case-insensitive: a name is found by its lower-case form and written as it
// was declared.
class SymbolTable {
 public:
  const Symbol* Find(std::string_view name) const;
  // Adds `symbol` unless a symbol of the same name (in any case) exists: then returns that one.
  const Symbol* Add(const Symbol& symbol);

 private:
  std::map<std::string, Symbol> by_lower_;
};

// What an expression may use.
struct Scope {
  const SymbolTable* symbols = nullptr;
  const std::vector<std::string>* arguments = nullptr;  // a function's arguments, else null
  std::string parameters_only;  // non-empty (what the expression is) for an initial value
};

// A definition or function an expression uses, for the check for cycles.
struct Reference {
  std::string name;
  Pos pos;
};

struct Expression {
  std::string text;                   // in the nsprc language
  bool primary = false;               // a number, name or call: needs no parentheses anywhere
  std::vector<Reference> references;  // definitions and functions used
  std::vector<std::string> notes;     // readings worth a look: "FILE:LINE:COLUMN: ..."
};

// Reads the expression from `lexer` to the end of its line and translates it.
Expression TranslateExpression(Lexer& lexer, const Scope& scope, const Reporter& reporter);

// Keywords and function names of XPPAUT and of nsprc: neither can be a declared name.
bool IsReservedName(std::string_view name);

// A number as nsprc and TOML read it: "0.5" for ".5", "5.0" for "5.", "1e3" for "1E3".
std::string NormalizeNumber(std::string_view text);

}  // namespace nsprc::ode
