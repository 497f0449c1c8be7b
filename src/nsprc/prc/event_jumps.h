#pragma once

#include "nsprc/model/active_field.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// Backward jump of the adjoint across an event: z- = P_before S^T z+, where P_before is the
// adjoint's projection of the sliding before the event (ActiveField::ProjectAdjoint). Crossing:
// S^T; landing: S = P, nothing jumps since z+ has no normal part; liftoff: S = I and P sets the
// normal part to zero. On a switching surface: the entry's S = P_d leaves z (z . d = 0) as it is,
// and the exit's P_d^T makes z . d = 0.
Vector AdjointJump(const Event& event, const Vector& z_after, ActiveField& active);

}  // namespace nsprc
