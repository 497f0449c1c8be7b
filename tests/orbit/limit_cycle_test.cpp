// Limit cycles: periods against closed forms, the monodromy's invariants, and clear statuses when
// there is no stable cycle.

#include <gtest/gtest.h>

#include <numbers>

#include "models/registry.h"
#include "nsprc/model/active_field.h"
#include "nsprc/orbit/limit_cycle.h"
#include "nsprc/orbit/monodromy.h"

namespace nsprc {
namespace {

constexpr double kSquarePeriod = 6.76618295818624;

void PrintTo(CycleStatus status, std::ostream* os) { *os << ToString(status); }

TEST(LimitCycle, StuartLandauHasItsExactPeriodAndMultipliers) {
  auto model = MakeModel("stuart-landau");
  const double w = model->parameter("w"), b = model->parameter("b");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  const double period = 2 * std::numbers::pi / (w - b);
  // rtol = 1e-10 over one period; Newton closes the orbit to the integration accuracy.
  EXPECT_NEAR(cycle.period, period, 1e-8 * period);
  EXPECT_LT(cycle.closure_residual, 1e-8);
  // The radial multiplier of the Hopf normal form is exp(-2 T).
  ASSERT_EQ(cycle.multipliers.size(), 2u);
  EXPECT_NEAR(std::abs(cycle.multipliers[0]), 1.0, 1e-7);
  EXPECT_NEAR(std::abs(cycle.multipliers[1]), std::exp(-2 * period), 1e-8);
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-7);
}

TEST(LimitCycle, SquareWallsPeriodAndSuperstableMultiplier) {
  auto model = MakeModel("square-walls");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  EXPECT_NEAR(cycle.period, kSquarePeriod, 1e-8 * kSquarePeriod);
  // Landing on a wall collapses the normal direction: the non-trivial multiplier is exactly 0.
  ASSERT_EQ(cycle.multipliers.size(), 2u);
  EXPECT_NEAR(std::abs(cycle.multipliers[1]), 0.0, 1e-12);
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-7);
  // One period: 4 landings and 4 liftoffs, the last being the phase reference at T.
  EXPECT_EQ(cycle.trajectory.events.size(), 8u);
  EXPECT_EQ(cycle.trajectory.events.back().t, cycle.period);
}

TEST(LimitCycle, MonodromyMapsTheFlowDirectionToItself) {
  auto model = MakeModel("sns-hip");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  ActiveField active(*model);
  Vector f(model->num_states());
  active.Field(cycle.discrete0, cycle.x0.data(), f.data());
  // M F(x0) = F(x(T)) = F(x0) on a periodic orbit, to the integration accuracy.
  EXPECT_LT((cycle.monodromy * f - f).norm() / f.norm(), 1e-6);
  EXPECT_NEAR(cycle.period, 540.956, 0.01);
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-6);
  EXPECT_LT(cycle.closure_residual, 1e-8);
  for (size_t i = 1; i < cycle.multipliers.size(); ++i) {
    EXPECT_LT(std::abs(cycle.multipliers[i]), 0.01) << "multiplier " << i;  // strongly stable
  }
}

// Two methods: CVODES forward sensitivities during the integration (what FindLimitCycle uses)
// and a separate variational sweep along the stored dense output.
TEST(LimitCycle, MonodromyBySensitivitiesMatchesAVariationalSweepAlongTheStoredCycle) {
  for (const char* name : {"sns-hip", "square-walls", "stuart-landau"}) {
    auto model = MakeModel(name);
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
    ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
    const Matrix sweep = Monodromy(*model, cycle.trajectory, Accuracy{});
    const double scale = cycle.monodromy.cwiseAbs().maxCoeff();
    // Both are integrated to rtol = 1e-10; the sweep also carries the dense output's error.
    EXPECT_LT((sweep - cycle.monodromy).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << name << "\nsensitivities:\n" << cycle.monodromy << "\nsweep:\n" << sweep;
  }
}

TEST(LimitCycle, WithoutSodiumCurrentTheHipDoesNotOscillate) {
  auto model = MakeModel("sns-hip");
  model->SetParameter("GNa", 0.0);  // no persistent sodium: the CPG decays to rest
  CycleOptions options;
  options.max_quiet_time_factor = 0.4;  // give up after 2000 ms without a phase event
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), options);
  EXPECT_EQ(cycle.status, CycleStatus::kNoOscillation);
  EXPECT_NE(cycle.message.find("theta = 10 deg"), std::string::npos) << cycle.message;
  EXPECT_EQ(cycle.period, 0.0);  // no number that could be mistaken for a period
}

TEST(LimitCycle, TransientBudgetTooShortIsNotConverged) {
  auto model = MakeModel("stuart-landau");
  CycleOptions options;
  options.max_transient_periods = 2;
  options.transient_tolerance = 1e-14;  // unreachable in two periods from r = 0.5
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), options);
  EXPECT_EQ(cycle.status, CycleStatus::kNotConverged);
  EXPECT_FALSE(cycle.message.empty());
}

}  // namespace
}  // namespace nsprc
