#include "nsprc/io/coupling_output.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "nsprc/io/csv.h"
#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/internal/summary_json.h"
#include "nsprc/prc/phase_locking.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

// Numbers that may be NaN (a lag not measured) as JSON null.
Json NumberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

std::string PairName(const NetworkCoupling& c, const PairLocking& p) {
  return c.instances[p.second].name + "-" + c.instances[p.first].name;
}

// A column of coupling.csv: a term's H or a pair's drift on the lags. An interrupted run leaves
// the later terms' H (and the pairs' drifts) empty: those have no column.
struct Column {
  std::string name;   // H_TERM, drift_SECOND-FIRST
  std::string title;  // in the plot's key
  const std::vector<double>* values = nullptr;
  bool drift = false;
};

std::vector<Column> Columns(const NetworkCoupling& c) {
  std::vector<Column> out;
  for (const CouplingTermResult& t : c.terms) {
    if (c.Tabulated(t.h)) out.push_back({"H_" + t.name, t.name, &t.h, false});
  }
  for (const PairLocking& p : c.pairs) {
    if (c.Tabulated(p.drift)) out.push_back({"drift_" + PairName(c, p), PairName(c, p), &p.drift, true});
  }
  return out;
}

std::string CouplingCsv(const NetworkCoupling& c, const std::vector<Column>& columns) {
  std::vector<std::string> header = {"psi"};
  for (const Column& column : columns) header.push_back(column.name);
  CsvTable table(header);
  for (size_t i = 0; i < c.lags.size(); ++i) {
    std::vector<double> row = {c.lags[i]};
    for (const Column& column : columns) row.push_back((*column.values)[i]);
    table.AddRow(row);
  }
  return table.text();
}

// One row per locked lag; `zero` (0) is the drift there, for the plot.
std::string LocksCsv(const NetworkCoupling& c) {
  CsvTable table({"pair", "lag", "slope", "stable", "zero"});
  for (const PairLocking& p : c.pairs) {
    for (const LockedLag& l : p.locks) {
      table.AddRow(std::vector<std::string>{PairName(c, p), FormatNumber(l.lag), FormatNumber(l.slope),
                                            l.stable() ? "1" : "0", "0"});
    }
  }
  return table.text();
}

std::string ChecksCsv(const NetworkCoupling& c) {
  CsvTable table({"configuration", "coupling_scale", "pair", "predicted", "measured", "error",
                  "status", "zero"});
  for (const LockCheck& k : c.checks) {
    for (size_t p = 0; p < c.pairs.size() && p < k.predicted.size() && p < k.measured.size();
         ++p) {
      // Each pair's own error (LockCheck::error is the configuration's largest); nan where
      // either lag is missing.
      const double error = std::isfinite(k.predicted[p]) && std::isfinite(k.measured[p])
                               ? LagDistance(k.predicted[p], k.measured[p])
                               : std::nan("");
      table.AddRow(std::vector<std::string>{
          std::to_string(k.configuration + 1), FormatNumber(k.coupling_scale), PairName(c, c.pairs[p]),
          FormatNumber(k.predicted[p]), FormatNumber(k.measured[p]), FormatNumber(error), k.status,
          "0"});
    }
  }
  return table.text();
}

bool AnyFinite(const std::vector<double>& values) {
  return std::any_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// gnuplot stops at a plot whose every point is undefined: a column without a finite value is
// left out (and named in the title), a panel left without lines too. Empty if nothing is drawn.
std::optional<PlotSpec> CouplingPlot(const ModelSpec& spec, const NetworkCoupling& c,
                                     const std::vector<Column>& columns) {
  PlotSpec plot;
  plot.title = spec.title + ": phase interaction functions and the drift of the relative phases";
  plot.x_label = "lag psi [cycles]";
  PlotPanel h{"H [1]", {}};
  PlotPanel drift{"drift [cycles/cycle]", {}};
  std::string not_finite;
  for (size_t k = 0; k < columns.size(); ++k) {
    const Column& column = columns[k];
    if (!AnyFinite(*column.values)) {
      not_finite += (not_finite.empty() ? "" : ", ") + column.name;
      continue;
    }
    (column.drift ? drift : h)
        .series.push_back({.file = "coupling.csv", .x_column = 1,
                           .y_column = static_cast<int>(k) + 2,
                           .title = EnhancedTextLiteral(column.title)});
  }
  if (!not_finite.empty()) {
    plot.title += " (not drawn, not finite at any lag: " + EnhancedTextLiteral(not_finite) + ")";
  }
  const bool any_lock = std::any_of(c.pairs.begin(), c.pairs.end(),
                                    [](const PairLocking& p) { return !p.locks.empty(); });
  const bool any_measured = std::any_of(c.checks.begin(), c.checks.end(),
                                        [](const LockCheck& k) { return AnyFinite(k.measured); });
  if (!drift.series.empty() && any_lock) {
    drift.series.push_back({.file = "locks.csv", .x_column = 2, .y_column = 5, .title = "stable lag",
                            .points = true, .line_type = -1, .point_type = 7, .point_size = 1.2,
                            .y_expression = "($4 == 1 ? $5 : NaN)"});
    drift.series.push_back({.file = "locks.csv", .x_column = 2, .y_column = 5,
                            .title = "unstable lag", .points = true, .line_type = -1,
                            .point_type = 6, .point_size = 1.2,
                            .y_expression = "($4 == 0 ? $5 : NaN)"});
  }
  if (!drift.series.empty() && any_measured) {
    drift.series.push_back({.file = "checks.csv", .x_column = 5, .y_column = 8,
                            .title = "measured on the network", .points = true, .line_type = 3,
                            .point_type = 2, .point_size = 1.5});
  }
  for (PlotPanel* panel : {&h, &drift}) {
    if (!panel->series.empty()) plot.panels.push_back(*panel);
  }
  if (plot.panels.empty()) return std::nullopt;
  return plot;
}

std::string LagSensitivityCsv(const HybridModel& model, const NetworkCoupling& c) {
  // configuration: the check's (checks.csv) it was found at, from 1 (0: the pair's own lag).
  CsvTable table(
      {"parameter", "pair", "configuration", "lag", "dlag_dp", "measured_dlag_dp", "status"});
  for (const LagSensitivity& s : c.lag_sensitivities) {
    table.AddRow(std::vector<std::string>{model.spec().parameters[s.parameter].name,
                                          PairName(c, c.pairs[s.pair]),
                                          std::to_string(s.configuration + 1), FormatNumber(s.lag),
                                          FormatNumber(s.dlag_dp), FormatNumber(s.measured_dlag_dp),
                                          s.status});
  }
  return table.text();
}

Json InstancesJson(const NetworkCoupling& c) {
  Json out = Json::array();
  for (const InstanceCycle& i : c.instances) {
    Json j = {{"name", i.name}, {"driven", i.driven}, {"cycle_status", ToString(i.cycle->status)}};
    if (i.cycle->period > 0) {
      j["period"] = i.cycle->period;
      j["multipliers"] = ComplexListJson(i.cycle->multipliers);
      j["cycle_diagnostics"] = CycleDiagnosticsJson(*i.cycle);
    }
    if (i.driven && !i.iprc->samples.empty()) j["iprc_diagnostics"] = IprcDiagnosticsJson(*i.iprc);
    out.push_back(j);
  }
  return out;
}

Json PairsJson(const NetworkCoupling& c) {
  Json out = Json::array();
  for (const PairLocking& p : c.pairs) {
    Json locks = Json::array();
    for (const LockedLag& l : p.locks) {
      locks.push_back({{"lag", l.lag}, {"slope", l.slope}, {"stable", l.stable()}});
    }
    out.push_back({{"first", c.instances[p.first].name},
                   {"second", c.instances[p.second].name},
                   {"lag_is", "phase of second minus phase of first, in cycles"},
                   {"tabulated", c.Tabulated(p.drift)},  // not: interrupted before its drift
                   {"locks", locks}});
  }
  return out;
}

Json ChecksJson(const NetworkCoupling& c) {
  Json out = Json::array();
  for (const LockCheck& k : c.checks) {
    Json predicted = Json::array(), measured = Json::array();
    for (double v : k.predicted) predicted.push_back(NumberOrNull(v));
    for (double v : k.measured) measured.push_back(NumberOrNull(v));
    out.push_back({{"configuration", k.configuration + 1},
                   {"coupling_scale", k.coupling_scale},
                   {"status", k.status},
                   {"message", k.message},
                   {"period", k.period},
                   {"predicted", predicted},
                   {"measured", measured},
                   {"error", NumberOrNull(k.error)}});
  }
  return out;
}

}  // namespace

CycleOutput WriteCouplingOutput(const std::filesystem::path& dir, const HybridModel& network,
                                const NetworkCoupling& coupling, const CouplingSummary& status,
                                const Provenance& provenance) {
  OutputFolder folder(dir);
  const std::vector<Column> columns = Columns(coupling);
  const bool computed = !columns.empty();
  if (computed) {
    folder.Write("coupling.csv", CouplingCsv(coupling, columns));
    folder.Write("locks.csv", LocksCsv(coupling));
    if (!coupling.checks.empty()) folder.Write("checks.csv", ChecksCsv(coupling));
    if (!coupling.lag_sensitivities.empty()) {
      folder.Write("lag_sensitivity.csv", LagSensitivityCsv(network, coupling));
    }
  }
  Json summary = SummaryHeader(network, provenance, "coupling");
  summary["accuracy"] = AccuracyJson(status.accuracy);
  summary["status"] = status.status;
  if (!status.message.empty()) summary["message"] = status.message;
  summary["instances"] = InstancesJson(coupling);
  Json terms = Json::array();
  for (const CouplingTermResult& t : coupling.terms) {
    // Not tabulated: an interrupted run stopped before this term's H (no column in coupling.csv).
    const bool tabulated = coupling.Tabulated(t.h);
    terms.push_back({{"name", t.name},
                     {"driven", coupling.instances[t.driven].name},
                     {"driver", coupling.instances[t.driver].name},
                     {"tabulated", tabulated},
                     {"quadrature_error", tabulated ? NumberOrNull(t.quadrature_error) : Json()},
                     {"state_error", tabulated ? NumberOrNull(t.state_error) : Json()},
                     {"zero_to_accuracy", t.zero_to_accuracy}});
  }
  summary["terms"] = terms;
  summary["lags"] = coupling.lags.size();
  summary["pairs"] = PairsJson(coupling);
  summary["pairs_are_network"] = coupling.pairs_are_network;
  if (!coupling.pairs_are_network && !coupling.network_locks_done) {
    summary["network_locks"] = nullptr;  // the phase model did not run to its end: none known
  } else if (!coupling.pairs_are_network) {
    Json locks = Json::array();
    for (const NetworkLock& l : coupling.network_locks) {
      Json phases = Json::object();
      for (size_t i = 0; i < coupling.instances.size() && i < l.phases.size(); ++i) {
        phases[coupling.instances[i].name] = NumberOrNull(l.phases[i]);
      }
      locks.push_back({{"phases", phases}, {"period", l.period}, {"growth", l.growth},
                       {"stable", l.stable()}});
    }
    summary["network_locks"] = locks;
    summary["network_lock_starts"] = {{"tried", coupling.starts_tried},
                                      {"settled", coupling.starts_settled}};
  }
  if (!coupling.checks.empty()) summary["checks"] = ChecksJson(coupling);
  if (!status.warning.empty()) summary["warning"] = status.warning;
  if (!coupling.lag_sensitivities.empty()) {
    Json sensitivities = Json::array();
    for (const LagSensitivity& s : coupling.lag_sensitivities) {
      sensitivities.push_back({{"parameter", network.spec().parameters[s.parameter].name},
                               {"pair", PairName(coupling, coupling.pairs[s.pair])},
                               {"configuration", s.configuration + 1},
                               {"lag", s.lag},
                               {"dlag_dp", NumberOrNull(s.dlag_dp)},
                               {"measured_dlag_dp", NumberOrNull(s.measured_dlag_dp)},
                               {"status", s.status}});
    }
    summary["lag_sensitivities"] = sensitivities;
  }
  CycleOutput out;
  const std::optional<PlotSpec> plot =
      computed ? CouplingPlot(network.spec(), coupling, columns) : std::nullopt;
  if (plot) {
    out.plot = folder.Plot(*plot, "coupling");
    summary["plot"] = PlotJson(out.plot, "coupling");
  } else if (computed) {
    out.plot = {false, "nothing to draw: no H or drift is finite at any lag"};
    summary["plot"] = PlotJson(out.plot, "coupling");
  }
  folder.WriteSummary(summary);
  out.files = folder.files();
  return out;
}

}  // namespace nsprc
