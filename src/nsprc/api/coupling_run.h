#pragma once

// nsprc coupling: phase interaction functions of a network's coupling terms, the relative
// phases they predict for weak coupling, and (with check) the same measured on the network.

#include <string>
#include <vector>

#include "nsprc/api/run_record.h"
#include "nsprc/prc/network_coupling.h"

namespace nsprc {

struct CouplingRunOptions {
  Accuracy accuracy;  // of every cycle and iPRC
  int lags = 100;     // H and the drift at psi = i / lags
  bool check = false;
  std::vector<double> check_strengths = {1.0, 0.5, 0.25};  // multiples of coupling_scale
  std::vector<std::string> lag_params;
  int threads = 0;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
    visit({"lags", "Lags psi = i / LAGS (in cycles) at which H and the drift are tabulated, 8 to "
                   "100000 (the locked lags are then refined to 1e-11)",
           {.min = 8, .max = 100000}},
          self.lags);
    visit({"check",
           "Also find the network's own locked cycle, started at each predicted stable lag, at "
           "each check strength, and compare its lags with the prediction (the error shrinks in "
           "proportion to the strength where the weak coupling theory holds)"},
          self.check);
    visit({.name = "check_strengths",
           .doc = "With check, the coupling strengths to run the network at, as multiples of "
                  "its coupling_scale (repeatable)",
           .bounds = Positive(),
           .flag = "--check-strength",
           .type_name = "FACTOR",
           .noun = "multiple",
           .needs = "check"},
          self.check_strengths);
    visit({.name = "lag_params",
           .doc = "A parameter whose effect on each stable locked lag, d psi*/dp, to find from H "
                  "(with check, also measured on the network at p +- 1%) (repeatable)",
           .flag = "--lag-param",
           .type_name = "NAME"},
          self.lag_params);
    visit({"threads", "Worker threads (0: every hardware thread)", NonNegative()}, self.threads);
  }
};

struct CouplingRun : RunRecord {
  CouplingRunOptions options;
  NetworkCoupling coupling;
  // False when the run was interrupted before the whole network's phase model (needed when the
  // pairs are not the network) ran to its end: coupling.network_locks is then short for want of
  // it, not because the network has no more locks.
  bool network_locks_done() const {
    return coupling.pairs_are_network || coupling.network_locks_done;
  }
  // With the check: why the predicted lags may not be the network's though every check ran (its
  // errors do not shrink with the strength: the coupling is beyond the weak-coupling range), or
  // empty.
  std::string warning;

  std::string BriefReport() const override;

 protected:
  std::string ResultsReport() const override;
};

// The model must be a network's composite model (a network file, docs/networks.md): anything
// else, or a network without coupling terms, is an InputError, as is an atol for a state the
// composite does not have (its states are named INSTANCE.STATE). Writes coupling.csv (psi, H per
// term, drift per pair), locks.csv, checks.csv with check, summary.json and the plot.
CouplingRun RunCoupling(const HybridModel& model, const CouplingRunOptions& options = {},
                        const RunContext& context = {});

}  // namespace nsprc
