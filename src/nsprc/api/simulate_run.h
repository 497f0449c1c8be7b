#pragma once

#include <optional>

#include "nsprc/api/run_record.h"
#include "nsprc/sim/rhythm.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

// nsprc simulate: the model integrated from its initial state.
struct SimulateRunOptions {
  Accuracy accuracy;
  std::optional<double> t_end;  // unset: the model's default end time

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
    visit({.name = "t_end",
           .doc = "End time in the model's time unit (default: the model's, 5000 ms for sns-hip; "
                  "at most 1000 times that)",
           .bounds = Positive(),
           .noun = "time"},
          self.t_end);
  }
};

struct SimulateRun : RunRecord {
  SimulateRunOptions options;
  SimulationResult result;
  RhythmSummary rhythm;

  std::string BriefReport() const override;

 protected:
  std::string ResultsReport() const override;
};

// Writes trajectory.csv, events.csv, summary.json and the plot, also when the run stopped early.
SimulateRun RunSimulate(const HybridModel& model, const SimulateRunOptions& options = {},
                        const RunContext& context = {});

}  // namespace nsprc
