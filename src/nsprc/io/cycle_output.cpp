#include "nsprc/io/cycle_output.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/simulation_output.h"
#include "nsprc/io/internal/state_tables.h"
#include "nsprc/io/internal/summary_json.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

Json CycleSummary(const HybridModel& model, const CycleOptions& options, const LimitCycle& cycle,
                  const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  Json summary = SummaryHeader(model, provenance, "cycle");
  summary["accuracy"] = AccuracyJson(options.simulation.accuracy);
  summary["status"] = ToString(cycle.status);
  if (!cycle.message.empty()) summary["message"] = cycle.message;
  if (cycle.period > 0) summary["period"] = cycle.period;  // none if the search failed early
  // A failed search may stop before it has a phase-zero state or multipliers.
  if (cycle.x0.size() == model.num_states()) summary["x0"] = StateObject(spec, cycle.x0);
  summary["multipliers"] = ComplexListJson(cycle.multipliers);
  summary["trivial_multiplier"] = ComplexJson(cycle.trivial_multiplier);
  summary["diagnostics"] = {{"trivial_multiplier_error", cycle.trivial_multiplier_error},
                            {"closure_residual", cycle.closure_residual},
                            {"newton_iterations", cycle.newton_iterations}};
  // How the monodromy was found: swept along the integrator's steps, or integrated (see
  // LimitCycle::swept_trivial_multiplier_error).
  summary["diagnostics"]["monodromy"] =
      std::isnan(cycle.swept_trivial_multiplier_error) ? "magnus_sweep" : "integrated";
  if (!std::isnan(cycle.swept_trivial_multiplier_error)) {
    summary["diagnostics"]["swept_trivial_multiplier_error"] = cycle.swept_trivial_multiplier_error;
  }
  summary["transient"] = {{"time", cycle.transient_time}, {"periods", cycle.transient_periods}};
  if (!cycle.start.empty()) summary["transient"]["start"] = cycle.start;
  summary["clearances"] = ClearancesJson(spec, cycle);
  summary["counts"] = CountsJson(cycle.counters);
  summary["counts"]["events_per_period_by_kind"] = EventsByKindJson(cycle.trajectory.events);
  summary["timing"] = {{"seconds", cycle.seconds}};
  return summary;
}

PlotSpec CyclePlot(const ModelSpec& spec, double period) {
  std::ostringstream title;
  title.precision(9);
  title << spec.title << ": limit cycle, T = " << period << UnitSuffix(spec.time_unit);
  PlotSpec plot;
  plot.title = title.str();
  plot.x_label = AxisLabel("t since phase zero", spec.time_unit);
  plot.panels = StatePanels(spec, "cycle.csv");
  return plot;
}

}  // namespace

CycleOutput WriteCycleOutput(const std::filesystem::path& dir, const HybridModel& model,
                             const CycleOptions& options, const LimitCycle& cycle,
                             const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  OutputFolder folder(dir);
  Json summary = CycleSummary(model, options, cycle, provenance);
  CycleOutput out;
  if (!cycle.trajectory.times.empty()) {
    folder.Write("cycle.csv", TrajectoryCsv(spec, cycle.trajectory));
    folder.Write("events.csv", EventsCsv(spec, cycle.trajectory.events));
    out.plot = folder.Plot(CyclePlot(spec, cycle.period), "cycle");
    summary["plot"] = PlotJson(out.plot, "cycle");
  }
  folder.WriteSummary(summary);
  out.files = folder.files();
  return out;
}

CycleOutput WriteStoppedRun(const std::filesystem::path& dir, const HybridModel& model,
                            const RunStop& stop, const Accuracy& accuracy,
                            const LimitCycle& cycle, const Provenance& provenance) {
  OutputFolder folder(dir);
  Json summary = SummaryHeader(model, provenance, stop.result);
  summary["accuracy"] = AccuracyJson(accuracy);
  summary["status"] = stop.status;
  if (!stop.message.empty()) summary["message"] = stop.message;
  if (cycle.period > 0) summary["period"] = cycle.period;  // none if the search failed early
  summary["multipliers"] = ComplexListJson(cycle.multipliers);
  summary["diagnostics"] = CycleDiagnosticsJson(cycle);
  summary["counts"] = {{"cycle", CountsJson(cycle.counters)}};
  summary["timing"] = {{"cycle_seconds", cycle.seconds}, {"total_seconds", cycle.seconds}};
  folder.WriteSummary(summary);
  return {folder.files(), {}};
}

}  // namespace nsprc
