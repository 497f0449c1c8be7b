#include "nsprc/sim/accuracy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
// 1/sqrt(rtol): a rate accepted is known to sqrt(rtol) relative, and so is the saltation matrix.
double Accuracy::GrazingMargin() const { return 1.0 / std::sqrt(rtol); }

// 10: the rate is then known to 10%, so its sign is certain; below, a landing cannot be told
// from a tangency that turns back.
double Accuracy::LandingMargin() const { return 10.0; }

// 100: far above where a located root leaves g (about 1 uncertainty), far below the grazing
// margin (1e5 at rtol = 1e-10), which after a reset swallowed a second guard reached 3e-5 later.
double Accuracy::OnSurfaceMargin() const { return 100.0; }

Accuracy Accuracy::Coarse() const { return NoTighterThan(1e-5); }

Accuracy Accuracy::NoTighterThan(double tolerance) const {
  Accuracy loose = *this;
  loose.rtol = std::max(rtol, tolerance);
  const double factor = loose.rtol / rtol;
  const auto raise = [&](double a) { return std::min(std::max(a, tolerance), a * factor); };
  loose.atol.all = raise(atol.all);
  for (auto& entry : loose.atol.by_name) entry.second = raise(entry.second);
  return loose;
}

double Accuracy::MinStep(double horizon) const { return 1e-13 * horizon; }

// CVODE places a root within a few ulps of t, so c at a located landing is of order atol.
double Accuracy::WallContactTolerance() const { return 10 * atol.all; }

// One period integrated at rtol per step carries an error of some rtol: 100 rtol leaves room for
// its growth over the period without accepting a return that is really different.
double Accuracy::ReturnTolerance() const { return 100 * rtol; }

// sqrt(rtol): half the integration's digits. A residual stuck above it is not roundoff.
double Accuracy::StallTolerance() const { return std::sqrt(rtol); }

// sqrt(rtol), half the integration's digits, as the grazing margin and the stall: the monodromy
// and the adjoint carry the integration error times the period's amplification (about 50 rtol for
// sns-hip's trivial multiplier and z . F), and an eigenvalue's conditioning on top of it, but an
// error of half the digits is no longer rounding. At rtol = 1e-10: 1e-5.
double Accuracy::InvariantTolerance() const { return std::sqrt(rtol); }

std::vector<double> StateAbsoluteTolerances(const ModelSpec& spec, const Accuracy& accuracy) {
  for (const auto& [name, value] : accuracy.atol.by_name) {
    if (spec.StateIndex(name) >= 0) continue;
    std::string known;
    for (const StateInfo& s : spec.states) known += (known.empty() ? "" : ", ") + s.name;
    throw InputError(OptionName("atol") + ": model " + QuoteInput(spec.name) + " has no state " +
                     QuoteInput(name) + " (states: " + known + ")");
  }
  std::vector<double> atol(spec.states.size(), accuracy.atol.all);
  for (size_t i = 0; i < atol.size(); ++i) {
    if (const double* own = accuracy.atol.Find(spec.states[i].name)) {
      atol[i] = *own;
    } else if (spec.states[i].atol > 0) {
      atol[i] = spec.states[i].atol;
    }
  }
  return atol;
}

}  // namespace nsprc
