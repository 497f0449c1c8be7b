#include "nsprc/sim/saltation.h"

namespace nsprc {

Matrix SaltationMatrix(const Event& event) {
  const int n = static_cast<int>(event.x.size());
  // The field is continuous at a liftoff and at the end of sliding along a surface (one that a
  // jump forced, Event::at_jump, leaves the change to the jump's own matrix).
  if (event.kind == EventKind::kLiftoff || event.kind == EventKind::kSurfaceExit) {
    return Matrix::Identity(n, n);
  }
  // The integrator refuses grazing events, so n^T F- is bounded away from zero here.
  const double rate = event.normal.dot(event.field_before);
  if (event.IsReset()) {
    Matrix s = event.reset_jacobian;
    s.noalias() += (event.field_after - event.reset_jacobian * event.field_before) *
                   event.normal.transpose() / rate;
    return s;
  }
  Matrix s = Matrix::Identity(n, n);
  s.noalias() += (event.field_after - event.field_before) * event.normal.transpose() / rate;
  return s;
}

}  // namespace nsprc
