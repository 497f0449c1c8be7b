#pragma once

// Where the relative phase of two weakly coupled oscillators settles: the zeros of its drift
// (docs/method.md, "Coupling"), a periodic function of the lag psi (period 1, in cycles).

#include <functional>
#include <vector>

namespace nsprc {

struct LockedLag {
  double lag = 0.0;    // in [0, 1)
  double slope = 0.0;  // d drift / d psi there
  bool stable() const { return slope < 0.0; }
};

// A drift that is zero at every lag (no coupling and no detuning): every lag is neutral.
bool ZeroDrift(const std::vector<double>& drift);

// The zeros of drift, found as sign changes of its values on the grid psi_i = i / n (n =
// drift_on_grid.size(), wrapping around) and refined with `drift_at` to `tolerance` in psi,
// ascending in lag. The slope is a central difference of drift_at over `slope_step`. With
// `stable_only`, the zeros where the grid's drift rises (unstable ones) are left out unrefined.
// A zero whose |slope| is within kLockSlopeResolution of the grid's largest |drift| is left out:
// the drift only touches zero there (identical instances whose drift is symmetric), and its
// rounding decides the sign, so the linear theory says nothing of that lag's stability.
std::vector<LockedLag> FindLockedLags(const std::vector<double>& drift_on_grid,
                                      const std::function<double(double)>& drift_at,
                                      double tolerance = 1e-11, double slope_step = 1e-6,
                                      bool stable_only = false);
// H is good to some 1e-13 of its largest value: over the slope's step of 1e-6, 1e-7 of it.
inline constexpr double kLockSlopeResolution = 1e-6;

// |a - b| on the circle of circumference 1.
double LagDistance(double a, double b);

// `lag` on that circle, in [0, 1); within `tolerance` of its origin (either side) exactly 0: in
// phase, not 3e-13 or 0.9999999.
double WrapLag(double lag, double tolerance = 0.0);

}  // namespace nsprc
