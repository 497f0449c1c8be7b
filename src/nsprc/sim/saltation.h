#pragma once

#include "nsprc/sim/trajectory.h"

namespace nsprc {

// Jump of a variation u across an event, u+ = S u-:
//   crossing or landing: S = I + (F+ - F-) n^T / (n^T F-), n the gradient of the event function
//   (for a landing this is exactly the projector P = I - n n^T / |n|^2);
//   liftoff: S = I (the field is continuous there);
//   reset x+ = R(x-): S = DR + (F+ - DR F-) n^T / (n^T F-), which is the crossing's with DR = I.
Matrix SaltationMatrix(const Event& event);

}  // namespace nsprc
