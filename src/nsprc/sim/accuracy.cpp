#include "nsprc/sim/accuracy.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"

namespace nsprc {
// 1/sqrt(rtol): a rate accepted is known to sqrt(rtol) relative, and so is the saltation matrix.
double Accuracy::GrazingMargin() const { return 1.0 / std::sqrt(rtol); }

Accuracy Accuracy::Coarse() const { return {std::max(rtol, 1e-5), std::max(atol, 1e-5)}; }

double Accuracy::MinStep(double horizon) const { return 1e-13 * horizon; }

// CVODE places a root within a few ulps of t, so c at a located landing is of order atol.
double Accuracy::WallContactTolerance() const { return 10 * atol; }

}  // namespace nsprc
