#include "nsprc/io/internal/plot_rows.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string_view>

namespace nsprc {
namespace {

// A line's fields at the columns asked for: their text and value.
struct Row {
  std::vector<std::string_view> text;  // x first, then the y columns
  std::vector<double> value;
};

// The comma-separated fields of `line`, as they are.
std::vector<std::string_view> Fields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (size_t begin = 0; begin <= line.size();) {
    const size_t end = std::min(line.find(',', begin), line.size());
    fields.push_back(line.substr(begin, end - begin));
    begin = end + 1;
  }
  return fields;
}

// The fields of `line` at the 1-based `columns` (x first), or nullopt if one is missing or not
// a number.
std::optional<Row> ReadRow(std::string_view line, const std::vector<int>& columns) {
  const std::vector<std::string_view> fields = Fields(line);
  Row row;
  for (int column : columns) {
    if (column > static_cast<int>(fields.size())) return std::nullopt;
    const std::string_view field = fields[column - 1];
    if (field.empty()) return std::nullopt;
    const std::string copy(field);
    char* stop = nullptr;
    const double value = std::strtod(copy.c_str(), &stop);
    if (*stop != '\0') return std::nullopt;
    row.text.push_back(field);
    row.value.push_back(value);
  }
  return row;
}

// The header's names at the 1-based `columns`, or nullopt if it has too few.
std::optional<std::vector<std::string_view>> ReadHeader(std::string_view line,
                                                        const std::vector<int>& columns) {
  const std::vector<std::string_view> all = Fields(line);
  std::vector<std::string_view> names;
  for (int column : columns) {
    if (column > static_cast<int>(all.size())) return std::nullopt;
    names.push_back(all[column - 1]);
  }
  return names;
}

}  // namespace

std::optional<std::string> PlotRows(const std::string& csv, int x_column,
                                    const std::vector<int>& y_columns, int buckets) {
  std::vector<std::string_view> lines;
  for (size_t begin = 0; begin < csv.size();) {
    size_t end = csv.find('\n', begin);
    if (end == std::string::npos) end = csv.size();
    if (end > begin) lines.emplace_back(csv.data() + begin, end - begin);
    begin = end + 1;
  }
  if (lines.size() <= 1 + 4 * static_cast<size_t>(buckets)) return std::nullopt;
  std::vector<int> columns = {x_column};
  columns.insert(columns.end(), y_columns.begin(), y_columns.end());
  // The header's names of the columns, as they are.
  const auto names = ReadHeader(lines.front(), columns);
  if (!names) return std::nullopt;
  std::vector<Row> rows;
  rows.reserve(lines.size() - 1);
  for (size_t i = 1; i < lines.size(); ++i) {
    auto row = ReadRow(lines[i], columns);
    if (!row || !std::isfinite(row->value[0])) return std::nullopt;
    rows.push_back(std::move(*row));
  }
  const double x0 = rows.front().value[0], x1 = rows.back().value[0];
  if (!(x1 > x0)) return std::nullopt;
  std::vector<bool> keep(rows.size(), false);
  auto bucket_of = [&](double x) {
    return std::clamp(static_cast<int>((x - x0) / (x1 - x0) * buckets), 0, buckets - 1);
  };
  for (size_t first = 0; first < rows.size();) {
    const int bucket = bucket_of(rows[first].value[0]);
    size_t end = first + 1;
    while (end < rows.size() && bucket_of(rows[end].value[0]) == bucket) ++end;
    keep[first] = keep[end - 1] = true;
    for (size_t c = 1; c < columns.size(); ++c) {
      size_t low = end, high = end;  // none yet
      for (size_t i = first; i < end; ++i) {
        const double y = rows[i].value[c];
        if (std::isnan(y)) {
          keep[i] = true;  // a gap in the line stays a gap
          continue;
        }
        if (low == end || y < rows[low].value[c]) low = i;
        if (high == end || y > rows[high].value[c]) high = i;
      }
      if (low != end) keep[low] = keep[high] = true;
    }
    first = end;
  }
  std::string out;
  auto append = [&out](const std::vector<std::string_view>& fields) {
    for (size_t c = 0; c < fields.size(); ++c) {
      if (c) out += ',';
      out += fields[c];
    }
    out += '\n';
  };
  append(*names);
  for (size_t i = 0; i < rows.size(); ++i) {
    if (keep[i]) append(rows[i].text);
  }
  return out;
}

}  // namespace nsprc
