#pragma once

// The text layer of the XPPAUT importer: logical lines (continuation lines joined, each character
// keeping the line and column it came from) and their tokens, read one at a time so that a
// statement's first word can decide how the rest of its line is read.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace nsprc::ode {

struct Pos {
  int line = 1;
  int column = 1;  // 1-based, in bytes
};

// Turns a problem into an InputError "FILE:LINE:COLUMN: problem".
class Reporter {
 public:
  explicit Reporter(std::string file) : file_(std::move(file)) {}
  std::string Where(Pos pos) const;  // "FILE:LINE:COLUMN"
  [[noreturn]] void Fail(Pos pos, const std::string& problem) const;

 private:
  std::string file_;
};

// 'text' for a message, cut short when long: messages quote excerpts, never whole inputs.
std::string Quote(std::string_view text);
std::string ToLower(std::string_view text);
bool IsBlank(char c);
bool IsNameChar(char c);

// One statement's text: physical lines joined where one ends with '\' (XPPAUT's continuation).
struct LogicalLine {
  std::string text;
  std::vector<Pos> pos;  // where text[i] came from, and one more entry: the end of the line
};
std::vector<LogicalLine> SplitLogicalLines(std::string_view text);

enum class TokenKind { kName, kNumber, kSymbol, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;
  Pos pos;
  size_t offset = 0;  // in the line's text
  size_t end = 0;     // just past the token

  bool Is(std::string_view symbol) const { return kind == TokenKind::kSymbol && text == symbol; }
  bool IsName(std::string_view lower_case) const;  // a name, compared case-insensitively
};

// A token for a message: quoted, or "the end of the line".
std::string Describe(const Token& token);

// Reads a line's tokens from `offset` on; '#' starts a comment that ends the line. A character no
// token starts with is an error when its token is read.
class Lexer {
 public:
  Lexer(const LogicalLine& line, const Reporter& reporter, size_t offset = 0);

  const Token& Peek();
  Token Next();
  // Reads the next token, which must be the symbol `symbol`; otherwise fails with `problem`.
  Token Expect(std::string_view symbol, const std::string& problem);
  size_t offset() const { return offset_; }  // where the tokens not yet read start
  // The next character that is not blank, without reading a token ('\0' at the end or a comment).
  char NextChar() const;
  Pos PosAt(size_t offset) const { return line_.pos[offset]; }
  const LogicalLine& line() const { return line_; }

 private:
  size_t SkipBlanks(size_t i) const;
  Token Read(size_t i) const;
  size_t NumberEnd(size_t i) const;
  [[noreturn]] void FailNumber(size_t begin, size_t end) const;  // a number run into a name
  [[noreturn]] void FailCharacter(size_t i) const;

  const LogicalLine& line_;
  const Reporter& reporter_;
  size_t offset_;
  bool peeked_ = false;
  Token peek_;
};

}  // namespace nsprc::ode
