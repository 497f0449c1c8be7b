#include "nsprc/io/iprc_output.h"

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

// The part of the summary known once the cycle is found, whether or not an iPRC follows.
Json IprcSummary(const HybridModel& model, const CycleOptions& cycle_options,
                 const IprcOptions& iprc_options, const LimitCycle& cycle,
                 const Provenance& provenance) {
  Json summary = SummaryHeader(model, provenance, "iprc");
  summary["accuracy"] = {{"cycle", AccuracyJson(cycle_options.simulation.accuracy)},
                         {"adjoint", AccuracyJson(iprc_options.accuracy)}};
  summary["status"] = ToString(cycle.status);
  if (!cycle.message.empty()) summary["message"] = cycle.message;
  if (cycle.period > 0) summary["period"] = cycle.period;  // none if the search failed early
  summary["multipliers"] = ComplexListJson(cycle.multipliers);
  summary["phases"] = iprc_options.phases;
  return summary;
}

PlotSpec IprcPlot(const ModelSpec& spec) {
  PlotSpec plot;
  plot.title = spec.title + ": infinitesimal phase response curve (z . F = 1)";
  plot.x_label = AxisLabel("t since phase zero", spec.time_unit);
  plot.panels = StatePanels(spec, "iprc.csv", {.per_state = "z"});
  return plot;
}

}  // namespace

std::string IprcCsv(const ModelSpec& spec, const Iprc& iprc) {
  CsvTable table(StateHeader(spec, {"t"}));
  for (const IprcSample& sample : iprc.samples) AddStateRow(table, sample.t, sample.z);
  return table.text();
}

IprcOutput WriteIprcOutput(const std::filesystem::path& dir, const HybridModel& model,
                           const CycleOptions& cycle_options, const IprcOptions& iprc_options,
                           const LimitCycle& cycle, const Iprc& iprc,
                           const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  OutputFolder folder(dir);
  folder.Write("iprc.csv", IprcCsv(spec, iprc));

  Json summary = IprcSummary(model, cycle_options, iprc_options, cycle, provenance);
  if (!iprc.ok()) {  // the samples written are those computed before the sweep stopped
    summary["status"] = "adjoint_failed";
    summary["message"] = iprc.message;
  }
  summary["samples"] = iprc.samples.size();
  summary["z0"] = StateObject(spec, iprc.z0);
  summary["diagnostics"] = IprcDiagnosticsJson(iprc);
  summary["counts"] = {{"cycle", CountsJson(cycle.counters)},
                       {"adjoint", CountsJson(iprc.counters)}};
  summary["timing"] = {{"cycle_seconds", cycle.seconds},
                       {"adjoint_seconds", iprc.seconds},
                       {"total_seconds", cycle.seconds + iprc.seconds}};

  IprcOutput out;
  out.plot = folder.Plot(IprcPlot(spec), "iprc");
  summary["plot"] = PlotJson(out.plot, "iprc");
  folder.WriteSummary(summary);
  out.files = folder.files();
  return out;
}


}  // namespace nsprc
