#pragma once

#include <functional>
#include <string>
#include <vector>

#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// The direct (brute-force) iPRC, for validation as in Fitzpatrick et al. (section 2.4): at each of N
// equally spaced phases, perturb each state component, integrate until the asymptotic phase shift
// has settled, and divide the shift (advance positive, in time units) by the perturbation. Each
// run stops as soon as its shift has settled to Accuracy::ReturnTolerance x the period (see
// PhaseShiftMeter and ShiftSettling).
struct BruteForceOptions {
  int phases = 250;
  double eps_rel = 1e-2;   // eps_i = eps_rel * mean over one period of |x_i|
  int settle_periods = 10; // at most this many periods after the perturbation
  bool central = false;    // central differences (Fitzpatrick et al.'s are one-sided, +eps)
  int threads = 0;         // 0: every hardware thread
  SimulationOptions simulation;  // recording is ignored: only events are kept

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"phases", "Equally spaced phases over one period, 1 to 100000", PhaseCount()}, self.phases);
    // Above 0.5 a perturbation is no longer small; below 1e-12 (and below 1000 rtol, checked in
    // Validate) the phase shift it causes drowns in the integration error.
    visit({"eps",
           "Perturbation of each state, relative to its mean |x| over one period (1e-12 to 0.5, "
           "and at least 1000 x rtol)",
           Between(1e-12, 0.5)},
          self.eps_rel);
    // A contracting cycle settles within a few periods; 1000 bounds the cost of one that does not.
    visit({"settle", "At most this many periods for the phase shift to settle (1 to 1000)",
           Between(1, 1000)},
          self.settle_periods);
    visit({"central",
           "Central differences (default: one-sided, +eps, as in Fitzpatrick et al.; where a "
           "hard wall forbids one side, the other is used)"},
          self.central);
    visit({"threads", "Worker threads (0: every hardware thread)", NonNegative()}, self.threads);
  }

  void Validate() const;  // throws InputError naming the bad option
};

struct BruteForceSample {
  double t = 0.0;  // time since phase zero
  Vector z;        // the direct iPRC
  // Per component: how the difference was taken (+1 forward, -1 backward, 0 central) and whether
  // the shift settled within settle_periods.
  std::vector<int> side;
  std::vector<bool> settled;
  bool done = false;  // computed (not: the run was interrupted before this phase)
  int failed = 0;     // perturbed runs (or the unperturbed one) that stopped: z is NaN there

  // "ok"; "unsettled" (some shift had not settled, reported as it was); "failed" (some run
  // stopped); "not_computed" (interrupted before this phase).
  const char* StatusCode() const {
    if (!done) return "not_computed";
    if (failed > 0) return "failed";
    for (const bool s : settled) {
      if (!s) return "unsettled";
    }
    return "ok";
  }
};

struct BruteForceIprc {
  std::vector<BruteForceSample> samples;  // t_j = j T / N, j = 0 .. N-1
  Vector eps;                             // the perturbation of each component
  int simulations = 0;
  int unsettled = 0;  // component samples whose shift had not settled (still reported)
  int failed = 0;     // runs that stopped with a failure status (their samples are NaN)
  int unperturbed_failed = 0;  // of those, unperturbed runs (each makes its whole phase NaN)
  std::string first_failure;
  SimulationCounters counters;
  double periods_integrated = 0.0;  // model time of every run, perturbed and unperturbed, in periods
  double seconds = 0.0;
  int threads = 1;
  // Stopped by Interrupted from the progress callback: the phases not done are NaN.
  bool interrupted = false;
  int phases_done = 0;

  // "ok"; "interrupted"; or "perturbed_runs_failed" when any run stopped, perturbed or the
  // unperturbed one of a phase (see first_failure and FailedRuns).
  const char* StatusCode() const {
    return interrupted ? "interrupted" : failed > 0 ? "perturbed_runs_failed" : "ok";
  }
  // Which runs stopped: "2 perturbed runs failed", "1 unperturbed run failed", or both ("2
  // perturbed runs and 1 unperturbed run failed"); empty if none did.
  std::string FailedRuns() const;
};

// Called from worker threads (serialised) as phases complete.
using ProgressCallback = std::function<void(int done, int total)>;

// Deterministic whatever the thread count: each phase is computed independently. The progress
// callback may throw Interrupted to stop early; the result then holds the phases done.
BruteForceIprc ComputeBruteForceIprc(const HybridModel& model, const LimitCycle& cycle,
                                     const BruteForceOptions& options = {},
                                     const ProgressCallback& progress = {});

}  // namespace nsprc
