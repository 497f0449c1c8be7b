#pragma once

#include <memory>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// dz/dt = (1 + i w) z - (1 + i b) |z|^2 z, z = x + i y: a smooth test problem with a closed-form
// period 2 pi / (w - b) and iPRC. See models/stuart_landau/README.md.
std::unique_ptr<HybridModel> MakeStuartLandau();

}  // namespace nsprc
