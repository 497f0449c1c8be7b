#include "nsprc/io/csv.h"

#include <stdexcept>

namespace nsprc {
namespace {

std::string EscapeCell(const std::string& cell) {
  if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

CsvTable::CsvTable(std::vector<std::string> header) : columns_(header.size()) {
  AddRow(header);
}

void CsvTable::AddRow(const std::vector<std::string>& cells) {
  if (cells.size() != columns_) throw std::logic_error("CSV row has the wrong number of cells");
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) text_ += ',';
    text_ += EscapeCell(cells[i]);
  }
  text_ += '\n';
}

void CsvTable::AddRow(const std::vector<double>& values) {
  if (values.size() != columns_) throw std::logic_error("CSV row has the wrong number of cells");
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) text_ += ',';
    text_ += FormatNumber(values[i]);
  }
  text_ += '\n';
}

}  // namespace nsprc
