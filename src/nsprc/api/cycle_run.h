#pragma once

#include "nsprc/api/run_record.h"
#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// nsprc cycle: the stable limit cycle reached from the model's initial state.
struct CycleRunOptions {
  Accuracy accuracy;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
  }
  CycleOptions ToCycleOptions() const;  // validated: throws InputError naming the option
};

struct CycleRun : RunRecord {
  CycleRunOptions options;
  LimitCycle cycle;

  std::string BriefReport() const override;

 protected:
  const LimitCycle* StartingCycle() const override { return &cycle; }
  std::string ResultsReport() const override;
};

// Writes cycle.csv, events.csv, summary.json and the plot (summary.json only if the search
// failed before it had a period).
CycleRun RunCycle(const HybridModel& model, const CycleRunOptions& options = {},
                  const RunContext& context = {});

}  // namespace nsprc
