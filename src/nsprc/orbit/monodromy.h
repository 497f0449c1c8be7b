#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/linear_flow_status.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// The monodromy matrix, or why the variational flow could not be carried over the period.
struct MonodromyResult {
  Matrix matrix;  // complete only when ok()
  // The flow up to the events that end the trajectory, before their jumps: Newton on a reset's
  // section needs it.
  Matrix before_return;
  LinearFlowStatus status = LinearFlowStatus::kOk;
  std::string message;  // empty when ok: where the sweep stopped and why

  bool ok() const { return status == LinearFlowStatus::kOk; }
};

// The propagators of a Magnus sweep, one per step: the adjoint runs along the same steps backward
// (z <- U^T z) instead of integrating again.
struct StepPropagators {
  struct Step {
    int segment = 0;
    int first_piece = 0, end_piece = 0;  // the dense-output pieces it spans
  };
  int n = 0;
  std::vector<Step> steps;       // in the sweep's order, ascending in t
  std::vector<double> matrices;  // U(t_end, t_begin) of each step, n x n column-major
  // What they hold for: the adjoint uses them only for this model at these parameter values and
  // choices, at this accuracy (set by the caller of Monodromy).
  std::string model_name;
  Vector parameters;
  std::vector<int> choices;
  Accuracy accuracy;

  Eigen::Map<const Matrix> U(size_t step) const {
    return Eigen::Map<const Matrix>(matrices.data() + step * n * n, n, n);
  }
  bool HoldFor(const HybridModel& m, const Accuracy& a) const;
};

// Kept up to this many states (the fixed sizes of the sweep): beyond, the memory of n^2 per step
// would grow with a network, and the adjoint's integration is a small share of its work.
constexpr int kMaxStatesForStoredPropagators = 16;

// The variational flow over a stored trajectory: dU/dt = DF_active U on every segment (P DF_free
// while sliding), U+ = S U- at every event, from U = I at the start to just after the last event.
// Sixth-order Magnus steps over the trajectory's own steps, two at a time, from its dense output:
// three Jacobians and one matrix exponential each, several times cheaper than CVODES forward
// sensitivities and more accurate (about 1e-9 of |M| for sns-hip, where those err by 1e-8).
// kNonFinite when the flow leaves double range on the way (a transient growth beyond 1e308).
// With `propagators`, each step's propagator is kept there too (the model's name, parameters and
// choices set, the accuracy left to the caller). `coarse`: steps of three times as many pieces,
// about three times cheaper and some 1e-6 of |M| (for a Newton step, not for the cycle's M).
MonodromyResult Monodromy(const HybridModel& model, const Trajectory& trajectory,
                          StepPropagators* propagators = nullptr, bool coarse = false);

// U(t1, t0) over [t0, t1] inside the dense-output pieces [first_piece, end_piece) of a segment, by
// one sixth-order Magnus step: the flow from a point inside a step of the sweep to its end.
class MagnusPropagator {
 public:
  MagnusPropagator(const HybridModel& model, const Trajectory& trajectory);
  ~MagnusPropagator();
  MagnusPropagator(const MagnusPropagator&) = delete;
  MagnusPropagator& operator=(const MagnusPropagator&) = delete;

  void Compute(int segment, int first_piece, int end_piece, double t0, double t1, Matrix& u);

  struct Impl;  // one per matrix size

 private:
  std::unique_ptr<Impl> impl_;
};

// The same, by CVODES integrating the linear flow (LinearFlow) to `accuracy` with its own steps:
// much slower, an independent check.
MonodromyResult MonodromyByLinearFlow(const HybridModel& model, const Trajectory& trajectory,
                                      const Accuracy& accuracy);

}  // namespace nsprc
