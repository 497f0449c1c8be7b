#pragma once

#include <CLI/CLI.hpp>
#include <functional>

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
Command AddSimulateCommand(CLI::App& app);
Command AddCycleCommand(CLI::App& app);
Command AddIprcCommand(CLI::App& app);
Command AddBruteForceCommand(CLI::App& app);
Command AddCompareCommand(CLI::App& app);
Command AddBenchCommand(CLI::App& app);
Command AddSensitivityCommand(CLI::App& app);
Command AddSweepCommand(CLI::App& app);

// Exit codes shared by all commands.
inline constexpr int kExitOk = 0;
inline constexpr int kExitNumericalFailure = 1;  // ran, but the result has a failure status
inline constexpr int kExitBadInput = 2;

}  // namespace nsprc::cli
