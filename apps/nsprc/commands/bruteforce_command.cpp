#include <memory>

#include "bruteforce_arguments.h"
#include "command.h"
#include "nsprc/io/bruteforce_output.h"

namespace nsprc::cli {
namespace {

int RunBruteForceCommand(const BruteForceArguments& args, const Provenance& provenance) {
  const auto model = args.cycle.model.Build();
  const CycleOptions cycle_options = args.cycle.Options();
  const BruteForceOptions options = args.Options();
  const std::string dir = args.cycle.OutputDir(*model);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), cycle_options);
  if (!cycle.ok()) {
    const BruteForceOutput output =
        WriteBruteForceCycleFailure(dir, *model, options, cycle, provenance);
    PrintCycleFailure(cycle);
    PrintOutput(dir, output);
    return kExitNumericalFailure;
  }
  PrintCycle(*model, cycle);  // before the long part, so the period shows while it runs
  const BruteForceIprc bruteforce = RunBruteForce(*model, cycle, options);
  const BruteForceOutput output =
      WriteBruteForceOutput(dir, *model, options, cycle, bruteforce, provenance);
  PrintBruteForce(*model, options, bruteforce);
  PrintOutput(dir, output);
  return bruteforce.failed > 0 ? kExitNumericalFailure : kExitOk;
}

}  // namespace

Command AddBruteForceCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "bruteforce",
      "Direct iPRC for validation: at each phase, perturb each state, integrate until the phase "
      "shift settles, divide by the perturbation; writes bruteforce.csv and a plot");
  auto args = std::make_shared<BruteForceArguments>();
  args->AddTo(*command);
  return {command, [args](const Provenance& p) { return RunBruteForceCommand(*args, p); }};
}

}  // namespace nsprc::cli
