#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "nsprc/io/provenance.h"
#include "nsprc/prc/bruteforce_iprc.h"

namespace nsprc {

// What `nsprc bench` measured on this machine, in one run.
struct BenchReport {
  int hardware_threads = 0;
  int runs = 0;  // repetitions behind each median
  double period = 0.0;
  // One period from phase zero, median wall-clock seconds, and the work of one such run.
  double one_period_events_seconds = 0.0;
  double one_period_dense_seconds = 0.0;
  SimulationCounters one_period_counters;
  // The analytical iPRC end to end (cycle from the default initial state + adjoint), median.
  double adjoint_seconds = 0.0;
  double cycle_seconds = 0.0;  // its cycle search, median
  // Round by round (each round times one period and then the iPRC), the iPRC in periods.
  std::vector<double> adjoint_periods_by_round;
  // One brute-force run on that cycle (none: seconds 0).
  BruteForceOptions bruteforce_options;
  double bruteforce_seconds = 0.0;
  int bruteforce_threads = 0;
  int bruteforce_simulations = 0;
  double ratio = 0.0;  // brute force / adjoint
  // The same model from a model file, timed the same way in the same run (empty: not asked).
  std::string file;
  double file_one_period_events_seconds = 0.0;
  double file_adjoint_seconds = 0.0;
};

// Writes DIR/bench.json (provenance, model, accuracy, the timings) and returns its path.
std::filesystem::path WriteBenchJson(const std::filesystem::path& dir, const HybridModel& model,
                                     const BenchReport& report, const Provenance& provenance);

}  // namespace nsprc
