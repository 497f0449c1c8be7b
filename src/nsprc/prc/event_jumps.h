#pragma once

#include "nsprc/model/active_field.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// Backward jump of the adjoint across an event: z- = P_before S^T z+, where P_before projects out
// the normals of the walls slid along before the event. Crossing: S^T; landing: S = P, nothing
// jumps since z+ has no normal part; liftoff: S = I and P sets the normal part to zero.
Vector AdjointJump(const Event& event, const Vector& z_after, ActiveField& active);

}  // namespace nsprc
