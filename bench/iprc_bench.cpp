// Speed of the analytical iPRC of sns-hip at the default accuracy, end to end: transient, Newton
// shooting with the monodromy, and the backward adjoint sweep.

#include <benchmark/benchmark.h>

#include "models/registry.h"
#include "models/sns_chain/sns_chain.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/model_cycle.h"
#include "nsprc/orbit/monodromy.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {
namespace {

void BM_SnsHipIprcEndToEnd(benchmark::State& state) {
  const auto model = MakeBuiltinModel("sns-hip");
  for (auto _ : state) {
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
    if (!cycle.ok()) state.SkipWithError(cycle.message.c_str());
    const Iprc iprc = ComputeIprc(*model, cycle);
    benchmark::DoNotOptimize(iprc.z0.data());
  }
}
BENCHMARK(BM_SnsHipIprcEndToEnd)->Unit(benchmark::kMillisecond);

// The parts: the cycle (transient, Newton shooting, monodromy, multipliers), then on a cycle found
// once, the monodromy alone (a Magnus sweep along the stored period) and the adjoint sweep.
void BM_SnsHipLimitCycle(benchmark::State& state) {
  const auto model = MakeBuiltinModel("sns-hip");
  for (auto _ : state) {
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
    if (!cycle.ok()) state.SkipWithError(cycle.message.c_str());
    state.counters["steps"] = static_cast<double>(cycle.counters.steps);
  }
}
BENCHMARK(BM_SnsHipLimitCycle)->Unit(benchmark::kMillisecond);

void BM_SnsHipMonodromy(benchmark::State& state) {
  const auto model = MakeBuiltinModel("sns-hip");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  for (auto _ : state) {
    const Matrix m = Monodromy(*model, cycle.trajectory).matrix;
    benchmark::DoNotOptimize(m.data());
  }
  state.counters["pieces"] = cycle.trajectory.dense.num_pieces();
}
BENCHMARK(BM_SnsHipMonodromy)->Unit(benchmark::kMillisecond);

// The 10-joint chain's monodromy on its stored period (70 states, 13,700 pieces): the accurate
// sweep that keeps the step propagators, and the coarse one of a Newton step; both on the two
// threads the chunks are shared between.
void BM_ChainMonodromy(benchmark::State& state) {
  const auto model = ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(10), "sns-chain"));
  const LimitCycle cycle = FindModelCycle(*model, {});
  if (!cycle.ok()) state.SkipWithError(cycle.message.c_str());
  const bool coarse = state.range(0) == 1;
  for (auto _ : state) {
    StepPropagators propagators;
    const Matrix m = Monodromy(*model, cycle.trajectory, coarse ? nullptr : &propagators, coarse).matrix;
    benchmark::DoNotOptimize(m.data());
  }
  state.counters["pieces"] = cycle.trajectory.dense.num_pieces();
}
BENCHMARK(BM_ChainMonodromy)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_SnsHipAdjointSweep(benchmark::State& state) {
  const auto model = MakeBuiltinModel("sns-hip");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  for (auto _ : state) {
    const Iprc iprc = ComputeIprc(*model, cycle);
    benchmark::DoNotOptimize(iprc.z0.data());
    state.counters["steps"] = static_cast<double>(iprc.counters.steps);
  }
}
BENCHMARK(BM_SnsHipAdjointSweep)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nsprc
