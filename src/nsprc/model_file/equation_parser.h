#pragma once

// The equation language of model files (docs/model-files.md): statements, one per line, of
//   x' = EXPR   |   dx/dt = EXPR   |   NAME = EXPR   |   NAME(a, b) = EXPR
// parsed into syntax trees that keep their place in the source. A small hand-written
// recursive-descent parser: the grammar is a dozen rules, its errors can say exactly what was
// expected where, and it is fuzzed (fuzz/model_file_fuzzer.cpp); nesting is limited so that no
// input can exhaust the stack.

#include <cstddef>
#include <string>
#include <vector>

#include "nsprc/model_file/source_text.h"

namespace nsprc::model_file {

struct Syntax {
  enum class Kind {
    kNumber,  // number
    kName,    // name
    kCall,    // name(args...)
    kUnary,   // name is "-" or "not"; args[0]
    kBinary,  // name is the operator: + - * / ^ < <= > >= and or; args[0], args[1]
    kIf,      // if args[0] then args[1] else args[2]
  };
  Kind kind = Kind::kNumber;
  std::string name;
  double number = 0.0;
  std::vector<Syntax> args;
  size_t begin = 0;  // offsets of its text in the source
  size_t end = 0;

  Syntax() = default;
  Syntax(const Syntax&) = default;
  Syntax(Syntax&&) noexcept = default;
  Syntax& operator=(const Syntax&) = default;
  Syntax& operator=(Syntax&&) noexcept = default;
  // Releases the tree without recursion: a sum of many terms is a tree as deep as it is long.
  ~Syntax();
};

struct Statement {
  enum class Kind { kEquation, kDefinition, kFunction };
  Kind kind = Kind::kDefinition;
  std::string name;                     // the state, definition or function
  std::vector<std::string> parameters;  // of a function
  Syntax body;
  size_t begin = 0;  // offset of the name
};

// Throws InputError "file:line:column: message" on the first syntax error.
std::vector<Statement> ParseEquations(const SourceText& source);
// One expression filling the whole text (an init value, a wall's c, the phase surface).
Syntax ParseExpression(const SourceText& source);

// The operator names and the deepest nesting accepted.
inline constexpr int kMaxNesting = 200;

}  // namespace nsprc::model_file
