#pragma once

// Small hybrid models written against the public API, for tests with known answers. Each declares
// the counts its equations index (AutoDiffModel checks them against the spec).

#include <cmath>
#include <memory>
#include <stdexcept>

#include "nsprc/model/autodiff_model.h"

namespace nsprc::testing {

// Piecewise-constant field across the curved jump surface g = x + k y^2 - c: the flow map is a
// translation on each side, so its derivative across the surface is exactly the saltation matrix.
struct ConstantFieldsAcrossCurve {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 2;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "constant-fields";
    s.title = "constant fields on both sides of a curve";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    s.parameters = {{"k", 0.2, "1", "curvature"}, {"c", 0.5, "1", "offset"}};
    s.surfaces = {{"curve", SurfaceKind::kJump, ""}};
    s.phase_reference = {0, +1};
    s.initial_state = {0.0, 0.3};
    return s;
  }
  template <class T>
  void Field(const DiscreteState& d, const T*, const T*, T* f) const {
    f[0] = T(d.Above(0) ? 0.3 : 1.0);
    f[1] = T(d.Above(0) ? 2.0 : 0.5);
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T* p) const {
    return x[0] + p[0] * x[1] * x[1] - p[1];
  }
};

// x' = 1, y' = 2 k x: parabolas y = k x^2 - depth with their minimum at x = 0; the wall y >= 0 is
// crossed at the rate 2 sqrt(k depth), almost tangentially when the depth is small. A large k
// keeps y well above the absolute tolerance while the rate is small.
struct Parabola {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 1;
  static constexpr int kNumWalls = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "parabola";
    s.title = "parabola against a wall";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    s.parameters = {{"k", 1e6, "1", "curvature"}};
    s.walls = {{"y >= 0", ""}};
    s.phase_reference.liftoff_wall = 0;
    s.initial_state = {-1e-3, 1.0};
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* f) const {
    f[0] = T(1.0);
    f[1] = 2.0 * p[0] * x[0];
  }
  template <class T>
  T Wall(int, const DiscreteState&, const T* x, const T*) const {
    return x[1];
  }
};

// x' = -1, y' = sqrt(x): the field becomes NaN once x < 0 (at t = 1 from x = 1).
struct SquareRootOfNegative {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 0;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "sqrt";
    s.title = "field undefined past x = 0";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    s.surfaces = {{"marker", SurfaceKind::kMarker, ""}};
    s.phase_reference = {0, +1};
    s.initial_state = {1.0, 0.0};
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T*, T* f) const {
    using std::sqrt;
    f[0] = T(-1.0);
    f[1] = sqrt(x[0]);
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[1] - 100.0;
  }
};

// x' = x^2 from x = 1: blows up at t = 1, where no step is small enough.
struct BlowUp {
  static constexpr int kNumStates = 1;
  static constexpr int kNumParameters = 0;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "blow-up";
    s.title = "finite-time blow-up";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}};
    s.surfaces = {{"marker", SurfaceKind::kMarker, ""}};
    s.phase_reference = {0, +1};
    s.initial_state = {1.0};
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T*, T* f) const {
    f[0] = x[0] * x[0];
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[0] + 1.0;
  }
};

// The Stuart-Landau cycle with w = 1, b = 0 (the unit circle, period 2 pi) and a third state z,
// z' = (a x - 1) z, which stays exactly 0 on the cycle. Its Floquet multipliers are 1, exp(-2 pi)
// (z: the integral of a cos t - 1 over a period) and exp(-4 pi) (radial), whatever a; but on the
// way from phase zero the variational flow of z grows as exp(a sin t - t), beyond double range
// (e^709) for a = 1000.
struct TransientGrowth {
  static constexpr int kNumStates = 3;
  static constexpr int kNumParameters = 1;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "transient-growth";
    s.title = "unit circle with a transiently growing transverse direction";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}, {"z", "1", ""}};
    s.parameters = {{"a", 1.0, "1", "growth rate of z at x = 1"}};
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
    f[2] = (p[0] * x[0] - 1.0) * x[2];
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[1];
  }
};

// The unit circle (Stuart-Landau with w = 1, b = 0) in the plane, for models built on it.
template <class T>
void UnitCircleField(const T* x, T* f) {
  const T r2 = x[0] * x[0] + x[1] * x[1];
  f[0] = x[0] - x[1] - r2 * x[0];
  f[1] = x[0] + x[1] - r2 * x[1];
}

// Its spec: states x and y, phase zero on the positive x axis (a marker), one parameter `flag`
// that the model uses to break something.
inline ModelSpec UnitCircleSpec(const char* name, const char* title, ParameterInfo flag) {
  ModelSpec s;
  s.name = name;
  s.title = title;
  s.time_unit = "1";
  s.states = {{"x", "1", ""}, {"y", "1", ""}};
  s.parameters = {std::move(flag)};
  s.surfaces = {{"y = 0", SurfaceKind::kMarker, "phase reference"}};
  s.phase_reference = {0, +1};
  s.initial_state = {0.5, 0.0};
  s.default_t_end = 50.0;
  return s;
}

// The Stuart-Landau cycle of TransientGrowth without z, whose surface throws std::logic_error
// (standing for a bug in a model) when the parameter `bug` is not 0. The first evaluation, from
// C++ at the start of an integration, throws, so no exception crosses CVODES.
struct BuggyAtOne {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 1;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    return UnitCircleSpec("buggy", "unit circle whose surface throws for bug != 0",
                          {"bug", 0.0, "1", "throw when not 0"});
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T*, T* f) const {
    UnitCircleField(x, f);
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T* p) const {
    if (p[0] != 0.0) throw std::logic_error("buggy model: surface evaluated with bug != 0");
    return x[1];
  }
};

// The Stuart-Landau cycle of BuggyAtOne, whose derivatives are not finite (the derivative of a
// square root at zero, as a model's sqrt(x - x0) at x = x0 gives) when the parameter `nan` is not
// 0; the field's values stay finite. A cycle found at nan = 0 is the cycle at any nan, so the
// sweeps along it see the non-finite Jacobian while the cycle itself was computed cleanly.
struct NonFiniteJacobian {
  static constexpr int kNumStates = 2;
  static constexpr int kNumParameters = 1;
  static constexpr int kNumSurfaces = 1;
  static ModelSpec Spec() {
    return UnitCircleSpec("non-finite-jacobian", "unit circle whose Jacobian is NaN for nan != 0",
                          {"nan", 0.0, "1", "non-finite derivatives when not 0"});
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* f) const {
    using std::sqrt;
    UnitCircleField(x, f);
    if (p[0] != 0.0) f[0] += sqrt(x[0] - x[0]);  // value 0, derivative 0 / 0
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[1];
  }
};

template <class Equations>
std::unique_ptr<HybridModel> Make() {
  return std::make_unique<AutoDiffModel<Equations>>();
}

}  // namespace nsprc::testing
