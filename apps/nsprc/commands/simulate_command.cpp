#include <cmath>
#include <iostream>
#include <memory>

#include "command.h"
#include "model_arguments.h"
#include "nsprc/io/simulation_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/sim/rhythm.h"

namespace nsprc::cli {
namespace {

struct SimulateArguments {
  ModelArguments model;
  AccuracyArguments accuracy;
  double t_end = 0.0;
  CLI::Option* t_end_option = nullptr;
  std::string out;
};

int RunSimulate(const SimulateArguments& args, const Provenance& provenance) {
  const auto model = args.model.Build();
  SimulationOptions options;
  options.accuracy = args.accuracy.accuracy;
  options.Validate();
  const bool given = args.t_end_option->count() > 0;
  if (given && !(std::isfinite(args.t_end) && args.t_end > 0)) {
    throw InputError("--t-end must be a positive finite time, got " + FormatNumber(args.t_end));
  }
  const double t_end = given ? args.t_end : model->spec().default_t_end;
  const std::string dir = args.out.empty() ? DefaultOutputDir(model->name()) : args.out;
  const SimulationResult result = Simulate(*model, model->InitialState(), 0.0, t_end, options);
  const SimulationOutput output =
      WriteSimulationOutput(dir, *model, options, result, provenance);

  const auto& unit = model->spec().time_unit;
  std::cout << model->name() << ": simulated 0 to " << result.t_end << " " << unit << " in "
            << result.seconds * 1e3 << " ms (" << result.counters.steps << " steps, "
            << result.counters.events << " events)\n";
  const RhythmSummary rhythm = SummarizeRhythm(model->spec(), result.trajectory);
  if (rhythm.last_period > 0) {
    std::cout.precision(9);
    std::cout << "  period between the last two phase-reference events: " << rhythm.last_period
              << " " << unit << "\n";
  }
  if (!output.plot.rendered) std::cout << "  plot: " << output.plot.message << "\n";
  std::cout << "  output: " << dir << "/ (trajectory.csv, events.csv, summary.json"
            << (output.plot.rendered ? ", trajectory.png" : "") << ")\n";
  if (!result.ok()) {
    std::cerr << "nsprc: simulation stopped early (" << ToString(result.status)
              << "): " << result.message << "\n";
    return kExitNumericalFailure;
  }
  return kExitOk;
}

}  // namespace

Command AddSimulateCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "simulate", "Integrate a model from its initial state; write trajectory, events and a plot");
  auto args = std::make_shared<SimulateArguments>();
  args->model.AddTo(*command);
  args->accuracy.AddTo(*command);
  args->t_end_option = command->add_option("--t-end", args->t_end, "End time in the model's time unit (default: the "
                                              "model's, 5000 ms for sns-hip)");
  command->add_option("--out", args->out, "Output folder (default: nsprc-out/MODEL)");
  return {command, [args](const Provenance& p) { return RunSimulate(*args, p); }};
}

}  // namespace nsprc::cli
