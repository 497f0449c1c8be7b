#pragma once

#include <vector>

#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/bruteforce_iprc.h"

namespace nsprc {

// How well the brute-force iPRC agrees with the adjoint one, per state component, at the
// brute-force phases. Differences are relative to that component's max |z| (adjoint, over the
// cycle). Phases within `event_window` of an event are reported separately: there the finite
// perturbation straddles the discontinuity and the brute force cannot match an infinitesimal one.
struct ComponentAgreement {
  double max_abs_z = 0.0;
  // Relative, at phases away from events (NaN if every phase is near one).
  double max_difference = 0.0;
  double rms_difference = 0.0;
  double max_difference_all = 0.0;  // relative, at every phase
};

struct IprcAgreement {
  std::vector<ComponentAgreement> components;
  double event_window = 0.0;
  int phases_compared = 0;      // away from events
  int phases_near_events = 0;
  double worst = 0.0;           // max over components of max_difference (NaN: none compared)
};

// Wall-clock time of each method. The adjoint's includes finding the cycle, which the brute
// force reuses, so the speed-up (brute force / adjoint) errs on the low side.
struct MethodTimes {
  double adjoint_seconds = 0.0;
  double bruteforce_seconds = 0.0;
  double speedup = 0.0;
};
MethodTimes CompareMethodTimes(const LimitCycle& cycle, const Iprc& adjoint,
                               const BruteForceIprc& bruteforce);

// Adjoint values at the brute-force phases come from its samples at the same times (both use
// t_j = j T / N); `adjoint` must have been computed with the same number of phases.
IprcAgreement CompareIprcs(const LimitCycle& cycle, const Iprc& adjoint,
                           const BruteForceIprc& bruteforce, double event_window);

// The adjoint sample at each brute-force phase (same t, not an event side); throws
// std::logic_error if the phase grids differ.
std::vector<const IprcSample*> AdjointAtPhases(const Iprc& adjoint, const BruteForceIprc& bruteforce);

}  // namespace nsprc
