#pragma once

// Internal to the io layer: the common head of every summary.json (tool, provenance, model,
// parameters), so that all commands describe their inputs the same way.

#include <nlohmann/json.hpp>
#include <string>

#include "nsprc/io/provenance.h"
#include "nsprc/model/hybrid_model.h"

namespace nsprc {

nlohmann::ordered_json SummaryHeader(const HybridModel& model, const Provenance& provenance,
                                     const std::string& command);
// The options as a JSON object, in field-list order (null for an optional field left unset).
nlohmann::ordered_json OptionsJson(const OptionList& options);
nlohmann::ordered_json StateObject(const ModelSpec& spec, const Vector& x);

}  // namespace nsprc
