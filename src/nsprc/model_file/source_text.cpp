#include "nsprc/model_file/source_text.h"

#include <algorithm>

#include "nsprc/model/errors.h"

namespace nsprc::model_file {

std::string SourceText::Where(size_t offset) const {
  offset = std::min(offset, text.size());
  if (line_starts.empty()) {
    line_starts.push_back(0);
    for (size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '\n') line_starts.push_back(i + 1);
    }
  }
  // The last line that starts at or before offset.
  const size_t index =
      std::upper_bound(line_starts.begin(), line_starts.end(), offset) - line_starts.begin() - 1;
  const int line = first_line + static_cast<int>(index);
  const int column = (index == 0 ? first_column : 1) + static_cast<int>(offset - line_starts[index]);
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
