#include "nsprc/io/compare_output.h"

#include <nlohmann/json.hpp>
#include <vector>

#include "nsprc/io/bruteforce_output.h"
#include "nsprc/io/csv.h"
#include "nsprc/io/iprc_output.h"
#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/simulation_output.h"
#include "nsprc/io/internal/summary_json.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

Json AgreementJson(const ModelSpec& spec, const IprcAgreement& agreement) {
  Json components = Json::object();
  for (size_t k = 0; k < spec.states.size(); ++k) {
    const ComponentAgreement& c = agreement.components[k];
    components[spec.states[k].name] = {{"max_abs_z", c.max_abs_z},
                                       {"max_difference", c.max_difference},
                                       {"rms_difference", c.rms_difference},
                                       {"max_difference_all", c.max_difference_all}};
  }
  return {{"relative_to", "max |z| of the adjoint iPRC, per state"},
          {"event_window", agreement.event_window},
          {"phases_compared", agreement.phases_compared},
          {"phases_near_events", agreement.phases_near_events},
          {"worst", agreement.worst},
          {"components", components}};
}

// Fitzpatrick et al.'s Fig. 2: per panel, the adjoint iPRC as coloured lines and the brute force as black
// dots over them (dots of the line's colour would vanish into it); one key entry for the dots.
PlotSpec ComparePlot(const ModelSpec& spec, const BruteForceOptions& options) {
  PlotSpec plot;
  plot.title = spec.title + ": iPRC, adjoint (lines) and brute force at " +
               std::to_string(options.phases) + " phases (dots)";
  plot.x_label = AxisLabel("t since phase zero", spec.time_unit);
  plot.panels = StatePanels(spec, "iprc.csv", {.per_state = "z"});
  const std::vector<PlotPanel> dots = StatePanels(spec, "bruteforce.csv", {.per_state = "z", .points = true});
  for (size_t p = 0; p < plot.panels.size(); ++p) {
    for (size_t i = 0; i < dots[p].series.size(); ++i) {
      PlotSeries dot = dots[p].series[i];
      dot.line_type = -1;
      dot.title = i == 0 ? "brute force" : "";
      plot.panels[p].series.push_back(dot);
    }
  }
  return plot;
}

}  // namespace

std::string CompareCsv(const ModelSpec& spec, const Iprc& adjoint,
                       const BruteForceIprc& bruteforce) {
  std::vector<std::string> header = {"t"};
  for (const auto& s : spec.states) {
    header.push_back(s.name + "_adjoint");
    header.push_back(s.name + "_bruteforce");
  }
  CsvTable table(header);
  const std::vector<const IprcSample*> at = AdjointAtPhases(adjoint, bruteforce);
  for (size_t j = 0; j < bruteforce.samples.size(); ++j) {
    const BruteForceSample& b = bruteforce.samples[j];
    std::vector<double> row = {b.t};
    for (int k = 0; k < b.z.size(); ++k) {
      row.push_back(at[j]->z[k]);
      row.push_back(b.z[k]);
    }
    table.AddRow(row);
  }
  return table.text();
}

CompareOutput WriteCompareOutput(const std::filesystem::path& dir, const HybridModel& model,
                                 const BruteForceOptions& options, const LimitCycle& cycle,
                                 const Iprc& adjoint, const BruteForceIprc& bruteforce,
                                 const IprcAgreement& agreement, const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  OutputFolder folder(dir);
  folder.Write("iprc.csv", IprcCsv(spec, adjoint));
  folder.Write("bruteforce.csv", BruteForceCsv(spec, bruteforce));
  folder.Write("compare.csv", CompareCsv(spec, adjoint, bruteforce));

  Json summary = SummaryHeader(model, provenance, "compare");
  summary["accuracy"] = AccuracyJson(options.simulation.accuracy);
  summary["status"] = bruteforce.StatusCode();
  summary["period"] = cycle.period;
  summary["multipliers"] = ComplexListJson(cycle.multipliers);
  summary["agreement"] = AgreementJson(spec, agreement);
  summary["bruteforce"] = BruteForceRunJson(spec, bruteforce);
  summary["diagnostics"] = {{"cycle", CycleDiagnosticsJson(cycle)},
                            {"adjoint", IprcDiagnosticsJson(adjoint)}};
  summary["counts"] = {{"cycle", CountsJson(cycle.counters)},
                       {"adjoint", CountsJson(adjoint.counters)},
                       {"bruteforce", CountsJson(bruteforce.counters)}};
  const MethodTimes times = CompareMethodTimes(cycle, adjoint, bruteforce);
  summary["timing"] = {{"cycle_seconds", cycle.seconds},
                       {"iprc_seconds", adjoint.seconds},
                       {"adjoint_seconds", times.adjoint_seconds},  // cycle + iprc
                       {"bruteforce_seconds", times.bruteforce_seconds},
                       {"speedup", times.speedup}};

  CompareOutput out;
  out.plot = folder.Plot(ComparePlot(spec, options), "compare");
  summary["plot"] = PlotJson(out.plot, "compare");
  folder.WriteSummary(summary);
  out.files = folder.files();
  return out;
}

}  // namespace nsprc
