#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "cycle_arguments.h"
#include "nsprc/io/sensitivity_output.h"
#include "nsprc/model/errors.h"

namespace nsprc::cli {
namespace {

struct SensitivityArguments {
  CycleArguments cycle;
  std::vector<std::string> params;
  bool all = false;
  bool check = false;
  int phases = SensitivityOptions{}.phases;
};

std::string ParameterList(const ModelSpec& spec) {
  std::string names;
  for (const auto& p : spec.parameters) names += (names.empty() ? "" : ", ") + p.name;
  return names;
}

// The index of a --param name; a choice is named as such, since it has no derivative.
int ParameterIndex(const HybridModel& model, const std::string& name) {
  const ModelSpec& spec = model.spec();
  if (spec.ChoiceIndex(name) >= 0) {
    throw InputError("'" + name + "' is a choice of " + model.name() +
                     ", not a parameter: a discrete option has no sensitivity (set it with --set " +
                     name + "=VALUE; parameters: " + ParameterList(spec) + ")");
  }
  return ParameterIndexOrThrow(model, name);
}

// Everything checked before any computation, so that bad input exits 2 with nothing written.
SensitivityRequest MakeRequest(const SensitivityArguments& args, const HybridModel& model,
                               const CycleOptions& cycle_options) {
  if (args.params.empty() && !args.all) {
    throw InputError(
        "give the parameters: --param NAME (repeatable) for dT/dp and the iSRC of "
        "each, or --all for the table of dT/dp over every parameter (" +
        model.name() + ": " + ParameterList(model.spec()) + ")");
  }
  if (args.phases < 1) {
    throw InputError("--phases must be at least 1, got " + std::to_string(args.phases));
  }
  SensitivityRequest request;
  for (const auto& name : args.params) {
    const int p = ParameterIndex(model, name);
    // A repeated name counts once.
    if (std::find(request.shapes.begin(), request.shapes.end(), p) == request.shapes.end()) {
      request.shapes.push_back(p);
    }
  }
  if (args.all) {
    for (int p = 0; p < model.num_parameters(); ++p) request.table.push_back(p);
  } else {
    request.table = request.shapes;
  }
  request.sort_by_effect = args.all;
  request.check = args.check;
  request.options.phases = args.phases;
  request.options.accuracy = cycle_options.simulation.accuracy;
  request.options.Validate();
  request.check_cycle = cycle_options;
  return request;
}

std::string TimeText(double seconds) {
  return seconds < 1 ? Significant(seconds * 1e3, 3) + " ms" : Significant(seconds, 3) + " s";
}

void PrintWork(const HybridModel& model, const SensitivityRequest& request,
               const SensitivityAnalysis& analysis) {
  std::cout << model.name() << ": iPRC in " << TimeText(analysis.iprc_step.seconds);
  if (analysis.iprc_step.ok()) {
    std::cout << ", dT/dp of " << request.table.size() << " parameter"
              << (request.table.size() == 1 ? "" : "s") << " in "
              << TimeText(analysis.periods_step.seconds);
  }
  if (!analysis.shapes.empty()) {
    double seconds = 0.0;
    for (const ShapeResult& s : analysis.shapes) seconds += s.step.seconds;
    std::cout << ", iSRC of " << analysis.shapes.size() << " in " << TimeText(seconds);
  }
  if (!analysis.checks.empty()) {
    double seconds = 0.0;
    for (const ParameterCheck& c : analysis.checks) seconds += c.step.seconds;
    std::cout << ", finite differences in " << TimeText(seconds);
  }
  std::cout << "\n";
}

// parameter, value, dT/dp with its unit, relative effect and, with a check, the difference from
// the finite differences; in the analysis' order.
void PrintTable(const HybridModel& model, const SensitivityAnalysis& analysis) {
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
    std::cout << "    " << std::left << std::setw(width[0] + 2) << r.name << std::setw(width[1] + 2)
              << r.value << std::setw(width[2] + 2) << r.dT_dp;
    if (checked) {
      std::cout << std::setw(width[3] + 2) << r.effect << r.check;
    } else {
      std::cout << r.effect;
    }
    std::cout << "\n";
  }
  std::cout << std::right;
}

// One line per iSRC: its own dT/dp against the adjoint's, its diagnostics, and the check.
void PrintShapes(const HybridModel& model, const SensitivityAnalysis& analysis) {
  const ModelSpec& spec = model.spec();
  for (const ShapeResult& shape : analysis.shapes) {
    if (!shape.step.ok()) continue;
    const ShapeResponse& r = shape.response;
    std::cout << "  iSRC of " << spec.parameters[shape.parameter].name << ": ";
    if (analysis.PeriodOf(shape.parameter) != nullptr) {
      std::cout << "forward dT/dp within " << Significant(shape.forward_relative_difference, 2)
                << " of the adjoint's, ";
    }
    std::cout << "periodicity error " << Significant(r.periodicity_error, 2) << "\n";
    const ParameterCheck* check = analysis.CheckOf(shape.parameter);
    if (check == nullptr || !check->has_shape) continue;
    const ShapeAgreement& a = check->shape;
    size_t worst = 0;
    for (size_t k = 0; k < a.components.size(); ++k) {
      if (a.components[k].relative_difference > a.components[worst].relative_difference) {
        worst = k;
      }
    }
    std::cout << "    against finite differences: max difference " << Significant(a.worst, 2)
              << " of the state's max |gamma_1| (" << spec.states[worst].name << "), at "
              << a.samples_compared << " samples (" << a.samples_near_events << " within "
              << WithUnit(Significant(a.event_window, 3), spec.time_unit)
              << " of an event set apart)\n";
  }
}

// Every step that failed, on stderr: the rest was kept.
void PrintFailures(const SensitivityAnalysis& analysis) {
  const auto print = [](const StepStatus& step) {
    if (!step.ok()) std::cerr << "nsprc: " << step.status << ": " << step.message << "\n";
  };
  print(analysis.iprc_step);
  print(analysis.periods_step);
  for (const ShapeResult& s : analysis.shapes) print(s.step);
  for (const ParameterCheck& c : analysis.checks) print(c.step);
}

int RunSensitivity(const SensitivityArguments& args, const Provenance& provenance) {
  const auto model = args.cycle.model.Build();
  const CycleOptions cycle_options = args.cycle.Options();
  const SensitivityRequest request = MakeRequest(args, *model, cycle_options);
  const std::string dir = args.cycle.OutputDir(*model);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), cycle_options);
  if (!cycle.ok()) {
    const SensitivityOutput output =
        WriteSensitivityCycleFailure(dir, *model, cycle_options, request, cycle, provenance);
    PrintCycleFailure(cycle);
    PrintOutput(dir, output);
    return kExitNumericalFailure;
  }
  PrintCycle(*model, cycle);
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  const SensitivityOutput output =
      WriteSensitivityOutput(dir, *model, cycle_options, request, cycle, analysis, provenance);
  PrintWork(*model, request, analysis);
  if (analysis.periods_step.ok()) PrintTable(*model, analysis);
  PrintShapes(*model, analysis);
  PrintFailures(analysis);
  PrintOutput(dir, output);
  return analysis.Overall().ok() ? kExitOk : kExitNumericalFailure;
}

}  // namespace

Command AddSensitivityCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "sensitivity",
      "Static parameter sensitivity of the limit cycle: dT/dp by the adjoint method (with the "
      "terms of parameters that move a surface or a wall) and the infinitesimal shape response "
      "curve (iSRC) of each --param; --all tabulates dT/dp over every parameter");
  auto args = std::make_shared<SensitivityArguments>();
  args->cycle.AddTo(*command);
  command
      ->add_option("--param", args->params,
                   "A parameter: its dT/dp and its iSRC, isrc_NAME.csv (repeatable)")
      ->type_name("NAME");
  command->add_flag("--all", args->all,
                    "dT/dp of every parameter, sorted by relative effect p/T dT/dp");
  command->add_flag("--check", args->check,
                    "Also central finite differences from two more cycles at p +- 1e-4 |p|: of "
                    "the period for each parameter, and of the shape for each --param");
  command->add_option("--phases", args->phases, "iSRC output phases (plus both sides of events)")
      ->capture_default_str();
  return {command, [args](const Provenance& p) { return RunSensitivity(*args, p); }};
}

}  // namespace nsprc::cli
