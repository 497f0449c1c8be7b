#include "nsprc/io/internal/state_tables.h"

namespace nsprc {
namespace {

std::string EventName(const ModelSpec& spec, const Event& e) {
  return e.AtSurface() ? spec.surfaces[e.index].name : spec.walls[e.index].name;
}

}  // namespace

std::vector<std::string> StateHeader(const ModelSpec& spec, std::vector<std::string> leading) {
  for (const auto& s : spec.states) leading.push_back(s.name);
  return leading;
}

void AddStateRow(CsvTable& table, double t, const Vector& x) {
  std::vector<double> row(x.size() + 1);
  row[0] = t;
  for (int k = 0; k < x.size(); ++k) row[k + 1] = x[k];
  table.AddRow(row);
}

std::string TrajectoryCsv(const ModelSpec& spec, const Trajectory& trajectory) {
  CsvTable table(StateHeader(spec, {"t"}));
  for (size_t i = 0; i < trajectory.times.size(); ++i) {
    AddStateRow(table, trajectory.times[i], trajectory.states[i]);
  }
  return table.text();
}

std::string EventsCsv(const ModelSpec& spec, const std::vector<Event>& events) {
  CsvTable table(StateHeader(spec, {"t", "kind", "name", "direction"}));
  for (const Event& e : events) {
    std::vector<std::string> cells = {FormatNumber(e.t), ToString(e.kind), EventName(spec, e),
                                      std::to_string(e.direction)};
    for (int k = 0; k < e.x.size(); ++k) cells.push_back(FormatNumber(e.x[k]));
    table.AddRow(cells);
  }
  return table.text();
}

}  // namespace nsprc
