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

}  // namespace nsprc
