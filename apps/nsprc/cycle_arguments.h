#pragma once

// The part shared by the commands that start from a limit cycle (cycle, iprc): their arguments,
// and the report of the cycle and of the files written.

#include <CLI/CLI.hpp>
#include <iosfwd>
#include <string>

#include "model_arguments.h"
#include "nsprc/io/cycle_output.h"
#include "nsprc/orbit/limit_cycle.h"

namespace nsprc::cli {

// MODEL, --params, --set, --rtol, --atol and --out.
struct CycleArguments {
  ModelArguments model;
  AccuracyArguments accuracy;
  std::string out;

  void AddTo(CLI::App& command);
  CycleOptions Options() const;  // validated: throws InputError
  std::string OutputDir(const HybridModel& model) const;
};

// "name: limit cycle found in ..." and the period (9 significant digits), the moduli of the
// Floquet multipliers and the diagnostics, on stdout.
void PrintCycle(const HybridModel& model, const LimitCycle& cycle);
// Why there is no usable cycle, on stderr.
void PrintCycleFailure(const LimitCycle& cycle);
// "output: DIR/ (files)", and why there is no plot if there is none.
void PrintOutput(const std::string& dir, const CycleOutput& output);

// `value` to `digits` significant digits; with `trailing_zeros` all of them are shown (6.28318530
// rather than 6.2831853, so that the printed precision is the one asked for).
std::string Significant(double value, int digits, bool trailing_zeros = false);
// "540.956032 ms", or the bare number for a dimensionless model ("1").
std::string WithUnit(const std::string& number, const std::string& unit);

}  // namespace nsprc::cli
