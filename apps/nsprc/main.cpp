// nsprc: phase response curves of non-smooth oscillators.

#include <iostream>

#include "command.h"
#include "nsprc/model/errors.h"
#include "nsprc/version.h"

int main(int argc, char** argv) {
  using namespace nsprc;
  CLI::App app{
      "nsprc: infinitesimal phase response curves of non-smooth oscillators (switching surfaces, "
      "hard walls with sliding), by the adjoint method with jump conditions."};
  app.set_version_flag("--version", std::string("nsprc ") + kVersion);
  app.require_subcommand(1);
  const std::vector<cli::Command> commands = {
      cli::AddModelsCommand(app), cli::AddParamsCommand(app), cli::AddSimulateCommand(app),
      cli::AddCycleCommand(app), cli::AddIprcCommand(app), cli::AddBruteForceCommand(app),
      cli::AddCompareCommand(app), cli::AddBenchCommand(app),
      cli::AddSensitivityCommand(app), cli::AddSweepCommand(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  const Provenance provenance = MakeProvenance(argc, argv);
  for (const auto& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run(provenance);
    } catch (const InputError& e) {
      std::cerr << "nsprc: error: " << e.what() << "\n";
      return cli::kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "nsprc: internal error: " << e.what() << "\n";
      return cli::kExitNumericalFailure;
    }
  }
  return cli::kExitBadInput;
}
