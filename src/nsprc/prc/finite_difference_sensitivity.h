#pragma once

#include <string>
#include <vector>

#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// The default relative step h / |p|. Central differences err by about h^2 (truncation) plus
// rtol / h (the cycles' integration error): the sum is least near rtol^(1/3), 5e-4 at the
// default rtol of 1e-10, and 1e-4 keeps both terms near 1e-8.
inline constexpr double kCheckStep = 1e-4;

// The brute-force counterpart of the static sensitivities, to check them: two more limit cycles at
// p +- h, their periods' central difference, and the central difference of their shapes in time
// rescaled to the unperturbed period (each from its own phase zero).
struct FiniteDifferenceSensitivity {
  int parameter = -1;
  double step = 0.0;          // h
  double dT_dp = 0.0;         // (T(p + h) - T(p - h)) / 2h, or one-sided
  // p - h is outside the parameter's domain (p at its edge): (T(p + h) - T(p)) / h, and the same
  // for the shapes, from the unperturbed cycle.
  bool one_sided = false;
  std::vector<double> times;  // as asked for, in [0, T]
  std::vector<Vector> gamma1;  // (gamma_+(t T+ / T) - gamma_-(t T- / T)) / 2h at those times
  // What the cycles' integration error alone makes of the differences: rtol T / h for dT/dp, and
  // per state a period's error (100 (rtol max |x_i| + atol_i), as Accuracy::ReturnTolerance
  // allows a return) over h for gamma_1: a state the parameter does not move (the relay's x under
  // omega, which only rescales time) differs by some 2 (rtol + atol) / h. A derivative below it
  // reads as zero.
  double dT_dp_resolution = 0.0;
  Vector gamma1_resolution;
  CycleStatus status = CycleStatus::kOk;  // the first perturbed cycle that failed, if any
  std::string message;

  bool ok() const { return status == CycleStatus::kOk; }
};

// h = relative_step |p| (relative_step itself if p = 0). Both cycles start from the unperturbed
// cycle's state in the middle of its longest segment that slides along nothing (phase zero may
// be a tangency the moved surfaces would make a grazing start).
FiniteDifferenceSensitivity FiniteDifferenceSensitivityOf(const HybridModel& model,
                                                          const LimitCycle& cycle, int parameter,
                                                          const std::vector<double>& times,
                                                          const CycleOptions& options = {},
                                                          double relative_step = kCheckStep);

}  // namespace nsprc
