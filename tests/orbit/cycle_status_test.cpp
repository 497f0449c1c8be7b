// A cycle is ok only when it is one: a phase reference on a jump surface converges to its closed
// form, an unstable cycle around a stable equilibrium is not reported as a cycle, and a cycle that
// touches a surface it does not cross says so.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "nsprc/orbit/limit_cycle.h"
#include "orbit/cycle_test_models.h"

namespace nsprc {

void PrintTo(CycleStatus status, std::ostream* os) { *os << ToString(status); }

namespace {

using testing::FociCycle;
using testing::ReversedStuartLandau;
using testing::SaddleCycle;
using testing::SwitchedFoci;
using testing::TouchingCircle;

TEST(CycleStatus, PhaseReferenceOnItsOwnJumpSurfaceConvergesToTheClosedForm) {
  const AutoDiffModel<SwitchedFoci> model;
  const FociCycle exact;
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  // rtol = 1e-10 per step over one period; the closed form is exact.
  EXPECT_NEAR(cycle.period, exact.period(), 1e-8 * exact.period());
  EXPECT_NEAR(cycle.x0[0], 0.0, 1e-12);  // on the section, to the projection's rounding
  // CVODES' global error over a period is about 100 rtol (it scales with rtol), and the fixed
  // point carries the return map's error divided by 1 - q (about 0.47).
  EXPECT_NEAR(cycle.x0[1], -exact.r(), 5e-8 * exact.r());
  EXPECT_LT(cycle.closure_residual, Accuracy{}.ReturnTolerance());
  // Multipliers 1 and q (the return map's slope), to the monodromy's accuracy.
  ASSERT_EQ(cycle.multipliers.size(), 2u);
  EXPECT_NEAR(std::abs(cycle.multipliers[0] - 1.0), 0.0, 1e-7);
  EXPECT_NEAR(cycle.multipliers[1].real(), exact.q(), 1e-7);
}

// From a point off the cycle, Newton must converge quadratically: the field jumps at the phase
// reference, and the return map's derivative pairs the saltation at t = T with the field after it.
// A linear (wrong-Jacobian) iteration stalls at a residual of about 1e-7 instead.
TEST(CycleStatus, NewtonConvergesQuadraticallyOnAJumpSurfaceReference) {
  const AutoDiffModel<SwitchedFoci> model;
  const FociCycle exact;
  CycleOptions options;
  options.transient_tolerance = 1e-2;  // leave Newton a long way to go
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState(), options);
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  EXPECT_GE(cycle.newton_iterations, 1);
  EXPECT_LE(cycle.newton_iterations, 4);  // quadratic from 1e-2: 1e-4, 1e-8, 1e-16
  EXPECT_LT(cycle.closure_residual, Accuracy{}.ReturnTolerance());
  EXPECT_NEAR(cycle.period, exact.period(), 1e-8 * exact.period());
}

// The transient spirals into the stable focus, so successive returns agree, but to a point: no
// cycle, whatever Newton does with it.
TEST(CycleStatus, UnstableCycleAroundAStableEquilibriumIsNotACycle) {
  const AutoDiffModel<ReversedStuartLandau> model;
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState());
  EXPECT_FALSE(cycle.ok());
  EXPECT_EQ(cycle.status, CycleStatus::kConvergedToEquilibrium) << cycle.message;
  EXPECT_STREQ(ToString(cycle.status), "converged_to_equilibrium");
  EXPECT_FALSE(cycle.message.empty());
}

// A saddle cycle: the transient settles on it (its unstable direction is exactly zero), Newton
// closes it, and the multiplier exp(2 pi a) outside the unit circle makes it unstable, with the
// cycle and its multipliers kept.
TEST(CycleStatus, ASaddleCycleIsUnstableWithItsMultipliersKept) {
  const AutoDiffModel<SaddleCycle> model;
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState());
  EXPECT_EQ(cycle.status, CycleStatus::kUnstable) << cycle.message;
  EXPECT_NE(cycle.message.find("not stable"), std::string::npos) << cycle.message;
  EXPECT_NEAR(cycle.period, 2 * std::numbers::pi, 1e-8);  // as the stable circle's
  ASSERT_EQ(cycle.multipliers.size(), 3u);
  // By decreasing modulus; each to the monodromy's accuracy (1e-7 of |M|, |M| about 2).
  EXPECT_NEAR(std::abs(cycle.multipliers[0]), std::exp(2 * std::numbers::pi * 0.1), 1e-7);
  EXPECT_NEAR(std::abs(cycle.multipliers[1]), 1.0, 1e-7);
  EXPECT_NEAR(std::abs(cycle.multipliers[2]), std::exp(-4 * std::numbers::pi), 1e-7);
}

// A circle of radius 1 touching the kink surface x = 1 at (1, 0), a quarter period after phase
// zero: the distance is 0 to the integration accuracy, below the threshold, and the cycle is
// near grazing, with the place and time reported.
TEST(CycleStatus, ACycleTouchingASurfaceIsNearGrazing) {
  AutoDiffModel<TouchingCircle> model;
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState());
  EXPECT_EQ(cycle.status, CycleStatus::kNearGrazing) << cycle.message;
  EXPECT_STREQ(ToString(cycle.status), "near_grazing");
  EXPECT_NE(cycle.message.find("'x = c'"), std::string::npos) << cycle.message;
  ASSERT_EQ(cycle.clearances.size(), 1u);  // the phase reference is crossed: not listed
  const Clearance& c = cycle.clearances[0];
  EXPECT_EQ(c.kind, Clearance::Kind::kSurface);
  EXPECT_EQ(c.index, 1);
  EXPECT_LT(c.distance, c.threshold);
  // The touching point is found on the dense output to the integration accuracy, and the time
  // to its square root (the distance is quadratic in the time there).
  EXPECT_LT(c.distance, 1e-8);
  EXPECT_NEAR(c.t, std::numbers::pi / 2, 1e-4);
  EXPECT_NEAR(cycle.period, 2 * std::numbers::pi, 1e-8);  // the cycle itself is kept
}

// The same circle with the surface at x = 1.01 clears it by exactly 0.01 at t = pi / 2.
TEST(CycleStatus, ACycleClearingASurfaceReportsItsDistance) {
  AutoDiffModel<TouchingCircle> model;
  model.SetParameter("c", 1.01);
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  ASSERT_EQ(cycle.clearances.size(), 1u);
  const Clearance& c = cycle.clearances[0];
  EXPECT_EQ(c.index, 1);
  // The cycle is the unit circle to 1e-9 or so; its farthest point is found on the dense output.
  EXPECT_NEAR(c.distance, 0.01, 1e-8);
  EXPECT_NEAR(c.t, std::numbers::pi / 2, 1e-4);
  EXPECT_GT(c.distance, c.threshold);
}

}  // namespace
}  // namespace nsprc
