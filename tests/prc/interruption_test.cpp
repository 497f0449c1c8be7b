// Interrupted from the progress callback: the brute force and the sweep stop early, keep what is
// done exactly as an uninterrupted run computes it, and mark the rest.

#include <gtest/gtest.h>

#include <cmath>

#include "nsprc/prc/bruteforce_iprc.h"
#include "nsprc/prc/parallel_for.h"
#include "nsprc/prc/parameter_sweep.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

TEST(Interruption, TheBruteForceKeepsThePhasesDone) {
  const testing::ComputedCycle c = testing::ComputeCycle("stuart-landau", 0);
  BruteForceOptions options;
  options.phases = 12;
  options.threads = 1;  // one worker: exactly the first phases are done
  const BruteForceIprc whole = ComputeBruteForceIprc(*c.model, c.cycle, options);
  const BruteForceIprc part = ComputeBruteForceIprc(
      *c.model, c.cycle, options, [](int done, int) {
        if (done == 5) throw Interrupted{};
      });
  EXPECT_FALSE(whole.interrupted);
  EXPECT_EQ(whole.StatusCode(), std::string("ok"));
  ASSERT_TRUE(part.interrupted);
  EXPECT_EQ(part.StatusCode(), std::string("interrupted"));
  EXPECT_EQ(part.phases_done, 5);
  ASSERT_EQ(part.samples.size(), 12u);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(part.samples[j].t, whole.samples[j].t);
    EXPECT_EQ(whole.samples[j].StatusCode(), std::string("ok")) << j;
    EXPECT_EQ(part.samples[j].StatusCode(), std::string(j < 5 ? "ok" : "not_computed")) << j;
    if (j < 5) {
      EXPECT_EQ(part.samples[j].z, whole.samples[j].z) << j;  // the same numbers, bit for bit
    } else {
      EXPECT_TRUE(part.samples[j].z.array().isNaN().all()) << j;
    }
  }
  EXPECT_LT(part.simulations, whole.simulations);
}

TEST(Interruption, TheSweepKeepsThePointsDone) {
  const auto model = MakeBuiltinModel("stuart-landau");
  SweepOptions options;
  options.axes = {ParseSweepAxis("w=1.5:3:8")};
  options.iprc.phases = 10;
  options.threads = 1;
  const ParameterSweep part = RunParameterSweep(*model, options, [](const SweepPoint&, int done, int) {
    if (done == 3) throw Interrupted{};
  });
  ASSERT_TRUE(part.interrupted);
  EXPECT_EQ(part.Count(SweepStatus::kInterrupted), 5);
  for (int j = 0; j < 8; ++j) {
    EXPECT_EQ(part.points[j].index, j);
    EXPECT_EQ(part.points[j].values.size(), 1u);  // its grid values, even if not computed
    EXPECT_EQ(part.points[j].status == SweepStatus::kInterrupted, j >= 3) << j;
  }
  EXPECT_EQ(std::string(ToString(SweepStatus::kInterrupted)), "interrupted");
}

}  // namespace
}  // namespace nsprc
