// Speed of the analytical iPRC of sns-hip at the default accuracy, end to end: transient, Newton
// shooting with the monodromy, and the backward adjoint sweep.

#include <benchmark/benchmark.h>

#include "models/registry.h"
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
