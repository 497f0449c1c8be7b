#pragma once

#include <filesystem>
#include <string>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {

// The text of iprc.csv: t,<states>, one row per sample (both sides of every event).
std::string IprcCsv(const ModelSpec& spec, const Iprc& iprc);

using IprcOutput = CycleOutput;  // the same: files written and the plot's outcome

// Writes an iPRC to `dir`: iprc.csv (t,<states>: z in time units per model unit of each state,
// one row per sample, both sides of every event), summary.json (period, multipliers, diagnostics,
// work of the cycle and of the adjoint) and the plot (iprc.gp, iprc.png: z per display unit).
IprcOutput WriteIprcOutput(const std::filesystem::path& dir, const HybridModel& model,
                           const CycleOptions& cycle_options, const IprcOptions& iprc_options,
                           const LimitCycle& cycle, const Iprc& iprc, const Provenance& provenance);


}  // namespace nsprc
