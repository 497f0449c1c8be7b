#include "nsprc/prc/propagator_sweep.h"

#include <stdexcept>

namespace nsprc {

PropagatorSweep::PropagatorSweep(const HybridModel& model, const LimitCycle& cycle)
    : trajectory_(cycle.trajectory),
      propagators_(*cycle.propagators),
      active_(model),
      inside_(model, cycle.trajectory),
      next_step_(cycle.propagators->steps.size()),
      x_(model.num_states()),
      w_(model.num_states()) {}

void PropagatorSweep::Sweep(int segment, Vector& z, const std::vector<double>& times,
                            const Observer& observer, const Observer& at_steps) {
  const Segment& seg = trajectory_.segments[segment];
  const DenseOutput& dense = trajectory_.dense;
  const bool sliding = seg.discrete.AnySliding() && seg.end_piece > seg.first_piece;
  // Along a switching surface the projection P_d^T changes with x: applied where z is wanted.
  const bool on_surface = seg.discrete.SlidingOnSurface() && seg.end_piece > seg.first_piece;
  auto project_on_surface = [&](int piece, double t, Vector& v) {
    dense.Evaluate(piece, t, x_.data());
    active_.ProjectAdjoint(seg.discrete, x_.data(), v);
  };
  // Walls are affine: P is the same anywhere on the segment (a low-rank update).
  if (sliding) dense.Evaluate(seg.first_piece, seg.t_begin, x_.data());
  auto project_on_walls = [&](Vector& v) { active_.ProjectOntoWalls(seg.discrete, x_.data(), v); };
  size_t next_time = 0;
  bool first_step = true;
  while (next_step_ > 0 && propagators_.steps[next_step_ - 1].segment == segment) {
    const StepPropagators::Step& step = propagators_.steps[next_step_ - 1];
    const double t_begin = dense.t_begin(step.first_piece);
    const double t_end = dense.t_end(step.end_piece - 1);
    if (at_steps && first_step) at_steps(t_end, z);
    first_step = false;
    for (; next_time < times.size() && times[next_time] >= t_end; ++next_time) {
      observer(times[next_time], z);
    }
    for (; next_time < times.size() && times[next_time] > t_begin; ++next_time) {
      inside_.Compute(segment, step.first_piece, step.end_piece, times[next_time], t_end, u_);
      w_.noalias() = u_.transpose() * z;
      if (sliding) project_on_walls(w_);
      if (on_surface) {
        project_on_surface(dense.FindPiece(times[next_time], step.first_piece, step.end_piece),
                           times[next_time], w_);
      }
      observer(times[next_time], w_);
    }
    propagators_.ApplyTransposed(next_step_ - 1, z, w_);
    z.swap(w_);
    if (sliding) project_on_walls(z);
    if (on_surface) project_on_surface(step.first_piece, t_begin, z);
    if (at_steps) at_steps(t_begin, z);
    --next_step_;
  }
  if (next_step_ > 0 && propagators_.steps[next_step_ - 1].segment > segment) {
    throw std::logic_error("PropagatorSweep: segments swept out of order");
  }
  for (; next_time < times.size(); ++next_time) observer(times[next_time], z);
}

}  // namespace nsprc
