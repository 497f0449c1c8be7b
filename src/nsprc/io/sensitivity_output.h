#pragma once

#include <filesystem>
#include <string>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/prc/sensitivity_analysis.h"

namespace nsprc {

using SensitivityOutput = CycleOutput;  // the same: files written and the plot's outcome

// "ms/mV": the model's time unit per the parameter's unit ("ms" for a dimensionless parameter).
std::string PeriodSensitivityUnit(const ModelSpec& spec, int parameter);

// "isrc_I_max": the iSRC files' name without extension (characters unsafe in a file name as _).
std::string ShapeResponseFileStem(const ModelSpec& spec, int parameter);

// The text of sensitivity.csv: one row per table parameter, in the analysis' order: parameter,
// value, unit, dT_dp, dT_dp_unit, integral, event_terms, relative_effect; forward_dT_dp if any
// parameter has an iSRC and fd_dT_dp, fd_relative_difference with a check (empty cells where not
// computed). Empty if the period sensitivities failed.
std::string SensitivityCsv(const HybridModel& model, const SensitivityAnalysis& analysis);

// The text of an isrc_NAME.csv: t,<states>: gamma_1 in model units per unit of the parameter, one
// row per sample, both sides of every event.
std::string ShapeResponseCsv(const ModelSpec& spec, const ShapeResponse& shape);

// Writes to `dir`: sensitivity.csv, isrc_NAME.csv and its plot (isrc_NAME.gp, .png: gamma_1 per
// state in display units) for each computed iSRC, and summary.json (status, period, cycle and
// iPRC diagnostics, per parameter dT/dp with its parts, the iSRC diagnostics and the check,
// work, timings, files). A failed step is recorded with its status and the rest is kept.
SensitivityOutput WriteSensitivityOutput(const std::filesystem::path& dir, const HybridModel& model,
                                         const CycleOptions& cycle_options,
                                         const SensitivityRequest& request, const LimitCycle& cycle,
                                         const SensitivityAnalysis& analysis,
                                         const Provenance& provenance);

}  // namespace nsprc
