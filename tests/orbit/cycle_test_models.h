#pragma once

// Small models for the cycle search's statuses, each with a known answer: a piecewise-affine
// oscillator whose phase reference is its own jump surface (closed-form period and iPRC), an
// unstable cycle around a stable equilibrium, and a circle that touches a surface.

#include <cmath>
#include <numbers>

#include "nsprc/model/autodiff_model.h"

namespace nsprc::testing {

// Two foci glued along the jump surface x = 0, which is also the phase reference (crossed
// upward, into x > 0). For x > 0 a stable focus at the origin, F = (-lam x - w1 y, w1 x - lam y);
// for x < 0 a centre at (0, b), b < 0, F = (-w2 (y - b), w2 x).
//
// Closed form (FociCycle below). Both half-turns take a fixed time whatever the radius: from
// (0, -r) the right-hand spiral x(t) = r e^{-lam t} (sin w1 t, -cos w1 t) returns to x = 0 at
// t1 = pi / w1, at (0, q r) with q = e^{-lam pi / w1}; the left-hand half circle about (0, b)
// maps (0, y) to (0, 2 b - y) in pi / w2. The return map on the section is r -> q r - 2 b, so
// the cycle has r = -2 b / (1 - q), period T = pi / w1 + pi / w2 and multipliers 1 and q.
// Since every point of the section returns to it after exactly T, the lower half of x = 0 is
// the isochron of phase 0 (and its upper half that of phase t1): the phase is the polar angle
// about the origin over w1 for x > 0, and t1 plus the polar angle about (0, b) over w2 for
// x < 0. Its gradient, the iPRC, is
//   0 < t < t1:  z = e^{lam t} (cos w1 t, sin w1 t) / (w1 r),
//   t1 < t < T:  z = -(cos w2 (t - t1), sin w2 (t - t1)) / (w2 s),   s = q r - b,
// the left circle's radius; z jumps across both crossings, and z . F = 1 on either side.
struct SwitchedFoci {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 4;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "switched-foci";
    s.title = "a stable focus and a centre glued along their jump surface";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    s.parameters = {{"w1", 1.0, "1", "rotation rate for x > 0"},
                    {"lam", 0.2, "1", "contraction rate for x > 0"},
                    {"w2", 2.0, "1", "rotation rate for x < 0"},
                    {"b", -0.5, "1", "centre (0, b) of the rotation for x < 0"}};
    s.surfaces = {{"x = 0", SurfaceKind::kJump, "the two fields; phase reference"}};
    s.phase_reference = {0, +1};
    s.initial_state = {1.0, 0.5};
    s.default_t_end = 50.0;
    return s;
  }
  template <class T>
  void Field(const DiscreteState& d, const T* x, const T* p, T* f) const {
    if (d.Above(0)) {
      f[0] = -p[1] * x[0] - p[0] * x[1];
      f[1] = p[0] * x[0] - p[1] * x[1];
    } else {
      f[0] = -p[2] * (x[1] - p[3]);
      f[1] = p[2] * x[0];
    }
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[0];
  }
};

// The closed form of SwitchedFoci's cycle.
struct FociCycle {
  double w1 = 1.0, lam = 0.2, w2 = 2.0, b = -0.5;
  double q() const { return std::exp(-lam * std::numbers::pi / w1); }
  double r() const { return -2 * b / (1 - q()); }
  double t1() const { return std::numbers::pi / w1; }
  double period() const { return std::numbers::pi / w1 + std::numbers::pi / w2; }
  Eigen::Vector2d Iprc(double t) const {
    if (t < t1()) return std::exp(lam * t) / (w1 * r()) * Eigen::Vector2d(std::cos(w1 * t),
                                                                        std::sin(w1 * t));
    const double s = q() * r() - b;
    const double a = w2 * (t - t1());
    return -Eigen::Vector2d(std::cos(a), std::sin(a)) / (w2 * s);
  }
};

// The Stuart-Landau normal form with time's sign reversed in the radius only:
// r' = -r + r^3, angle' = w - b r^2. The circle r = 1 is an unstable cycle around the stable
// focus at the origin; from r = 0.5 the state spirals into the focus.
struct ReversedStuartLandau {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 2;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "reversed-stuart-landau";
    s.title = "unstable cycle around a stable focus";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    s.parameters = {{"w", 2.0, "1", ""}, {"b", 1.0, "1", ""}};
    s.surfaces = {{"y = 0", SurfaceKind::kMarker, "phase reference"}};
    s.phase_reference = {0, +1};
    s.initial_state = {0.5, 0.0};
    s.default_t_end = 50.0;
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* f) const {
    const T r2 = x[0] * x[0] + x[1] * x[1];
    f[0] = -x[0] - p[0] * x[1] + r2 * (x[0] + p[1] * x[1]);
    f[1] = p[0] * x[0] - x[1] + r2 * (x[1] - p[1] * x[0]);
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[1];
  }
};

// The unit circle of the Stuart-Landau oscillator (w = 1, b = 0, period 2 pi) with a third state
// z' = a z that is exactly 0 on it and starts there: the integration keeps it exactly 0 (its field
// is a z = 0), so the transient settles on the circle, which is a saddle cycle with multipliers
// 1, exp(-4 pi) (radial) and exp(2 pi a) > 1.
struct SaddleCycle {
  static constexpr int kNumStates = 3;
  static constexpr int kNumParameters = 1;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "saddle-cycle";
    s.title = "unit circle with an unstable transverse direction";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}, {"z", "1", ""}};
    s.parameters = {{"a", 0.1, "1", "growth rate of z"}};
    s.surfaces = {{"y = 0", SurfaceKind::kMarker, "phase reference"}};
    s.phase_reference = {0, +1};
    s.initial_state = {0.5, 0.0, 0.0};
    s.default_t_end = 50.0;
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* f) const {
    const T r2 = x[0] * x[0] + x[1] * x[1];
    f[0] = x[0] - x[1] - r2 * x[0];
    f[1] = x[0] + x[1] - r2 * x[1];
    f[2] = p[0] * x[2];
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[1];
  }
};

// The Stuart-Landau cycle with w = 1, b = 0 (the unit circle, period 2 pi), phase zero where it
// crosses x = 0 upward, and a kink surface x = c that the field ignores (the same field on both
// sides). For c = 1 the circle touches it at (1, 0), a quarter period after phase zero; for
// c > 1 it clears it by c - 1.
struct TouchingCircle {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 1;
  static constexpr int kNumSurfaces = 2;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "touching-circle";
    s.title = "unit circle beside the surface x = c";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    s.parameters = {{"c", 1.0, "1", "position of the surface"}};
    s.surfaces = {{"x = 0", SurfaceKind::kMarker, "phase reference"},
                  {"x = c", SurfaceKind::kKink, "touched by the cycle for c = 1"}};
    s.phase_reference = {0, +1};
    s.initial_state = {0.0, -0.5};
    s.default_t_end = 50.0;
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T*, T* f) const {
    const T r2 = x[0] * x[0] + x[1] * x[1];
    f[0] = x[0] - x[1] - r2 * x[0];
    f[1] = x[0] + x[1] - r2 * x[1];
  }
  template <class T>
  T Surface(int k, const DiscreteState&, const T* x, const T* p) const {
    return k == 0 ? x[0] : x[0] - p[0];
  }
};

}  // namespace nsprc::testing
