#pragma once

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// The integrator's error in each state at x: rtol |x_i| + atol_i.
inline Vector StateError(const Vector& x, double rtol, const Vector& atol) {
  return (rtol * x.array().abs() + atol.array()).matrix();
}

// That error seen across a surface of gradient `grad`: |grad| . (rtol |x| + atol), in the units
// of the surface's function. A |g| below (a multiple of) it cannot tell the sides apart.
inline double ErrorAcross(const Vector& grad, const Vector& x, double rtol, const Vector& atol) {
  return grad.cwiseAbs().dot(StateError(x, rtol, atol));
}

}  // namespace nsprc
