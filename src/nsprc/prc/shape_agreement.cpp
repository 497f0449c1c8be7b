#include "nsprc/prc/shape_agreement.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace nsprc {
namespace {

bool NearEvent(const LimitCycle& cycle, const ShapeSample& s, double window) {
  if (s.event >= 0) return true;
  for (const Event& e : cycle.trajectory.events) {
    if (std::abs(e.t - s.t) < window || std::abs(e.t - cycle.period - s.t) < window ||
        std::abs(e.t + cycle.period - s.t) < window) {
      return true;
    }
  }
  return false;
}

// Whether t is within `window` of a span over which an event moves between the perturbed
// cycles (around phase zero too).
bool InEventSpan(const FiniteDifferenceSensitivity& fd, double period, double t, double window) {
  for (const auto& [low, high] : fd.event_spans) {
    for (const double shift : {-period, 0.0, period}) {
      if (t > low + shift - window && t < high + shift + window) return true;
    }
  }
  return false;
}

}  // namespace

std::vector<double> ShapeTimesAwayFromEvents(const LimitCycle& cycle, const ShapeResponse& shape,
                                             double event_window) {
  std::vector<double> times;
  for (const ShapeSample& s : shape.samples) {
    if (!NearEvent(cycle, s, event_window)) times.push_back(s.t);
  }
  return times;
}

ShapeAgreement CompareShapes(const LimitCycle& cycle, const ShapeResponse& shape,
                             const FiniteDifferenceSensitivity& fd, double event_window) {
  ShapeAgreement a;
  a.event_window = event_window;
  if (shape.samples.empty()) return a;
  const int n = static_cast<int>(shape.samples.front().gamma1.size());
  a.components.resize(n);
  const bool extrapolated = !fd.gamma1_truncation.empty();
  if (extrapolated && fd.gamma1_truncation.size() != fd.times.size()) {
    throw std::logic_error("the finite-difference truncation estimates are not at its times");
  }
  size_t k = 0;
  for (const ShapeSample& s : shape.samples) {
    for (int i = 0; i < n; ++i) {
      a.components[i].max_abs_gamma1 =
          std::max(a.components[i].max_abs_gamma1, std::abs(s.gamma1[i]));
    }
    if (NearEvent(cycle, s, event_window)) {
      ++a.samples_near_events;
      continue;
    }
    if (k >= fd.times.size() || fd.times[k] != s.t || k >= fd.gamma1.size()) {
      throw std::logic_error("the finite-difference shape is not at the iSRC's sample times");
    }
    if (InEventSpan(fd, cycle.period, s.t, event_window)) {
      ++k;
      ++a.samples_near_events;
      continue;
    }
    for (int i = 0; i < n; ++i) {
      const double d = std::abs(s.gamma1[i] - fd.gamma1[k][i]);
      // A non-finite difference is total disagreement, never agreement.
      a.components[i].max_difference =
          std::max(a.components[i].max_difference, std::isfinite(d) ? d : INFINITY);
      if (extrapolated && std::isfinite(fd.gamma1_truncation[k][i])) {
        a.components[i].max_truncation =
            std::max(a.components[i].max_truncation, fd.gamma1_truncation[k][i]);
      }
    }
    ++k;
    ++a.samples_compared;
  }
  if (k != fd.times.size()) {
    throw std::logic_error("the finite-difference shape has more times than the iSRC's samples");
  }
  for (int i = 0; i < n; ++i) {
    ShapeComponentAgreement& c = a.components[i];
    // A component that is zero is compared with what the differences can resolve.
    const double resolution = fd.gamma1_resolution.size() == n ? fd.gamma1_resolution[i] : 0.0;
    const double scale = std::max(c.max_abs_gamma1, resolution);
    c.relative_difference = scale > 0               ? c.max_difference / scale
                            : c.max_difference > 0 ? INFINITY
                                                   : 0.0;
    c.relative_truncation = scale > 0 ? c.max_truncation / scale : 0.0;
    if (a.worst_component < 0 || c.relative_difference > a.worst) {
      a.worst = c.relative_difference;
      a.worst_component = i;
    }
  }
  return a;
}

}  // namespace nsprc
