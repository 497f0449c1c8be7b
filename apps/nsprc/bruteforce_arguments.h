#pragma once

// The part shared by the commands that run the brute-force iPRC (bruteforce, compare): their
// arguments, the run with a progress bar, and its report.

#include <CLI/CLI.hpp>
#include <string>

#include "cycle_arguments.h"
#include "nsprc/prc/bruteforce_iprc.h"

namespace nsprc::cli {

// The cycle's arguments and --phases, --eps, --settle, --central, --threads.
struct BruteForceArguments {
  CycleArguments cycle;
  int phases = BruteForceOptions{}.phases;
  double eps = BruteForceOptions{}.eps_rel;
  int settle = BruteForceOptions{}.settle_periods;
  bool central = BruteForceOptions{}.central;
  int threads = BruteForceOptions{}.threads;

  void AddTo(CLI::App& command);
  // Validated, with the integrator's accuracy: throws InputError naming the option as typed.
  BruteForceOptions Options() const;
};

// ComputeBruteForceIprc with a progress bar on stderr when it is a terminal.
BruteForceIprc RunBruteForce(const HybridModel& model, const LimitCycle& cycle,
                             const BruteForceOptions& options);

// "name: brute-force iPRC at N phases in S s (...)" on stdout; unsettled samples as a note, and
// failed perturbed runs on stderr.
void PrintBruteForce(const HybridModel& model, const BruteForceOptions& options,
                     const BruteForceIprc& bruteforce);

// "0.0912 s", "31.2 s": a wall-clock time to 3 significant digits.
std::string SecondsText(double seconds);

}  // namespace nsprc::cli
