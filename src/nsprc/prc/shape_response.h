#pragma once

#include <string>
#include <vector>

#include "nsprc/prc/period_sensitivity.h"

namespace nsprc {

// One output point of the iSRC, laid out like IprcSample: at an event there are two points with
// the same t, the side before the event first.
struct ShapeSample {
  double t = 0.0;
  Vector gamma1;
  int event = -1;  // index into the cycle's events for the two event-side samples, else -1
};

// The infinitesimal shape response curve gamma_1 of one parameter: how the cycle's shape, in time
// rescaled to the unperturbed period, changes per unit change of p. Phase zero stays at the
// phase-reference event, so gamma_1(0) is the derivative of that event's state.
struct ShapeResponse {
  // Whether the forward sweep reached the period's end; samples are empty if not.
  LinearFlowStatus status = LinearFlowStatus::kOk;
  std::string message;  // empty when ok: the segment where the sweep stopped and why
  int parameter = -1;
  double dT_dp = 0.0;  // from the forward sweep: -z0 . u(T), a second method for the period
                       // sensitivity (compare with ComputePeriodSensitivities)
  double dT_dp_scale = 0.0;  // |z0| |u(T)|: the size of the terms that dot product sums
  std::vector<ShapeSample> samples;  // ordered by t in [0, period]
  // Diagnostics.
  double periodicity_error = 0.0;  // |gamma_1(T) - gamma_1(0)| / max(|gamma_1|, |u(T)|)
  double phase_condition_error = 0.0;  // residual of the phase-zero condition, relative
  SimulationCounters counters;
  double seconds = 0.0;

  bool ok() const { return status == LinearFlowStatus::kOk; }
};

// gamma_1 solves d gamma_1/dt = DF gamma_1 + (T_1 / T) F + dF/dp with the saltation, landing and
// liftoff rules of the variational equation, the impulses of a parameter that moves a surface or
// wall (see ParameterForcing), T-periodicity and the phase-zero condition. One forward sweep
// gives the monodromy and the forced response u(T) from u(0) = 0; T_1 = -z0 . u(T) makes the
// periodic problem solvable, and the phase condition picks its one solution. `iprc` gives z0.
// The cycle and the iPRC must be ok() and the index valid (std::logic_error); a sweep that stops
// comes back as the result's status.
ShapeResponse ComputeShapeResponse(const HybridModel& model, const LimitCycle& cycle,
                                   const Iprc& iprc, int parameter,
                                   const SensitivityOptions& options = {});

}  // namespace nsprc
