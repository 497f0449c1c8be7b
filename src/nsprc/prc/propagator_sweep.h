#pragma once

#include <functional>
#include <vector>

#include "nsprc/model/active_field.h"
#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// The adjoint carried backward along a cycle by the transposed step propagators of its monodromy
// sweep (LimitCycle::propagators), z(t_begin) = U(t_end, t_begin)^T z(t_end), instead of
// integrating dz/dt = -DF^T z again: the exact adjoint of the same discrete flow, so z . F is
// conserved as the monodromy conserves F. While sliding z is projected by P after each step
// (P U^T P = P U^T, so this is the sliding adjoint of (P DF P)^T). Inside a step, z at an output
// time comes from one Magnus step from there to the step's end.
class PropagatorSweep {
 public:
  using Observer = std::function<void(double t, const Vector& z)>;

  // `cycle.propagators` must hold for the model (StepPropagators::HoldFor).
  PropagatorSweep(const HybridModel& model, const LimitCycle& cycle);

  // Carries z from the end of segment `segment` back to its start, reporting z at `times`
  // (strictly inside the segment, descending), and (if `at_steps`) z at the end and the start of
  // each step, from the latest. Segments must be swept from the last to the first.
  void Sweep(int segment, Vector& z, const std::vector<double>& times, const Observer& observer,
             const Observer& at_steps = {});

 private:
  const Trajectory& trajectory_;
  const StepPropagators& propagators_;
  ActiveField active_;
  MagnusPropagator inside_;
  size_t next_step_;  // one past the latest step not yet swept
  Matrix u_;
  Vector x_, w_;
};

}  // namespace nsprc
