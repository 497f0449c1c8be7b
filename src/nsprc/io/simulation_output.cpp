#include "nsprc/io/simulation_output.h"

#include <map>
#include <nlohmann/json.hpp>

#include "nsprc/io/atomic_file.h"
#include "nsprc/io/csv.h"
#include "nsprc/io/summary_json.h"
#include "nsprc/sim/rhythm.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

std::vector<std::string> StateHeader(const ModelSpec& spec, std::vector<std::string> leading) {
  for (const auto& s : spec.states) leading.push_back(s.name);
  return leading;
}

std::string EventName(const ModelSpec& spec, const Event& e) {
  return e.kind == EventKind::kCrossing ? spec.surfaces[e.index].name : spec.walls[e.index].name;
}

std::string TrajectoryCsv(const ModelSpec& spec, const Trajectory& trajectory) {
  CsvTable table(StateHeader(spec, {"t"}));
  std::vector<double> row(spec.states.size() + 1);
  for (size_t i = 0; i < trajectory.times.size(); ++i) {
    row[0] = trajectory.times[i];
    for (size_t k = 0; k < spec.states.size(); ++k) row[k + 1] = trajectory.states[i][k];
    table.AddRow(row);
  }
  return table.text();
}

std::string EventsCsv(const ModelSpec& spec, const Trajectory& trajectory) {
  CsvTable table(StateHeader(spec, {"t", "kind", "name", "direction"}));
  for (const Event& e : trajectory.events) {
    std::vector<std::string> cells = {FormatNumber(e.t), ToString(e.kind), EventName(spec, e),
                                      std::to_string(e.direction)};
    for (int k = 0; k < e.x.size(); ++k) cells.push_back(FormatNumber(e.x[k]));
    table.AddRow(cells);
  }
  return table.text();
}

Json RhythmJson(const ModelSpec& spec, const RhythmSummary& rhythm) {
  Json out;
  out["phase_reference_events"] = rhythm.phase_times.size();
  if (rhythm.last_period > 0) {
    out["last_period"] = rhythm.last_period;
    Json ranges;
    for (size_t k = 0; k < spec.states.size(); ++k) {
      const StateInfo& s = spec.states[k];
      ranges[s.name] = {{"min", rhythm.minimum[k] * s.display_scale},
                        {"max", rhythm.maximum[k] * s.display_scale},
                        {"unit", s.display_unit.empty() ? s.unit : s.display_unit}};
    }
    out["range_over_last_period"] = ranges;
  }
  return out;
}

}  // namespace

std::vector<PlotPanel> StatePanels(const ModelSpec& spec, const std::string& file,
                                   const std::string& suffix) {
  std::vector<std::vector<std::string>> layout = spec.plot_panels;
  if (layout.empty()) {
    for (const auto& s : spec.states) layout.push_back({s.name});
  }
  std::vector<PlotPanel> panels;
  for (const auto& names : layout) {
    PlotPanel panel;
    for (const auto& name : names) {
      const int k = spec.StateIndex(name);
      const StateInfo& s = spec.states[k];
      const std::string unit = s.display_unit.empty() ? s.unit : s.display_unit;
      if (!panel.y_label.empty()) panel.y_label += ", ";
      panel.y_label += name + suffix;
      PlotSeries series;
      series.file = file;
      series.x_column = 1;
      series.y_column = k + 2;
      series.scale = s.display_scale;
      series.title = name;
      panel.series.push_back(series);
      if (&name == &names.back()) panel.y_label += " [" + unit + "]";
    }
    panels.push_back(std::move(panel));
  }
  return panels;
}

SimulationOutput WriteSimulationOutput(const std::filesystem::path& dir, const HybridModel& model,
                                       const SimulationOptions& options,
                                       const SimulationResult& result,
                                       const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  SimulationOutput out;
  EnsureDirectory(dir);
  auto write = [&](const char* name, const std::string& text) {
    WriteFileAtomically(dir / name, text);
    out.files.push_back(dir / name);
  };
  write("trajectory.csv", TrajectoryCsv(spec, result.trajectory));
  write("events.csv", EventsCsv(spec, result.trajectory));

  Json summary = SummaryHeader(model, provenance, "simulate");
  summary["accuracy"] = {{"rtol", options.accuracy.rtol}, {"atol", options.accuracy.atol}};
  summary["status"] = ToString(result.status);
  if (!result.ok()) summary["message"] = result.message;
  summary["t_begin"] = result.t_begin;
  summary["t_end"] = result.t_end;
  summary["initial_state"] = StateObject(spec, result.trajectory.states.empty()
                                                   ? model.InitialState()
                                                   : result.trajectory.states.front());
  summary["final_state"] = StateObject(spec, result.final_state);
  std::map<std::string, int> by_kind;
  for (const Event& e : result.trajectory.events) by_kind[ToString(e.kind)] += 1;
  const SimulationCounters& c = result.counters;
  summary["counts"] = {{"steps", c.steps},
                       {"rhs_evaluations", c.rhs_evaluations},
                       {"jacobian_evaluations", c.jacobian_evaluations},
                       {"root_function_evaluations", c.root_evaluations},
                       {"restarts", c.restarts},
                       {"events", c.events},
                       {"events_by_kind", by_kind}};
  summary["timing"] = {{"integration_seconds", result.seconds}};
  summary["rhythm"] = RhythmJson(spec, SummarizeRhythm(spec, result.trajectory));

  PlotSpec plot;
  plot.title = spec.title;
  plot.x_label = "t [" + spec.time_unit + "]";
  plot.panels = StatePanels(spec, "trajectory.csv");
  plot.script = dir / "trajectory.gp";
  plot.image = dir / "trajectory.png";
  out.plot = RenderPlot(plot);
  out.files.push_back(plot.script);
  if (out.plot.rendered) out.files.push_back(plot.image);
  summary["plot"] = out.plot.rendered ? Json("trajectory.png") : Json(out.plot.message);
  write("summary.json", summary.dump(2) + "\n");
  return out;
}

}  // namespace nsprc
