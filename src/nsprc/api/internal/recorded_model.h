#pragma once

// Internal to the api layer: the model a summary.json records, as the runs that read one back
// (rerun, sweep-merge) load it.

#include <memory>
#include <string>

#include "nsprc/io/run_summary.h"
#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// Through the catalogue's one path, its parameter values and choices set as --set sets them
// (FormatNumber reads back exactly). Throws InputError prefixed with `source`.
std::unique_ptr<HybridModel> LoadRecordedModel(const RunInputs& inputs, const std::string& source);

}  // namespace nsprc
