// Speed of the event-driven integration at the default accuracy (rtol = atol = 1e-10).

#include <benchmark/benchmark.h>

#include "models/registry.h"
#include "models/sns_chain/sns_chain.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/model_cycle.h"
#include "nsprc/sim/rhythm.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {
namespace {

// A state on the settled sns-hip cycle (at a phase-reference event) and the period there.
struct OnCycle {
  Vector x0;
  double period = 0.0;
};

const OnCycle& SnsHipOnCycle(const HybridModel& model) {
  static const OnCycle on_cycle = [&] {
    const SimulationResult warm = Simulate(model, model.InitialState(), 0.0, 5000.0);
    OnCycle c;
    for (const Event& e : warm.trajectory.events) {
      if (IsPhaseReference(model.spec(), e)) c.x0 = e.x;
    }
    c.period = SummarizeRhythm(model.spec(), warm.trajectory).last_period;
    return c;
  }();
  return on_cycle;
}

void OnePeriod(benchmark::State& state, const HybridModel& model, const OnCycle& c) {
  SimulationOptions options;
  options.recording = state.range(0) ? Recording::kFull : Recording::kEvents;
  SimulationCounters counters;
  for (auto _ : state) {
    const SimulationResult r = Simulate(model, c.x0, 0.0, c.period, options);
    if (!r.ok()) state.SkipWithError(r.message.c_str());
    counters = r.counters;
    benchmark::DoNotOptimize(r.final_state.data());
  }
  state.counters["steps"] = static_cast<double>(counters.steps);
  state.counters["rhs_evals"] = static_cast<double>(counters.rhs_evaluations);
  state.counters["jac_evals"] = static_cast<double>(counters.jacobian_evaluations);
  state.counters["events"] = static_cast<double>(counters.events);
  state.SetLabel(state.range(0) ? "dense output recorded" : "events only");
}

void BM_SnsHipOnePeriod(benchmark::State& state) {
  const auto model = MakeBuiltinModel("sns-hip");
  OnePeriod(state, *model, SnsHipOnCycle(*model));
}
BENCHMARK(BM_SnsHipOnePeriod)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// The 10-joint chain (70 states): its steps are shared by ten joints and cut at all their events.
void BM_ChainOnePeriod(benchmark::State& state) {
  const auto model = ModelFromNetwork(CompileNetworkText(SnsChainNetworkText(10), "sns-chain"));
  const LimitCycle cycle = FindModelCycle(*model, {});
  if (!cycle.ok()) state.SkipWithError(cycle.message.c_str());
  OnePeriod(state, *model, OnCycle{cycle.x0, cycle.period});
}
BENCHMARK(BM_ChainOnePeriod)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace nsprc

BENCHMARK_MAIN();
