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

}  // namespace nsprc
