#include "nsprc/io/simulation_output.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/internal/state_tables.h"
#include "nsprc/io/internal/summary_json.h"
#include "nsprc/model/format.h"
#include "nsprc/sim/rhythm.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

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
                                   const StatePanelStyle& style) {
  std::vector<std::vector<std::string>> layout = spec.plot_panels;
  if (layout.empty()) {
    for (const auto& s : spec.states) layout.push_back({s.name});
  }
  const bool per_state = !style.per_state.empty();
  std::vector<PlotPanel> panels;
  auto label_of = [&](const std::string& name) {
    // gnuplot's enhanced text: "z_{theta}" draws theta as z's subscript ("z_theta" would
    // subscript only the t).
    const std::string shown = EnhancedTextLiteral(name);
    return per_state ? style.per_state + "_{" + shown + "}" : shown;
  };
  for (const auto& names : layout) {
    PlotPanel panel;
    std::vector<std::string> labels, own_labels;  // own: without the network's instance prefix
    std::string unit;
    for (const auto& name : names) {
      const int k = spec.StateIndex(name);
      const StateInfo& s = spec.states[k];
      const std::string state_unit = s.display_unit.empty() ? s.unit : s.display_unit;
      unit = state_unit;
      if (per_state) unit = PerUnit(spec.time_unit, state_unit);
      if (!style.per_unit.empty()) unit = EnhancedTextLiteral(PerUnit(state_unit, style.per_unit));
      const std::string label = label_of(name);
      labels.push_back(label);
      const std::string own = label_of(name.substr(name.find('.') + 1));
      if (std::find(own_labels.begin(), own_labels.end(), own) == own_labels.end()) {
        own_labels.push_back(own);
      }
      PlotSeries series;
      series.file = file;
      series.x_column = 1;
      series.y_column = k + 2;
      // A time per state unit is shown per display unit: ms/deg = (ms/rad) / (deg/rad).
      series.scale = per_state ? 1.0 / s.display_scale : s.display_scale;
      series.title = label;
      series.points = style.points;
      panel.series.push_back(series);
    }
    // Many instances' states in one panel: the axis names the states, the key the instances.
    for (const std::string& label : labels.size() > 4 ? own_labels : labels) {
      if (!panel.y_label.empty()) panel.y_label += ", ";
      panel.y_label += label;
    }
    panel.y_label = AxisLabel(panel.y_label, unit);
    panels.push_back(std::move(panel));
  }
  return panels;
}

SimulationOutput WriteSimulationOutput(const std::filesystem::path& dir, const HybridModel& model,
                                       const SimulationOptions& options,
                                       const SimulationResult& result,
                                       const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  OutputFolder folder(dir);
  folder.Write("trajectory.csv", TrajectoryCsv(spec, result.trajectory));
  folder.Write("events.csv", EventsCsv(spec, result.trajectory.events));

  Json summary = SummaryHeader(model, provenance, "simulate");
  summary["accuracy"] = AccuracyJson(options.accuracy);
  summary["status"] = ToString(result.status);
  if (!result.ok()) summary["message"] = result.message;
  summary["t_begin"] = result.t_begin;
  summary["t_end"] = result.t_end;
  summary["initial_state"] = StateObject(spec, result.trajectory.states.empty()
                                                   ? model.InitialState()
                                                   : result.trajectory.states.front());
  summary["final_state"] = StateObject(spec, result.final_state);
  summary["counts"] = CountsJson(result.counters);
  summary["counts"]["events_by_kind"] = EventsByKindJson(result.trajectory.events);
  summary["timing"] = {{"integration_seconds", result.seconds}};
  summary["rhythm"] = RhythmJson(spec, SummarizeRhythm(spec, result.trajectory));

  PlotSpec plot;
  plot.title = spec.title;
  plot.x_label = AxisLabel("t", spec.time_unit);
  plot.panels = StatePanels(spec, "trajectory.csv");
  SimulationOutput out;
  out.plot = folder.Plot(plot, "trajectory");
  summary["plot"] = PlotJson(out.plot, "trajectory");
  folder.WriteSummary(summary);
  out.files = folder.files();
  return out;
}

}  // namespace nsprc
