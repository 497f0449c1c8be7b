#include <iostream>
#include <memory>

#include "command.h"
#include "cycle_arguments.h"
#include "nsprc/io/cycle_output.h"

namespace nsprc::cli {
namespace {

int RunCycle(const CycleArguments& args, const Provenance& provenance) {
  const auto model = args.model.Build();
  const CycleOptions options = args.Options();
  const std::string dir = args.OutputDir(*model);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), options);
  const CycleOutput output = WriteCycleOutput(dir, *model, options, cycle, provenance);
  if (!cycle.ok()) {
    PrintCycleFailure(cycle);
    PrintOutput(dir, output);
    return kExitNumericalFailure;
  }
  PrintCycle(*model, cycle);
  PrintOutput(dir, output);
  return kExitOk;
}

}  // namespace

Command AddCycleCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "cycle",
      "Find the stable limit cycle from the model's initial state: period, Floquet multipliers, "
      "one period's trajectory, events and a plot");
  auto args = std::make_shared<CycleArguments>();
  args->AddTo(*command);
  return {command, [args](const Provenance& p) { return RunCycle(*args, p); }};
}

}  // namespace nsprc::cli
