#pragma once

// Closed-form iPRCs of the test problems of method.md, shared by the adjoint and brute-force tests.

#include <cmath>
#include <numbers>

#include "nsprc/model/hybrid_model.h"

namespace nsprc::testing {

// Stuart-Landau on r = 1 at angle th = (w - b) t from phase zero on the positive x axis.
inline Vector StuartLandauIprc(double w, double b, double t) {
  const double th = (w - b) * t;
  return (Vector(2) << -std::sin(th) - b * std::cos(th), std::cos(th) - b * std::sin(th))
             .finished() /
         (w - b);
}

// Square with hard walls (Wang et al. section 4), a = 0.2, w = 1, phase zero at liftoff from
// x = 1: landing on y = 1 at t1 = kLanding, x = kLandingX.
constexpr double kA = 0.2, kW = 1.0;
constexpr double kLanding = 0.79373167047037;  // t1
constexpr double kLandingX = 0.65469560881530;
constexpr double kPeriod = 6.76618295818624;

inline Vector Rotate(const Vector& v, double q) {
  return (Vector(2) << std::cos(q) * v[0] - std::sin(q) * v[1],
          std::sin(q) * v[0] + std::cos(q) * v[1]).finished();
}

// The closed form of method.md on the first quarter, rotated by +90 deg per quarter.
inline Vector SquareWallsIprc(double t) {
  const int quarter = static_cast<int>(std::floor(t / (kPeriod / 4)));
  const double s = t - quarter * kPeriod / 4;
  Vector z(2);
  if (s < kLanding) {
    const Vector landing = (Vector(2) << 1.0 / (kA * kLandingX - kW), 0.0).finished();
    z = std::exp(-kA * (s - kLanding)) * Rotate(landing, kW * (s - kLanding));
  } else {
    const double x_s = kW / kA + (kLandingX - kW / kA) * std::exp(kA * (s - kLanding));
    z << 1.0 / (kA * x_s - kW), 0.0;
  }
  return Rotate(z, quarter * std::numbers::pi / 2);
}

}  // namespace nsprc::testing
