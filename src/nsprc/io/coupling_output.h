#pragma once

#include <filesystem>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/prc/network_coupling.h"

namespace nsprc {

// What the coupling analysis ran with and ended as, for summary.json.
struct CouplingSummary {
  Accuracy accuracy;
  std::string status;
  std::string message;
  std::string warning;  // CouplingRun::warning
};

// Writes a network's coupling analysis to `dir`: coupling.csv (psi, H_TERM per coupling term,
// drift_SECOND-FIRST per pair), locks.csv (the locked lags), checks.csv (with the check),
// lag_sensitivity.csv (d psi*/dp of each parameter asked for),
// summary.json (status, each instance's own cycle, every term, pair and check) and the plot
// (coupling.gp, coupling.png: H above, the drifts below with the locked lags marked, filled if
// stable, and the lags measured on the network).
// Any partial state of an interrupted analysis is written as far as it goes: a term or pair
// without values on the lags has no column and is "tabulated": false in summary.json.
CycleOutput WriteCouplingOutput(const std::filesystem::path& dir, const HybridModel& network,
                                const NetworkCoupling& coupling, const CouplingSummary& summary,
                                const Provenance& provenance);

}  // namespace nsprc
