#include "nsprc/prc/iprc_agreement.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace nsprc {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::vector<const IprcSample*> AdjointAtPhases(const Iprc& adjoint,
                                               const BruteForceIprc& bruteforce) {
  std::vector<const IprcSample*> out;
  size_t k = 0;
  for (const BruteForceSample& s : bruteforce.samples) {
    while (k < adjoint.samples.size() &&
           (adjoint.samples[k].event >= 0 || adjoint.samples[k].t < s.t)) {
      ++k;
    }
    if (k == adjoint.samples.size() || adjoint.samples[k].t != s.t) {
      throw std::logic_error("adjoint and brute-force iPRCs use different phases");
    }
    out.push_back(&adjoint.samples[k]);
  }
  return out;
}

IprcAgreement CompareIprcs(const LimitCycle& cycle, const Iprc& adjoint,
                           const BruteForceIprc& bruteforce, double event_window) {
  const int n = static_cast<int>(adjoint.z0.size());
  IprcAgreement a;
  a.event_window = event_window;
  a.components.resize(n);
  for (const IprcSample& s : adjoint.samples) {
    for (int i = 0; i < n; ++i) {
      a.components[i].max_abs_z = std::max(a.components[i].max_abs_z, std::abs(s.z[i]));
    }
  }
  const std::vector<const IprcSample*> at = AdjointAtPhases(adjoint, bruteforce);
  std::vector<double> sum_squares(n, 0.0);
  for (size_t j = 0; j < bruteforce.samples.size(); ++j) {
    const BruteForceSample& b = bruteforce.samples[j];
    bool near_event = false;
    for (const Event& e : cycle.trajectory.events) {
      near_event |= std::abs(e.t - b.t) < event_window ||
                    std::abs(e.t - cycle.period - b.t) < event_window;  // wraps around phase 0
    }
    near_event ? ++a.phases_near_events : ++a.phases_compared;
    for (int i = 0; i < n; ++i) {
      ComponentAgreement& c = a.components[i];
      const double scale = c.max_abs_z > 0 ? c.max_abs_z : 1.0;
      // A failed perturbed run (NaN) counts as total disagreement, never as agreement.
      const double d = std::isfinite(b.z[i]) ? std::abs(b.z[i] - at[j]->z[i]) / scale : INFINITY;
      c.max_difference_all = std::max(c.max_difference_all, d);
      if (near_event) continue;
      c.max_difference = std::max(c.max_difference, d);
      sum_squares[i] += d * d;
    }
  }
  // With no phase away from the events nothing was compared there: not a difference of 0.
  if (a.phases_compared == 0) {
    for (ComponentAgreement& c : a.components) c.max_difference = c.rms_difference = kNaN;
    a.worst = kNaN;
    return a;
  }
  for (int i = 0; i < n; ++i) {
    ComponentAgreement& c = a.components[i];
    c.rms_difference = std::sqrt(sum_squares[i] / a.phases_compared);
    a.worst = std::max(a.worst, c.max_difference);
  }
  return a;
}

MethodTimes CompareMethodTimes(const LimitCycle& cycle, const Iprc& adjoint,
                               const BruteForceIprc& bruteforce) {
  MethodTimes times;
  times.adjoint_seconds = cycle.seconds + adjoint.seconds;
  times.bruteforce_seconds = bruteforce.seconds;
  times.speedup = times.adjoint_seconds > 0 ? times.bruteforce_seconds / times.adjoint_seconds : 0;
  return times;
}

}  // namespace nsprc
