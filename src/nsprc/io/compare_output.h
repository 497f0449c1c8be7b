#pragma once

#include <filesystem>
#include <string>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/prc/iprc_agreement.h"

namespace nsprc {

using CompareOutput = CycleOutput;  // the same: files written and the plot's outcome

// Wall-clock time of each method. The adjoint's includes finding the cycle, which the brute
// force reuses, so the speed-up (brute force / adjoint) errs on the low side.
struct MethodTimes {
  double adjoint_seconds = 0.0;
  double bruteforce_seconds = 0.0;
  double speedup = 0.0;
};
MethodTimes CompareMethodTimes(const LimitCycle& cycle, const Iprc& adjoint,
                               const BruteForceIprc& bruteforce);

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
