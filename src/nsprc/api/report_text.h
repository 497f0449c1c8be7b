#pragma once

// Pieces of the text reports that several analyses print the same way.

#include <string>

#include "nsprc/api/run_record.h"
#include "nsprc/model/format.h"  // WithUnit
#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {

// `value` to `digits` significant digits; with `trailing_zeros` all of them are shown (6.28318530
// rather than 6.2831853, so that the printed precision is the one asked for).
std::string Significant(double value, int digits, bool trailing_zeros = false);
// "0.0912 s", "31.2 s": a wall-clock time to 3 significant digits.
std::string SecondsText(double seconds);
// "83.8 ms" below a second, else "1.23 s".
std::string DurationText(double seconds);

// "name: limit cycle found in ..." and the period (9 significant digits), the moduli of the
// Floquet multipliers and the diagnostics.
std::string CycleReport(const HybridModel& model, const LimitCycle& cycle);
// Why there is no usable cycle: "no usable limit cycle (CODE): message".
RunStatus CycleFailureStatus(const LimitCycle& cycle);
// The adjoint sweep stopped: "adjoint_failed", and where and why.
RunStatus AdjointFailureStatus(const Iprc& iprc);
// "  output: DIR/ (files)", and why there is no plot if there is none; empty if nothing was
// written. Plot scripts and, with `skip_folder`, files in that subfolder go unmentioned.
std::string FilesReport(const WrittenFiles& output, const std::string& skip_folder = "");

}  // namespace nsprc
