// Expected numerical failures come back as statuses with messages; bad input throws InputError.

#include <gtest/gtest.h>

#include <cmath>

#include "models/registry.h"
#include "models/sns_hip/sns_hip.h"
#include "nsprc/model/errors.h"
#include "nsprc/sim/hybrid_integrator.h"
#include "nsprc/sim/simulate.h"
#include "sim/test_models.h"
#include "test_util.h"

namespace nsprc {
namespace {

// The paper's literal start (I = 0 at theta = omega = 0): the motor torque is below tau_ext, so
// the hip cannot leave theta = 0 transversally (it would stick there): reported, not guessed.
TEST(Status, SnsHipFromZeroCurrentCannotLeaveTheFrictionSurface) {
  auto model = MakeBuiltinModel("sns-hip");
  Vector x0 = model->InitialState();
  x0[sns_hip::kI] = 0.0;
  const SimulationResult r = Simulate(*model, x0, 0.0, 100.0);
  EXPECT_EQ(r.status, SimulationStatus::kGrazing);
  EXPECT_NE(r.message.find("friction sign"), std::string::npos) << r.message;
  EXPECT_LT(r.t_end, 1e-3);  // found at once, not after a long wrong run
}

// Parabola y = k x^2 - depth from x = -1/sqrt(k) (where y = 1 - depth): the landing rate is
// 2 sqrt(k depth), its uncertainty about 2 k atol. Walls are affine, so a landing is refused only
// when its rate is within LandingMargin (10) times that uncertainty: its sign, whether the state
// lands at all, must be known; the saltation (the projector onto the wall) does not involve it.
SimulationResult RunParabola(double depth, double k = 1e6) {
  auto model = testing::Make<testing::Parabola>();
  model->SetParameter("k", k);
  const double x_start = -1 / std::sqrt(k);
  Vector x0(2);
  x0 << x_start, 1.0 - depth;
  SimulationOptions options;
  options.max_step = 1e-4 * -x_start;  // resolve a dip below the wall that lasts 2 sqrt(depth/k)
  return Simulate(*model, x0, 0.0, -2 * x_start, options);
}

// k = 1e12, depth 1e-7: rate 632, uncertainty 200: the sign of the rate is barely known.
TEST(Status, NearlyTangentWallContactIsGrazing) {
  const SimulationResult r = RunParabola(1e-7, 1e12);
  EXPECT_EQ(r.status, SimulationStatus::kGrazing);
  EXPECT_NE(r.message.find("y >= 0"), std::string::npos) << r.message;
}

// k = 1e6, depth 1e-6: rate 2, uncertainty 2e-4. The crossing rule (GrazingMargin 1e5) would
// refuse it; as a landing it is transversal, only slow, and the state slides.
TEST(Status, SlowTransversalWallContactSlides) {
  const SimulationResult r = RunParabola(1e-6);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.trajectory.events.size(), 2u);
  EXPECT_EQ(r.trajectory.events[0].kind, EventKind::kLanding);
  EXPECT_NEAR(r.trajectory.events[0].x[0], -1e-6, 1e-9);  // where k x^2 = depth
  EXPECT_EQ(r.trajectory.events[1].kind, EventKind::kLiftoff);
}

TEST(Status, TransversalWallContactOfTheSameShapeSlides) {
  const SimulationResult r = RunParabola(1e-2);  // rate 200
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.trajectory.events.size(), 2u);
  EXPECT_EQ(r.trajectory.events[0].kind, EventKind::kLanding);
  // Where k x^2 = depth; y is known to ~atol at a rate of 200, plus the run's global error.
  EXPECT_NEAR(r.trajectory.events[0].x[0], -1e-4, 1e-10);
  EXPECT_EQ(r.trajectory.events[1].kind, EventKind::kLiftoff);
  EXPECT_NEAR(r.trajectory.events[1].x[0], 0.0, 1e-12);  // y' = 2 k x turns inward at x = 0
}

TEST(Status, ManyEventsInAShortWindowIsChattering) {
  auto model = MakeBuiltinModel("stuart-landau");
  SimulationOptions options;
  options.chatter_events = 3;
  options.chatter_window = 0.5;  // 3 events within half the horizon: a period is 2 pi
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 50.0, options);
  EXPECT_EQ(r.status, SimulationStatus::kChattering);
  EXPECT_NE(r.message.find("3 events"), std::string::npos) << r.message;
}

TEST(Status, NonFiniteFieldStopsWithAStatus) {
  auto model = testing::Make<testing::SquareRootOfNegative>();
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 3.0);
  EXPECT_EQ(r.status, SimulationStatus::kNonFinite);
  EXPECT_NEAR(r.t_end, 1.0, 1e-3);  // sqrt(x) is undefined once x = 1 - t < 0
  EXPECT_FALSE(r.message.empty());
}

TEST(Status, FiniteTimeBlowUpStopsNearTheSingularity) {
  auto model = testing::Make<testing::BlowUp>();
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 2.0);
  // The error test fails with h at its floor (1e-13 of the span) just before t = 1.
  EXPECT_EQ(r.status, SimulationStatus::kStepTooSmall) << r.message;
  EXPECT_NEAR(r.t_end, 1.0, 1e-6);
  EXPECT_FALSE(r.message.empty());
}

TEST(Status, BadInputThrowsInputError) {
  auto model = MakeBuiltinModel("square-walls");
  const Vector x0 = model->InitialState();
  EXPECT_THROW(Simulate(*model, x0, 1.0, 1.0), InputError);
  EXPECT_THROW(Simulate(*model, x0, 0.0, std::nan("")), InputError);
  EXPECT_THROW(Simulate(*model, Vector::Zero(3), 0.0, 1.0), InputError);
  Vector outside(2);
  outside << 1.5, 0.0;
  EXPECT_THROW(Simulate(*model, outside, 0.0, 1.0), InputError);
  Vector not_finite(2);
  not_finite << 0.0, std::numeric_limits<double>::infinity();
  EXPECT_THROW(Simulate(*model, not_finite, 0.0, 1.0), InputError);
  SimulationOptions bad;
  bad.accuracy.rtol = 0.0;
  EXPECT_THROW(Simulate(*model, x0, 0.0, 1.0, bad), InputError);
  bad.accuracy = {1e-8, -1.0};
  EXPECT_THROW(Simulate(*model, x0, 0.0, 1.0, bad), InputError);
}

}  // namespace
}  // namespace nsprc

namespace nsprc {
namespace {

// An integrator reused for many runs (as the brute force does) limits each run, not its lifetime.
TEST(Status, StepLimitCountsEachRunNotTheIntegratorsLifetime) {
  auto model = MakeBuiltinModel("stuart-landau");
  SimulationOptions options;
  options.recording = Recording::kEvents;
  HybridIntegrator probe(*model, options);
  probe.Start(0.0, model->InitialState(), 10.0);
  while (probe.Advance(10.0) == HybridIntegrator::Progress::kEvent) {
  }
  const long steps_per_run = probe.counters().steps;
  options.max_steps = steps_per_run + 100;  // enough for one run, not for three
  HybridIntegrator integrator(*model, options);
  for (int run = 0; run < 3; ++run) {
    integrator.Start(0.0, model->InitialState(), 10.0);
    while (integrator.Advance(10.0) == HybridIntegrator::Progress::kEvent) {
    }
    EXPECT_EQ(integrator.status(), SimulationStatus::kOk) << "run " << run << ": "
                                                          << integrator.message();
  }
}

}  // namespace
}  // namespace nsprc
