#include "nsprc/prc/phase_locking.h"

#include <algorithm>
#include <cmath>

namespace nsprc {
namespace {

// Illinois regula falsi on [a, b] (fa, fb of opposite signs; b may exceed 1, the grid wrapping).
double Refine(const std::function<double(double)>& f, double a, double fa, double b, double fb,
              double tolerance) {
  constexpr int kMaxIterations = 100;
  int side = 0;
  for (int i = 0; i < kMaxIterations && b - a > tolerance; ++i) {
    const double c = (a * fb - b * fa) / (fb - fa);
    const double fc = f(c);
    if (fc == 0.0) return c;
    if ((fc > 0) == (fb > 0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
  }
  return std::abs(fa) < std::abs(fb) ? a : b;
}

}  // namespace

double WrapLag(double lag, double tolerance) {
  lag -= std::floor(lag);
  return lag < tolerance || lag > 1.0 - tolerance ? 0.0 : lag;
}

double LagDistance(double a, double b) {
  const double d = WrapLag(a - b);
  return std::min(d, 1.0 - d);
}

bool ZeroDrift(const std::vector<double>& drift) {
  return std::all_of(drift.begin(), drift.end(), [](double d) { return d == 0.0; });
}

std::vector<LockedLag> FindLockedLags(const std::vector<double>& drift,
                                      const std::function<double(double)>& drift_at,
                                      double tolerance, double slope_step, bool stable_only) {
  const int n = static_cast<int>(drift.size());
  std::vector<LockedLag> locks;
  // A drift that is zero everywhere (no coupling at all) leaves every lag neutral: none is a lock.
  if (ZeroDrift(drift)) return locks;
  double largest = 0.0;
  for (double d : drift) largest = std::max(largest, std::abs(d));
  for (int i = 0; i < n; ++i) {
    const double a = static_cast<double>(i) / n, b = static_cast<double>(i + 1) / n;
    const double fa = drift[i], fb = drift[(i + 1) % n];
    double lag;
    if (fa == 0.0) {
      lag = a;
    } else if (fb != 0.0 && (fa > 0) != (fb > 0)) {
      if (stable_only && fb > 0) continue;  // rising through zero: unstable
      lag = Refine(drift_at, a, fa, b, fb, tolerance);
    } else {
      continue;
    }
    LockedLag lock;
    lock.lag = WrapLag(lag, tolerance);  // the refinement's tolerance
    lock.slope = (drift_at(lag + slope_step) - drift_at(lag - slope_step)) / (2 * slope_step);
    if (!(std::abs(lock.slope) > kLockSlopeResolution * largest)) continue;
    locks.push_back(lock);
  }
  std::sort(locks.begin(), locks.end(),
            [](const LockedLag& x, const LockedLag& y) { return x.lag < y.lag; });
  return locks;
}

}  // namespace nsprc
