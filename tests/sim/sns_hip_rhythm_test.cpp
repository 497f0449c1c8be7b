// The flagship model reproduces the reference figures of its specification.

#include <gtest/gtest.h>

#include <numbers>

#include "models/registry.h"
#include "models/sns_hip/sns_hip.h"
#include "nsprc/sim/rhythm.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {
namespace {

TEST(SnsHipRhythm, SettlesOnThePeriodCurrentLimitAndAngleRangeOfTheSpecification) {
  auto model = MakeBuiltinModel("sns-hip");
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 5000.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const RhythmSummary rhythm = SummarizeRhythm(model->spec(), r.trajectory);
  ASSERT_GE(rhythm.phase_times.size(), 8u);
  EXPECT_NEAR(rhythm.last_period, 540.956, 0.01);  // the specification's +-0.01 ms
  const double deg = 180.0 / std::numbers::pi;
  // "about -15.2 to 35.1 deg": to the 0.1 deg the specification quotes.
  EXPECT_NEAR(rhythm.minimum[sns_hip::kTheta] * deg, -15.2, 0.1);
  EXPECT_NEAR(rhythm.maximum[sns_hip::kTheta] * deg, 35.1, 0.1);
  // Flat at +-I_max: the current reaches the limit (to the wall contact tolerance) and no further.
  EXPECT_NEAR(rhythm.maximum[sns_hip::kI], 8.76, 1e-8);
  EXPECT_NEAR(rhythm.minimum[sns_hip::kI], -8.76, 1e-8);
}

TEST(SnsHipRhythm, CoulombFrictionOptionAlsoOscillates) {
  auto model = MakeBuiltinModel("sns-hip");
  model->SetChoice("friction", "omega");
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 3000.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const RhythmSummary rhythm = SummarizeRhythm(model->spec(), r.trajectory);
  ASSERT_GE(rhythm.phase_times.size(), 4u);
  // A different rhythm than with sign(theta) (553.28 ms when this test was written), but a rhythm.
  EXPECT_GT(rhythm.last_period, 500.0);
  EXPECT_LT(rhythm.last_period, 600.0);
  const double previous = rhythm.phase_times[rhythm.phase_times.size() - 2] -
                          rhythm.phase_times[rhythm.phase_times.size() - 3];
  EXPECT_NEAR(rhythm.last_period, previous, 1e-3);  // settled
}

}  // namespace
}  // namespace nsprc
