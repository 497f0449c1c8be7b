// Field and Jacobian evaluation of sns-hip: the compiled model against the same model read from
// its model file (the interpreter over AutoDiff), at a state on the cycle.

#include <benchmark/benchmark.h>

#include "models/registry.h"
#include "nsprc/model_file/file_model.h"

namespace nsprc {
namespace {

std::unique_ptr<HybridModel> Model(bool from_file) {
  return from_file ? LoadModelFile(std::string(NSPRC_SOURCE_DIR) + "/models/sns_hip/sns_hip.toml")
                   : MakeBuiltinModel("sns-hip");
}

// A state inside every region: the neurons between 0 and R, the angle between the thresholds.
Vector TypicalState() {
  Vector x(7);
  x << 2.0, 0.1, 0.5, 12.0, 3.0, 0.5, 0.6;
  return x;
}

void BM_SnsHipField(benchmark::State& state) {
  const auto model = Model(state.range(0) != 0);
  const Vector x = TypicalState();
  const DiscreteState d = model->DiscreteAt(x);
  Vector f(7);
  for (auto _ : state) {
    model->FreeField(d, x.data(), f.data());
    benchmark::DoNotOptimize(f.data());
  }
}
BENCHMARK(BM_SnsHipField)->ArgName("file")->Arg(0)->Arg(1);

void BM_SnsHipJacobian(benchmark::State& state) {
  const auto model = Model(state.range(0) != 0);
  const Vector x = TypicalState();
  const DiscreteState d = model->DiscreteAt(x);
  Matrix j(7, 7);
  for (auto _ : state) {
    model->FreeJacobian(d, x.data(), j.data());
    benchmark::DoNotOptimize(j.data());
  }
}
BENCHMARK(BM_SnsHipJacobian)->ArgName("file")->Arg(0)->Arg(1);

}  // namespace
}  // namespace nsprc
