#include "nsprc/model/format.h"

#include <charconv>
#include <cmath>

namespace nsprc {

std::string FormatNumber(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

ReadNumberResult ReadNumber(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  ReadNumberResult result;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), result.value);
  if (ec == std::errc::result_out_of_range) {
    result.outcome = ReadNumberResult::kOutOfRange;
  } else if (!text.empty() && ec == std::errc() && end == text.data() + text.size()) {
    result.outcome = ReadNumberResult::kOk;
  }
  return result;
}

std::string PerUnit(const std::string& numerator, const std::string& denominator) {
  if (denominator == "1") return numerator;
  const auto compound = [](const std::string& u) {
    return u.find_first_of("/ *") != std::string::npos ? "(" + u + ")" : u;
  };
  return compound(numerator) + "/" + compound(denominator);
}

std::string QuoteInput(std::string_view text) {
  constexpr size_t kLongest = 60;
  std::string out(1, '\'');  // appended, not "'" + text: GCC 12 warns falsely on that
  out += text.substr(0, kLongest);
  out += text.size() > kLongest ? "...'" : "'";
  return out;
}

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string ShellWord(const std::string& text) {
  constexpr std::string_view kPlain =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._/-+=:,";
  if (!text.empty() && text.find_first_not_of(kPlain) == std::string::npos) return text;
  return ShellQuote(text);
}

std::string QuotePath(std::string_view path) {
  constexpr size_t kLongest = 200;
  constexpr size_t kTail = 60;
  std::string out(1, '\'');
  if (path.size() <= kLongest) {
    out += path;
  } else {
    out += path.substr(0, kLongest - kTail - 3);
    out += "...";
    out += path.substr(path.size() - kTail);
  }
  return out + "'";
}

std::string UnitSuffix(const std::string& unit) { return unit == "1" ? "" : " " + unit; }

std::string WithUnit(const std::string& number, const std::string& unit) {
  return number + UnitSuffix(unit);
}

std::string AxisLabel(const std::string& label, const std::string& unit) {
  return unit == "1" ? label : label + " [" + unit + "]";
}

std::string CountOf(long count, std::string_view noun) {
  std::string out = std::to_string(count);
  out += ' ';
  out += noun;
  return count == 1 ? out : out + "s";
}

}  // namespace nsprc
