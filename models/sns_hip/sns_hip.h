#pragma once

#include <memory>

#include "nsprc/model/hybrid_model.h"

namespace nsprc {

// Fitzpatrick et al.'s hip joint: half-center CPG of two persistent-sodium neurons driving a DC motor
// with a current limit, with hip-angle feedback. See models/sns_hip/README.md.
std::unique_ptr<HybridModel> MakeSnsHip();

namespace sns_hip {
enum State { kI, kTheta, kOmega, kU1, kU2, kH1, kH2, kNumStates };
enum Parameter {
  kKv, kRm, kL, kKt, kB, kTauExt, kJ, kImax, kGm, kGsyn, kDEsyn, kGNa, kDENa, kIapp, kCm,
  kTauhMax, kR, kS, kThetaFlx, kThetaExt, kGfb, kDEfb, kNumParameters
};
enum Surface {
  kFlexion,       // theta = theta_flx: feedback onto neuron 1 switches
  kExtension,     // theta = theta_ext: feedback onto neuron 2 switches
  kFrictionSign,  // theta = 0 (or omega = 0): the sign of the friction torque flips
  kU1Zero, kU1Range, kU2Zero, kU2Range,  // kinks of Gsyn and clip
  kPhaseSection,  // theta = 10 deg: phase zero when crossed upward
  kNumSurfaces
};
enum Wall { kCurrentMax, kCurrentMin, kNumWalls };
enum Choice { kFriction, kNumChoices };
enum FrictionChoice { kFrictionTheta, kFrictionOmega };
}  // namespace sns_hip

}  // namespace nsprc
