#pragma once

#include <memory>
#include <string>
#include <vector>

#include "nsprc/sim/accuracy.h"
#include "nsprc/sim/chunked_doubles.h"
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
  // The step propagators asked for were kept (within kMaxStoredPropagatorDoubles).
  bool propagators_kept = false;

  bool ok() const { return status == LinearFlowStatus::kOk; }
};

// The propagators of a Magnus sweep, one per step: the adjoint runs along the same steps backward
// (z <- U^T z) instead of integrating again. A step's propagator is block diagonal in the groups
// of states its Jacobians couple (a network's joints, between the jumps that couple them), and is
// kept as those blocks: n^2 per step for one joint, 7^2 N for a chain of N.
struct StepPropagators {
  struct Step {
    int segment = 0;
    int first_piece = 0, end_piece = 0;  // the dense-output pieces it spans
    int groups = -1;                     // its groups (group_sets), -1 for the identity
    ChunkedDoubles::Position blocks;     // its blocks in `matrices`, group after group
  };
  int n = 0;
  std::vector<Step> steps;  // in the sweep's order, ascending in t
  // Each set partitions the states into groups, members ascending; steps share the sets.
  std::vector<std::vector<std::vector<int>>> group_sets;
  ChunkedDoubles matrices;  // each group's block m x m, column-major
  size_t doubles = 0;       // how many `matrices` holds
  // What they hold for: the adjoint uses them only for this model at these parameter values and
  // choices, at this accuracy (set by the caller of Monodromy).
  std::string model_name;
  Vector parameters;
  std::vector<int> choices;
  Accuracy accuracy;

  // out = U^T z for step `step` (out must not alias z).
  void ApplyTransposed(size_t step, const Vector& z, Vector& out) const;
  // Appends a step whose blocks, for the groups `groups`, follow in `blocks` (ignored for the
  // identity: groups empty).
  void Append(const Step& step, const std::vector<std::vector<int>>& groups, const double* blocks);
  // Appends the steps of `later`, swept after these; its segments and pieces are numbered from
  // `first_segment` and `first_piece` of the trajectory (a slice's from 0).
  void Append(StepPropagators&& later, int first_segment = 0, int first_piece = 0);
  bool HoldFor(const HybridModel& m, const Accuracy& a) const;
};

// The stored propagators' largest size, in doubles (256 MB): a larger network's adjoint
// integrates again instead.
constexpr size_t kMaxStoredPropagatorDoubles = size_t{1} << 25;

// The variational flow over a stored trajectory: dU/dt = DF_active U on every segment (P DF_free
// while sliding), U+ = S U- at every event, from U = I at the start to just after the last event.
// Sixth-order Magnus steps over the trajectory's own steps, two at a time, from its dense output:
// three Jacobians and one matrix exponential each, several times cheaper than CVODES forward
// sensitivities and more accurate (about 1e-9 of |M| for sns-hip, where those err by 1e-8).
// kNonFinite when the flow leaves double range on the way (a transient growth beyond 1e308).
// With `propagators`, each step's propagator is kept there too (the model's name, parameters and
// choices set, the accuracy left to the caller), unless they would outgrow
// kMaxStoredPropagatorDoubles (see propagators_kept). `coarse`: steps of three times as many pieces,
// about three times cheaper and some 1e-6 of |M| (for a Newton step, not for the cycle's M).
MonodromyResult Monodromy(const HybridModel& model, const Trajectory& trajectory,
                          StepPropagators* propagators = nullptr, bool coarse = false);

// A network's period (more states than one joint) is swept in chunks of segments, on two threads
// when there are two, and the chunks' flows multiplied; the chunks depend on the trajectory
// only, so neither do the numbers. While a period is recorded its completed chunks can be swept
// already (MonodromyStream): the Magnus sweep then runs on the other core beside the integration.
bool SweepsInChunks(const HybridModel& model);

// The monodromy of a period swept chunk by chunk while it is being recorded (for a model that
// SweepsInChunks): Recorded after every event hands the completed chunks to a thread of its own,
// Finish sweeps what is left on both threads. The same numbers as Monodromy of the whole record.
class MonodromyStream {
 public:
  MonodromyStream(const HybridModel& model, bool coarse, bool keep_propagators);
  ~MonodromyStream();  // stops as Stop does
  MonodromyStream(const MonodromyStream&) = delete;
  MonodromyStream& operator=(const MonodromyStream&) = delete;

  bool coarse() const;
  // The recording so far (its last segment still open): its completed chunks are swept from now
  // on, reading its coefficients, which must stay until Finish or Stop.
  void Recorded(const Trajectory& so_far);
  // The monodromy of `whole`, the complete recording (the one handed over so far, moved or not),
  // as Monodromy computes it; with `propagators` (if the stream keeps them) its step propagators.
  MonodromyResult Finish(const Trajectory& whole, StepPropagators* propagators = nullptr);
  // Sweeps no more, and waits for a chunk being swept: the recording may go then.
  void Stop();

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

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
