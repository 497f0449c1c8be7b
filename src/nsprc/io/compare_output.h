#pragma once

#include <filesystem>
#include <string>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/prc/iprc_agreement.h"

namespace nsprc {

using CompareOutput = CycleOutput;  // the same: files written and the plot's outcome

// The text of compare.csv: t,<state>_adjoint,<state>_bruteforce,... at the brute-force phases.
std::string CompareCsv(const ModelSpec& spec, const Iprc& adjoint,
                       const BruteForceIprc& bruteforce);

// Writes the comparison of the two iPRCs (on the same phase grid) to `dir`: iprc.csv,
// bruteforce.csv, compare.csv, summary.json (agreement per state, the brute force's options and
// work, diagnostics of both, time of each method and the speed-up) and the plot compare.gp,
// compare.png: the model's panels with the adjoint iPRC as lines and the brute force as dots.
CompareOutput WriteCompareOutput(const std::filesystem::path& dir, const HybridModel& model,
                                 const BruteForceOptions& options, const LimitCycle& cycle,
                                 const Iprc& adjoint, const BruteForceIprc& bruteforce,
                                 const IprcAgreement& agreement, const Provenance& provenance);

}  // namespace nsprc
