#pragma once

#include <optional>

#include "nsprc/api/bruteforce_run.h"
#include "nsprc/prc/iprc_agreement.h"

namespace nsprc {

// nsprc compare: the adjoint and brute-force iPRCs on the same phases, and their agreement.
struct CompareRunOptions {
  Accuracy accuracy;
  BruteForceOptions bruteforce;  // the adjoint uses the same phases
  std::optional<double> event_window;  // unset: 0.1% of the period

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
    BruteForceOptions::Fields(self.bruteforce, visit);
    visit({.name = "event_window",
           .doc = "Phases this near an event (model time units) are reported apart: there a "
                  "finite perturbation straddles the discontinuity (default: 0.1% of the period)",
           .bounds = NonNegative(),
           .noun = "time"},
          self.event_window);
  }
};

struct CompareRun : RunRecord {
  CompareRunOptions options;
  LimitCycle cycle;
  Iprc adjoint;                // these four are empty unless the cycle is ok
  BruteForceIprc bruteforce;
  IprcAgreement agreement;
  MethodTimes times;

  std::string BriefReport() const override;

 protected:
  const LimitCycle* StartingCycle() const override { return &cycle; }
  std::string ResultsReport() const override;
};

// Writes iprc.csv, bruteforce.csv, compare.csv, summary.json and the plot (Fitzpatrick et al.'s
// Fig. 2: adjoint lines, brute-force dots); summary.json only without a cycle.
CompareRun RunCompare(const HybridModel& model, const CompareRunOptions& options = {},
                      const RunContext& context = {});

}  // namespace nsprc
