#include "nsprc/model_file/source_text.h"

#include <algorithm>

#include "nsprc/model/errors.h"

namespace nsprc::model_file {

std::string SourceText::Where(size_t offset) const {
  offset = std::min(offset, text.size());
  int line = first_line;
  int column = first_column;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  std::string where = file;
  where += ':';
  where += std::to_string(line);
  where += ':';
  where += std::to_string(column);
  return where;
}

void FailAt(const SourceText& source, size_t offset, const std::string& message) {
  throw InputError(source.Where(offset) + ": " + message);
}

}  // namespace nsprc::model_file
