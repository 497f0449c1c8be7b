#include "nsprc/prc/bruteforce_iprc.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/prc/parallel_for.h"
#include "nsprc/sim/hybrid_integrator.h"
#include "nsprc/prc/phase_shift_meter.h"

namespace nsprc {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Mean of |x_i| over one period, by the trapezoid rule on the stored integrator steps.
Vector MeanAbsoluteState(const Trajectory& tr, double period) {
  Vector sum = Vector::Zero(tr.states.front().size());
  for (size_t k = 1; k < tr.times.size(); ++k) {
    if (tr.times[k] > period) break;
    sum += 0.5 * (tr.times[k] - tr.times[k - 1]) *
           (tr.states[k].cwiseAbs() + tr.states[k - 1].cwiseAbs());
  }
  return sum / period;
}

// The state of the stored cycle at time t in [0, T).
Vector CycleState(const Trajectory& tr, double t) {
  if (tr.segments.empty() || t < tr.segments.front().t_begin || !(t < tr.segments.back().t_end)) {
    return tr.states.front();
  }
  Vector x(tr.dense.dimension());
  tr.StateAt(tr.SegmentAt(t), t, x.data());
  return x;
}

bool InsideWalls(const HybridModel& model, const Vector& x, double contact) {
  const DiscreteState d = model.DiscreteAt(x);
  for (int j = 0; j < model.num_walls(); ++j) {
    if (model.Wall(j, d, x.data()) < -contact) return false;
  }
  return true;
}

// A perturbed start must stay on the cycle's side (`cycle`, its discrete state there) of every
// reset guard: a run started across one would never apply the reset the perturbation triggered.
// A start on the guard itself (just after an impact) counts as on the cycle's side, as long as
// the perturbation does not move it across (`base`: the unperturbed state).
bool OnGuardSides(const HybridModel& model, const DiscreteState& cycle, const Vector& base,
                  const Vector& x) {
  for (int k = 0; k < model.num_surfaces(); ++k) {
    if (model.spec().surfaces[k].kind != SurfaceKind::kReset) continue;
    if (!KeepsReferenceSide(cycle.side[k], model.Surface(k, cycle, x.data()),
                            model.Surface(k, cycle, base.data()))) {
      return false;
    }
  }
  return true;
}

// Where a perturbed start may go: inside the walls, and on the cycle's side of the guards.
bool Admissible(const HybridModel& model, const DiscreteState& cycle, const Vector& base,
                const Vector& x, double contact) {
  return InsideWalls(model, x, contact) && OnGuardSides(model, cycle, base, x);
}

}  // namespace

std::string BruteForceIprc::FailedRuns() const {
  const auto runs = [](int count, const char* kind) {
    return std::to_string(count) + " " + kind + (count == 1 ? " run" : " runs");
  };
  const int perturbed = failed - unperturbed_failed;
  if (perturbed > 0 && unperturbed_failed > 0) {
    return runs(perturbed, "perturbed") + " and " + runs(unperturbed_failed, "unperturbed") +
           " failed";
  }
  if (perturbed > 0) return runs(perturbed, "perturbed") + " failed";
  if (unperturbed_failed > 0) return runs(unperturbed_failed, "unperturbed") + " failed";
  return "";
}

void BruteForceOptions::Validate() const {
  ValidateFields(*this);
  simulation.Validate();
  if (eps_rel < 1000 * simulation.accuracy.rtol) {
    throw InputError(OptionName("eps") + " = " + FormatNumber(eps_rel) + " is below 1000 x " +
                     OptionName("rtol") + " = " + FormatNumber(1000 * simulation.accuracy.rtol) +
                     ": the phase shift it causes would not stand above the integration error");
  }
}

BruteForceIprc ComputeBruteForceIprc(const HybridModel& model, const LimitCycle& cycle,
                                     const BruteForceOptions& options,
                                     const ProgressCallback& progress) {
  options.Validate();
  if (!cycle.ok()) throw std::logic_error("ComputeBruteForceIprc needs a converged, stable cycle");
  const auto clock_start = std::chrono::steady_clock::now();
  const int n = model.num_states();
  const double period = cycle.period;
  const double contact = options.simulation.accuracy.WallContactTolerance();

  BruteForceIprc result;
  result.eps = options.eps_rel * MeanAbsoluteState(cycle.trajectory, period);
  for (int i = 0; i < n; ++i) {
    if (!(result.eps[i] > 0)) result.eps[i] = options.eps_rel;  // a state that is always zero
  }
  result.samples.resize(options.phases);
  for (int j = 0; j < options.phases; ++j) {  // as a phase not done reads, if interrupted
    result.samples[j].t = period * j / options.phases;
    result.samples[j].z = Vector::Constant(n, kNaN);
    result.samples[j].side.assign(n, 0);
    result.samples[j].settled.assign(n, false);
  }
  std::vector<char> done(options.phases, 0);
  const int threads = ParallelThreads(options.phases, options.threads);
  std::vector<std::unique_ptr<PhaseShiftMeter>> meters(threads);  // one per worker
  // Per phase, so that the tallies and the first failure (by phase) do not depend on the order
  // in which the workers finish.
  std::vector<int> failures(options.phases, 0), unsettled(options.phases, 0);
  std::vector<char> reference_failures(options.phases, 0);
  std::vector<double> periods(options.phases, 0.0);
  std::vector<std::string> failure(options.phases);
  auto measure = [&](int worker, int j) {
    if (!meters[worker]) {
      meters[worker] = std::make_unique<PhaseShiftMeter>(model, cycle, options.simulation,
                                                         options.settle_periods);
    }
    PhaseShiftMeter& meter = *meters[worker];
    BruteForceSample& sample = result.samples[j];
    sample.t = period * j / options.phases;
    sample.z = Vector::Constant(n, kNaN);
    sample.side.assign(n, 0);
    sample.settled.assign(n, true);
    const Vector x = CycleState(cycle.trajectory, sample.t);
    const DiscreteState& here =
        cycle.trajectory.segments[cycle.trajectory.SegmentAt(sample.t)].discrete;
    meter.StartPhase(sample.t, x, here);
    for (int i = 0; i < n && !meter.reference_failed(); ++i) {
      Vector plus = x, minus = x;
      plus[i] += result.eps[i];
      minus[i] -= result.eps[i];
      const bool plus_ok = Admissible(model, here, x, plus, contact);
      const bool minus_ok = Admissible(model, here, x, minus, contact);
      // One-sided forward as in Fitzpatrick et al.; backward only where a wall or a reset guard
      // forbids the forward side.
      const int side = options.central && plus_ok && minus_ok ? 0 : (plus_ok ? +1 : -1);
      if (!plus_ok && !minus_ok) continue;
      sample.side[i] = side;
      const PhaseShift a = meter.Measure(side >= 0 ? plus : minus);
      // One-sided, the unperturbed run is the other side: the meter measures against it.
      const PhaseShift b = side == 0 ? meter.Measure(minus) : PhaseShift{0.0, true};
      if (meter.reference_failed()) break;
      if (a.failed || b.failed) {
        ++failures[j];
        if (failure[j].empty()) failure[j] = a.failed ? a.message : b.message;
        continue;
      }
      sample.settled[i] = a.settled && b.settled;
      unsettled[j] += !sample.settled[i];
      const double width = side == 0 ? 2 * result.eps[i] : result.eps[i];
      sample.z[i] = (side >= 0 ? a.value - b.value : b.value - a.value) / width;
    }
    if (meter.reference_failed()) {  // counted once, as the run it is; the phase stays NaN
      ++failures[j];
      reference_failures[j] = 1;
      if (failure[j].empty()) failure[j] = meter.reference_message();
      sample.z = Vector::Constant(n, kNaN);
      unsettled[j] = 0;
    }
    periods[j] = meter.phase_periods();
    sample.failed = failures[j];
    sample.done = true;
    done[j] = 1;
  };
  result.threads = threads;
  try {
    ParallelFor(options.phases, options.threads, measure, progress);
  } catch (const Interrupted&) {
    result.interrupted = true;
  }
  for (int j = 0; j < options.phases; ++j) result.phases_done += done[j];
  for (int j = 0; j < options.phases; ++j) {
    result.failed += failures[j];
    result.unperturbed_failed += reference_failures[j];
    result.unsettled += unsettled[j];
    result.periods_integrated += periods[j];
    if (result.first_failure.empty()) result.first_failure = failure[j];
  }
  for (const auto& meter : meters) {
    if (meter) result.counters += meter->counters();
  }

  for (int j = 0; j < options.phases; ++j) {
    if (!done[j]) continue;
    const BruteForceSample& s = result.samples[j];
    result.simulations += 1;  // the reference run
    for (int i = 0; i < n; ++i) result.simulations += s.side[i] == 0 && options.central ? 2 : 1;
  }
  result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  return result;
}

}  // namespace nsprc
