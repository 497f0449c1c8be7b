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

struct Shift {
  double value = kNaN;  // asymptotic phase shift, time units, advance positive
  bool settled = false;
  bool failed = false;
  std::string message;
};

// Integrates from (t0, x) until successive returns to the section give the same phase shift.
class PhaseShiftMeter {
 public:
  PhaseShiftMeter(const HybridModel& model, const BruteForceOptions& options, double period)
      : model_(model),
        options_(options),
        period_(period),
        integrator_(model, EventsOnly(options)),
        tolerance_(options.simulation.accuracy.ReturnTolerance() * period) {}

  Shift Measure(double t0, const Vector& x) {
    Shift shift;
    const double horizon = (options_.settle_periods + 1) * period_;
    integrator_.Start(t0, x, horizon);
    int returns = 0;
    while (returns < options_.settle_periods && !shift.settled) {
      const auto progress = integrator_.Advance(t0 + horizon);
      if (progress == HybridIntegrator::Progress::kFailed) {
        shift.failed = true;
        shift.message = integrator_.message();
        break;
      }
      if (progress == HybridIntegrator::Progress::kReached) break;
      const auto& events = integrator_.trajectory().events;
      for (size_t i = events.size() - integrator_.new_events(); i < events.size(); ++i) {
        if (!IsPhaseReference(model_.spec(), events[i])) continue;
        // The unperturbed cycle crosses at multiples of T: match the nearest one.
        const double t = events[i].t;
        const double value = std::round(t / period_) * period_ - t;
        shift.settled = returns > 0 && std::abs(value - shift.value) < tolerance_;
        shift.value = value;
        ++returns;
      }
    }
    events_ += static_cast<long>(integrator_.trajectory().events.size());
    return shift;
  }

  SimulationCounters counters() const {
    SimulationCounters c = integrator_.counters();  // cumulative over every run
    c.events = events_;
    return c;
  }

 private:
  static SimulationOptions EventsOnly(const BruteForceOptions& options) {
    SimulationOptions s = options.simulation;
    s.recording = Recording::kEvents;
    return s;
  }

  const HybridModel& model_;
  const BruteForceOptions& options_;
  double period_;
  HybridIntegrator integrator_;
  double tolerance_;
  long events_ = 0;
};

bool InsideWalls(const HybridModel& model, const Vector& x, double contact) {
  const DiscreteState d = model.DiscreteAt(x);
  for (int j = 0; j < model.num_walls(); ++j) {
    if (model.Wall(j, d, x.data()) < -contact) return false;
  }
  return true;
}

}  // namespace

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
  std::vector<std::string> failure(options.phases);
  auto measure = [&](int worker, int j) {
    if (!meters[worker]) meters[worker] = std::make_unique<PhaseShiftMeter>(model, options, period);
    PhaseShiftMeter& meter = *meters[worker];
    BruteForceSample& sample = result.samples[j];
    sample.t = period * j / options.phases;
    sample.z = Vector::Constant(n, kNaN);
    sample.side.assign(n, 0);
    sample.settled.assign(n, true);
    const Vector x = CycleState(cycle.trajectory, sample.t);
    // The unperturbed run from the same point, by the same integrator: its (tiny) phase error
    // cancels in the difference, instead of accumulating against multiples of T.
    const Shift reference = meter.Measure(sample.t, x);
    if (reference.failed) {
      ++failures[j];
      failure[j] = reference.message;
    }
    for (int i = 0; i < n; ++i) {
      Vector plus = x, minus = x;
      plus[i] += result.eps[i];
      minus[i] -= result.eps[i];
      const bool plus_ok = InsideWalls(model, plus, contact);
      const bool minus_ok = InsideWalls(model, minus, contact);
      // One-sided forward as in Fitzpatrick et al.; inward only where a wall forbids the other
      // side.
      int side = options.central && plus_ok && minus_ok ? 0 : (plus_ok ? +1 : -1);
      if ((!plus_ok && !minus_ok) || reference.failed) continue;
      sample.side[i] = side;
      Shift a = side >= 0 ? meter.Measure(sample.t, plus) : meter.Measure(sample.t, minus);
      const Shift b = side == 0 ? meter.Measure(sample.t, minus) : reference;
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
    result.unsettled += unsettled[j];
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
