#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bruteforce_arguments.h"
#include "command.h"
#include "models/registry.h"
#include "nsprc/io/bench_output.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc::cli {
namespace {

constexpr int kRuns = 5;  // the median of five shrugs off one run disturbed by the machine

struct BenchArguments {
  std::string model = "sns-hip";
  int phases = BruteForceOptions{}.phases;
  std::string out;
};

double MedianSeconds(const std::function<void()>& run) {
  std::vector<double> seconds;
  for (int i = 0; i < kRuns; ++i) {
    const auto start = std::chrono::steady_clock::now();
    run();
    seconds.push_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::nth_element(seconds.begin(), seconds.begin() + kRuns / 2, seconds.end());
  return seconds[kRuns / 2];
}

std::string Milliseconds(double seconds) { return Significant(seconds * 1e3, 3) + " ms"; }

// One period from phase zero, recorded as asked; fails loudly rather than timing a failed run.
SimulationResult OnePeriod(const HybridModel& model, const LimitCycle& cycle, Recording recording) {
  SimulationOptions options;
  options.recording = recording;
  SimulationResult result =
      IntegrateOnePeriod(model, cycle.x0, cycle.discrete0, 3 * cycle.period, options);
  if (!result.ok()) throw std::runtime_error("one period: " + result.message);
  return result;
}

int RunBench(const BenchArguments& args, const Provenance& provenance) {
  const auto model = MakeModel(args.model);
  if (args.phases < 1) {
    throw InputError("--phases must be at least 1, got " + std::to_string(args.phases));
  }
  BenchReport report;
  report.hardware_threads = static_cast<int>(std::thread::hardware_concurrency());
  report.runs = kRuns;
  report.bruteforce_options.phases = args.phases;  // the rest: Fitzpatrick et al.'s one-sided defaults
  const std::string dir = args.out.empty() ? DefaultOutputDir(model->name()) : args.out;

  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  if (!cycle.ok()) {
    PrintCycleFailure(cycle);
    return kExitNumericalFailure;
  }
  report.period = cycle.period;
  report.one_period_counters = OnePeriod(*model, cycle, Recording::kEvents).counters;
  report.one_period_events_seconds =
      MedianSeconds([&] { OnePeriod(*model, cycle, Recording::kEvents); });
  report.one_period_dense_seconds =
      MedianSeconds([&] { OnePeriod(*model, cycle, Recording::kFull); });

  IprcOptions iprc_options;
  iprc_options.phases = args.phases;
  report.adjoint_seconds = MedianSeconds([&] {
    const LimitCycle found = FindLimitCycle(*model, model->InitialState());
    if (!found.ok()) throw std::runtime_error("cycle: " + found.message);
    const Iprc iprc = ComputeIprc(*model, found, iprc_options);
    if (!iprc.ok()) throw std::runtime_error("iPRC: " + iprc.message);
  });

  const BruteForceIprc bruteforce = RunBruteForce(*model, cycle, report.bruteforce_options);
  report.bruteforce_seconds = bruteforce.seconds;
  report.bruteforce_threads = bruteforce.threads;
  report.bruteforce_simulations = bruteforce.simulations;
  report.ratio = bruteforce.seconds / report.adjoint_seconds;
  const auto file = WriteBenchJson(dir, *model, report, provenance);

  const Accuracy& accuracy = report.bruteforce_options.simulation.accuracy;
  const BruteForceOptions& bf = report.bruteforce_options;
  std::cout << "nsprc bench " << model->name() << ": " << report.hardware_threads
            << " hardware threads, rtol " << FormatNumber(accuracy.rtol) << ", atol "
            << FormatNumber(accuracy.atol) << "\n";
  std::cout << "  one period of " << WithUnit(Significant(cycle.period, 6), model->spec().time_unit)
            << " (" << report.one_period_counters.steps << " steps, "
            << report.one_period_counters.events << " events), median of " << kRuns
            << ": events only " << Milliseconds(report.one_period_events_seconds)
            << ", with dense output " << Milliseconds(report.one_period_dense_seconds) << "\n";
  std::cout << "  analytical iPRC end to end (cycle from the initial state + adjoint, "
            << args.phases << " phases), median of " << kRuns << ": "
            << Milliseconds(report.adjoint_seconds) << "\n";
  std::cout << "  brute-force iPRC (" << bf.phases << " phases, "
            << (bf.central ? "central" : "one-sided") << ", eps " << FormatNumber(bf.eps_rel)
            << ", settle " << bf.settle_periods << ", " << bruteforce.threads
            << " threads): " << SecondsText(bruteforce.seconds) << "\n";
  std::cout << "  brute force / analytical: " << Significant(report.ratio, 3) << "x\n";
  std::cout << "  output: " << file.string() << "\n";
  if (bruteforce.failed > 0) {
    std::cerr << "nsprc: " << bruteforce.failed
              << " perturbed runs failed; the first: " << bruteforce.first_failure << "\n";
    return kExitNumericalFailure;
  }
  return kExitOk;
}

}  // namespace

Command AddBenchCommand(CLI::App& app) {
  auto* command = app.add_subcommand(
      "bench",
      "Time, on this machine: one period, the analytical iPRC end to end and the brute-force "
      "iPRC (Fitzpatrick et al.'s settings); writes bench.json");
  auto args = std::make_shared<BenchArguments>();
  command->add_option("model", args->model, "Model name")->capture_default_str();
  command->add_option("--phases", args->phases, "Phases of both iPRCs (fewer: a quicker run)")
      ->capture_default_str();
  command->add_option("--out", args->out, "Output folder (default: nsprc-out/MODEL)");
  return {command, [args](const Provenance& p) { return RunBench(*args, p); }};
}

}  // namespace nsprc::cli
