// Field and Jacobian evaluation of sns-hip: the compiled model against the same model read from
// its model file (the interpreter over AutoDiff), at a state on the cycle.

#include <benchmark/benchmark.h>

#include "models/registry.h"
#include "models/sns_chain/sns_chain.h"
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

// The 10-joint chain (70 states) at its initial state, where its composite field, compressed
// Jacobian and surfaces are evaluated: what one step of the network's integration evaluates.
struct ChainAtItsStart {
  std::unique_ptr<HybridModel> model =
      ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(10), "sns-chain"));
  Vector x = model->InitialState();
  DiscreteState d = model->DiscreteAt(x);
};

void BM_ChainField(benchmark::State& state) {
  const ChainAtItsStart c;
  Vector f(c.x.size());
  for (auto _ : state) {
    c.model->FreeField(c.d, c.x.data(), f.data());
    benchmark::DoNotOptimize(f.data());
  }
}
BENCHMARK(BM_ChainField);

void BM_ChainJacobian(benchmark::State& state) {
  const ChainAtItsStart c;
  Matrix j(c.x.size(), c.x.size());
  for (auto _ : state) {
    c.model->FreeJacobian(c.d, c.x.data(), j.data());
    benchmark::DoNotOptimize(j.data());
  }
}
BENCHMARK(BM_ChainJacobian);

// All the surfaces, as a step's root check evaluates them (in one program) and one by one.
void BM_ChainSurfaces(benchmark::State& state) {
  const ChainAtItsStart c;
  const HybridModel& model = *c.model;
  Vector g(model.num_surfaces());
  const bool together = state.range(0) == 1;
  for (auto _ : state) {
    if (together) {
      model.Surfaces(c.d, c.x.data(), g.data());
    } else {
      for (int k = 0; k < model.num_surfaces(); ++k) g[k] = model.Surface(k, c.d, c.x.data());
    }
    benchmark::DoNotOptimize(g.data());
  }
  state.counters["surfaces"] = model.num_surfaces();
}
BENCHMARK(BM_ChainSurfaces)->ArgName("together")->Arg(1)->Arg(0);

}  // namespace
}  // namespace nsprc
