#include "nsprc/io/sensitivity_output.h"

#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "nsprc/io/internal/output_folder.h"
#include "nsprc/io/simulation_output.h"
#include "nsprc/io/internal/result_json.h"
#include "nsprc/io/internal/state_tables.h"
#include "nsprc/io/internal/summary_json.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

using Json = nlohmann::ordered_json;

std::string Cell(double value) { return FormatNumber(value); }

// The cells after "relative_effect": forward, then the check's, empty where not computed.
void AddOptionalCells(std::vector<std::string>& row, const SensitivityAnalysis& analysis,
                      bool forward_column, int parameter) {
  if (forward_column) {
    const ShapeResult* shape = analysis.ShapeOf(parameter);
    row.push_back(shape && shape->step.ok() ? Cell(shape->response.dT_dp) : "");
  }
  if (!analysis.checks.empty()) {
    const ParameterCheck* check = analysis.CheckOf(parameter);
    const bool ok = check && check->step.ok();
    row.push_back(ok ? Cell(check->fd.dT_dp) : "");
    row.push_back(ok ? Cell(check->relative_difference) : "");
  }
}

Json StepJson(const StepStatus& step) {
  Json out = {{"status", step.status}};
  if (!step.message.empty()) out["message"] = step.message;
  return out;
}

Json ShapeJson(const ModelSpec& spec, const ShapeResult& shape, const PeriodSensitivity* period,
               const std::string& stem) {
  Json out = StepJson(shape.step);
  if (!shape.step.ok()) return out;
  const ShapeResponse& r = shape.response;
  out["file"] = stem + ".csv";
  out["samples"] = r.samples.size();
  out["gamma1_at_phase_zero"] = StateObject(spec, r.samples.front().gamma1);
  out["forward_dT_dp"] = r.dT_dp;
  if (period != nullptr) {
    out["forward_relative_difference"] = shape.forward_relative_difference;
    out["forward_resolution"] = shape.forward_resolution;
  }
  out["diagnostics"] = {{"periodicity_error", r.periodicity_error},
                        {"phase_condition_error", r.phase_condition_error}};
  out["counts"] = CountsJson(r.counters);
  out["seconds"] = r.seconds;
  return out;
}

Json CheckJson(const ModelSpec& spec, const ParameterCheck& check) {
  Json out = StepJson(check.step);
  if (!check.step.ok()) return out;
  out["step"] = check.fd.step;
  // Differences at h/2 too where those at h disagreed: fd_dT_dp is then their extrapolation.
  out["steps"] = check.fd.extrapolated ? Json::array({check.fd.step, 0.5 * check.fd.step})
                                       : Json::array({check.fd.step});
  out["fd_dT_dp"] = check.fd.dT_dp;
  if (check.fd.extrapolated) out["dT_dp_truncation"] = check.fd.dT_dp_truncation;
  out["relative_difference"] = check.relative_difference;
  if (check.has_shape) {
    const ShapeAgreement& a = check.shape;
    Json components = Json::object();
    for (size_t k = 0; k < a.components.size(); ++k) {
      const ShapeComponentAgreement& c = a.components[k];
      components[spec.states[k].name] = {{"max_abs_gamma1", c.max_abs_gamma1},
                                         {"max_difference", c.max_difference},
                                         {"relative_difference", c.relative_difference}};
      if (check.fd.extrapolated) {
        components[spec.states[k].name]["max_truncation"] = c.max_truncation;
        components[spec.states[k].name]["relative_truncation"] = c.relative_truncation;
      }
    }
    out["shape"] = {{"relative_to", "max |gamma_1| of the iSRC, per state"},
                    {"samples_compared", a.samples_compared},
                    {"samples_near_events", a.samples_near_events},
                    {"worst", a.worst},
                    {"components", components}};
  }
  out["seconds"] = check.step.seconds;
  return out;
}

// One table parameter: its dT/dp with the parts, its iSRC and its check where there are any.
Json ParameterJson(const HybridModel& model, const SensitivityAnalysis& analysis, int parameter) {
  const ModelSpec& spec = model.spec();
  const ParameterInfo& info = spec.parameters[parameter];
  Json out = {{"parameter", info.name},
              {"value", model.parameters()[parameter]},
              {"unit", info.unit},
              {"dT_dp_unit", PeriodSensitivityUnit(spec, parameter)}};
  const PeriodSensitivity* period = analysis.PeriodOf(parameter);
  if (period != nullptr) {
    out["dT_dp"] = period->dT_dp;
    out["integral"] = period->integral;
    out["event_terms"] = period->event_terms;
    out["relative_effect"] = period->relative_effect;
  }
  if (const ShapeResult* shape = analysis.ShapeOf(parameter)) {
    out["isrc"] = ShapeJson(spec, *shape, period, ShapeResponseFileStem(spec, parameter));
  }
  if (const ParameterCheck* check = analysis.CheckOf(parameter)) {
    out["check"] = CheckJson(spec, *check);
  }
  return out;
}

// The part known once the cycle is found (or not).
Json SensitivitySummary(const HybridModel& model, const CycleOptions& cycle_options,
                        const SensitivityRequest& request, const LimitCycle& cycle,
                        const Provenance& provenance) {
  Json summary = SummaryHeader(model, provenance, "sensitivity");
  summary["accuracy"] = {{"cycle", AccuracyJson(cycle_options.simulation.accuracy)},
                         {"sensitivity", AccuracyJson(request.options.accuracy)}};
  summary["status"] = ToString(cycle.status);
  if (!cycle.message.empty()) summary["message"] = cycle.message;
  if (cycle.period > 0) summary["period"] = cycle.period;  // none if the search failed early
  summary["multipliers"] = ComplexListJson(cycle.multipliers);
  summary["phases"] = request.options.phases;
  summary["order"] = request.sort_by_effect ? "by |relative_effect|, largest first" : "as given";
  return summary;
}

PlotSpec ShapePlot(const ModelSpec& spec, int parameter, double dT_dp, const std::string& file) {
  const std::string name = EnhancedTextLiteral(spec.parameters[parameter].name);
  std::ostringstream title;
  title.precision(6);
  const std::string unit = PeriodSensitivityUnit(spec, parameter);
  title << spec.title << ": shape response (iSRC) to " << name << ", dT/d" << name << " = "
        << dT_dp;
  if (unit != "1") title << " " << EnhancedTextLiteral(unit);  // none for a dimensionless ratio
  PlotSpec plot;
  plot.title = title.str();
  plot.x_label =
      AxisLabel("t since phase zero", spec.time_unit) + " (time rescaled to the period)";
  // gamma_1 per state in display units (theta in deg per unit of p), in the model's panels.
  plot.panels = StatePanels(spec, file, {.per_unit = spec.parameters[parameter].unit});
  return plot;
}

Json TimingJson(const LimitCycle& cycle, const SensitivityAnalysis& analysis) {
  double isrc = 0.0, check = 0.0;
  for (const ShapeResult& s : analysis.shapes) isrc += s.step.seconds;
  for (const ParameterCheck& c : analysis.checks) check += c.step.seconds;
  const double total =
      cycle.seconds + analysis.iprc_step.seconds + analysis.periods_step.seconds + isrc + check;
  return {{"cycle_seconds", cycle.seconds},
          {"iprc_seconds", analysis.iprc_step.seconds},
          {"period_sensitivity_seconds", analysis.periods_step.seconds},
          {"isrc_seconds", isrc},
          {"check_seconds", check},
          {"total_seconds", total}};
}

// Every file this command may write but summary.json: an earlier run's iSRC of a parameter not
// asked for now would pass for this run's.
std::vector<std::string> SensitivityFiles(const ModelSpec& spec) {
  std::vector<std::string> names = {"sensitivity.csv"};
  for (int p = 0; p < static_cast<int>(spec.parameters.size()); ++p) {
    for (const char* extension : {".csv", ".gp", ".png"}) {
      names.push_back(ShapeResponseFileStem(spec, p) + extension);
    }
  }
  return names;
}

Json FileNames(const std::vector<std::filesystem::path>& files) {
  Json out = Json::array();
  for (const auto& f : files) out.push_back(f.filename().string());
  out.push_back("summary.json");
  return out;
}

}  // namespace

std::string PeriodSensitivityUnit(const ModelSpec& spec, int parameter) {
  return PerUnit(spec.time_unit, spec.parameters.at(parameter).unit);
}

std::string ShapeResponseFileStem(const ModelSpec& spec, int parameter) {
  std::string stem = "isrc_" + spec.parameters.at(parameter).name;
  for (char& c : stem) {
    const bool safe =
        std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
    if (!safe) c = '_';
  }
  return stem;
}

std::string SensitivityCsv(const HybridModel& model, const SensitivityAnalysis& analysis) {
  if (!analysis.periods_step.ok()) return "";
  const ModelSpec& spec = model.spec();
  std::vector<std::string> header = {"parameter",  "value",    "unit",        "dT_dp",
                                     "dT_dp_unit", "integral", "event_terms", "relative_effect"};
  const bool forward_column = !analysis.shapes.empty();
  if (forward_column) header.push_back("forward_dT_dp");
  if (!analysis.checks.empty()) {
    header.push_back("fd_dT_dp");
    header.push_back("fd_relative_difference");
  }
  CsvTable table(header);
  for (const PeriodSensitivity& e : analysis.periods.entries) {
    const ParameterInfo& info = spec.parameters[e.parameter];
    std::vector<std::string> row = {info.name,
                                    Cell(model.parameters()[e.parameter]),
                                    info.unit,
                                    Cell(e.dT_dp),
                                    PeriodSensitivityUnit(spec, e.parameter),
                                    Cell(e.integral),
                                    Cell(e.event_terms),
                                    Cell(e.relative_effect)};
    AddOptionalCells(row, analysis, forward_column, e.parameter);
    table.AddRow(row);
  }
  return table.text();
}

std::string ShapeResponseCsv(const ModelSpec& spec, const ShapeResponse& shape) {
  CsvTable table(StateHeader(spec, {"t"}));
  for (const ShapeSample& s : shape.samples) AddStateRow(table, s.t, s.gamma1);
  return table.text();
}

SensitivityOutput WriteSensitivityOutput(const std::filesystem::path& dir, const HybridModel& model,
                                         const CycleOptions& cycle_options,
                                         const SensitivityRequest& request, const LimitCycle& cycle,
                                         const SensitivityAnalysis& analysis,
                                         const Provenance& provenance) {
  const ModelSpec& spec = model.spec();
  OutputFolder folder(dir);
  folder.RemoveStale(SensitivityFiles(spec));
  SensitivityOutput out;
  if (analysis.periods_step.ok()) folder.Write("sensitivity.csv", SensitivityCsv(model, analysis));
  for (const ShapeResult& shape : analysis.shapes) {
    if (!shape.step.ok()) continue;
    const std::string stem = ShapeResponseFileStem(spec, shape.parameter);
    folder.Write(stem + ".csv", ShapeResponseCsv(spec, shape.response));
    const PeriodSensitivity* period = analysis.PeriodOf(shape.parameter);
    const double dT_dp = period != nullptr ? period->dT_dp : shape.response.dT_dp;
    const PlotResult plot =
        folder.Plot(ShapePlot(spec, shape.parameter, dT_dp, stem + ".csv"), stem);
    if (!plot.rendered && out.plot.message.empty()) out.plot = plot;  // the first that failed
  }

  Json summary = SensitivitySummary(model, cycle_options, request, cycle, provenance);
  const StepStatus overall = analysis.Overall();
  summary["status"] = overall.status;
  if (!overall.message.empty()) summary["message"] = overall.message;
  Json diagnostics = {{"cycle", CycleDiagnosticsJson(cycle)}};
  if (analysis.iprc_step.ok()) diagnostics["iprc"] = IprcDiagnosticsJson(analysis.iprc);
  summary["diagnostics"] = diagnostics;
  Json period_step = StepJson(analysis.periods_step);
  if (analysis.periods_step.ok()) {
    period_step["periodicity_error"] = analysis.periods.periodicity_error;
  }
  summary["period_sensitivity"] = period_step;
  Json parameters = Json::array();
  for (int p : analysis.table) parameters.push_back(ParameterJson(model, analysis, p));
  summary["sensitivities"] = parameters;
  if (request.check) {
    summary["check"] = {{"relative_step", request.check_step},
                        {"event_window", analysis.event_window},
                        {"accuracy", AccuracyJson(request.check_cycle.simulation.accuracy)}};
  }
  Json counts = {{"cycle", CountsJson(cycle.counters)}};
  if (analysis.iprc_step.ok()) counts["iprc"] = CountsJson(analysis.iprc.counters);
  if (analysis.periods_step.ok()) {
    counts["period_sensitivity"] = CountsJson(analysis.periods.counters);
  }
  summary["counts"] = counts;
  summary["timing"] = TimingJson(cycle, analysis);
  summary["files"] = FileNames(folder.files());
  folder.WriteSummary(summary);
  out.files = folder.files();
  return out;
}


}  // namespace nsprc
