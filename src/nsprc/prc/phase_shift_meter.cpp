#include "nsprc/prc/phase_shift_meter.h"

#include <cmath>

#include "nsprc/prc/shift_settling.h"

namespace nsprc {
namespace {

SimulationOptions EventsOnly(SimulationOptions options) {
  options.recording = Recording::kEvents;
  return options;
}

}  // namespace

PhaseShiftMeter::PhaseShiftMeter(const HybridModel& model, const LimitCycle& cycle,
                                 const SimulationOptions& simulation, int settle_periods)
    : once_per_period_(cycle.trajectory.events),
      period_(cycle.period),
      decay_(cycle.LargestNontrivialMultiplier()),
      tolerance_(simulation.accuracy.ReturnTolerance() * cycle.period),
      settle_periods_(settle_periods),
      simulation_(EventsOnly(simulation)),
      perturbed_(model, simulation_),
      reference_(model, simulation_) {
  if (std::isnan(decay_)) decay_ = 0.0;  // one state: nothing but the phase to perturb
}

// Both runs get the same horizon, so the same minimum step and chattering window. The unperturbed
// one may go a period further than the perturbed ones (it needs half a period more, for the
// events that their last ones are matched with), and always steps towards the same end.
void PhaseShiftMeter::StartPhase(double t0, const Vector& x, const DiscreteState& discrete) {
  t0_ = t0;
  x0_ = x;
  discrete0_ = discrete;
  phase_time_ = 0.0;
  reference_times_.assign(once_per_period_.size(), {});
  reference_failed_ = false;
  reference_message_.clear();
  reference_.Start(t0, x, discrete, (settle_periods_ + 1) * period_);
  reference_running_ = true;
}

bool PhaseShiftMeter::AdvanceReference() {
  if (!reference_running_) return false;
  const double t_before = reference_.t();
  const auto progress = reference_.Advance(t0_ + (settle_periods_ + 1) * period_);
  phase_time_ += reference_.t() - t_before;
  if (progress == HybridIntegrator::Progress::kFailed) {
    reference_failed_ = true;
    reference_message_ = "unperturbed run: " + reference_.message();
  }
  if (progress != HybridIntegrator::Progress::kEvent) {
    reference_running_ = false;
    return false;
  }
  const auto& events = reference_.trajectory().events;
  events_ += reference_.new_events();
  for (size_t i = events.size() - reference_.new_events(); i < events.size(); ++i) {
    const int e = once_per_period_.Find(events[i]);
    if (e >= 0) reference_times_[e].push_back(events[i].t);
  }
  return true;
}

// The event happens once per period on the cycle, so at most one of its occurrences lies within
// half a period of t.
int PhaseShiftMeter::ReferenceOccurrenceNear(int event, double t) {
  while (true) {
    const std::vector<double>& times = reference_times_[event];
    for (int k = static_cast<int>(times.size()); k-- > 0;) {
      if (std::abs(times[k] - t) < 0.5 * period_) return k;
      if (times[k] < t) break;
    }
    if (reference_.t() >= t + 0.5 * period_ || !AdvanceReference()) return -1;
  }
}

PhaseShift PhaseShiftMeter::Measure(const Vector& x_perturbed) {
  PhaseShift shift;
  ShiftSettling settling(once_per_period_.size(), decay_, tolerance_);
  perturbed_.StartOff(t0_, x_perturbed, x0_, discrete0_, (settle_periods_ + 1) * period_);
  while (!settling.settled()) {
    const auto progress = perturbed_.Advance(t0_ + settle_periods_ * period_);
    if (progress == HybridIntegrator::Progress::kFailed) {
      shift.failed = true;
      shift.message = perturbed_.message();
      break;
    }
    if (progress == HybridIntegrator::Progress::kReached) break;
    const auto& events = perturbed_.trajectory().events;
    for (size_t i = events.size() - perturbed_.new_events(); i < events.size(); ++i) {
      const int e = once_per_period_.Find(events[i]);
      if (e < 0) continue;
      const int k = ReferenceOccurrenceNear(e, events[i].t);
      if (reference_failed_) {
        shift.failed = true;
        shift.message = reference_message_;
        break;
      }
      if (k < 0) continue;  // the perturbation added this event, or removed the unperturbed one
      if (settling.Add(e, k, reference_times_[e][k] - events[i].t)) break;
    }
    if (shift.failed) break;
  }
  phase_time_ += perturbed_.t() - t0_;
  events_ += static_cast<long>(perturbed_.trajectory().events.size());
  if (!shift.failed) {
    shift.value = settling.value();
    shift.settled = settling.settled();
  }
  return shift;
}

SimulationCounters PhaseShiftMeter::counters() const {
  SimulationCounters c = perturbed_.counters();  // cumulative over every run
  c += reference_.counters();
  c.events = events_;
  return c;
}

}  // namespace nsprc
