#pragma once

#include <limits>
#include <string>
#include <vector>

#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/prc/once_per_period_events.h"
#include "nsprc/sim/hybrid_integrator.h"

namespace nsprc {

struct PhaseShift {
  double value = std::numeric_limits<double>::quiet_NaN();  // time units, advance positive
  bool settled = false;  // see ShiftSettling
  bool failed = false;   // the perturbed run, or the unperturbed one, stopped: see message
  std::string message;
};

// Measures the asymptotic phase shift of states perturbed off the cycle at one phase, against the
// unperturbed run from the same point by the same integrator (its small phase error then cancels
// in the difference instead of counting against multiples of the period).
//
// The shift is read at every event that the cycle passes once per period (OncePerPeriodEvents),
// as the unperturbed run's time of that event minus the perturbed run's, and a perturbed run
// stops as soon as its shift has settled to Accuracy::ReturnTolerance x the period
// (ShiftSettling), or after `settle_periods` periods. The unperturbed run is integrated once per
// phase, only as far as the perturbed runs need it. Results do not depend on the order of the
// calls or on what the meter measured before: every run starts afresh, and the unperturbed one
// steps the same however far it is asked to go.
class PhaseShiftMeter {
 public:
  PhaseShiftMeter(const HybridModel& model, const LimitCycle& cycle,
                  const SimulationOptions& simulation, int settle_periods);

  // Starts the unperturbed run from the cycle's state x at time t0 (the phase), in the discrete
  // state the cycle has there: as the cycle goes on from that point, not as the discrete state
  // derived from x would (at a tangency, such as phase zero at a sliding exit, the side x lies on
  // is rounding's, and a start on the wrong side would graze the surface at once).
  void StartPhase(double t0, const Vector& x, const DiscreteState& discrete);
  // The shift of x_perturbed, started at the phase's t0 off the cycle's state there
  // (HybridIntegrator::StartOff: in the cycle's discrete state on every surface and wall the
  // perturbation did not move it across or off).
  PhaseShift Measure(const Vector& x_perturbed);
  // The unperturbed run has stopped (so does every measurement at this phase).
  bool reference_failed() const { return reference_failed_; }
  const std::string& reference_message() const { return reference_message_; }

  // Integration work of every run so far.
  SimulationCounters counters() const;
  // Model time integrated at this phase (both runs), in periods.
  double phase_periods() const { return phase_time_ / period_; }

 private:
  // Advances the unperturbed run to its next event; false if it has stopped.
  bool AdvanceReference();
  // The unperturbed run's occurrence of once-per-period event `event` within half a period of t
  // (-1 if none), integrating it as far as that takes.
  int ReferenceOccurrenceNear(int event, double t);

  OncePerPeriodEvents once_per_period_;
  double period_;
  double decay_;      // the largest non-trivial multiplier: see ShiftSettling
  double tolerance_;  // on the shift, time units
  int settle_periods_;
  SimulationOptions simulation_;
  HybridIntegrator perturbed_;
  HybridIntegrator reference_;

  double t0_ = 0.0;
  Vector x0_;                // the cycle's state at the phase
  DiscreteState discrete0_;  // and its discrete state there
  bool reference_running_ = false;
  bool reference_failed_ = false;
  std::string reference_message_;
  std::vector<std::vector<double>> reference_times_;  // per event, its occurrences in order
  double phase_time_ = 0.0;
  long events_ = 0;
};

}  // namespace nsprc
