#pragma once

#include <memory>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// Expanding rotation (a x - w y, w x + a y) confined to [-1, 1]^2 by four hard walls: the limit
// cycle with sliding of Wang et al. (SIADS 2021), section 4. See models/square_walls/README.md.
std::unique_ptr<HybridModel> MakeSquareWalls();

}  // namespace nsprc
