#pragma once

#include <string>
#include <string_view>

namespace nsprc {

// Shortest text that reads back as the same double ("nan", "inf", "-inf" for non-finite values).
// Used for CSV cells and for values quoted in error messages (std::to_string would print 1e-20
// as 0.000000).
std::string FormatNumber(double value);

// A number as a user types it (std::from_chars syntax, a leading '+' allowed, "inf" and "nan"
// read as such so that a finiteness check can name them): the whole text must be the number.
struct ReadNumberResult {
  enum Outcome { kOk, kNotANumber, kOutOfRange } outcome = kNotANumber;
  double value = 0.0;
};
ReadNumberResult ReadNumber(std::string_view text);

// Text a user gave, quoted for an error message: 'text', cut to its first 60 characters and
// "..." when longer, so that a message never echoes a whole input.
std::string QuoteInput(std::string_view text);

// A path for an error message: 'path', its middle cut to "..." when it is longer than 200
// characters (the start and the file's name are what tell a path apart).
std::string QuotePath(std::string_view path);
// `text` as one word for a POSIX shell: in single quotes, each ' written '\''.
std::string ShellQuote(const std::string& text);
// The same, but bare where no character needs quoting (a command to paste, easier to read).
std::string ShellWord(const std::string& text);

// A dimensionless quantity's unit "1" is never printed: "5 ms" but "5", "t [ms]" but "t".
// " ms" to follow a number, or "" for unit "1".
std::string UnitSuffix(const std::string& unit);
// "540.956032 ms", or the bare number for unit "1".
std::string WithUnit(const std::string& number, const std::string& unit);
// A plot axis: "t since phase zero [ms]", or the bare label for unit "1".
std::string AxisLabel(const std::string& label, const std::string& unit);

// "1 number", "3 numbers": a count and its noun, plural unless the count is 1.
std::string CountOf(long count, std::string_view noun);

// A unit per another: "ms/mV", "ms/(rad/s)", "(rad/s)/A"; a dimensionless denominator ("1") drops
// out.
std::string PerUnit(const std::string& numerator, const std::string& denominator);

}  // namespace nsprc
