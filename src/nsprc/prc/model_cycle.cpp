#include "nsprc/prc/model_cycle.h"

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "nsprc/model/network.h"
#include "nsprc/prc/network_coupling.h"

namespace nsprc {

LimitCycle FindModelCycle(const HybridModel& model, const CycleOptions& options) {
  const auto clock_start = std::chrono::steady_clock::now();
  const std::string separate = SeparateGroupsNote(model);
  const PredictedStart predicted = PredictNetworkStart(model, options);
  // The prediction's time counts as the search's.
  const double predicting =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  std::string fallback;
  if (predicted.ok()) {
    std::string start = "each instance on its own cycle at the predicted lags";
    for (const PredictedStart::Lag& lag : predicted.lags) {
      char value[32];
      std::snprintf(value, sizeof value, " %.4g", lag.lag);
      start += (&lag == &predicted.lags.front() ? " " : ", ");
      start += lag.pair;
      start += value;
    }
    LimitCycle cycle = FindNetworkCycleFrom(model, predicted.x0, predicted.period, options);
    cycle.start = start;
    cycle.seconds += predicting;
    if (cycle.ok()) return cycle;
    if (!separate.empty()) {  // the initial state has no isolated cycle to settle to either
      cycle.message += separate;
      return cycle;
    }
    fallback = start;
    fallback += " gave ";
    fallback += ToString(cycle.status);
    fallback += ": ";
    fallback += cycle.message;
  } else if (!predicted.reason.empty()) {
    fallback = "no predicted start: " + predicted.reason;
  }
  LimitCycle cycle = FindLimitCycle(model, model.InitialState(), options);
  cycle.seconds += predicting;
  if (!fallback.empty()) cycle.start = "the model's initial state (" + fallback + ")";
  if (!cycle.ok()) cycle.message += separate;
  return cycle;
}

}  // namespace nsprc
