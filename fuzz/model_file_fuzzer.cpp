// Fuzzes the model-file loader (nsprc iprc FILE.toml): the input is the file's text, a model
// file or a network file (its format says which: docs/networks.md). A refused
// file must say where: its message starts with the file's name. An accepted file is built into a
// model whose every function is evaluated at the initial state, as the first step of any run does,
// under each value of each choice; the values may be anything (NaN included), but nothing may
// crash or throw.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "fuzz_checks.h"
#include "nsprc/model/network.h"
#include "nsprc/model_file/file_model.h"

namespace nsprc::fuzz {
namespace {

// Model-file messages are "file:line:column: message" (or "file: message") with short excerpts
// of the input.
constexpr size_t kMaxModelMessageLength = 400;
const std::string kMessageStart = kWhere + ":";

// Every function of the model, at its initial state and the discrete state there.
void EvaluateAtInitialState(const HybridModel& model) {
  const int n = model.num_states();
  const Vector x0 = model.InitialState();
  const DiscreteState d = model.DiscreteAt(x0);
  std::vector<double> f(n), jacobian(static_cast<size_t>(n) * n), gradient(n);
  model.FreeField(d, x0.data(), f.data());
  model.FreeJacobian(d, x0.data(), jacobian.data());
  for (int k = 0; k < model.num_surfaces(); ++k) {
    model.Surface(k, d, x0.data());
    model.SurfaceGradient(k, d, x0.data(), gradient.data());
  }
  for (int j = 0; j < model.num_walls(); ++j) {
    model.Wall(j, d, x0.data());
    model.WallGradient(j, d, x0.data(), gradient.data());
  }
}

// The same under each value of each choice in turn (surfaces may depend on the choice).
void EvaluateUnderEachChoice(HybridModel& model) {
  EvaluateAtInitialState(model);
  for (const ChoiceInfo& choice : model.spec().choices) {
    const std::string chosen = model.choice(choice.name);
    for (const std::string& value : choice.values) {
      model.SetChoice(choice.name, value);
      EvaluateAtInitialState(model);
    }
    model.SetChoice(choice.name, chosen);
  }
}

// A network file: the composite model as any model, and each coupling term and each instance
// alone, as the coupling analysis uses them.
void FuzzNetwork(const std::string& text) {
  std::optional<model_file::CompiledNetwork> compiled;
  const bool read = ReadsOrRefuses(
      "CompileNetworkText", [&] { compiled = CompileNetworkText(text, kWhere); },
      kMaxModelMessageLength, kMessageStart);
  if (!read) return;
  ReadsOrRefuses("DescribeCompiledNetwork", [&] { DescribeCompiledNetwork(*compiled); });
  std::unique_ptr<HybridModel> model;
  const bool built =
      ReadsOrRefuses("ModelFromNetwork", [&] { model = ModelFromNetwork(std::move(*compiled)); });
  if (!built) return;
  ReadsOrRefuses("evaluation at the initial state", [&] {
    EvaluateUnderEachChoice(*model);
    const NetworkView& network = *model->network();
    const Vector x0 = model->InitialState();
    const DiscreteState d = model->DiscreteAt(x0);
    for (size_t k = 0; k < network.couplings().size(); ++k) {
      network.Coupling(static_cast<int>(k), d, x0.data(), model->parameters().data());
    }
    for (size_t i = 0; i < network.instances().size(); ++i) {
      EvaluateAtInitialState(*network.Alone(static_cast<int>(i), *model));
    }
  });
}

}  // namespace
}  // namespace nsprc::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace nsprc;
  using namespace nsprc::fuzz;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (text.find("nsprc-network") != std::string::npos) {
    FuzzNetwork(text);
    return 0;
  }
  std::optional<model_file::CompiledModel> compiled;
  const bool read = ReadsOrRefuses(
      "CompileModelText", [&] { compiled = CompileModelText(text, kWhere); },
      kMaxModelMessageLength, kMessageStart);
  if (!read) return 0;
  ReadsOrRefuses("DescribeCompiledModel", [&] { DescribeCompiledModel(*compiled); });
  std::unique_ptr<HybridModel> model;
  const bool built =
      ReadsOrRefuses("ModelFromCompiled", [&] { model = ModelFromCompiled(std::move(*compiled)); });
  if (!built) return 0;
  ReadsOrRefuses("evaluation at the initial state", [&] { EvaluateUnderEachChoice(*model); });
  return 0;
}
