#include "nsprc/io/bruteforce_output.h"

#include <nlohmann/json.hpp>

#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/simulation_output.h"
#include "nsprc/io/internal/state_tables.h"
#include "nsprc/io/internal/summary_json.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

// The part of the summary known once the cycle search is over, whether or not it succeeded.
Json BruteForceSummary(const HybridModel& model, const BruteForceOptions& options,
                       const LimitCycle& cycle, const Provenance& provenance,
                       const std::string& command) {
  Json summary = SummaryHeader(model, provenance, command);
  summary["accuracy"] = AccuracyJson(options.simulation.accuracy);
  summary["status"] = ToString(cycle.status);
  if (!cycle.message.empty()) summary["message"] = cycle.message;
  if (cycle.period > 0) summary["period"] = cycle.period;  // none if the search failed early
  summary["multipliers"] = ComplexListJson(cycle.multipliers);
  return summary;
}

PlotSpec BruteForcePlot(const ModelSpec& spec, const BruteForceOptions& options) {
  PlotSpec plot;
  plot.title = spec.title + ": brute-force iPRC at " + std::to_string(options.phases) +
               " phases, eps = " + FormatNumber(options.eps_rel) + " x mean |x_i| (" +
               (options.central ? "central" : "one-sided") + ")";
  plot.x_label = AxisLabel("t since phase zero", spec.time_unit);
  plot.panels = StatePanels(spec, "bruteforce.csv", {.per_state = "z", .points = true});
  return plot;
}

}  // namespace

std::string BruteForceCsv(const ModelSpec& spec, const BruteForceIprc& bruteforce) {
  CsvTable table(StateHeader(spec, {"t"}));
  for (const BruteForceSample& sample : bruteforce.samples) AddStateRow(table, sample.t, sample.z);
  return table.text();
}

BruteForceOutput WriteBruteForceOutput(const std::filesystem::path& dir, const HybridModel& model,
                                       const BruteForceOptions& options, const LimitCycle& cycle,
                                       const BruteForceIprc& bruteforce,
                                       const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  OutputFolder folder(dir);
  folder.Write("bruteforce.csv", BruteForceCsv(spec, bruteforce));

  Json summary = BruteForceSummary(model, options, cycle, provenance, "bruteforce");
  summary["status"] = bruteforce.StatusCode();
  summary["bruteforce"] = BruteForceRunJson(spec, bruteforce);
  summary["diagnostics"] = CycleDiagnosticsJson(cycle);
  summary["counts"] = {{"cycle", CountsJson(cycle.counters)},
                       {"bruteforce", CountsJson(bruteforce.counters)}};
  summary["timing"] = {{"cycle_seconds", cycle.seconds},
                       {"bruteforce_seconds", bruteforce.seconds},
                       {"total_seconds", cycle.seconds + bruteforce.seconds}};

  BruteForceOutput out;
  out.plot = folder.Plot(BruteForcePlot(spec, options), "bruteforce");
  summary["plot"] = PlotJson(out.plot, "bruteforce");
  folder.WriteSummary(summary);
  out.files = folder.files();
  return out;
}


}  // namespace nsprc
