#pragma once

// A piece of a model file (an equation block, an expression in a string) and where it sits in the
// file, so that every error can name file:line:column.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace nsprc::model_file {

struct SourceText {
  std::string text;
  std::string file;      // as the user named it
  int first_line = 1;    // of text[0] in the file
  int first_column = 1;  // of text[0] in its line

  // "file:line:column" of text[offset]. The text must not change after the first call.
  std::string Where(size_t offset) const;

  // Where each line of text starts, found by the first Where: a model names as many places as
  // it has surfaces, and scanning the text from its start for each was quadratic.
  mutable std::vector<size_t> line_starts;
};

// InputError "file:line:column: message" at text[offset].
[[noreturn]] void FailAt(const SourceText& source, size_t offset, const std::string& message);

}  // namespace nsprc::model_file
