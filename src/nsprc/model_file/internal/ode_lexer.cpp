#include "nsprc/model_file/internal/ode_lexer.h"

#include <cctype>
#include <cstdio>

#include "nsprc/model/errors.h"

namespace nsprc::ode {
namespace {

constexpr size_t kMaxQuoted = 40;

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

// A physical line without its end of line; `continued` if it ends with '\' (blanks after it are
// allowed: they are invisible in an editor).
struct PhysicalLine {
  std::string_view text;
  bool continued = false;
};

PhysicalLine CutLine(std::string_view line) {
  size_t end = line.size();
  while (end > 0 && IsBlank(line[end - 1])) --end;
  if (end > 0 && line[end - 1] == '\\') return {line.substr(0, end - 1), true};
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return {line, false};
}

void Append(LogicalLine& logical, std::string_view text, int line) {
  for (size_t i = 0; i < text.size(); ++i) {
    logical.text += text[i];
    logical.pos.push_back({line, static_cast<int>(i) + 1});
  }
}

}  // namespace

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
bool IsNameChar(char c) { return IsLetter(c) || IsDigit(c) || c == '_'; }

std::string Reporter::Where(Pos pos) const {
  std::string where = file_;
  where += ':';
  where += std::to_string(pos.line);
  where += ':';
  where += std::to_string(pos.column);
  return where;
}

void Reporter::Fail(Pos pos, const std::string& problem) const {
  std::string message = Where(pos);
  message += ": ";
  message += problem;
  throw InputError(message);
}

std::string Quote(std::string_view text) {
  std::string quoted = "'";
  if (text.size() <= kMaxQuoted) {
    quoted += text;
  } else {
    quoted += text.substr(0, kMaxQuoted);
    quoted += "...";
  }
  quoted += '\'';
  return quoted;
}

std::string ToLower(std::string_view text) {
  std::string lower(text);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return lower;
}

std::vector<LogicalLine> SplitLogicalLines(std::string_view text) {
  std::vector<LogicalLine> lines;
  LogicalLine current;
  int line_number = 0;
  Pos end;
  size_t start = 0;
  while (start <= text.size()) {
    size_t stop = text.find('\n', start);
    if (stop == std::string_view::npos) stop = text.size();
    ++line_number;
    const PhysicalLine physical = CutLine(text.substr(start, stop - start));
    Append(current, physical.text, line_number);
    end = {line_number, static_cast<int>(physical.text.size()) + 1};
    if (!physical.continued) {
      current.pos.push_back(end);
      lines.push_back(std::move(current));
      current = LogicalLine{};
    }
    start = stop + 1;
  }
  if (!current.pos.empty() || !current.text.empty()) {  // the last line ended with '\'
    current.pos.push_back(end);
    lines.push_back(std::move(current));
  }
  return lines;
}

std::string Describe(const Token& token) {
  return token.kind == TokenKind::kEnd ? std::string("the end of the line") : Quote(token.text);
}

bool Token::IsName(std::string_view lower_case) const {
  return kind == TokenKind::kName && ToLower(text) == lower_case;
}

Lexer::Lexer(const LogicalLine& line, const Reporter& reporter, size_t offset)
    : line_(line), reporter_(reporter), offset_(offset) {}

const Token& Lexer::Peek() {
  if (!peeked_) {
    peek_ = Read(offset_);
    peeked_ = true;
  }
  return peek_;
}

Token Lexer::Next() {
  Token token = Peek();
  peeked_ = false;
  offset_ = token.end;
  return token;
}

Token Lexer::Expect(std::string_view symbol, const std::string& problem) {
  if (!Peek().Is(symbol)) reporter_.Fail(Peek().pos, problem);
  return Next();
}

char Lexer::NextChar() const {
  const size_t i = SkipBlanks(offset_);
  if (i >= line_.text.size() || line_.text[i] == '#') return '\0';
  return line_.text[i];
}

size_t Lexer::SkipBlanks(size_t i) const {
  while (i < line_.text.size() && IsBlank(line_.text[i])) ++i;
  return i;
}

// Digits with an optional fraction and exponent: 2, .5, 5., 1e-3, 1.5E+3. An 'e' that no digit
// follows is not part of the number.
size_t Lexer::NumberEnd(size_t i) const {
  const std::string& s = line_.text;
  while (i < s.size() && IsDigit(s[i])) ++i;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && IsDigit(s[i])) ++i;
  }
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    if (j < s.size() && IsDigit(s[j])) {
      while (j < s.size() && IsDigit(s[j])) ++j;
      i = j;
    }
  }
  return i;
}

Token Lexer::Read(size_t i) const {
  const std::string& s = line_.text;
  i = SkipBlanks(i);
  Token token;
  token.offset = i;
  token.pos = line_.pos[i];
  if (i >= s.size() || s[i] == '#') {
    token.end = i;
    return token;
  }
  size_t end = i + 1;
  const char c = s[i];
  if (IsLetter(c) || c == '_') {
    token.kind = TokenKind::kName;
    while (end < s.size() && IsNameChar(s[end])) ++end;
  } else if (IsDigit(c) || (c == '.' && i + 1 < s.size() && IsDigit(s[i + 1]))) {
    token.kind = TokenKind::kNumber;
    end = NumberEnd(i);
    // XPPAUT reads values with C's atof (0x10 is 16): rather than split such a number into a
    // number and a name, it is refused.
    if (end < s.size() && (IsLetter(s[end]) || s[end] == '_')) FailNumber(i, end);
  } else {
    token.kind = TokenKind::kSymbol;
    const std::string_view two = std::string_view(s).substr(i, 2);
    if (two == "**" || two == "<=" || two == ">=" || two == "==" || two == "!=") {
      end = i + 2;
    } else if (std::string_view("+-*/^(),='<>&|!").find(c) == std::string_view::npos) {
      FailCharacter(i);
    }
  }
  token.text = s.substr(i, end - i);
  token.end = end;
  return token;
}

void Lexer::FailNumber(size_t begin, size_t end) const {
  const std::string& s = line_.text;
  while (end < s.size() && IsNameChar(s[end])) ++end;
  const std::string text = s.substr(begin, end - begin);
  if (text.size() > 1 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    reporter_.Fail(line_.pos[begin],
                   "hexadecimal number " + Quote(text) + " is not supported: write it in decimal");
  }
  reporter_.Fail(line_.pos[begin], Quote(text) +
                                       " is not a number (digits, then perhaps a "
                                       "fraction and an exponent, as 1.5e-3)");
}

void Lexer::FailCharacter(size_t i) const {
  const char c = line_.text[i];
  if (c == '[') reporter_.Fail(line_.pos[i], "arrays ('x[1..n]') are not supported");
  const auto byte = static_cast<unsigned char>(c);
  // A UTF-8 character (a lead byte and its continuation bytes), quoted whole.
  if (byte >= 0xc2 && byte <= 0xf4) {
    size_t j = i + 1;
    while (j < line_.text.size() && j < i + 4 &&
           (static_cast<unsigned char>(line_.text[j]) & 0xc0) == 0x80) {
      ++j;
    }
    const size_t length = byte >= 0xf0 ? 4 : byte >= 0xe0 ? 3 : 2;
    if (j - i == length) {
      reporter_.Fail(line_.pos[i], Quote(std::string_view(&line_.text[i], length)) +
                                       " is not ASCII: names are ASCII letters, digits and _");
    }
  }
  if (byte < 0x20 || byte >= 0x7f) {
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", byte);
    reporter_.Fail(line_.pos[i], std::string("unexpected byte ") + hex +
                                     (byte >= 0x80 ? " (not ASCII: names are ASCII letters, "
                                                     "digits and _)"
                                                   : ""));
  }
  reporter_.Fail(line_.pos[i], "unexpected " + Quote(std::string_view(&line_.text[i], 1)));
}

}  // namespace nsprc::ode
