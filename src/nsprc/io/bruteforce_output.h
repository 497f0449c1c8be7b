#pragma once

#include <filesystem>
#include <string>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/prc/bruteforce_iprc.h"

namespace nsprc {

using BruteForceOutput = CycleOutput;  // the same: files written and the plot's outcome

// The text of bruteforce.csv: t,<states>, one row per phase, laid out as iprc.csv (nan where a
// perturbed run failed).
std::string BruteForceCsv(const ModelSpec& spec, const BruteForceIprc& bruteforce);

// Writes a brute-force iPRC to `dir`: bruteforce.csv, summary.json (options, perturbation sizes,
// simulations run, unsettled and failed samples, the cycle's period, multipliers and diagnostics,
// work and time) and the plot (bruteforce.gp, bruteforce.png: dots, z per display unit).
BruteForceOutput WriteBruteForceOutput(const std::filesystem::path& dir, const HybridModel& model,
                                       const BruteForceOptions& options, const LimitCycle& cycle,
                                       const BruteForceIprc& bruteforce,
                                       const Provenance& provenance);


}  // namespace nsprc
