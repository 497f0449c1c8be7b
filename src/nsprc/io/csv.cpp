#include "nsprc/io/csv.h"

#include <stdexcept>

#include "nsprc/model/errors.h"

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

CsvRows ParseCsv(const std::string& text, const std::string& where) {
  CsvRows rows;
  std::vector<std::string> row(1);
  bool quoted = false;
  int line = 1;
  auto end_row = [&] {
    if (!rows.empty() && row.size() != rows.front().size()) {
      throw InputError(where + ", line " + std::to_string(line) + ": " +
                       std::to_string(row.size()) + " cells where the header has " +
                       std::to_string(rows.front().size()));
    }
    rows.push_back(std::move(row));
    row.assign(1, std::string());
  };
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        row.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        row.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      row.emplace_back();
    } else if (c == '\n') {
      end_row();
    } else {
      row.back() += c;
    }
    if (c == '\n') ++line;
  }
  if (quoted) throw InputError(where + ": a quoted cell is not closed");
  if (row.size() > 1 || !row.front().empty()) end_row();  // a last line without its line break
  return rows;
}

}  // namespace nsprc
