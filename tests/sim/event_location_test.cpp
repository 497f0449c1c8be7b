// Events are located to the integration accuracy: crossing and landing times against exact values.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/registry.h"
#include "nsprc/sim/hybrid_integrator.h"
#include "nsprc/sim/rhythm.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {
namespace {

// Landing time and point of the square-walls cycle after liftoff from x = 1 (method.md).
constexpr double kSquareLanding = 0.79373167047037;
constexpr double kSquareLandingX = 0.65469560881530;
constexpr double kSquarePeriod = 6.76618295818624;

// A perturbed start keeps its reference's side of a surface where its g has that side's sign,
// or where the reference's g has the other sign by rounding and the start is no further off. A
// start the perturbation moved across (g from +1e-3 to -5e-4) takes the other side: keeping it
// because it is nearer the surface than the reference would run the wrong side's field.
TEST(PerturbedStart, KeepsTheReferencesSideOnlyWhereItIsOnIt) {
  EXPECT_TRUE(KeepsReferenceSide(+1, 5e-4, 1e-3));
  EXPECT_TRUE(KeepsReferenceSide(+1, 2.0, 1e-3));
  EXPECT_FALSE(KeepsReferenceSide(+1, -5e-4, 1e-3));
  EXPECT_FALSE(KeepsReferenceSide(-1, 5e-4, -1e-3));
  EXPECT_TRUE(KeepsReferenceSide(+1, -1e-17, -2e-17));  // on rounding's side, no further off
  EXPECT_FALSE(KeepsReferenceSide(+1, -3e-17, -2e-17));
}

TEST(EventLocation, StuartLandauPhaseCrossingsAreMultiplesOfThePeriod) {
  auto model = MakeBuiltinModel("stuart-landau");
  const double w = model->parameter("w"), b = model->parameter("b");
  const double period = 2 * std::numbers::pi / (w - b);
  Vector on_cycle(2);
  on_cycle << 1.0, 0.0;  // on r = 1, at phase zero
  const SimulationResult r = Simulate(*model, on_cycle, 0.0, 5.5 * period);
  ASSERT_TRUE(r.ok()) << r.message;
  const RhythmSummary rhythm = SummarizeRhythm(model->spec(), r.trajectory);
  ASSERT_EQ(rhythm.phase_times.size(), 5u);  // the start itself is not an event
  for (size_t k = 0; k < rhythm.phase_times.size(); ++k) {
    // Global error of an rtol = 1e-10 run over a few periods: well below 1e-8.
    EXPECT_NEAR(rhythm.phase_times[k], (k + 1) * period, 1e-8 * period) << "crossing " << k;
  }
}

TEST(EventLocation, SquareWallsLandingAndPeriodMatchTheClosedForm) {
  auto model = MakeBuiltinModel("square-walls");
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 3 * kSquarePeriod);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& events = r.trajectory.events;
  // Find the first liftoff from x = 1 (phase zero) and the landing that follows it.
  size_t lift = 0;
  while (lift < events.size() && !IsPhaseReference(model->spec(), events[lift])) ++lift;
  ASSERT_LT(lift + 1, events.size());
  const Event& landing = events[lift + 1];
  EXPECT_EQ(landing.kind, EventKind::kLanding);
  EXPECT_EQ(model->spec().walls[landing.index].name, "y <= 1");
  // 1e-8: event times inherit the trajectory's global error (rtol = atol = 1e-10 over ~1 unit).
  EXPECT_NEAR(landing.t - events[lift].t, kSquareLanding, 1e-8);
  EXPECT_NEAR(landing.x[0], kSquareLandingX, 1e-8);
  EXPECT_DOUBLE_EQ(landing.x[1], 1.0);  // projected exactly onto the wall
  const RhythmSummary rhythm = SummarizeRhythm(model->spec(), r.trajectory);
  // The acceptance: the period to 1e-8 relative.
  EXPECT_NEAR(rhythm.last_period, kSquarePeriod, 1e-8 * kSquarePeriod);
}

TEST(EventLocation, TighterToleranceLocatesTheLandingMoreAccurately) {
  auto model = MakeBuiltinModel("square-walls");
  auto landing_error = [&](double tol) {
    SimulationOptions options;
    options.accuracy = {tol, tol};
    const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 1.5, options);
    EXPECT_TRUE(r.ok()) << r.message;
    const auto& e = r.trajectory.events;
    EXPECT_GE(e.size(), 2u);
    return std::abs((e[1].t - e[0].t) - kSquareLanding);
  };
  const double coarse = landing_error(1e-6);
  const double fine = landing_error(1e-10);
  EXPECT_LT(fine, 1e-8);
  EXPECT_LT(fine, coarse) << "coarse " << coarse << " fine " << fine;
}

}  // namespace
}  // namespace nsprc
