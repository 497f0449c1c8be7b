#include "nsprc/sim/saltation.h"

namespace nsprc {

Matrix SaltationMatrix(const Event& event) {
  const int n = static_cast<int>(event.x.size());
  Matrix s = Matrix::Identity(n, n);
  if (event.kind == EventKind::kLiftoff) return s;
  // The integrator refuses grazing events, so n^T F- is bounded away from zero here.
  const double rate = event.normal.dot(event.field_before);
  s.noalias() += (event.field_after - event.field_before) * event.normal.transpose() / rate;
  return s;
}

}  // namespace nsprc
