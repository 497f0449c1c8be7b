#include "nsprc/sim/accuracy.h"

#include <cmath>
#include <string>

#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

void CheckTolerance(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0) || !(value < 1)) {
    throw InputError(std::string(name) + " must be a finite number in (0, 1), got " +
                     std::to_string(value));
  }
}

}  // namespace

void Accuracy::Validate() const {
  CheckTolerance("rtol", rtol);
  CheckTolerance("atol", atol);
}

// The field is known to about rtol, so a transversality much above rtol is meaningful;
// sqrt(rtol)/10 keeps the saltation matrix accurate to about sqrt(rtol).
double Accuracy::GrazingTolerance() const { return 0.1 * std::sqrt(rtol); }

// CVODE places a root within a few ulps of t, so c at a located landing is of order atol.
double Accuracy::WallContactTolerance() const { return 10 * atol; }

}  // namespace nsprc
