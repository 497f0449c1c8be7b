#pragma once

#include <string>
#include <vector>

#include "nsprc/model/format.h"  // FormatNumber

namespace nsprc {

// Builds a CSV table in memory (written in one piece by WriteFileAtomically).
class CsvTable {
 public:
  explicit CsvTable(std::vector<std::string> header);
  void AddRow(const std::vector<double>& values);
  void AddRow(const std::vector<std::string>& cells);
  const std::string& text() const { return text_; }
  size_t columns() const { return columns_; }

 private:
  size_t columns_;
  std::string text_;
};

using CsvRows = std::vector<std::vector<std::string>>;

// The rows of CSV text as CsvTable writes it, the header first: a cell is in double quotes when
// it holds a comma, a quote (doubled) or a line break. Throws InputError naming `where` (and the
// line) for an unclosed quote or a row without the header's number of cells.
CsvRows ParseCsv(const std::string& text, const std::string& where);

}  // namespace nsprc
