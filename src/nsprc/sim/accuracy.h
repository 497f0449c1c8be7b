#pragma once

#include <vector>

#include "nsprc/model/model_spec.h"
#include "nsprc/model/option_fields.h"

namespace nsprc {

// The one accuracy knob. Every derived tolerance (event location, grazing, Newton, perturbation
// sizes) is computed from it here, so there is no tolerance soup elsewhere.
struct Accuracy {
  double rtol = 1e-10;  // CVODE relative tolerance (Fitzpatrick et al.'s)
  // CVODE absolute tolerance: `all` for every state that neither the model (StateInfo::atol) nor
  // an override by state name gives its own.
  NumberByName atol = 1e-10;

  // At rtol >= 1e-14 (some 50 rounding units) CVODE can always meet the tolerance; below it the
  // step control, event location and the grazing tests would act on rounding noise.
  static constexpr double kSmallestRtol = 1e-14;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"rtol", "Relative tolerance of the integrator",
           {.min = kSmallestRtol, .max = 1, .max_exclusive = true}},
          self.rtol);
    visit({"atol",
           "Absolute tolerance of the integrator: a number for every state, STATE=VALUE for one "
           "(repeatable; a state's own tolerance in the model applies where none is given)",
           OpenInterval(0, 1), {}, "VALUE|STATE=VALUE"},
          self.atol);
  }
  // Throws InputError naming the bad field: rtol in [1e-14, 1), each atol finite, positive and
  // below 1. State names are checked against a model by StateAbsoluteTolerances.
  void Validate() const { ValidateFields(*this); }

  // For work that only has to approach an answer (a transient): at most 1e-5.
  Accuracy Coarse() const;
  // This accuracy with every tolerance (rtol, atol and each state's) raised to at least
  // `tolerance`, an absolute tolerance by no more than rtol is: a state whose atol declares it
  // small (1e-16 for a cycle of size 1e-6) keeps its scale, and is not swamped by 1e-5.
  Accuracy NoTighterThan(double tolerance) const;

  // A crossing is grazing when its rate n . F is within GrazingMargin() times its own uncertainty
  // at this accuracy (so the saltation matrix would be known to worse than 1 / margin).
  double GrazingMargin() const;
  // A landing on a hard wall is refused as grazing only when its rate is within this many times
  // its uncertainty: walls are affine, so the landing's saltation matrix is the projector onto
  // the wall whatever the rate, and only the rate's sign (whether the state lands at all) must be
  // known.
  double LandingMargin() const;
  // A state just reset is on a surface (an impact keeps the position on its guard) when its g is
  // within this many times its uncertainty: a located event leaves g at about one of them, while
  // a state that only approaches the surface (another guard, reached a moment later) must still
  // cross it.
  double OnSurfaceMargin() const;
  // Shortest step worth taking over a run spanning `horizon`: below it t + h is hardly told from
  // t. The integrator may take a few shorter ones (a restart at a time scale far below the
  // horizon's), not many in a row (a crawl).
  double MinStep(double horizon) const;
  // A wall counts as touched when |c(x)| is below this (in units of c).
  double WallContactTolerance() const;
  // Two returns to the phase section are the same below this relative difference (of the states,
  // or of the return times in units of the period): Newton shooting has closed the cycle, a
  // perturbed run's phase shift has settled.
  double ReturnTolerance() const;
  // A Newton iteration that stopped improving has converged as far as the integration allows
  // only if its residual is below this; above it the iteration stalled.
  double StallTolerance() const;
  // An invariant that the exact cycle holds, and its computation only to the integration's
  // accuracy amplified over a period (a Floquet multiplier equal to 1, z . F = 1 for the iPRC), is
  // held to this: a result off by more is not right to the requested accuracy.
  double InvariantTolerance() const;
};

// The absolute tolerance of each state: an override by its name in accuracy.atol, else the
// state's own (StateInfo::atol) where the model gives one, else accuracy.atol.all. Throws
// InputError naming the option when an override names no state of the model.
std::vector<double> StateAbsoluteTolerances(const ModelSpec& spec, const Accuracy& accuracy);

}  // namespace nsprc
