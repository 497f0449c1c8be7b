#pragma once

// TOML text for the model files the importer writes: strings quoted and escaped, comments and
// numbers that every TOML reader accepts.

#include <string>
#include <string_view>

namespace nsprc::toml_text {

// A basic string, "...", with '"', '\\' and control characters escaped and bytes that are not
// UTF-8 replaced by '?'.
std::string String(std::string_view text);
// A comment line "# text\n" (control characters and bytes that are not UTF-8 replaced by '?').
std::string Comment(std::string_view text);
// The shortest form that reads back to `value` (finite); integers beyond 15 digits in exponent
// form, as TOML integers stop at 2^63.
std::string Number(double value);
// The body of a multi-line basic string, """...""", with '"' and '\\' escaped.
std::string MultilineBody(std::string_view text);

}  // namespace nsprc::toml_text
