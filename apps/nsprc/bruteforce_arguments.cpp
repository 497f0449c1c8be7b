#include "bruteforce_arguments.h"

#include <cmath>
#include <iostream>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "progress_bar.h"

namespace nsprc::cli {

void BruteForceArguments::AddTo(CLI::App& command) {
  cycle.AddTo(command);
  command.add_option("--phases", phases, "Equally spaced phases over one period")
      ->capture_default_str();
  command.add_option("--eps", eps, "Perturbation of each state, relative to its mean |x|")
      ->capture_default_str();
  command.add_option("--settle", settle, "At most this many periods for the phase shift to settle")
      ->capture_default_str();
  command.add_flag("--central", central,
                   "Central differences (default: one-sided, +eps, as in Fitzpatrick et al.)");
  command.add_option("--threads", threads, "Worker threads (0: every hardware thread)")
      ->capture_default_str();
}

BruteForceOptions BruteForceArguments::Options() const {
  // Checked here as well as in the library, so that the messages name the options as typed.
  if (phases < 1) {
    throw InputError("--phases must be at least 1, got " + std::to_string(phases));
  }
  if (!(std::isfinite(eps) && eps > 0)) {
    throw InputError("--eps must be a positive finite number, got " + FormatNumber(eps));
  }
  if (settle < 1) {
    throw InputError("--settle must be at least 1 period, got " + std::to_string(settle));
  }
  if (threads < 0) {
    throw InputError("--threads must be 0 (every hardware thread) or positive, got " +
                     std::to_string(threads));
  }
  BruteForceOptions options;
  options.phases = phases;
  options.eps_rel = eps;
  options.settle_periods = settle;
  options.central = central;
  options.threads = threads;
  options.simulation = cycle.Options().simulation;
  options.Validate();
  return options;
}

BruteForceIprc RunBruteForce(const HybridModel& model, const LimitCycle& cycle,
                             const BruteForceOptions& options) {
  ProgressBar bar("brute force", "phases");
  bar.Update(0, options.phases);  // at once: the first phase may take a while
  return ComputeBruteForceIprc(model, cycle, options,
                               [&bar](int done, int total) { bar.Update(done, total); });
}

void PrintBruteForce(const HybridModel& model, const BruteForceOptions& options,
                     const BruteForceIprc& bruteforce) {
  std::cout << model.name() << ": brute-force iPRC at " << options.phases << " phases in "
            << SecondsText(bruteforce.seconds) << " (" << bruteforce.simulations
            << " simulations on " << bruteforce.threads
            << (bruteforce.threads == 1 ? " thread" : " threads")
            << "; eps = " << FormatNumber(options.eps_rel) << " x mean |x_i|, "
            << (options.central ? "central" : "one-sided") << ")\n";
  if (bruteforce.unsettled > 0) {
    std::cout << "  note: " << bruteforce.unsettled << " samples had not settled within "
              << options.settle_periods << " periods (reported as they were)\n";
  }
  if (bruteforce.failed > 0) {
    std::cerr << "nsprc: " << bruteforce.failed
              << " perturbed runs failed (nan in bruteforce.csv); the first: "
              << bruteforce.first_failure << "\n";
  }
}

std::string SecondsText(double seconds) { return Significant(seconds, 3) + " s"; }

}  // namespace nsprc::cli
