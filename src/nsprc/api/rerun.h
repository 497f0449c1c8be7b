#pragma once

#include <filesystem>
#include <memory>

#include "nsprc/api/run_record.h"

namespace nsprc {

// Repeats the run a summary.json records, with the same model, parameter values, choices and
// options, so that it writes the same result files (provenance and timings aside). Throws
// InputError if the file is not an nsprc summary or names an unknown model, option or analysis.
std::unique_ptr<RunRecord> Rerun(const std::filesystem::path& summary,
                                 const RunContext& context = {});

}  // namespace nsprc
