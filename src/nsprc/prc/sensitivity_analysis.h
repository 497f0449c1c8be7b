#pragma once

#include <limits>
#include <string>
#include <vector>

#include "nsprc/prc/finite_difference_sensitivity.h"
#include "nsprc/prc/period_sensitivity.h"
#include "nsprc/prc/shape_agreement.h"
#include "nsprc/prc/shape_response.h"

namespace nsprc {

// What to compute from a limit cycle: dT/dp for a table of parameters, the iSRC of some of them,
// and, to check both, the finite-difference sensitivities.
struct SensitivityRequest {
  std::vector<int> table;       // parameter indices, in the order given
  std::vector<int> shapes;      // parameters with an iSRC
  bool sort_by_effect = false;  // table rows by |relative effect|, largest first
  bool check = false;           // finite differences of every table parameter
  SensitivityOptions options;   // the iPRC uses the same accuracy and phases
  CycleOptions check_cycle;     // for the perturbed cycles
  double check_step = kCheckStep;  // relative to |p| (see kCheckStep for why this size)
  // In periods: iSRC samples this near an event are not checked. The perturbed cycles cross an
  // event at shifted times, so there the difference measures that shift, not the iSRC's error;
  // 1e-3 periods covers the shift of a relative step 1e-4 with a wide margin.
  double event_window = 1e-3;
};

// The outcome of one step that may fail without losing the others.
struct StepStatus {
  // "ok", or the failed result's own code: a LinearFlowStatus for the iPRC, period sensitivity
  // and iSRC steps, a CycleStatus for a check's perturbed cycles.
  std::string status = "ok";
  std::string message;
  double seconds = 0.0;
  bool ok() const { return status == "ok"; }
};

struct ShapeResult {
  int parameter = -1;
  StepStatus step;
  ShapeResponse response;  // when step.ok()
  // |forward dT/dp - adjoint dT/dp| / |adjoint dT/dp| (NaN without both)
  double forward_relative_difference = std::numeric_limits<double>::quiet_NaN();
  // What the two can differ by and still agree (ForwardDisagreement): where that is more than
  // kCheckTolerance of dT/dp (a dT/dp near zero, its forward dot product of larger terms), the
  // relative difference says little. NaN without both.
  double forward_resolution = std::numeric_limits<double>::quiet_NaN();
  // The two differ beyond what either resolves (ForwardDisagreement): the message, else empty.
  std::string disagreement;
};

struct ParameterCheck {
  int parameter = -1;
  StepStatus step;                   // the perturbed cycles' status
  FiniteDifferenceSensitivity fd;    // when step.ok()
  double relative_difference = 0.0;  // |adjoint - fd| / |fd| of dT/dp (NaN without the adjoint)
  // The two differ by more than kCheckTolerance of the differences' dT/dp plus their resolution
  // (PeriodCheckDisagreement), or the iSRC's shape by more than kShapeCheckTolerance: that result
  // is not right (why, in the message). Where the differences at h disagree, those at h/2 are
  // taken and the two extrapolated (fd.extrapolated) before the adjoint is blamed.
  std::string disagreement;
  bool has_shape = false;            // an iSRC was compared
  ShapeAgreement shape;
};
// The finite differences' own error is some 1e-5 of dT/dp at most (sns-hip's 22 parameters:
// 1e-9 to 1.2e-5): a difference beyond 1e-3 is the adjoint's, unless T(p) is strongly curved,
// which the differences at h/2 tell (FiniteDifferenceSensitivity::dT_dp_truncation).
inline constexpr double kCheckTolerance = 1e-3;
// The shapes' differences are coarser where gamma_1 is nearly zero (Stuart-Landau's w: 0.019 of
// the resolution-floored scale, from their O(h^2) truncation): beyond a tenth it is the iSRC's.
inline constexpr double kShapeCheckTolerance = 0.1;

// What the iSRC's forward dT/dp (-z0 . u(T)) and the adjoint's may differ by: kCheckTolerance of
// the adjoint's plus sqrt(rtol) of the forward dot product's terms (two zeros computed as 1e-8
// and 3e-8 agree) plus `unresolved` (UnresolvedPeriodSensitivity).
double ForwardResolution(const ShapeResponse& shape, double adjoint_dT_dp, const Accuracy& accuracy,
                         double unresolved = 0.0);
// Why the two are not one number (they differ by more than ForwardResolution), or "".
std::string ForwardDisagreement(const std::string& parameter, const ShapeResponse& shape,
                                double adjoint_dT_dp, const Accuracy& accuracy,
                                double unresolved = 0.0);
// A dT/dp below which the run cannot tell it from zero: a relative effect p/T dT/dp of rtol (p
// taken as 1 where smaller). A parameter the cycle does not depend on has a dT/dp of roundoff
// from both sides (3e-17 against -2e-17), which no relative criterion accepts.
double UnresolvedPeriodSensitivity(const Accuracy& accuracy, double period, double value);
// Why the adjoint's dT/dp and the finite differences' are not one number, or "" if they agree to
// kCheckTolerance of the differences' plus their resolution and their truncation estimate (with
// extrapolated differences; a strongly curved T(p) makes the difference at one step err by more
// than kCheckTolerance: LIF at I = 1.001 by 0.0034).
std::string PeriodCheckDisagreement(const std::string& parameter, double adjoint_dT_dp,
                                    const FiniteDifferenceSensitivity& fd);
// Why the iSRC and the shapes' central difference are not one curve (beyond kShapeCheckTolerance
// of a component's largest |gamma_1| plus its relative truncation estimate, naming the worst), or
// "".
std::string ShapeDisagreement(const std::string& parameter, const ShapeAgreement& agreement,
                              const ModelSpec& spec);

struct SensitivityAnalysis {
  StepStatus iprc_step;
  Iprc iprc;
  StepStatus periods_step;
  PeriodSensitivities periods;         // entries in table order (sorted if asked)
  std::vector<int> table;              // the table's parameters in that same order
  std::vector<ShapeResult> shapes;     // in the order asked for
  std::vector<ParameterCheck> checks;  // in table order; empty without a check
  double event_window = 0.0;           // absolute, as used by the check

  const PeriodSensitivity* PeriodOf(int parameter) const;  // nullptr if not computed
  const ShapeResult* ShapeOf(int parameter) const;         // nullptr if not asked for
  const ParameterCheck* CheckOf(int parameter) const;      // nullptr if not checked
  // "ok", or the first failed step as "iprc_failed", "period_sensitivity_failed", "isrc_failed"
  // (its sweep, or its forward dT/dp against the adjoint's) or "check_failed", with that step's
  // message.
  StepStatus Overall() const;
};

// Every step after the cycle: the iPRC, the period sensitivities, each iSRC, each check. A step
// that fails records its status and the others go on (those that need its result are skipped).
// The cycle must be ok(); parameter indices are checked (std::logic_error).
SensitivityAnalysis AnalyzeSensitivity(const HybridModel& model, const LimitCycle& cycle,
                                       const SensitivityRequest& request);

}  // namespace nsprc
