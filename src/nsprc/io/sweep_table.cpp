#include "nsprc/io/sweep_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "nsprc/io/csv.h"
#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

const char* MatchText(RhythmMatch match) {
  switch (match) {
    case RhythmMatch::kSame:
      return "yes";
    case RhythmMatch::kDifferent:
      return "no";
    case RhythmMatch::kUnknown:
      break;
  }
  return "";
}

struct CounterColumn {
  const char* name;
  long SimulationCounters::*member;
};
// As summary.json's "counts" name them.
constexpr CounterColumn kCounterColumns[] = {
    {"steps", &SimulationCounters::steps},
    {"rhs_evaluations", &SimulationCounters::rhs_evaluations},
    {"jacobian_evaluations", &SimulationCounters::jacobian_evaluations},
    {"root_function_evaluations", &SimulationCounters::root_evaluations},
    {"restarts", &SimulationCounters::restarts},
    {"events", &SimulationCounters::events}};

std::vector<std::string> SweepHeader(const std::vector<SweepAxis>& axes) {
  std::vector<std::string> header = {"index"};
  for (const SweepAxis& axis : axes) header.push_back(axis.name);
  header.insert(header.end(), SweepResultColumns().begin(), SweepResultColumns().end());
  return header;
}

std::vector<std::string> DetailsHeader(int num_states) {
  std::vector<std::string> header = {"index", "observed", "seconds"};
  for (const CounterColumn& c : kCounterColumns) header.push_back(c.name);
  header.push_back("multipliers");
  for (int k = 1; k <= num_states; ++k) {
    header.push_back("mu" + std::to_string(k) + "_re");
    header.push_back("mu" + std::to_string(k) + "_im");
  }
  return header;
}

// One row of a table read back: its cells by column, each checked as what its column holds;
// a bad cell is InputError naming the table, the line and the column.
class RowReader {
 public:
  RowReader(const std::string& table, const std::vector<std::string>& header,
            const std::vector<std::string>& cells, size_t line)
      : table_(table), header_(header), cells_(cells), line_(line) {}

  const std::string& Text(size_t column) const { return cells_.at(column); }
  double Number(size_t column) const {
    const ReadNumberResult number = ReadNumber(Text(column));
    if (number.outcome != ReadNumberResult::kOk) Bad(column, "is not a number");
    return number.value;
  }
  double Finite(size_t column) const {
    const double value = Number(column);
    if (!std::isfinite(value)) Bad(column, "is not a finite number");
    return value;
  }
  long Whole(size_t column, long min, long max) const {
    const std::string& text = Text(column);
    long value = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < min ||
        value > max) {
      Bad(column, "is not a whole number from " + std::to_string(min) + " to " +
                      std::to_string(max));
    }
    return value;
  }
  [[noreturn]] void Bad(size_t column, const std::string& what) const {
    throw InputError(table_ + ", line " + std::to_string(line_) + ", column " +
                     header_.at(column) + ": " + QuoteInput(Text(column)) + " " + what);
  }

 private:
  const std::string& table_;
  const std::vector<std::string>& header_;
  const std::vector<std::string>& cells_;
  size_t line_;
};

CsvRows ParseTable(const std::string& text, const std::string& table,
                   const std::vector<std::string>& header, const std::string& expected) {
  CsvRows rows = ParseCsv(text, table);
  if (rows.empty() || rows.front() != header) {
    throw InputError(table + ": its header is not " + expected);
  }
  return rows;
}

RhythmMatch MatchFromText(const RowReader& row, size_t column) {
  for (const RhythmMatch match : {RhythmMatch::kSame, RhythmMatch::kDifferent,
                                  RhythmMatch::kUnknown}) {
    if (row.Text(column) == MatchText(match)) return match;
  }
  row.Bad(column, "is not yes, no or empty");
}

SweepPoint ReadSweepRow(const RowReader& row, int axes, int grid_points) {
  SweepPoint p;
  size_t k = 0;
  p.index = static_cast<int>(row.Whole(k++, 0, grid_points - 1));
  for (int a = 0; a < axes; ++a) p.values.push_back(row.Finite(k++));
  const auto status = SweepStatusFromString(row.Text(k));
  if (!status) row.Bad(k, "is not a sweep point's status");
  p.status = *status;
  p.message = row.Text(++k);
  p.period = row.Number(++k);
  p.max_multiplier = row.Number(++k);
  p.trivial_multiplier_error = row.Number(++k);
  p.max_normalization_error = row.Number(++k);
  p.rhythm = row.Text(++k);
  p.same_rhythm = MatchFromText(row, ++k);
  p.rhythm_period = row.Number(++k);
  p.events = row.Text(++k);
  return p;
}

void ReadDetailsRow(const RowReader& row, int num_states, SweepPoint& p) {
  size_t k = 1;  // after the index, checked by the caller
  p.observed = row.Whole(k++, 0, 1) == 1;
  p.seconds = row.Number(k++);
  for (const CounterColumn& c : kCounterColumns) p.counters.*c.member = row.Whole(k++, 0, 1L << 62);
  const long multipliers = row.Whole(k++, 0, num_states);
  for (long m = 0; m < multipliers; ++m) {
    const double re = row.Number(k + 2 * m), im = row.Number(k + 2 * m + 1);
    p.multipliers.emplace_back(re, im);
  }
}

}  // namespace

const std::vector<std::string>& SweepResultColumns() {
  static const std::vector<std::string> names = {"status",
                                                 "message",
                                                 "period",
                                                 "max_nontrivial_multiplier",
                                                 "trivial_multiplier_error",
                                                 "max_normalization_error",
                                                 "rhythm",
                                                 "same_rhythm",
                                                 "rhythm_period",
                                                 "events",
                                                 "iprc_file"};
  return names;
}

std::string SweepIprcFile(int index, int points) {
  const int digits = std::max(4, static_cast<int>(std::to_string(std::max(points - 1, 0)).size()));
  std::string number = std::to_string(index);
  number.insert(0, std::max(0, digits - static_cast<int>(number.size())), '0');
  return "iprc/point_" + number + ".csv";
}

std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepPoint>& points) {
  CsvTable table(SweepHeader(axes));
  int total = 1;
  for (const SweepAxis& axis : axes) total *= axis.count;
  for (const SweepPoint& p : points) {
    std::vector<std::string> row = {std::to_string(p.index)};
    for (double v : p.values) row.push_back(FormatNumber(v));
    row.push_back(ToString(p.status));
    row.push_back(p.message);
    row.push_back(FormatNumber(p.period));
    row.push_back(FormatNumber(p.max_multiplier));
    row.push_back(FormatNumber(p.trivial_multiplier_error));
    row.push_back(FormatNumber(p.max_normalization_error));
    row.push_back(p.rhythm);
    row.push_back(MatchText(p.same_rhythm));
    row.push_back(FormatNumber(p.rhythm_period));
    row.push_back(p.events);
    row.push_back(p.ok() ? SweepIprcFile(p.index, total) : "");
    table.AddRow(row);
  }
  return table.text();
}

std::string SweepDetailsCsv(const std::vector<SweepPoint>& points, int num_states) {
  CsvTable table(DetailsHeader(num_states));
  for (const SweepPoint& p : points) {
    std::vector<std::string> row = {std::to_string(p.index), p.observed ? "1" : "0",
                                    FormatNumber(p.seconds)};
    for (const CounterColumn& c : kCounterColumns) row.push_back(std::to_string(p.counters.*c.member));
    const int multipliers = std::min(static_cast<int>(p.multipliers.size()), num_states);
    row.push_back(std::to_string(multipliers));
    for (int k = 0; k < num_states; ++k) {
      row.push_back(FormatNumber(k < multipliers ? p.multipliers[k].real() : SweepPoint::kNaN));
      row.push_back(FormatNumber(k < multipliers ? p.multipliers[k].imag() : SweepPoint::kNaN));
    }
    table.AddRow(row);
  }
  return table.text();
}

std::vector<SweepPoint> ReadSweepTables(const std::string& sweep_csv,
                                        const std::string& details_csv,
                                        const std::vector<SweepAxis>& axes, int num_states,
                                        const std::string& where) {
  int grid_points = 1;
  for (const SweepAxis& axis : axes) grid_points *= axis.count;
  const std::string sweep_table = where + ": sweep.csv";
  const std::vector<std::string> sweep_header = SweepHeader(axes);
  std::string names;
  for (const SweepAxis& axis : axes) names += (names.empty() ? "" : ", ") + axis.name;
  const CsvRows sweep_rows =
      ParseTable(sweep_csv, sweep_table, sweep_header, "that of a sweep of " + names);

  const std::string details_table = where + ": shard.csv";
  const std::vector<std::string> details_header = DetailsHeader(num_states);
  const CsvRows details_rows =
      ParseTable(details_csv, details_table, details_header, "that of a shard's details");
  if (details_rows.size() != sweep_rows.size()) {
    throw InputError(where + ": shard.csv has " + std::to_string(details_rows.size() - 1) +
                     " points, sweep.csv " + std::to_string(sweep_rows.size() - 1));
  }

  std::vector<std::vector<double>> axis_values;
  for (const SweepAxis& axis : axes) axis_values.push_back(axis.Values());
  std::vector<SweepPoint> points;
  for (size_t r = 1; r < sweep_rows.size(); ++r) {
    const RowReader row(sweep_table, sweep_header, sweep_rows[r], r + 1);
    SweepPoint point = ReadSweepRow(row, static_cast<int>(axes.size()), grid_points);
    const std::vector<double> grid = GridPointValues(axis_values, point.index);
    for (size_t a = 0; a < axes.size(); ++a) {
      if (point.values[a] != grid[a]) {
        row.Bad(1 + a, "is not the grid's " + axes[a].name + " at point " +
                           std::to_string(point.index) + " (" + FormatNumber(grid[a]) + ")");
      }
    }
    if (!points.empty() && point.index <= points.back().index) {
      row.Bad(0, "is not after the row before's index (the rows are in grid order)");
    }
    const RowReader details(details_table, details_header, details_rows[r], r + 1);
    if (details.Text(0) != row.Text(0)) details.Bad(0, "is not sweep.csv's point on this line");
    ReadDetailsRow(details, num_states, point);
    points.push_back(std::move(point));
  }
  return points;
}

void CheckSweepIprcFile(const std::string& text, const std::string& where, const ModelSpec& spec,
                        const SweepPoint& point) {
  std::vector<std::string> header = {"t"};
  for (const StateInfo& state : spec.states) header.push_back(state.name);
  const CsvRows rows = ParseTable(text, where, header, "t and the model's states");
  double last = 0.0;
  for (size_t r = 1; r < rows.size(); ++r) {
    const RowReader row(where, header, rows[r], r + 1);
    for (size_t k = 0; k < header.size(); ++k) row.Finite(k);
    const double t = row.Number(0);
    if (t < last) row.Bad(0, "is before the line before's t (the samples are in order of t)");
    last = t;
  }
  // The samples end at the event that closes the period: a file cut short ends before it.
  if (rows.size() < 2 || last != point.period) {
    throw InputError(where + ": its samples end at t = " + FormatNumber(last) +
                     ", not at the period " + FormatNumber(point.period) +
                     " (the file is cut short, or another point's)");
  }
}

}  // namespace nsprc
