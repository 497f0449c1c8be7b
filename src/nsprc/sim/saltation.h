#pragma once

#include "nsprc/sim/trajectory.h"

namespace nsprc {

// Jump of a variation u across an event, u+ = S u-:
//   crossing or landing: S = I + (F+ - F-) n^T / (n^T F-), n the gradient of the event function
//   (for a landing this is exactly the projector P = I - n n^T / |n|^2);
//   liftoff, and the end of sliding along a switching surface: S = I (the field is continuous);
//   the start of sliding along a switching surface: S = P_d = I - d n^T / (n^T d), d = F+ - F-,
//   which is the crossing's formula with F+ the Filippov field;
//   reset x+ = R(x-): S = DR + (F+ - DR F-) n^T / (n^T F-), which is the crossing's with DR = I.
Matrix SaltationMatrix(const Event& event);

}  // namespace nsprc
