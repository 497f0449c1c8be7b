#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "bruteforce_arguments.h"
#include "command.h"
#include "nsprc/io/bruteforce_output.h"
#include "nsprc/io/compare_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc::cli {
namespace {

struct CompareArguments {
  BruteForceArguments bruteforce;
  double event_window = 0.0;  // if not given: 0.1% of the period
  CLI::Option* event_window_option = nullptr;
};

IprcOptions MakeIprcOptions(const BruteForceOptions& options) {
  IprcOptions iprc;
  iprc.phases = options.phases;  // the same grid, so that the phases can be compared one to one
  iprc.accuracy = options.simulation.accuracy;
  iprc.Validate();
  return iprc;
}

std::string Percent(double fraction) { return Significant(100 * fraction, 2) + " %"; }

void PrintAgreement(const HybridModel& model, const IprcAgreement& agreement) {
  const ModelSpec& spec = model.spec();
  const std::string window = WithUnit(Significant(agreement.event_window, 3), spec.time_unit);
  std::cout << "  agreement, % of each state's max |z|, at " << agreement.phases_compared << " of "
            << agreement.phases_compared + agreement.phases_near_events << " phases ("
            << agreement.phases_near_events << " within " << window << " of an event set apart):\n";
  if (agreement.phases_compared == 0) {
    std::cout << "    (every phase is near an event: only the last column compares; see "
                 "--event-window)\n";
  }
  size_t width = 5;
  for (const auto& s : spec.states) width = std::max(width, s.name.size());
  std::cout << "    " << std::left << std::setw(width + 2) << "state" << std::setw(12) << "max |z|"
            << std::setw(12) << "max diff" << std::setw(12) << "rms diff"
            << "max diff, all phases\n";
  for (size_t k = 0; k < spec.states.size(); ++k) {
    const ComponentAgreement& c = agreement.components[k];
    std::cout << "    " << std::setw(width + 2) << spec.states[k].name << std::setw(12)
              << Significant(c.max_abs_z, 4) << std::setw(12) << Percent(c.max_difference)
              << std::setw(12) << Percent(c.rms_difference) << Percent(c.max_difference_all)
              << "\n";
  }
  std::cout << std::right;
}

// "adjoint 0.09 s, brute force 31.2 s: 350x faster"
void PrintTimes(const MethodTimes& times) {
  std::cout << "  adjoint " << SecondsText(times.adjoint_seconds) << " (cycle included), brute "
            << "force " << SecondsText(times.bruteforce_seconds) << ": ";
  if (times.speedup >= 1) {
    // 350x, not 350.4x; below 10 the first decimal still says something.
    const double shown = times.speedup < 10 ? times.speedup : std::round(times.speedup);
    std::cout << Significant(shown, times.speedup < 10 ? 2 : 12) << "x faster\n";
  } else {
    std::cout << "the adjoint took " << Significant(1 / times.speedup, 2) << "x as long\n";
  }
}

int RunCompare(const CompareArguments& args, const Provenance& provenance) {
  const auto model = args.bruteforce.cycle.model.Build();
  const CycleOptions cycle_options = args.bruteforce.cycle.Options();
  const BruteForceOptions options = args.bruteforce.Options();
  const bool window_given = args.event_window_option->count() > 0;
  if (window_given && !(std::isfinite(args.event_window) && args.event_window >= 0)) {
    throw InputError("--event-window must be a finite time >= 0, got " +
                     FormatNumber(args.event_window));
  }
  const IprcOptions iprc_options = MakeIprcOptions(options);
  const std::string dir = args.bruteforce.cycle.OutputDir(*model);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), cycle_options);
  if (!cycle.ok()) {
    const CompareOutput output =
        WriteBruteForceCycleFailure(dir, *model, options, cycle, provenance, "compare");
    PrintCycleFailure(cycle);
    PrintOutput(dir, output);
    return kExitNumericalFailure;
  }
  PrintCycle(*model, cycle);
  const Iprc adjoint = ComputeIprc(*model, cycle, iprc_options);
  if (!adjoint.ok()) throw std::runtime_error("iPRC: " + adjoint.message);
  std::cout << model->name() << ": adjoint iPRC at " << options.phases << " phases in "
            << SecondsText(adjoint.seconds) << " (max |z . F - 1| "
            << Significant(adjoint.max_normalization_error, 2) << ")\n";
  const BruteForceIprc bruteforce = RunBruteForce(*model, cycle, options);
  PrintBruteForce(*model, options, bruteforce);
  // The window scales with the rhythm: 0.1% of the period (0.54 ms for sns-hip).
  const double window = window_given ? args.event_window : 1e-3 * cycle.period;
  const IprcAgreement agreement = CompareIprcs(cycle, adjoint, bruteforce, window);
  const CompareOutput output =
      WriteCompareOutput(dir, *model, options, cycle, adjoint, bruteforce, agreement, provenance);
  PrintAgreement(*model, agreement);
  PrintTimes(CompareMethodTimes(cycle, adjoint, bruteforce));
  PrintOutput(dir, output);
  return bruteforce.failed > 0 ? kExitNumericalFailure : kExitOk;
}

}  // namespace

Command AddCompareCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "compare",
      "Adjoint and brute-force iPRCs on the same phases: agreement per state, the time of each "
      "method, and Fitzpatrick et al.'s Fig. 2 (adjoint lines, brute-force dots)");
  auto args = std::make_shared<CompareArguments>();
  args->bruteforce.AddTo(*command);
  args->event_window_option = command->add_option("--event-window", args->event_window,
                   "Phases this near an event (model time units) are reported apart: there a "
                   "finite perturbation straddles the discontinuity (default: 0.1% of the period)");
  return {command, [args](const Provenance& p) { return RunCompare(*args, p); }};
}

}  // namespace nsprc::cli
