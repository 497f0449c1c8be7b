#include "nsprc/prc/event_jumps.h"

#include "nsprc/sim/saltation.h"

namespace nsprc {

Vector AdjointJump(const Event& event, const Vector& z_after, ActiveField& active) {
  Vector z = SaltationMatrix(event).transpose() * z_after;
  if (!event.at_jump) active.ProjectAdjoint(event.before, event.StateBefore().data(), z);
  return z;
}

}  // namespace nsprc
