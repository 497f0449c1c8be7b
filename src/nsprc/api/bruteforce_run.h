#pragma once

#include "nsprc/api/run_record.h"
#include "nsprc/prc/bruteforce_iprc.h"

namespace nsprc {

// nsprc bruteforce: the limit cycle, then the direct iPRC by perturbed simulations.
struct BruteForceRunOptions {
  Accuracy accuracy;
  BruteForceOptions bruteforce;  // its simulation accuracy is set from `accuracy`

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
    BruteForceOptions::Fields(self.bruteforce, visit);
  }
  BruteForceOptions ToBruteForceOptions() const;  // validated
};

struct BruteForceRun : RunRecord {
  BruteForceRunOptions options;
  LimitCycle cycle;
  BruteForceIprc bruteforce;  // empty unless the cycle is ok

  std::string BriefReport() const override;

 protected:
  const LimitCycle* StartingCycle() const override { return &cycle; }
  std::string ResultsReport() const override;
};

// Writes bruteforce.csv, summary.json and the plot (summary.json only without a cycle). The
// status is "perturbed_runs_failed" if any run stopped, perturbed or unperturbed (its samples are
// NaN).
BruteForceRun RunBruteForce(const HybridModel& model, const BruteForceRunOptions& options = {},
                            const RunContext& context = {});

// The parts of a brute-force report that compare shares: "name: brute-force iPRC at N phases in
// S s (...)" and the note on unsettled samples; and the status of failed runs.
std::string BruteForceReport(const HybridModel& model, const BruteForceOptions& options,
                             const BruteForceIprc& bruteforce);
RunStatus BruteForceRunStatus(const BruteForceIprc& bruteforce);

}  // namespace nsprc
