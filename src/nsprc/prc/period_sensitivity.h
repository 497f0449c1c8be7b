#pragma once

#include <string>
#include <vector>

#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {

struct SensitivityOptions {
  Accuracy accuracy;  // of the linear sweeps along the stored cycle
  int phases = 250;   // iSRC output phases (plus both sides of every event)

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"phases", "iSRC output phases, 1 to 100000 (plus both sides of every event)", PhaseCount()},
          self.phases);
  }
  void Validate() const;  // throws InputError naming the bad option
};

// dT/dp for one parameter, with its parts.
struct PeriodSensitivity {
  int parameter = -1;          // index into the model's parameters
  double dT_dp = 0.0;          // integral + event_terms
  double integral = 0.0;       // -integral over the cycle of z . dF/dp (with the wall offset)
  double event_terms = 0.0;    // moving surfaces and walls: -sum z+ . impulse, liftoff offsets
  double relative_effect = 0.0;  // (p / T) dT/dp: the period's relative change per relative
                                 // change of p (0 if p = 0)
};

struct PeriodSensitivities {
  // Whether the backward sweep reached phase zero; entries are empty if not.
  LinearFlowStatus status = LinearFlowStatus::kOk;
  std::string message;  // empty when ok: the segment where the sweep stopped and why
  std::vector<PeriodSensitivity> entries;  // in the order asked for
  double periodicity_error = 0.0;  // z(0) after this sweep against the iPRC's z0, relative
  SimulationCounters counters;
  double seconds = 0.0;

  bool ok() const { return status == LinearFlowStatus::kOk; }
};

// Period sensitivities dT/dp = -integral_0^T z . dF/dp dt - sum over events of z+ . b, by one
// backward adjoint sweep with a quadrature per parameter, split at every event. The events add
// the impulse b of a parameter that moves a switching surface or a wall (docs/method.md derives
// them); while sliding the integrand includes the wall's displacement, and a liftoff adds
// z+ . w_p. `iprc` gives z0; the cycle and the iPRC must be ok() and the parameter indices valid
// (std::logic_error); a sweep that stops comes back as the result's status.
PeriodSensitivities ComputePeriodSensitivities(const HybridModel& model, const LimitCycle& cycle,
                                               const Iprc& iprc, const std::vector<int>& parameters,
                                               const SensitivityOptions& options = {});

// Index of the parameter called `name`, or InputError listing the model's parameters.
int ParameterIndexOrThrow(const HybridModel& model, const std::string& name);

}  // namespace nsprc
