// The brute force's early stop: each perturbed run lasts until its phase shift has settled to
// the tolerance and no longer, says so when it has not, and gives the same numbers whatever the
// thread count and whatever the workers measured before.

#include <gtest/gtest.h>

#include <string>

#include "nsprc/prc/bruteforce_iprc.h"
#include "prc/closed_forms.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

// Stuart-Landau turning fast (w - b = 119): the radial perturbation shrinks only by 0.9 per
// period (multiplier exp(-2 T)), and with b = 1 it shifts the phase, so the shift takes many
// periods to settle.
struct SlowlyContracting : ::testing::Test {
  void SetUp() override {
    model = MakeBuiltinModel("stuart-landau");
    model->SetParameter("w", 120.0);
    model->SetParameter("b", 1.0);
    cycle = FindLimitCycle(*model, model->InitialState());
    ASSERT_TRUE(cycle.ok()) << cycle.message;
    options.phases = 4;
    options.eps_rel = 1e-4;
    options.central = true;
  }
  std::unique_ptr<HybridModel> model;
  LimitCycle cycle;
  BruteForceOptions options;
};

TEST_F(SlowlyContracting, TooFewPeriodsLeaveTheShiftUnsettled) {
  options.settle_periods = 10;  // 0.9^10: a third of the perturbation is left
  const BruteForceIprc bf = ComputeBruteForceIprc(*model, cycle, options);
  // At these phases (angles 0, 90, 180, 270 degrees) one of x, y is radial, and the other
  // moves the state along the cycle: a pure phase shift, settled at once.
  EXPECT_EQ(bf.unsettled, 4);
  for (const BruteForceSample& s : bf.samples) EXPECT_STREQ(s.StatusCode(), "unsettled");
}

// The shift stops where the decay predicts at most ReturnTolerance x T left, not where two
// readings a period apart agree to it: that would leave 0.9 / (1 - 0.9) = 9 times more.
TEST_F(SlowlyContracting, SettledShiftsAreWithinTheTolerance) {
  options.settle_periods = 400;
  const BruteForceIprc bf = ComputeBruteForceIprc(*model, cycle, options);
  EXPECT_EQ(bf.unsettled, 0);
  const double tolerance = options.simulation.accuracy.ReturnTolerance() * cycle.period;
  const double w = model->parameter("w"), b = model->parameter("b");
  for (const BruteForceSample& s : bf.samples) {
    EXPECT_STREQ(s.StatusCode(), "ok");
    const Vector exact = testing::StuartLandauIprc(w, b, s.t);
    for (int i = 0; i < 2; ++i) {
      // Central: each shift within the tolerance, their difference over 2 eps. 20% for the
      // decay's departure from its linearisation at a finite eps; eps^2 and the integration
      // error are far below.
      EXPECT_LT(std::abs(s.z[i] - exact[i]), 1.2 * tolerance / bf.eps[i]) << "t = " << s.t;
    }
  }
}

using OnCycle = nsprc::testing::ComputedCycle;

BruteForceOptions FewPhases(int phases, int threads) {
  BruteForceOptions o;  // Fitzpatrick et al.'s: one-sided, eps = 1e-2
  o.phases = phases;
  o.threads = threads;
  return o;
}

// sns-hip contracts by 3.3e-3 per period: most shifts are settled a period after the
// perturbation, the slowest (the sodium inactivations') in two. Waiting for two returns to the
// section that agree took 2.7 periods per run.
TEST(BruteForceSettling, SnsHipRunsStopOnceTheirShiftHasSettled) {
  const OnCycle s = nsprc::testing::ComputeCycle("sns-hip", 0);
  ASSERT_TRUE(s.cycle.ok());
  const BruteForceIprc bf = ComputeBruteForceIprc(*s.model, s.cycle, FewPhases(5, 1));
  EXPECT_EQ(bf.failed, 0) << bf.first_failure;
  EXPECT_EQ(bf.unsettled, 0);
  EXPECT_EQ(bf.simulations, 5 * 8);
  EXPECT_LT(bf.periods_integrated / bf.simulations, 1.6);
}

TEST(BruteForceSettling, SameNumbersWithOneAndTwoThreads) {
  const OnCycle s = nsprc::testing::ComputeCycle("sns-hip", 0);
  ASSERT_TRUE(s.cycle.ok());
  const BruteForceIprc one = ComputeBruteForceIprc(*s.model, s.cycle, FewPhases(4, 1));
  const BruteForceIprc two = ComputeBruteForceIprc(*s.model, s.cycle, FewPhases(4, 2));
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  EXPECT_EQ(one.simulations, two.simulations);
  EXPECT_EQ(one.unsettled, two.unsettled);
  EXPECT_EQ(one.counters.steps, two.counters.steps);
  EXPECT_EQ(one.periods_integrated, two.periods_integrated);  // summed in phase order
  ASSERT_EQ(one.samples.size(), two.samples.size());
  for (size_t j = 0; j < one.samples.size(); ++j) {
    EXPECT_EQ(one.samples[j].side, two.samples[j].side);
    EXPECT_EQ(one.samples[j].settled, two.samples[j].settled);
    for (int i = 0; i < s.model->num_states(); ++i) {
      EXPECT_EQ(one.samples[j].z[i], two.samples[j].z[i]) << "phase " << j << " state " << i;
    }
  }
}

// A worker's integrators are reused from phase to phase: what they measured before must not
// show. Phases 0 and T/2 measured alone, and after T/4 and 3T/4 on the same worker.
TEST(BruteForceSettling, APhaseDoesNotDependOnThePhasesMeasuredBeforeIt) {
  const OnCycle s = nsprc::testing::ComputeCycle("sns-hip", 0);
  ASSERT_TRUE(s.cycle.ok());
  const BruteForceIprc two = ComputeBruteForceIprc(*s.model, s.cycle, FewPhases(2, 1));
  const BruteForceIprc four = ComputeBruteForceIprc(*s.model, s.cycle, FewPhases(4, 1));
  for (int j = 0; j < 2; ++j) {
    ASSERT_EQ(two.samples[j].t, four.samples[2 * j].t);
    for (int i = 0; i < s.model->num_states(); ++i) {
      EXPECT_EQ(two.samples[j].z[i], four.samples[2 * j].z[i]) << "phase " << j << " state " << i;
    }
  }
}

}  // namespace
}  // namespace nsprc
