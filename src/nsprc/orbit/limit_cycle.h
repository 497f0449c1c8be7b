#pragma once

#include <complex>
#include <string>
#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

enum class CycleStatus {
  kOk,
  kNoOscillation,     // no phase-reference event for a long time: a fixed point or divergence
  kNotConverged,      // the transient did not settle, or Newton shooting did not converge
  kUnstable,          // the cycle has a Floquet multiplier of modulus >= 1 besides the trivial one
  kSimulationFailed,  // the integration stopped (grazing, chattering, ...): see message
  kLinearFlowFailed,  // the monodromy (variational flow over the period) could not be computed
};
const char* ToString(CycleStatus status);

struct CycleOptions {
  SimulationOptions simulation;
  // The transient ends when successive returns to the phase section agree to this, relative to
  // the state's size; Newton shooting then closes the cycle to the integration accuracy (for a
  // strongly contracting cycle the next return is already closed, and no Newton step is needed).
  // Not an accuracy: 1e-4 is close enough for Newton to converge in a few steps, and Newton
  // (Accuracy::ReturnTolerance) sets how closed the cycle is.
  double transient_tolerance = 1e-4;
  int max_transient_periods = 500;
  // No phase-reference event within this many times the model's default run time: no oscillation.
  double max_quiet_time_factor = 10.0;
  int max_newton_iterations = 8;

  void Validate() const;  // throws InputError naming the bad option
};

// A limit cycle with phase zero at the model's phase-reference event, and its linear stability.
struct LimitCycle {
  CycleStatus status = CycleStatus::kOk;
  std::string message;

  double period = 0.0;
  Vector x0;                  // state at phase zero (just after the phase-reference event)
  DiscreteState discrete0;    // discrete state at phase zero
  Trajectory trajectory;      // one period, t in [0, period], full recording; its last event is
                              // the phase-reference event at t = period
  Matrix monodromy;           // variational flow over one period with every saltation matrix
  std::vector<std::complex<double>> multipliers;  // Floquet multipliers, by decreasing modulus
  std::complex<double> trivial_multiplier;        // the one for the flow direction (ideally 1)
  // Diagnostics.
  double trivial_multiplier_error = 0.0;  // |trivial multiplier - 1|
  double closure_residual = 0.0;          // |x(T) - x(0)| / max(1, |x(0)|)
  int newton_iterations = 0;
  double transient_time = 0.0;            // model time integrated before Newton shooting
  int transient_periods = 0;
  SimulationCounters counters;            // all integration work, transient included
  double seconds = 0.0;

  bool ok() const { return status == CycleStatus::kOk; }
};

// Finds the stable limit cycle reached from x0: runs the transient until the phase-reference
// events repeat, refines the cycle by Newton shooting on the section with the monodromy matrix,
// and computes the Floquet multipliers. Expected failures come back as statuses, never as a wrong
// period; bad input throws InputError.
LimitCycle FindLimitCycle(const HybridModel& model, const Vector& x0,
                          const CycleOptions& options = {});

// The state at phase zero, the discrete state there, and the stored cycle, integrated for one
// period from a point on the phase section (used by FindLimitCycle, exposed for tests).
SimulationResult IntegrateOnePeriod(const HybridModel& model, const Vector& x0,
                                    const DiscreteState& discrete0, double max_time,
                                    const SimulationOptions& options);

}  // namespace nsprc
