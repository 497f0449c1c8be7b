#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

#include "nsprc/io/provenance.h"

namespace nsprc::cli {

// Each subcommand registers itself on the app and returns the action to run when it is chosen.
// Actions return the process exit code.
struct Command {
  CLI::App* app;
  std::function<int(const Provenance&)> run;
};

Command AddModelsCommand(CLI::App& app);
Command AddParamsCommand(CLI::App& app);
Command AddCheckCommand(CLI::App& app);
Command AddRerunCommand(CLI::App& app);
Command AddSweepMergeCommand(CLI::App& app);  // a sweep's shards -> the sweep's folder
Command AddImportOdeCommand(CLI::App& app);  // XPPAUT .ode -> model file
// One subcommand per analysis of the api's list.
std::vector<Command> AddAnalysisCommands(CLI::App& app);

// Exit codes shared by all commands (the README and --help list them).
inline constexpr int kExitOk = 0;
inline constexpr int kExitNumericalFailure = 1;  // ran, but the result has a failure status
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternalError = 3;  // a bug
inline constexpr int kExitInterrupted = 130;  // SIGINT or SIGTERM: what was done is written

}  // namespace nsprc::cli
