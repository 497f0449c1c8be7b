// Sliding along hard walls: landing, the projected field, and liftoff where n . F_free turns inward.

#include <gtest/gtest.h>

#include <cmath>

#include "models/registry.h"
#include "nsprc/sim/saltation.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {
namespace {

class SquareWallsSliding : public ::testing::TestWithParam<std::pair<double, double>> {};

TEST_P(SquareWallsSliding, LandsSlidesAndLiftsOffWhereTheFreeFieldTurnsInward) {
  const auto [a, w] = GetParam();
  auto model = MakeBuiltinModel("square-walls");
  model->SetParameter("a", a);
  model->SetParameter("w", w);
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 20.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& events = r.trajectory.events;
  ASSERT_GE(events.size(), 8u);
  // Starting on x = 1 and pushed into it: liftoff first, then landing/liftoff alternate, wall
  // after wall counter-clockwise: right, top, left, bottom.
  for (size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    EXPECT_EQ(e.kind, i % 2 == 0 ? EventKind::kLiftoff : EventKind::kLanding) << "event " << i;
    EXPECT_EQ(e.index, static_cast<int>(((i + 1) / 2) % 4)) << "event " << i;
  }
  for (const Event& e : events) {
    const double along = e.index % 2 == 0 ? e.x[1] : e.x[0];
    const double across = e.index % 2 == 0 ? e.x[0] : e.x[1];
    EXPECT_DOUBLE_EQ(std::abs(across), 1.0);  // on the wall
    if (e.kind == EventKind::kLiftoff) {
      // On the wall x = +-1 the free normal rate vanishes at y = +-a/w (and likewise for y walls).
      EXPECT_NEAR(std::abs(along), a / w, 1e-9) << "liftoff at t = " << e.t;
    } else {
      // Landing: the sliding field has no normal component, and S is the projector P.
      const int normal_axis = e.index % 2 == 0 ? 0 : 1;
      EXPECT_EQ(e.field_after[normal_axis], 0.0);
      const Matrix s = SaltationMatrix(e);
      EXPECT_NEAR(s(normal_axis, normal_axis), 0.0, 1e-14);
      EXPECT_NEAR(s(1 - normal_axis, 1 - normal_axis), 1.0, 1e-14);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Parameters, SquareWallsSliding,
                         ::testing::Values(std::pair{0.2, 1.0}, std::pair{0.3, 0.8},
                                           std::pair{0.1, 2.0}));

TEST(Sliding, StateStaysExactlyOnTheWallWhileSliding) {
  auto model = MakeBuiltinModel("square-walls");
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 7.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const Trajectory& tr = r.trajectory;
  int sliding_points = 0;
  for (const Segment& seg : tr.segments) {
    for (int j = 0; j < model->num_walls(); ++j) {
      if (!seg.discrete.Sliding(j)) continue;
      const int axis = j % 2 == 0 ? 0 : 1;
      const double wall = j < 2 ? 1.0 : -1.0;
      for (size_t i = 0; i < tr.times.size(); ++i) {
        if (tr.times[i] < seg.t_begin || tr.times[i] > seg.t_end) continue;
        // The sliding field's normal component is exactly zero, so the coordinate cannot drift.
        EXPECT_EQ(tr.states[i][axis], wall) << "t = " << tr.times[i];
        ++sliding_points;
      }
    }
  }
  EXPECT_GT(sliding_points, 20);
}

TEST(Sliding, SnsHipCurrentIsFlatAtTheLimitWhileSliding) {
  auto model = MakeBuiltinModel("sns-hip");
  const double i_max = model->parameter("I_max");
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 1200.0);
  ASSERT_TRUE(r.ok()) << r.message;
  int landings = 0;
  for (const Event& e : r.trajectory.events) {
    if (e.kind != EventKind::kLanding) continue;
    ++landings;
    EXPECT_DOUBLE_EQ(std::abs(e.x[0]), i_max);
    EXPECT_EQ(e.field_after[0], 0.0);  // dI/dt = 0 while sliding
  }
  EXPECT_GE(landings, 4);  // both limits, twice per cycle
}

}  // namespace
}  // namespace nsprc
