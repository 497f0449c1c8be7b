// The adjoint iPRC against the closed forms of method.md, and its invariants.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/registry.h"
#include "nsprc/model/active_field.h"
#include "nsprc/model/errors.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "prc/closed_forms.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

using nsprc::testing::kLanding;
using nsprc::testing::kLandingX;
using nsprc::testing::kPeriod;
using nsprc::testing::SquareWallsIprc;
using nsprc::testing::StuartLandauIprc;

using Computed = nsprc::testing::ComputedCycle;
using nsprc::testing::ComputeCycle;

// --- Stuart-Landau: z = (-sin th - b cos th, cos th - b sin th) / (w - b), th = (w - b) t. ---

TEST(ClosedFormIprc, StuartLandauMatchesAtEveryOutputPhase) {
  const Computed c = ComputeCycle("stuart-landau", 250);
  ASSERT_TRUE(c.cycle.ok());
  const double w = c.model->parameter("w"), b = c.model->parameter("b");
  ASSERT_GE(c.iprc.samples.size(), 250u);
  for (const IprcSample& s : c.iprc.samples) {
    const Vector exact = StuartLandauIprc(w, b, s.t);
    // The acceptance: 1e-7 relative at every output phase.
    EXPECT_LT((s.z - exact).norm(), 1e-7 * exact.norm()) << "t = " << s.t;
  }
}

// Strong shear, slow phase (w - b = 0.1, T = 63): the integrator's steps, long for the state,
// are too long for the linear flow's Magnus sweep (its trivial multiplier off by 1e-4, the cycle
// refused as not periodic); the monodromy is then integrated, and the adjoint with it.
TEST(ClosedFormIprc, StuartLandauWithStrongShearMatchesToo) {
  auto model = MakeBuiltinModel("stuart-landau");
  model->SetParameter("b", 1.9);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  EXPECT_GT(cycle.swept_trivial_multiplier_error, 1e-6);
  EXPECT_EQ(cycle.propagators, nullptr);
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-7);
  EXPECT_NEAR(std::abs(cycle.multipliers[1]), 0.0, 1e-12);  // exp(-2 T)
  IprcOptions options;
  options.phases = 50;
  const Iprc iprc = ComputeIprc(*model, cycle, options);
  ASSERT_TRUE(iprc.ok()) << iprc.message;
  for (const IprcSample& s : iprc.samples) {
    const Vector exact = StuartLandauIprc(2.0, 1.9, s.t);
    EXPECT_LT((s.z - exact).norm(), 1e-7 * exact.norm()) << "t = " << s.t;
  }
  // At the default shear the sweep's own monodromy stands, propagators and all.
  const Computed c = ComputeCycle("stuart-landau", 0);
  EXPECT_TRUE(std::isnan(c.cycle.swept_trivial_multiplier_error));
  EXPECT_NE(c.cycle.propagators, nullptr);
}

// --- Square with hard walls (Wang et al. section 4), phase zero at liftoff from x = 1. ---

TEST(ClosedFormIprc, SquareWallsClosedFormReproducesTheSpecificationSamples) {
  // Guards the test's own formula: method.md's sample values to their 12 digits.
  EXPECT_NEAR(SquareWallsIprc(0.3)[0], -1.118404534580, 1e-11);
  EXPECT_NEAR(SquareWallsIprc(0.3)[1], 0.601915333612, 1e-11);
  EXPECT_NEAR(SquareWallsIprc(2.0)[0], -0.591437772617, 1e-11);
  EXPECT_NEAR(SquareWallsIprc(2.0)[1], -1.121555266263, 1e-11);
}

TEST(ClosedFormIprc, SquareWallsMatchesEverywhereIncludingEventSides) {
  const Computed c = ComputeCycle("square-walls", 250);
  ASSERT_TRUE(c.cycle.ok());
  EXPECT_NEAR(c.cycle.period, kPeriod, 1e-6);
  const auto& events = c.cycle.trajectory.events;
  EXPECT_NEAR(events[0].t, kLanding, 1e-6);  // the first landing, on y = 1
  // Event k of the cycle: even k lands (quarter k/2, at t1), odd k lifts off (end of the quarter).
  auto exact_event_time = [](int k) {
    return k % 2 == 0 ? k / 2 * kPeriod / 4 + kLanding : (k + 1) / 2 * kPeriod / 4;
  };
  for (size_t i = 0; i < c.iprc.samples.size(); ++i) {
    const IprcSample& s = c.iprc.samples[i];
    double t = s.t;
    if (s.event >= 0) {
      // Both sides of an event: the closed form just before or after the exact event time.
      const bool before = i + 1 < c.iprc.samples.size() && c.iprc.samples[i + 1].t == s.t &&
                          c.iprc.samples[i + 1].event == s.event;
      t = exact_event_time(s.event) + (before ? -1e-12 : 1e-12);
    } else {
      // Event times are located to ~1e-8: a sample that close to one could be on either side.
      bool near_event = false;
      for (const Event& e : events) near_event |= std::abs(e.t - s.t) < 1e-6;
      if (near_event) continue;
    }
    if (t >= kPeriod) t -= kPeriod;  // just after the liftoff at T is phase 0+
    t = std::max(t, 0.0);
    const Vector exact = SquareWallsIprc(t);
    EXPECT_LT((s.z - exact).cwiseAbs().maxCoeff(), 1e-6)
        << "t = " << s.t << " z = " << s.z.transpose();
  }
}

TEST(ClosedFormIprc, SquareWallsLiftoffJump) {
  const Computed c = ComputeCycle("square-walls", 50);
  ASSERT_TRUE(c.cycle.ok());
  // The last two samples: both sides of the liftoff from x = 1 at t = T (phase zero).
  const auto& samples = c.iprc.samples;
  ASSERT_GE(samples.size(), 2u);
  const IprcSample& before = samples[samples.size() - 2];
  const IprcSample& after = samples.back();
  ASSERT_EQ(before.t, after.t);
  EXPECT_NEAR(before.z[0], 0.0, 1e-12);  // sliding: the normal component is exactly zero
  EXPECT_NEAR(before.z[1], 0.961538461538, 1e-6);
  EXPECT_NEAR(after.z[0], -0.945644570322, 1e-6);
  EXPECT_NEAR(after.z[1], 0.961538461538, 1e-6);
}

// --- Invariants, for every built-in model. ---

class IprcInvariants : public ::testing::TestWithParam<std::string> {};

TEST_P(IprcInvariants, InitialValueIsTheNormalisedLeftEigenvectorAndZDotFIsOne) {
  const Computed c = ComputeCycle(GetParam(), 60);
  ASSERT_TRUE(c.cycle.ok());
  const Vector& z0 = c.iprc.z0;
  // Left eigenvector for the multiplier 1: M^T z0 = z0 (to the monodromy's accuracy).
  EXPECT_LT((c.cycle.monodromy.transpose() * z0 - z0).norm(), 1e-6 * z0.norm());
  ActiveField active(*c.model);
  Vector f(c.model->num_states());
  active.Field(c.cycle.discrete0, c.cycle.x0.data(), f.data());
  EXPECT_NEAR(z0.dot(f), 1.0, 1e-12);  // imposed exactly
  // Conserved along the sweep and across every jump: the reported diagnostics are small...
  EXPECT_LT(c.iprc.max_normalization_error, 1e-6);
  EXPECT_LT(c.iprc.periodicity_error, 1e-6);
  // ... and honest: recompute z . F at the interior samples from the stored cycle.
  const Trajectory& tr = c.cycle.trajectory;
  Vector x(c.model->num_states());
  for (const IprcSample& s : c.iprc.samples) {
    if (s.event >= 0 || s.t <= 0) continue;
    for (const Segment& seg : tr.segments) {
      if (s.t <= seg.t_begin || s.t >= seg.t_end) continue;
      tr.dense.Evaluate(tr.dense.FindPiece(s.t, seg.first_piece, seg.end_piece), s.t, x.data());
      active.Field(seg.discrete, x.data(), f.data());
      EXPECT_NEAR(s.z.dot(f), 1.0, 1e-6) << "t = " << s.t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, IprcInvariants,
                         ::testing::Values("stuart-landau", "square-walls", "sns-hip"));

TEST(IprcOptions, BadPhaseCountIsRejected) {
  IprcOptions options;
  options.phases = 0;
  EXPECT_THROW(options.Validate(), InputError);
}

}  // namespace
}  // namespace nsprc
