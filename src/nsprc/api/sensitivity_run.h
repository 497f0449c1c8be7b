#pragma once

#include <string>
#include <vector>

#include "nsprc/api/run_record.h"
#include "nsprc/prc/sensitivity_analysis.h"

namespace nsprc {

// nsprc sensitivity: the limit cycle, then dT/dp by the adjoint method and the iSRC of each named
// parameter, or dT/dp of every parameter, optionally checked by finite differences.
struct SensitivityRunOptions {
  Accuracy accuracy;
  std::vector<std::string> params;  // dT/dp and an iSRC each; a repeated name counts once
  bool all = false;                 // dT/dp of every parameter, sorted by relative effect
  bool check = false;               // central finite differences of every tabulated parameter
  SensitivityOptions sensitivity;   // its accuracy is set from `accuracy`

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
    visit({.name = "params",
           .doc = "A parameter: its dT/dp and its iSRC, isrc_NAME.csv (repeatable)",
           .flag = "--param",
           .type_name = "NAME"},
          self.params);
    visit({"all", "dT/dp of every parameter, sorted by relative effect p/T dT/dp"}, self.all);
    visit({"check",
           "Also central finite differences from two more cycles at p +- 1e-4 |p|: of the period "
           "for each parameter, and of the shape for each --param"},
          self.check);
    SensitivityOptions::Fields(self.sensitivity, visit);
  }
};

struct SensitivityRun : RunRecord {
  SensitivityRunOptions options;
  SensitivityRequest request;  // the parameters resolved to indices
  LimitCycle cycle;
  SensitivityAnalysis analysis;  // empty unless the cycle is ok

  std::string BriefReport() const override;

 protected:
  const LimitCycle* StartingCycle() const override { return &cycle; }
  std::string ResultsReport() const override;
};

// Everything is checked before any computation (unknown or choice names, nothing asked for), so
// that bad input throws InputError with nothing written. Writes sensitivity.csv, isrc_NAME.csv and
// plot per iSRC, summary.json; a failed step is recorded with its status and the rest kept.
SensitivityRun RunSensitivity(const HybridModel& model, const SensitivityRunOptions& options,
                              const RunContext& context = {});

}  // namespace nsprc
