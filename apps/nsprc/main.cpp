// nsprc: phase response curves of non-smooth oscillators.

#include <iostream>

#include "command.h"
#include "nsprc/prc/parallel_for.h"
#include "run_printer.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/option_fields.h"
#include "nsprc/version.h"

int main(int argc, char** argv) {
  using namespace nsprc;
  SetOptionNaming(OptionNaming::kCommandLine);  // messages name options as typed: --phases
  CLI::App app{
      "nsprc: infinitesimal phase response curves of non-smooth oscillators (switching surfaces, "
      "hard walls with sliding), by the adjoint method with jump conditions."};
  app.footer(
      "Exit codes: 0 ok; 1 a numerical failure (no stable cycle, grazing, chattering, ...: what "
      "was computed is written, with its status); 2 bad input; 3 an internal error (a bug); 130 "
      "interrupted (Ctrl-C or SIGTERM: what was done is written, with status interrupted).");
  app.set_version_flag("--version", std::string("nsprc ") + kVersion);
  app.require_subcommand(1);
  // Flag errors start as every other bad input does.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return "nsprc: error: " + std::string(e.what()) + "\nRun with --help for more information.\n";
  });
  std::vector<cli::Command> commands = {cli::AddModelsCommand(app), cli::AddParamsCommand(app),
                                        cli::AddCheckCommand(app)};
  for (auto& command : cli::AddAnalysisCommands(app)) commands.push_back(std::move(command));
  commands.push_back(cli::AddSweepMergeCommand(app));
  commands.push_back(cli::AddRerunCommand(app));
  commands.push_back(cli::AddImportOdeCommand(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? cli::kExitOk : cli::kExitBadInput;
  }
  const Provenance provenance = MakeProvenance(argc, argv);
  cli::InstallInterruptHandlers();
  for (const auto& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run(provenance);
    } catch (const InputError& e) {
      std::cerr << "nsprc: error: " << e.what() << "\n";
      return cli::kExitBadInput;
    } catch (const Interrupted&) {  // before there was anything to write
      std::cerr << "nsprc: interrupted\n";
      return cli::kExitInterrupted;
    } catch (const OutputError& e) {  // what was written before stays
      std::cerr << "nsprc: error: " << e.what() << "\n";
      return cli::kExitNumericalFailure;
    } catch (const std::exception& e) {
      std::cerr << "nsprc: internal error (a bug: please report it with the command line): "
                << e.what() << "\n";
      return cli::kExitInternalError;
    }
  }
  return cli::kExitBadInput;
}
