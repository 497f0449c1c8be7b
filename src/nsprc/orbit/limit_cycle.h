#pragma once

#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "nsprc/model/hybrid_model.h"
#include "nsprc/orbit/monodromy.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

enum class CycleStatus {
  kOk,
  kNoOscillation,     // no phase-reference event for a long time: a fixed point or divergence
  kNotConverged,      // the transient did not settle, Newton shooting did not close the cycle to
                      // Accuracy::ReturnTolerance, or no Floquet multiplier is 1 to
                      // Accuracy::InvariantTolerance
  kConvergedToEquilibrium,  // the returns to the section shrink to a point: an equilibrium
  kUnstable,          // a Floquet multiplier besides the trivial one is not inside the unit circle
  kNearGrazing,       // the cycle comes closer to a surface or wall it does not cross than the
                      // integration can resolve (Clearance::threshold): the iPRC is ill-defined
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
  // If positive, the start is near a cycle of about this period already (a network's predicted
  // locks: every instance on its own cycle): one return at the coarse accuracy kills the fast
  // modes and Newton takes over from it, whatever the contraction (the period bounds Newton's
  // first integration, as the returns' spacing does otherwise). If Newton does not close the
  // cycle from there, the transient goes on as usual.
  double near_cycle_period = 0.0;

  void Validate() const;  // throws InputError naming the bad option
};

// How close the cycle comes to a switching surface or hard wall that it never crosses, lands on
// or slides along: the smallest |g| / |grad g| over the recorded period (a distance in the
// state's units), found on the dense output.
struct Clearance {
  enum class Kind { kSurface, kWall };
  Kind kind = Kind::kSurface;
  int index = -1;         // into the spec's surfaces or walls
  double distance = 0.0;  // smallest |g| / |grad g| over the period
  double t = 0.0;         // where it is smallest, in [0, period]
  // Below this distance the cycle is near grazing: GrazingMargin() times the uncertainty of g
  // there, sum_i |dg/dx_i| (rtol |x_i| + atol_i), over |grad g|. Whether the cycle crosses the
  // surface cannot be told with the confidence every located crossing is held to, and a
  // perturbation of that size would change the sequence of events.
  double threshold = 0.0;
  // The farthest the recorded period goes to the surface's other side (or beyond the wall)
  // between the events located: a crossing and back within one step, which the root finding,
  // comparing the step's ends, does not see.
  double beyond = 0.0;

  bool near_grazing() const { return distance <= threshold; }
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
  // The monodromy's step propagators along `trajectory` (shared by copies; null when they would
  // outgrow kMaxStoredPropagatorDoubles):
  // the adjoint sweeps back along them.
  std::shared_ptr<const StepPropagators> propagators;
  std::vector<std::complex<double>> multipliers;  // Floquet multipliers, by decreasing modulus
  std::complex<double> trivial_multiplier;        // the one for the flow direction (ideally 1)
  // Diagnostics.
  double trivial_multiplier_error = 0.0;  // |trivial multiplier - 1|
  // The Magnus sweep's |trivial multiplier - 1| where the monodromy was integrated by CVODES
  // instead (its steps too long for the linear flow), else NaN; then `propagators` is null.
  double swept_trivial_multiplier_error = std::numeric_limits<double>::quiet_NaN();
  double closure_residual = 0.0;          // |W (x(T) - x(0))| / max(1, |W x(0)|), W as below
  // Largest |W (x(t) - x(0))| / max(1, |W x(0)|) over the period: below
  // Accuracy::StallTolerance the returns have shrunk to a point. W scales each state by
  // max(atol, rtol) / atol_i (the identity unless a state has its own atol or atol < rtol).
  double extent = 0.0;
  std::vector<Clearance> clearances;      // per surface and wall the cycle does not cross
  // Two events that change the flow met together by it (CoincidentEvents: instances firing in
  // phase), or empty. The cycle stands, but its return map is not differentiable there: its
  // multipliers, iPRC and dT/dp are one-sided, and the iPRC refuses it.
  std::string coincident_events;
  int newton_iterations = 0;
  double transient_time = 0.0;            // model time integrated before Newton shooting
  int transient_periods = 0;
  SimulationCounters counters;            // all integration work, transient included
  double seconds = 0.0;
  // Where the search started, when it was not the model's initial state or that needs saying
  // (set by the caller: FindModelCycle for networks).
  std::string start;

  bool ok() const { return status == CycleStatus::kOk; }
  // The modulus of the largest non-trivial Floquet multiplier: at most how much of a
  // perturbation survives each period once the transient has passed. NaN for a one-state model
  // (only the trivial multiplier).
  double LargestNontrivialMultiplier() const;
  // Whether some segment slides along a switching surface (Filippov sliding).
  bool SlidesAlongASurface() const;
  // Adds the work of an earlier attempt this search went on from (transient, Newton, counts,
  // time): the record then counts every attempt.
  void AddWorkOf(const LimitCycle& earlier);
  // The clearance that makes the cycle near grazing, the smallest relative to its threshold
  // (nullptr if none).
  const Clearance* NearGrazing() const;
};

// Finds the stable limit cycle reached from x0: runs the transient until the phase-reference
// events repeat, refines the cycle by Newton shooting on the section with the monodromy matrix,
// and computes the Floquet multipliers. The status is kOk only when the cycle is closed to
// Accuracy::ReturnTolerance, does not shrink to a point, has a multiplier within
// Accuracy::InvariantTolerance of 1 and the others inside the unit circle, and clears every
// surface and wall it does not cross. Otherwise the status says which test failed, with what was
// computed kept (period, x0, trajectory, monodromy, multipliers, clearances when they exist).
// Bad input throws InputError.
LimitCycle FindLimitCycle(const HybridModel& model, const Vector& x0,
                          const CycleOptions& options = {});

// The state at phase zero, the discrete state there, and the stored cycle, integrated for one
// period from a point on the phase section (used by FindLimitCycle, exposed for tests).
// With `stream`, the recording is handed to it after every event (MonodromyStream::Recorded); it
// is stopped if the integration throws.
SimulationResult IntegrateOnePeriod(const HybridModel& model, const Vector& x0,
                                    const DiscreteState& discrete0, double max_time,
                                    const SimulationOptions& options,
                                    MonodromyStream* stream = nullptr);

}  // namespace nsprc
