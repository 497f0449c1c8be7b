#pragma once

#include <filesystem>
#include <vector>

#include "nsprc/io/gnuplot.h"
#include "nsprc/io/provenance.h"
#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// What an output writer wrote: the files, and whether the plot was rendered (and why not).
struct CycleOutput {
  std::vector<std::filesystem::path> files;
  PlotResult plot;
};

// Writes a limit cycle to `dir`: cycle.csv (t,<states> at the step points of one period, t since
// phase zero), events.csv (that period's events), summary.json (status, period, phase-zero state,
// Floquet multipliers, diagnostics, work) and the plot (cycle.gp, cycle.png). A failed cycle with
// no recorded period gets summary.json only. Each file is written whole or not at all.
CycleOutput WriteCycleOutput(const std::filesystem::path& dir, const HybridModel& model,
                             const CycleOptions& options, const LimitCycle& cycle,
                             const Provenance& provenance);

// A run that stopped after its cycle search (the cycle failed, or the step after it): summary.json
// alone, with the run's name, its status and message, and the cycle's period, multipliers and
// diagnostics as far as they go.
struct RunStop {
  std::string result;  // the analysis: "iprc", "compare", ...
  std::string status;  // its status code
  std::string message;
};
CycleOutput WriteStoppedRun(const std::filesystem::path& dir, const HybridModel& model,
                            const RunStop& stop, const Accuracy& accuracy,
                            const LimitCycle& cycle, const Provenance& provenance);

}  // namespace nsprc
