#include "nsprc/api/sensitivity_run.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

#include "nsprc/api/cycle_run.h"
#include "nsprc/api/report_text.h"
#include "nsprc/api/internal/run_steps.h"
#include "nsprc/io/cycle_output.h"
#include "nsprc/io/sensitivity_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
namespace {

std::string ParameterList(const ModelSpec& spec) {
  std::string names;
  for (const auto& p : spec.parameters) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

const Field kParamsField{.name = "params", .flag = "--param"};

// Whether messages name options as the command line's flags: there a choice is set with
// --set NAME=VALUE and a list by repeating a flag; elsewhere (Python) as a keyword and a list.
bool CommandLineNaming() { return OptionName(kParamsField) == CommandLineFlag(kParamsField); }

// The index of a named parameter; a choice is named as such, since it has no derivative.
int ParameterIndex(const HybridModel& model, const std::string& name) {
  const ModelSpec& spec = model.spec();
  if (spec.ChoiceIndex(name) >= 0) {
    throw InputError(QuoteInput(name) + " is a choice of " + model.name() +
                     ", not a parameter: a discrete option has no sensitivity (set it " +
                     (CommandLineNaming() ? "with --set " : "among the model's settings, ") +
                     name + "=VALUE; parameters: " + ParameterList(spec) + ")");
  }
  return ParameterIndexOrThrow(model, name);
}

SensitivityRequest MakeRequest(const SensitivityRunOptions& options, const HybridModel& model,
                               const CycleOptions& cycle_options) {
  if (options.params.empty() && !options.all) {
    const bool flags = CommandLineNaming();
    throw InputError("give the parameters: " +
                     std::string(flags ? "--param NAME (repeatable)" : "params=[NAME, ...]") +
                     " for dT/dp and the iSRC of each, or " + (flags ? "--all" : "all=True") +
                     " for the table of dT/dp over every parameter (" + model.name() + ": " +
                     ParameterList(model.spec()) + ")");
  }
  SensitivityRequest request;
  for (const auto& name : options.params) {
    const int p = ParameterIndex(model, name);
    if (std::find(request.shapes.begin(), request.shapes.end(), p) == request.shapes.end()) {
      request.shapes.push_back(p);
    }
  }
  if (options.all) {
    for (int p = 0; p < model.num_parameters(); ++p) request.table.push_back(p);
  } else {
    request.table = request.shapes;
  }
  request.sort_by_effect = options.all;
  request.check = options.check;
  request.options = options.sensitivity;
  request.options.accuracy = options.accuracy;
  request.options.Validate();
  request.check_cycle = cycle_options;
  return request;
}

void WorkReport(std::ostream& out, const HybridModel& model, const SensitivityRequest& request,
                const SensitivityAnalysis& analysis) {
  out << model.name() << ": iPRC in " << DurationText(analysis.iprc_step.seconds);
  if (analysis.iprc_step.ok()) {
    out << ", dT/dp of " << request.table.size() << " parameter"
        << (request.table.size() == 1 ? "" : "s") << " in "
        << DurationText(analysis.periods_step.seconds);
  }
  if (!analysis.shapes.empty()) {
    double seconds = 0.0;
    for (const ShapeResult& s : analysis.shapes) seconds += s.step.seconds;
    out << ", iSRC of " << analysis.shapes.size() << " in " << DurationText(seconds);
  }
  if (!analysis.checks.empty()) {
    double seconds = 0.0;
    for (const ParameterCheck& c : analysis.checks) seconds += c.step.seconds;
    out << ", finite differences in " << DurationText(seconds);
  }
  out << "\n";
}

// parameter, value, dT/dp with its unit, relative effect and, with a check, the difference from
// the finite differences; in the analysis' order.
void TableReport(std::ostream& out, const HybridModel& model, const SensitivityAnalysis& analysis) {
  const ModelSpec& spec = model.spec();
  struct Row {
    std::string name, value, dT_dp, effect, check;
  };
  std::vector<Row> rows = {{"parameter", "value", "dT/dp", "p/T dT/dp", "FD rel. diff."}};
  for (const PeriodSensitivity& e : analysis.periods.entries) {
    const ParameterInfo& info = spec.parameters[e.parameter];
    Row row{info.name, WithUnit(Significant(model.parameters()[e.parameter], 6), info.unit),
            WithUnit(Significant(e.dT_dp, 7), PeriodSensitivityUnit(spec, e.parameter)),
            Significant(e.relative_effect, 4), ""};
    if (const ParameterCheck* check = analysis.CheckOf(e.parameter)) {
      row.check =
          check->step.ok() ? Significant(check->relative_difference, 2) : check->step.status;
    }
    rows.push_back(row);
  }
  size_t width[4] = {0, 0, 0, 0};
  for (const Row& r : rows) {
    width[0] = std::max(width[0], r.name.size());
    width[1] = std::max(width[1], r.value.size());
    width[2] = std::max(width[2], r.dT_dp.size());
    width[3] = std::max(width[3], r.effect.size());
  }
  const bool checked = !analysis.checks.empty();
  for (const Row& r : rows) {
    out << "    " << std::left << std::setw(width[0] + 2) << r.name << std::setw(width[1] + 2)
        << r.value << std::setw(width[2] + 2) << r.dT_dp;
    if (checked) {
      out << std::setw(width[3] + 2) << r.effect << r.check;
    } else {
      out << r.effect;
    }
    out << "\n";
  }
  out << std::right;
}

// One line per check whose differences at h disagreed and were taken again at h/2: the table's
// difference is from their extrapolation, and the truncation estimate says how far h alone was off.
void ExtrapolationReport(std::ostream& out, const HybridModel& model,
                         const SensitivityAnalysis& analysis) {
  for (const ParameterCheck& check : analysis.checks) {
    if (!check.step.ok() || !check.fd.extrapolated) continue;
    const FiniteDifferenceSensitivity& fd = check.fd;
    out << "  finite differences of " << model.spec().parameters[check.parameter].name
        << " at h = " << Significant(fd.step, 3) << " and h/2, extrapolated: truncation estimate "
        << Significant(fd.dT_dp_truncation / std::max(std::abs(fd.dT_dp), fd.dT_dp_resolution), 2)
        << " of dT/dp\n";
  }
}

// One line per iSRC: its own dT/dp against the adjoint's, its diagnostics, and the check.
void ShapesReport(std::ostream& out, const HybridModel& model,
                  const SensitivityAnalysis& analysis) {
  const ModelSpec& spec = model.spec();
  for (const ShapeResult& shape : analysis.shapes) {
    if (!shape.step.ok()) continue;
    const ShapeResponse& r = shape.response;
    out << "  iSRC of " << spec.parameters[shape.parameter].name << ": ";
    if (const PeriodSensitivity* period = analysis.PeriodOf(shape.parameter)) {
      // Near zero a relative difference says little: what they may differ by does.
      if (shape.forward_resolution > kCheckTolerance * std::abs(period->dT_dp) * 10) {
        out << "forward dT/dp " << Significant(r.dT_dp, 2) << ", the adjoint's "
            << Significant(period->dT_dp, 2) << " (within the resolution "
            << Significant(shape.forward_resolution, 2) << "), ";
      } else {
        out << "forward dT/dp within " << Significant(shape.forward_relative_difference, 2)
            << " of the adjoint's, ";
      }
    }
    out << "periodicity error " << Significant(r.periodicity_error, 2) << "\n";
    const ParameterCheck* check = analysis.CheckOf(shape.parameter);
    if (check == nullptr || !check->has_shape) continue;
    const ShapeAgreement& a = check->shape;
    const int worst = std::max(a.worst_component, 0);
    out << "    against finite differences: max difference " << Significant(a.worst, 2)
        << " of the state's max |gamma_1| (" << spec.states[worst].name;
    if (check->fd.extrapolated && worst < static_cast<int>(a.components.size())) {
      out << ", truncation estimate " << Significant(a.components[worst].relative_truncation, 2);
    }
    out << "), at "
        << a.samples_compared << " samples (" << a.samples_near_events << " within "
        << WithUnit(Significant(a.event_window, 3), spec.time_unit)
        << " of an event, or of where the perturbed cycles meet it, set apart)\n";
  }
}

// Every step that failed: the rest was kept.
std::string FailedSteps(const SensitivityAnalysis& analysis) {
  std::string text;
  const auto add = [&](const StepStatus& step) {
    if (!step.ok()) text += (text.empty() ? "" : "\n") + step.status + ": " + step.message;
  };
  add(analysis.iprc_step);
  add(analysis.periods_step);
  for (const ShapeResult& s : analysis.shapes) add(s.step);
  for (const ShapeResult& s : analysis.shapes) {
    if (!s.disagreement.empty()) text += (text.empty() ? "" : "\n") + s.disagreement;
  }
  for (const ParameterCheck& c : analysis.checks) add(c.step);
  for (const ParameterCheck& c : analysis.checks) {
    if (!c.disagreement.empty()) text += (text.empty() ? "" : "\n") + c.disagreement;
  }
  return text;
}

}  // namespace

SensitivityRun RunSensitivity(const HybridModel& model, const SensitivityRunOptions& options,
                              const RunContext& context) {
  const Stopwatch clock;
  ValidateFields(options);
  const CycleOptions cycle_options = CycleRunOptions{options.accuracy}.ToCycleOptions();
  auto run = StartRecord<SensitivityRun>("sensitivity", model, options);
  run.request = MakeRequest(options, model, cycle_options);
  StagedOutput stage(context);
  if (FindCycleOrStop(run, stage, cycle_options, options, context)) {
    run.analysis = AnalyzeSensitivity(model, run.cycle, run.request);
    const StepStatus overall = run.analysis.Overall();
    if (!overall.ok()) run.status = {overall.status, FailedSteps(run.analysis)};
    if (stage.active()) {
      run.output = stage.Commit(WriteSensitivityOutput(stage.dir(), model, cycle_options,
                                                  run.request, run.cycle, run.analysis,
                                                  ProvenanceOf(*context.output, options)));
    }
  }
  run.seconds = clock.Seconds();
  return run;
}

std::string SensitivityRun::ResultsReport() const {
  std::ostringstream out;
  if (cycle.ok()) {
    WorkReport(out, *model, request, analysis);
    if (analysis.periods_step.ok()) TableReport(out, *model, analysis);
    ExtrapolationReport(out, *model, analysis);
    ShapesReport(out, *model, analysis);
  }
  return out.str();
}

std::string SensitivityRun::BriefReport() const {
  if (!ok()) return model->name() + ": sensitivity: " + StatusLine(*this);
  return model->name() + ": sensitivity ok, dT/dp of " + std::to_string(request.table.size()) +
         " parameters, " + std::to_string(analysis.shapes.size()) + " iSRCs";
}

}  // namespace nsprc
