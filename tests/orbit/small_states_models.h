#pragma once

// The square with hard walls (Wang et al., section 4) at a scale s: at s = 1e-8 the states live
// near 1e-8 and every landing is slow (a rate of about 1e-8) against the default absolute
// tolerance.

#include <cmath>
#include <numbers>

#include "nsprc/model/autodiff_model.h"

namespace nsprc::testing {

// Field (a x - w y, w x + a y) inside the square |x|, |y| <= s, all four walls hard, phase zero at
// liftoff from x = s. The field is linear, so the cycle at scale s is the cycle at scale 1 times s,
// with the same period, and the iPRC divided by s. With kSmall, s = 1e-8 and each state declares
// the absolute tolerance 1e-18 (the default 1e-10 at scale 1, times s) unless kOwnAtol is false.
template <bool kSmall, bool kOwnAtol = kSmall>
struct SlowSquare {
  static constexpr double kScale = kSmall ? 1e-8 : 1.0;
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 2;
  static constexpr int kNumWalls = 4;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = kSmall ? "slow-square-small" : "slow-square";
    s.title = "square with hard walls, slow landings";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    if (kOwnAtol) s.states[0].atol = s.states[1].atol = 1e-18 * (kScale / 1e-8);
    s.parameters = {{"a", 0.2, "1", "outward spiral rate"}, {"w", 1.0, "1", "rotation rate"}};
    s.walls = {{"x <= s", ""}, {"y <= s", ""}, {"x >= -s", ""}, {"y >= -s", ""}};
    s.phase_reference.liftoff_wall = 0;
    s.initial_state = {kScale, 0.0};  // on the right wall, slides up to the liftoff
    s.default_t_end = 50.0;
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* f) const {
    f[0] = p[0] * x[0] - p[1] * x[1];
    f[1] = p[1] * x[0] + p[0] * x[1];
  }
  template <class T>
  T Wall(int j, const DiscreteState&, const T* x, const T*) const {
    switch (j) {
      case 0: return kScale - x[0];
      case 1: return kScale - x[1];
      case 2: return kScale + x[0];
      default: return kScale + x[1];
    }
  }
};

// The closed form at scale 1 (each quarter is the previous one turned by 90 degrees), for any a
// and w (a = 0.2, w = 1: method.md's T = 6.76618295818624, t1 = 0.79373167047037). From the
// liftoff at (1, a/w) = r0 (cos phi, sin phi), the free flow is r0 e^{a t} at the angle
// phi + w t; it lands on y = 1 at the angle pi/2 + u (u < 0, small when a is), where
// log cos u + log r0 + a t1 = 0 with t1 = (pi/2 + u - phi) / w, at x_L = -r0 e^{a t1} sin u.
// It then slides along y = 1 with x' = a x - w, x = w/a + (x_L - w/a) e^{a tau}, until the push
// -(w x + a) turns inward at x = -a/w: tau2 = log1p((-a/w - x_L) / (x_L - w/a)) / a.
// Period 4 (t1 + tau2); the landing rate is y' = w x_L + a.
struct SlowSquareCycle {
  double a = 0.2, w = 1.0;
  double phi() const { return std::atan(a / w); }
  double log_r0() const { return 0.5 * std::log1p(a * a / (w * w)); }
  double t1_of(double u) const { return (std::numbers::pi / 2 + u - phi()) / w; }
  double u() const {
    // Newton on h(u) = log cos u + log r0 + a t1(u), from the small-u estimate.
    double u = -std::sqrt(2 * (log_r0() + a * t1_of(0.0)));
    for (int i = 0; i < 50; ++i) {
      const double s = std::sin(u / 2);
      const double h = std::log1p(-2 * s * s) + log_r0() + a * t1_of(u);
      const double dh = -std::tan(u) + a / w;
      u -= h / dh;
    }
    return u;
  }
  double t1() const { return t1_of(u()); }
  double landing_x() const { return -std::exp(log_r0() + a * t1()) * std::sin(u()); }
  double slide_time() const {
    const double x = landing_x();
    return std::log1p((-a / w - x) / (x - w / a)) / a;
  }
  double period() const { return 4 * (t1() + slide_time()); }
};

}  // namespace nsprc::testing
