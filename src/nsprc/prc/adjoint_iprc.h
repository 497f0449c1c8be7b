#pragma once

#include <string>
#include <vector>

#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/sim/linear_flow_status.h"

namespace nsprc {

struct IprcOptions {
  int phases = 250;  // equally spaced output phases (plus both sides of every event)
  Accuracy accuracy;  // of the backward adjoint integration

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
  Vector z0;                         // z at phase zero: left eigenvector of the monodromy, z . F = 1
  // Diagnostics carried by every result.
  double max_normalization_error = 0.0;  // max |z . F - 1| over the samples
  double periodicity_error = 0.0;        // |z(0) after one backward sweep - z0| / |z0|
  double trivial_multiplier_error = 0.0; // copied from the cycle
  // max |z . F - 1| must not exceed this (Accuracy::InvariantTolerance of the options' accuracy):
  // z . F is conserved exactly by the adjoint and across every jump, so a larger error means the
  // cycle or its monodromy is not what it claims to be.
  double normalization_tolerance = 0.0;
  SimulationCounters counters;  // the backward sweep's integration work
  double seconds = 0.0;

  bool normalization_ok() const { return max_normalization_error <= normalization_tolerance; }
  // Right to the requested accuracy: the sweep completed and z . F = 1 held.
  bool ok() const { return status == LinearFlowStatus::kOk && normalization_ok(); }
  // "ok", the sweep's LinearFlowStatus code, or "normalization_failed".
  const char* code() const;
};

// The infinitesimal phase response curve of a stable limit cycle, by the adjoint method:
// dz/dt = -DF^T z backward over one period from the left eigenvector of the monodromy, with
// z- = S^T z+ at crossings, (P DF P)^T while sliding and z- = P z+ at liftoffs. Works for any
// model written against the public API. The cycle must be ok() (std::logic_error); a sweep that
// stops comes back as the result's status, a normalization error above its tolerance as
// ok() == false with normalization_ok() == false and the message saying so.
Iprc ComputeIprc(const HybridModel& model, const LimitCycle& cycle, const IprcOptions& options = {});

}  // namespace nsprc
