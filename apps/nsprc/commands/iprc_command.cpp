#include <iostream>
#include <memory>
#include <stdexcept>

#include "command.h"
#include "cycle_arguments.h"
#include "nsprc/io/iprc_output.h"
#include "nsprc/model/errors.h"

namespace nsprc::cli {
namespace {

struct IprcArguments {
  CycleArguments cycle;
  int phases = IprcOptions{}.phases;
};

IprcOptions MakeIprcOptions(const IprcArguments& args) {
  // Checked here too, so that the message names the option as typed.
  if (args.phases < 1) {
    throw InputError("--phases must be at least 1, got " + std::to_string(args.phases));
  }
  IprcOptions options;
  options.phases = args.phases;
  options.accuracy = args.cycle.accuracy.accuracy;
  options.Validate();
  return options;
}

int RunIprc(const IprcArguments& args, const Provenance& provenance) {
  const auto model = args.cycle.model.Build();
  const CycleOptions cycle_options = args.cycle.Options();
  const IprcOptions iprc_options = MakeIprcOptions(args);
  const std::string dir = args.cycle.OutputDir(*model);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), cycle_options);
  if (!cycle.ok()) {
    const IprcOutput output =
        WriteIprcCycleFailure(dir, *model, cycle_options, iprc_options, cycle, provenance);
    PrintCycleFailure(cycle);
    PrintOutput(dir, output);
    return kExitNumericalFailure;
  }
  const Iprc iprc = ComputeIprc(*model, cycle, iprc_options);
  if (!iprc.ok()) throw std::runtime_error("iPRC: " + iprc.message);
  const IprcOutput output =
      WriteIprcOutput(dir, *model, cycle_options, iprc_options, cycle, iprc, provenance);

  PrintCycle(*model, cycle);
  std::cout << model->name() << ": iPRC at " << iprc_options.phases << " phases ("
            << iprc.samples.size() << " samples with both sides of each event) in "
            << Significant(iprc.seconds * 1e3, 3) << " ms ("
            << Significant((cycle.seconds + iprc.seconds) * 1e3, 3) << " ms in all)\n";
  std::cout << "  diagnostics: max |z . F - 1| " << Significant(iprc.max_normalization_error, 2)
            << ", periodicity error " << Significant(iprc.periodicity_error, 2) << "\n";
  PrintOutput(dir, output);
  return kExitOk;
}

}  // namespace

Command AddIprcCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "iprc",
      "Infinitesimal phase response curve of the model's limit cycle by the adjoint method, with "
      "jumps at switching surfaces and sliding on hard walls; writes iprc.csv and a plot");
  auto args = std::make_shared<IprcArguments>();
  args->cycle.AddTo(*command);
  command->add_option("--phases", args->phases, "Equally spaced output phases (plus event sides)")
      ->capture_default_str();
  return {command, [args](const Provenance& p) { return RunIprc(*args, p); }};
}

}  // namespace nsprc::cli
