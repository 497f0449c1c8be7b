#pragma once

#include <string>
#include <utility>
#include <vector>

#include "nsprc/orbit/limit_cycle.h"

namespace nsprc {

// The default relative step h / |p|. Central differences err by about h^2 (truncation) plus
// rtol / h (the cycles' integration error): the sum is least near rtol^(1/3), 5e-4 at the
// default rtol of 1e-10, and 1e-4 keeps both terms near 1e-8.
inline constexpr double kCheckStep = 1e-4;

// How much of an extrapolation's truncation estimate |D(h) - D(h/2)| a check allows beyond its
// own tolerance. The estimate is 3/4 of D(h)'s error and the extrapolation's own is of higher
// order (2e-4 of dT/dp where the estimate was 1.2e-2, on a weakly locked pair): a quarter leaves
// it room, and an adjoint as wrong as D(h) itself still fails.
inline constexpr double kTruncationAllowance = 0.25;

// The brute-force counterpart of the static sensitivities, to check them: two more limit cycles at
// p +- h, their periods' central difference, and the central difference of their shapes in time
// rescaled to the unperturbed period (each from its own phase zero). Where T(p) is strongly
// curved the difference errs by its truncation, h^2 T'''/6: taken again at h/2 and extrapolated,
// it says how much (ExtrapolatedFromHalfStep).
struct FiniteDifferenceSensitivity {
  int parameter = -1;
  double step = 0.0;          // h
  // Also differenced at h/2: dT_dp, gamma1 and their resolutions are the Richardson
  // extrapolation's from h and h/2, and the truncation estimates are set.
  bool extrapolated = false;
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
  // When extrapolated: |D(h) - D(h/2)| of dT/dp, and per time and state of gamma_1 (0 and empty
  // otherwise: not estimated). It is 3/4 of D(h)'s truncation error (one-sided: half), and bounds
  // the extrapolation's, which is of higher order.
  double dT_dp_truncation = 0.0;
  std::vector<Vector> gamma1_truncation;
  // Per event of the unperturbed cycle, the span of times (rescaled to its period) between it and
  // the same surface's or wall's nearest event in each perturbed cycle: the differences straddle
  // that event's jump over it. A parameter that moves an event far (a weakly locked lag) makes it
  // much wider than an event window.
  std::vector<std::pair<double, double>> event_spans;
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

// `at_h` (ok, not yet extrapolated) differenced again at h/2, on the same side(s), and the two
// extrapolated (RichardsonExtrapolation); a failed cycle at p +- h/2 is returned as it failed.
FiniteDifferenceSensitivity ExtrapolatedFromHalfStep(const HybridModel& model,
                                                     const LimitCycle& cycle,
                                                     const FiniteDifferenceSensitivity& at_h,
                                                     const CycleOptions& options = {});

// (4 D(h/2) - D(h)) / 3 of central differences, (2 D(h/2) - D(h)) of one-sided ones, for dT/dp and
// gamma_1 alike, with the truncation estimates |D(h) - D(h/2)|. The two must be one parameter's
// differences at the same times, of the same kind, at steps h and h/2 (std::logic_error).
FiniteDifferenceSensitivity RichardsonExtrapolation(const FiniteDifferenceSensitivity& at_h,
                                                    const FiniteDifferenceSensitivity& at_half_h);

}  // namespace nsprc
