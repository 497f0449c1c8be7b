#include "nsprc/prc/internal/network_stages.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "nsprc/model/network.h"
#include "nsprc/prc/parallel_for.h"
#include "nsprc/prc/phase_locking.h"

namespace nsprc {
namespace network_internal {
namespace {

// The first time instance i's own phase reference occurs on the network's cycle. An instance
// whose section the network's phase zero lies on (in phase with the instance that sets it, to
// the state's error) crosses it there: the integration counts that crossing as already past at
// t = 0 and as still ahead at T, so no event records it.
double PhaseEventTime(const HybridModel& model, const LimitCycle& cycle,
                      const NetworkInstance& instance) {
  for (const Event& e : cycle.trajectory.events) {
    if (IsPhaseReference(instance.phase, e)) return e.t;
  }
  const PhaseReference& ref = instance.phase;
  const int k = ref.surface;
  if (k < 0 || ref.liftoff_wall >= 0 || ref.sliding_exit || cycle.x0.size() == 0) return kNaN;
  Vector grad(model.num_states()), f(model.num_states());
  model.SurfaceGradient(k, cycle.discrete0, cycle.x0.data(), grad.data());
  model.FreeField(cycle.discrete0, cycle.x0.data(), f.data());
  if (grad.dot(f) * ref.direction <= 0) return kNaN;  // not crossing it the reference's way
  const double g = model.Surface(k, cycle.discrete0, cycle.x0.data());
  const double scale = std::max(1.0, cycle.x0.norm());
  // Relative to the state's size: above the integration's noise there (about 1e-9), and a lag
  // it could hide is below what the check resolves.
  constexpr double kOnSection = 1e-7;
  return std::abs(g) <= kOnSection * scale * grad.norm() ? 0.0 : kNaN;
}

// The network's cycle at `model`, started with the pairs at `lags`: the lags measured on it (nan
// where not found), and its status.
std::vector<double> MeasuredLags(const NetworkCoupling& run, const HybridModel& model,
                                 const CycleOptions& cycles, const std::vector<double>& lags,
                                 std::string& status, double* period = nullptr) {
  const NetworkView& network = *model.network();
  // Groups that no term joins have no isolated cycle to measure: not sought (500 periods each).
  if (const std::string separate = SeparateGroupsNote(model); !separate.empty()) {
    status = std::string(ToString(CycleStatus::kNotConverged)) + ": " + separate.substr(2);
    if (period != nullptr) *period = 0.0;
    return std::vector<double>(run.pairs.size(), kNaN);
  }
  const LimitCycle cycle =
      FindNetworkCycleFrom(model, StateAtPhases(run, model, PhasesFromLags(run, lags)),
                           LongestOwnPeriod(run), cycles);
  // A cycle search the interrupt stopped measured nothing: the stage ends here.
  const auto& stop = cycles.simulation.stop_requested;
  if (!cycle.ok() && stop && stop()) throw Interrupted();
  status = cycle.ok() ? "ok" : std::string(ToString(cycle.status)) + ": " + cycle.message;
  if (period != nullptr) *period = cycle.period;
  std::vector<double> measured;
  for (size_t p = 0; p < run.pairs.size(); ++p) {
    double lag = kNaN;
    if (cycle.ok()) {
      const double t1 = PhaseEventTime(model, cycle, network.instances()[run.pairs[p].first]);
      const double t2 = PhaseEventTime(model, cycle, network.instances()[run.pairs[p].second]);
      lag = (t1 - t2) / cycle.period;
      lag -= std::floor(lag);
      // Beside the started lag on the circle: 0.9999999 read as -1e-7 next to a lag of 0.
      if (!std::isnan(lags[p])) {
        const double d = lag - lags[p] + 0.5;
        lag = lags[p] + (d - std::floor(d)) - 0.5;
      }
    }
    measured.push_back(lag);
  }
  return measured;
}

// Relative steps of the parameter for d psi* / dp: the drift's central difference, and the
// network's (whose lags are measured to about 1e-7 of a cycle, so the step must move them more).
constexpr double kDriftStep = 1e-4;

constexpr double kMeasuredStep = 1e-2;

double StepFor(double value, double relative) { return relative * std::max(std::abs(value), 1e-3); }

// The network's own lags at p +- kMeasuredStep p (parameter `name`, at `value`), started at
// `start`, and the status code of the first that failed ("ok" if none): what
// LagSensitivity::measured_dlag_dp differences.
std::vector<std::vector<double>> MeasuredAtSteps(const NetworkCoupling& run,
                                                 const HybridModel& model,
                                                 const CycleOptions& cycles,
                                                 const std::string& name, double value,
                                                 const std::vector<double>& start,
                                                 std::string& code) {
  std::vector<std::vector<double>> measured;
  code = "ok";
  for (double sign : {+1.0, -1.0}) {
    auto m = model.Clone();
    m->SetParameter(name, value + sign * StepFor(value, kMeasuredStep));
    std::string status;
    measured.push_back(MeasuredLags(run, *m, cycles, start, status));
    if (status != "ok" && code == "ok") code = status.substr(0, status.find(':'));
  }
  return measured;
}

// Where the pairs are not the network: at each of the whole network's stable locks, from its
// phase model, each pair's lag moving as the difference of its instances' phases.
void FindNetworkLagSensitivities(NetworkCoupling& run, const HybridModel& model,
                                 const NetworkCouplingOptions& options,
                                 const std::vector<InteractionQuadrature>& terms, int parameter,
                                 bool ok, const std::vector<std::unique_ptr<Prepared>>& prepared) {
  const std::string& name = model.spec().parameters[parameter].name;
  const double value = model.parameters()[parameter];
  const std::vector<StableConfiguration> configurations = StableConfigurations(run.network_locks);
  const PhaseModel at = PhaseModelOf(run, terms);
  std::vector<PhaseModel> shifted;
  if (ok) {
    for (const auto& p : prepared) shifted.push_back(PhaseModelOf(p->coupling, p->terms, 1.0, &run));
  }
  for (size_t c = 0; c < configurations.size(); ++c) {
    const std::vector<double> lags = PairLagsOf(run, configurations[c].phases);
    // How each instance's phase moves: from the lock of its group.
    std::vector<double> d_phase(run.instances.size(), kNaN);
    std::string status = ok ? "ok" : "instance_failed";
    for (const NetworkLock* lock : configurations[c].locks) {
      if (!ok) break;
      const std::vector<double> d =
          LockPhaseSensitivity(at, shifted[0], shifted[1], StepFor(value, kDriftStep), *lock);
      if (d.empty()) status = "singular_lock";
      for (size_t i = 0; i < d.size(); ++i) {
        if (!std::isnan(d[i])) d_phase[i] = d[i];
      }
    }
    // With the check, the network's own lags at p +- 1%, started at this lock.
    std::vector<std::vector<double>> measured;
    std::string measured_status = "ok";
    if (options.check && ok) {
      measured = MeasuredAtSteps(run, model, options.cycle, name, value, lags, measured_status);
    }
    for (size_t p = 0; p < run.pairs.size(); ++p) {
      LagSensitivity s;
      s.parameter = parameter;
      s.pair = static_cast<int>(p);
      s.configuration = static_cast<int>(c);
      s.lag = lags[p];
      s.dlag_dp = status == "ok" ? d_phase[run.pairs[p].second] - d_phase[run.pairs[p].first] : kNaN;
      s.status = status;
      if (!measured.empty()) {
        s.measured_dlag_dp =
            (measured[0][p] - measured[1][p]) / (2 * StepFor(value, kMeasuredStep));
        if (measured_status != "ok" && s.status == "ok") s.status = measured_status;
      }
      run.lag_sensitivities.push_back(s);
    }
  }
}

}  // namespace

void CheckLocks(NetworkCoupling& run, const HybridModel& model, const CycleOptions& cycles,
                const std::vector<double>& strengths,
                const std::vector<InteractionQuadrature>& terms) {
  const std::vector<std::vector<double>> configurations = Configurations(run);
  const double base = model.parameter(kCouplingScale);
  for (size_t c = 0; c < configurations.size(); ++c) {
    for (double strength : strengths) {
      LockCheck check;
      check.configuration = static_cast<int>(c);
      check.coupling_scale = base * strength;
      // The prediction at this strength (H scales with it, a detuning does not), started from.
      std::vector<double> start = configurations[c];
      check.predicted = run.pairs_are_network
                            ? PredictedPairLags(run, terms, strength, start)
                            : PredictedNetworkLags(run, terms, strength, start);
      bool predicted = true;
      for (size_t p = 0; p < run.pairs.size(); ++p) {
        if (!std::isnan(check.predicted[p])) start[p] = check.predicted[p];
        predicted = predicted && !(std::isnan(check.predicted[p]) && !std::isnan(configurations[c][p]));
      }
      // The lock is gone at this strength: a network started anywhere would measure some other
      // state (drifting, or a lock no prediction names).
      if (!predicted) {
        check.status = kNoLockPredicted;
        check.message = "no lock predicted at this strength";
        check.period = 0.0;  // no cycle sought
        check.measured.assign(run.pairs.size(), kNaN);
        check.error = kNaN;
        run.checks.push_back(std::move(check));
        continue;
      }
      auto composite = model.Clone();
      composite->SetParameter(kCouplingScale, base * strength);
      std::string status;
      check.measured = MeasuredLags(run, *composite, cycles, start, status, &check.period);
      check.status = status.substr(0, status.find(':'));
      check.message = status.find(": ") == std::string::npos ? "" : status.substr(status.find(": ") + 2);
      int compared = 0;
      for (size_t p = 0; p < run.pairs.size(); ++p) {
        const double predicted = check.predicted[p], measured = check.measured[p];
        if (!std::isnan(predicted) && !std::isnan(measured)) {
          check.error = std::max(check.error, LagDistance(predicted, measured));
          ++compared;
        } else if (!std::isnan(predicted)) {
          check.error = kNaN;
        }
      }
      if (compared == 0) check.error = kNaN;  // nothing measured against a prediction
      run.checks.push_back(std::move(check));
    }
  }
}

void FindLagSensitivities(NetworkCoupling& run, const HybridModel& model,
                          const NetworkCouplingOptions& options,
                          const std::vector<InteractionQuadrature>& terms) {
  for (int parameter : options.lag_parameters) {
    const std::string& name = model.spec().parameters[parameter].name;
    const double value = model.parameters()[parameter];
    // The drift at p +- h, everything it depends on found again.
    std::vector<std::unique_ptr<HybridModel>> shifted;
    std::vector<std::unique_ptr<Prepared>> prepared;
    bool ok = true;
    for (double sign : {+1.0, -1.0}) {
      shifted.push_back(model.Clone());
      shifted.back()->SetParameter(name, value + sign * StepFor(value, kDriftStep));
      prepared.push_back(std::make_unique<Prepared>());
      ok = Prepare(*shifted.back(), options, *prepared.back()) && ok;
    }
    // Each pair's own lock is not the network's: the whole network's phase model decides.
    if (!run.pairs_are_network) {
      FindNetworkLagSensitivities(run, model, options, terms, parameter, ok, prepared);
      continue;
    }
    // With the check, the network's own lags at p +- 1%, started at the locks.
    std::vector<std::vector<double>> measured;
    std::string measured_status = "ok";
    if (options.check && ok) {
      measured = MeasuredAtSteps(run, model, options.cycle, name, value, FirstStableLags(run),
                                 measured_status);
    }
    for (size_t p = 0; p < run.pairs.size(); ++p) {
      const PairLocking& pair = run.pairs[p];
      bool first_stable = true;
      for (const LockedLag& lock : pair.locks) {
        if (!lock.stable()) continue;
        LagSensitivity s;
        s.parameter = parameter;
        s.pair = static_cast<int>(p);
        s.lag = lock.lag;
        if (!ok) {
          s.status = "instance_failed";
          s.dlag_dp = kNaN;
        } else {
          const double h = StepFor(value, kDriftStep);
          const double d_drift = (ExactDrift(run, *prepared[0], pair, lock.lag) -
                                  ExactDrift(run, *prepared[1], pair, lock.lag)) / (2 * h);
          s.dlag_dp = -d_drift / lock.slope;
        }
        // The network's lags were started at the first stable lag of each pair.
        if (!measured.empty() && first_stable) {
          s.measured_dlag_dp = (measured[0][p] - measured[1][p]) / (2 * StepFor(value, kMeasuredStep));
          if (measured_status != "ok") s.status = measured_status;
        }
        first_stable = false;
        run.lag_sensitivities.push_back(s);
      }
    }
  }
}

}  // namespace network_internal

}  // namespace nsprc
