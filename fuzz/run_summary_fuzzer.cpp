// Fuzzes the summary reader (nsprc rerun DIR/summary.json): the input is the summary's text. What
// it reads is then given to the model and the options as rerun gives it (the named built-in model,
// each parameter as --set text, each choice, the options onto a field list with one field of each
// kind), which must also either work or refuse with InputError.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_checks.h"
#include "models/registry.h"
#include "nsprc/io/run_summary.h"
#include "nsprc/model/format.h"
#include "nsprc/model/option_fields.h"

namespace nsprc::fuzz {
namespace {

// One field of each kind that options structs use, with bounds like theirs.
struct AllKindsOptions {
  int phases = 250;
  long seed = 0;
  double eps = 1e-2;
  std::optional<double> window;
  bool central = false;
  std::string mode = "adjoint";
  std::vector<std::string> params;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"phases", "output phases", AtLeast(1)}, self.phases);
    visit({"seed", "a long integer", NonNegative()}, self.seed);
    visit({"eps", "a relative size", OpenInterval(0, 1)}, self.eps);
    visit({"window", "an optional time", Positive()}, self.window);
    visit({"central", "a switch"}, self.central);
    visit({"mode", "a name"}, self.mode);
    visit({"params", "a list", {}, "param", "NAME=VALUE", "setting", true}, self.params);
  }
};

void UseInputs(const RunInputs& inputs) {
  ReadsOrRefuses("the model from a summary", [&] {
    auto model = MakeBuiltinModel(inputs.model);
    for (const auto& [name, value] : inputs.parameters) model->SetFromText(name, FormatNumber(value));
    for (const auto& [name, value] : inputs.choices) model->SetChoice(name, value);
  });
  ReadsOrRefuses("the options from a summary", [&] {
    AllKindsOptions options;
    ApplyOptions(inputs.options, kWhere, options);
    ValidateFields(options);
  });
}

}  // namespace
}  // namespace nsprc::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nsprc;
  using namespace nsprc::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  RunInputs inputs;
  if (ReadsOrRefuses("RunInputsFromText", [&] { inputs = RunInputsFromText(text, kWhere); })) {
    UseInputs(inputs);
  }
  return 0;
}
