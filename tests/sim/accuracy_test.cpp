// The tolerances derived from Accuracy: their values at Fitzpatrick et al.'s rtol = atol = 1e-10
// (the README's figures depend on them) and how they scale with rtol.

#include "nsprc/sim/accuracy.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nsprc {
namespace {

TEST(Accuracy, DerivedTolerancesAtTheDefaultAccuracy) {
  const Accuracy a;
  EXPECT_EQ(a.ReturnTolerance(), 100 * 1e-10);
  EXPECT_EQ(a.StallTolerance(), std::sqrt(1e-10));
  EXPECT_EQ(a.WallContactTolerance(), 10 * 1e-10);
  // The stall test must be the looser one, or a converged Newton iteration would be "stalled".
  EXPECT_LT(a.ReturnTolerance(), a.StallTolerance());
}

TEST(Accuracy, ReturnToleranceIsLinearAndStallToleranceHalvesTheDigits) {
  const Accuracy fine{1e-12, 1e-12}, coarse{1e-6, 1e-6};
  EXPECT_DOUBLE_EQ(coarse.ReturnTolerance() / fine.ReturnTolerance(), 1e6);
  EXPECT_DOUBLE_EQ(coarse.StallTolerance() / fine.StallTolerance(), 1e3);
}

}  // namespace
}  // namespace nsprc
