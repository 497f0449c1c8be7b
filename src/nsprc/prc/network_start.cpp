#include "nsprc/prc/internal/network_stages.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "nsprc/model/network.h"

namespace nsprc {
namespace network_internal {
namespace {

// Phases, in cycles, this close below 1 are read as 0 (well below the locks' 1e-9 tolerance).
constexpr double kPhaseRounding = 1e-12;

}  // namespace

double LongestOwnPeriod(const NetworkCoupling& run) {
  double longest = 0.0;
  for (const InstanceCycle& own : run.instances) {
    if (own.cycle->ok()) longest = std::max(longest, own.cycle->period);
  }
  return longest;
}

Vector StateAtPhases(const NetworkCoupling& run, const HybridModel& model,
                     const std::vector<double>& phases) {
  const NetworkView& network = *model.network();
  Vector x0 = model.InitialState();
  for (size_t i = 0; i < run.instances.size(); ++i) {
    const NetworkInstance& instance = network.instances()[i];
    const InstanceCycle& own = run.instances[i];
    if (!own.cycle->ok()) continue;
    Vector xi(instance.num_states);
    // A phase a rounding short of 1 is phase 0: the state after the cycle's last events, not the
    // one arriving at them (an instance read just before its reset, on its guard, would be held
    // past the guard and never fire).
    double phase = phases[i] - std::floor(phases[i]);
    if (1.0 - phase < kPhaseRounding) phase = 0.0;
    const double t = phase * own.cycle->period;
    own.cycle->trajectory.StateAt(own.cycle->trajectory.SegmentAt(t), t, xi.data());
    x0.segment(instance.first_state, instance.num_states) = xi;
  }
  return x0;
}

}  // namespace network_internal

using namespace network_internal;

LimitCycle FindNetworkCycleFrom(const HybridModel& model, const Vector& x0, double period,
                                 const CycleOptions& options) {
  // Weak coupling makes the lags' multipliers close to 1 and Newton's first steps from a
  // prediction short of quadratic: go on from where it stopped.
  constexpr int kNewtonRestarts = 3;
  if (!(period > 0)) throw std::logic_error("FindNetworkCycleFrom needs the instances' period");
  CycleOptions near = options;
  near.near_cycle_period = period;  // every instance starts on its own cycle
  LimitCycle cycle = FindLimitCycle(model, x0, near);
  for (int retry = 0; retry < kNewtonRestarts && cycle.status == CycleStatus::kNotConverged &&
                      cycle.x0.size() == x0.size();
       ++retry) {
    LimitCycle next = FindLimitCycle(model, cycle.x0, near);
    next.AddWorkOf(cycle);
    cycle = std::move(next);
  }
  return cycle;
}

PredictedStart PredictNetworkStart(const HybridModel& composite, const CycleOptions& options) {
  PredictedStart out;
  const NetworkView* view = composite.network();
  if (view == nullptr || view->couplings().empty()) return out;
  NetworkCouplingOptions coupling;
  coupling.cycle = options;
  coupling.iprc.accuracy = options.simulation.accuracy;  // the cycle's: its propagators serve
  coupling.iprc.phases = kStartIprcPhases;
  coupling.lags = kStartLags;
  coupling.lock_tolerance = kStartLockTolerance;
  coupling.stable_locks_only = true;
  coupling.coarse_quadrature = true;
  const NetworkCoupling run = AnalyzeNetworkCoupling(composite, coupling);
  if (!run.failed_instance.empty()) {
    out.reason = "instance '" + run.failed_instance + "' has no cycle of its own";
    return out;
  }
  // Without a stable lock of the whole network (a relative phase that no pathway sets, between
  // two undriven instances), the pairs' own locks still make a start.
  const bool stable_lock = std::any_of(run.network_locks.begin(), run.network_locks.end(),
                                       [](const NetworkLock& l) { return l.stable(); });
  const std::vector<std::vector<double>> configurations =
      Configurations(run, /*pairs_only=*/!stable_lock);
  const std::vector<double> lags =
      configurations.empty() ? std::vector<double>{} : configurations.front();
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    const std::string pair = view->instances()[run.pairs[p].first].name + "-" +
                             view->instances()[run.pairs[p].second].name;
    if (lags.empty() || std::isnan(lags[p])) {
      out.reason = "the pair " + pair + " has no stable locked lag";
      return out;
    }
    out.lags.push_back({pair, lags[p]});
  }
  out.x0 = StateAtPhases(run, composite, PhasesFromLags(run, lags));
  out.period = LongestOwnPeriod(run);
  return out;
}

}  // namespace nsprc
