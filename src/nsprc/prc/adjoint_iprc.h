#pragma once

#include <string>
#include <vector>

#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/sim/linear_flow_status.h"

namespace nsprc {

struct IprcOptions {
  int phases = 250;  // equally spaced output phases (plus both sides of every event)
  Accuracy accuracy;  // of the backward adjoint integration
  bool record_dense = false;  // also keep z(t) between the samples (Iprc::Evaluate): not in Fields
  // With record_dense, z(t) as cubic Hermite pieces between the cycle's own step propagators
  // where the cycle kept them (no integration; 1e-4 of z's scale where a long step holds a stiff
  // mode's boundary layer): for a start.
  bool coarse_dense = false;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"phases", "Equally spaced output phases, 1 to 100000 (plus both sides of every event)", PhaseCount()},
          self.phases);
  }

  void Validate() const;  // throws InputError naming the bad option
};

// One output point of the iPRC: time since phase zero and z there. At an event there are two
// points with the same t: the side before the event (in forward time) first.
struct IprcSample {
  double t = 0.0;
  Vector z;
  int event = -1;  // index into the cycle's events for the two event-side samples, else -1
};

struct Iprc {
  // Whether the backward sweep reached phase zero; if not, samples and diagnostics are partial.
  LinearFlowStatus status = LinearFlowStatus::kOk;
  // Empty when ok(): the segment where the sweep stopped and why, or by how much z . F = 1 failed.
  std::string message;
  std::vector<IprcSample> samples;  // ordered by t in [0, period]
  // z at phase zero: left eigenvector of the monodromy, z . F = 1 (its normal part dropped where
  // phase zero slides, as the sweep drops it at every event while sliding).
  Vector z0;
  // Diagnostics carried by every result.
  double max_normalization_error = 0.0;  // max |z . F - 1| over the samples
  double periodicity_error = 0.0;        // |z(0) after one backward sweep - z0| / |z0|
  double trivial_multiplier_error = 0.0; // copied from the cycle
  // A bound on z0's own uncertainty: the monodromy's error (its trivial multiplier's) over the
  // gap between 1 and the largest other multiplier, as perturbation theory bounds an eigenvector.
  // Near a Hopf bifurcation (|mu| = 0.99994) it is reached, 1.7e-4 where every other diagnostic
  // reads 1e-8; between weakly coupled identical instances the monodromy's error hardly reaches
  // the slow mode and z is good to 1e-8 under a bound of 1e-4. So above sqrt(rtol) it warns.
  double eigenvector_error = 0.0;
  std::string warning;  // why the result may be less accurate than asked, or empty
  // max |z . d| / (|z| |d|) over the samples on segments that slide along a switching surface
  // (d = F+ - F-): zero by the Filippov rule, so its size is the sweep's error (0 if none slide).
  double max_sliding_constraint = 0.0;
  // max |z . F - 1| must not exceed this (Accuracy::InvariantTolerance of the options' accuracy):
  // z . F is conserved exactly by the adjoint and across every jump, so a larger error means the
  // cycle or its monodromy is not what it claims to be.
  double normalization_tolerance = 0.0;
  SimulationCounters counters;  // the backward sweep's integration work
  double seconds = 0.0;

  // z as a continuous function of t at the sweep's accuracy, kept when IprcOptions::record_dense
  // and the sweep reached phase zero: the sweep's interpolating polynomials, ascending in t.
  // Segment s of the cycle's trajectory has the pieces [segment_pieces[s], segment_pieces[s + 1]);
  // a segment of zero length (at t = period after the phase-reference event) one constant piece.
  DenseOutput dense;
  std::vector<int> segment_pieces;  // one more than the trajectory's segments, or empty

  bool normalization_ok() const { return max_normalization_error <= normalization_tolerance; }
  // One backward sweep brought z0 back to within the same tolerance.
  bool periodicity_ok() const { return periodicity_error <= normalization_tolerance; }
  // z0 is known to the same tolerance, by the bound above (else `warning` says so).
  bool conditioning_ok() const { return eigenvector_error <= normalization_tolerance; }
  // The cycle's return map is differentiable (LimitCycle::coincident_events is empty).
  bool differentiable = true;
  // Right to the requested accuracy: the cycle has an iPRC, the sweep completed, z . F = 1 held
  // and z came back to z0.
  bool ok() const {
    return differentiable && status == LinearFlowStatus::kOk && normalization_ok() &&
           periodicity_ok();
  }
  // "ok", the sweep's LinearFlowStatus code, "not_differentiable", "normalization_failed" or
  // "periodicity_failed".
  const char* code() const;

  bool has_dense() const { return !segment_pieces.empty(); }
  // z(t) on segment `segment` of the cycle's trajectory (n values), t clamped to the segment's
  // [t_begin, t_end]. z jumps at events, so the segment picks the side: at its t_end z just before
  // the events that end it, at its t_begin just after those that begin it (the event-side samples;
  // between events at one instant only the samples have z). On a sliding segment z is the sliding
  // adjoint's, as the samples. Throws std::logic_error without has_dense(), std::out_of_range for
  // a segment that does not exist.
  void Evaluate(double t, int segment, double* z) const;
  Vector Evaluate(double t, int segment) const;
};

// The infinitesimal phase response curve of a stable limit cycle, by the adjoint method:
// dz/dt = -DF^T z backward over one period from the left eigenvector of the monodromy, with
// z- = S^T z+ at crossings, (P DF P)^T while sliding and z- = P z+ at liftoffs. Works for any
// model written against the public API. The cycle must be ok() (std::logic_error); a sweep that
// stops comes back as the result's status, a normalization error above its tolerance as
// ok() == false with normalization_ok() == false and the message saying so (and likewise a z
// that one sweep does not bring back to z0).
Iprc ComputeIprc(const HybridModel& model, const LimitCycle& cycle, const IprcOptions& options = {});

}  // namespace nsprc
