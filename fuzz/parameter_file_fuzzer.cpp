// Fuzzes the parameter-file reader (--params FILE): the input is the file's text, applied to every
// built-in model. A file that is accepted must leave every parameter finite, and the model's
// parameters written back as JSON (as summaries do) must read back to the same values.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_checks.h"
#include "models/registry.h"
#include "nsprc/io/parameter_file.h"

namespace nsprc::fuzz {
namespace {

void CheckRoundTrip(const BuiltinModel& entry, const HybridModel& model) {
  for (int i = 0; i < model.num_parameters(); ++i) {
    if (!std::isfinite(model.parameters()[i])) {
      Finding(entry.name + ": an accepted file left parameter '" + model.spec().parameters[i].name +
              "' non-finite");
    }
  }
  const std::string written = ParametersJson(model);
  auto fresh = entry.make();
  if (!ReadsOrRefuses("ApplyParameterText (written back)",
                      [&] { ApplyParameterText(*fresh, written, kWhere); })) {
    Finding(entry.name + ": the model's own parameters were refused: " + written);
  }
  if (fresh->parameters() != model.parameters() || fresh->choices() != model.choices()) {
    Finding(entry.name + ": parameters written back read back different: " + written);
  }
}

}  // namespace
}  // namespace nsprc::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nsprc;
  using namespace nsprc::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const BuiltinModel& entry : BuiltinModels()) {
    auto model = entry.make();
    if (ReadsOrRefuses("ApplyParameterText", [&] { ApplyParameterText(*model, text, kWhere); })) {
      CheckRoundTrip(entry, *model);
    }
  }
  return 0;
}
