// The iPRC of a cycle whose phase reference is its own jump surface, against its closed form, and
// the normalization check that makes an iPRC not ok when z . F = 1 fails.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "models/registry.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "orbit/cycle_test_models.h"

namespace nsprc {
namespace {

using testing::FociCycle;
using testing::SwitchedFoci;

// Every sample against the closed form of cycle_test_models.h, both sides of both crossings
// included (the crossing at T, the phase reference, is phase 0 seen from before).
void ExpectFociIprc(const Accuracy& accuracy, double tolerance) {
  const AutoDiffModel<SwitchedFoci> model;
  const FociCycle exact;
  CycleOptions cycle_options;
  cycle_options.simulation.accuracy = accuracy;
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState(), cycle_options);
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  ASSERT_EQ(cycle.trajectory.events.size(), 2u);  // x = 0 crossed down at t1, up at T
  IprcOptions options;
  options.accuracy = accuracy;
  options.phases = 100;
  const Iprc iprc = ComputeIprc(model, cycle, options);
  ASSERT_TRUE(iprc.ok()) << iprc.message;
  EXPECT_TRUE(iprc.normalization_ok());
  double worst = 0;
  for (size_t i = 0; i < iprc.samples.size(); ++i) {
    const IprcSample& s = iprc.samples[i];
    double t = s.t;
    if (s.event >= 0) {
      // The side before the event comes first; evaluate the closed form just off the exact time.
      const bool before = i + 1 < iprc.samples.size() && iprc.samples[i + 1].event == s.event;
      const double t_exact = s.event == 0 ? exact.t1() : exact.period();
      t = before ? t_exact - 1e-13 : (s.event == 0 ? t_exact + 1e-13 : 1e-13);
    }
    const double error = (s.z - exact.Iprc(t)).norm() / exact.Iprc(t).norm();
    worst = std::max(worst, error);
    EXPECT_LT(error, tolerance) << "t = " << s.t << " z = " << s.z.transpose();
  }
  EXPECT_GT(worst, 0.0);
}

// At rtol = 1e-12 the integration's own error (about 100 rtol over a period) is far below the
// issue's acceptance of 1e-8; a Newton step paired with the wrong side of the jump left errors
// of 4e-7 at the default accuracy.
TEST(IprcStatus, JumpSurfaceReferenceMatchesTheClosedFormTo1e8) {
  ExpectFociIprc(Accuracy{1e-12, 1e-12}, 1e-8);
}

// At the default rtol = 1e-10: the closed form to the integration's global error, about 100 rtol,
// carried into the cycle's radius divided by 1 - q (q = 0.53), with a factor 2 of room.
TEST(IprcStatus, JumpSurfaceReferenceMatchesTheClosedFormAtTheDefaultAccuracy) {
  ExpectFociIprc(Accuracy{}, 5e-8);
}

// z . F is conserved along the adjoint and across every jump, so it checks the cycle handed in:
// the Stuart-Landau cycle with x0 moved along its section by 1e-3 (no longer the start of its own
// trajectory) gives an iPRC that is not ok, its error reported against its tolerance; the
// cycle as found passes.
TEST(IprcStatus, AnIprcThatIsNotNormalisedIsNotOk) {
  auto model = MakeBuiltinModel("stuart-landau");
  LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  const Iprc good = ComputeIprc(*model, cycle);
  ASSERT_TRUE(good.ok()) << good.message;
  EXPECT_STREQ(good.code(), "ok");
  EXPECT_EQ(good.normalization_tolerance, Accuracy{}.InvariantTolerance());
  EXPECT_LT(good.max_normalization_error, good.normalization_tolerance);

  cycle.x0[0] += 1e-3;
  const Iprc bad = ComputeIprc(*model, cycle);
  EXPECT_EQ(bad.status, LinearFlowStatus::kOk);  // the sweep itself completed
  EXPECT_FALSE(bad.normalization_ok());
  EXPECT_FALSE(bad.ok());
  EXPECT_STREQ(bad.code(), "normalization_failed");
  // F changes by about 1e-3 relative over a move of 1e-3 on the unit circle.
  EXPECT_GT(bad.max_normalization_error, 1e-4);
  EXPECT_NE(bad.message.find("max |z . F - 1|"), std::string::npos) << bad.message;
  EXPECT_FALSE(bad.samples.empty());  // what was computed is kept
}

}  // namespace
}  // namespace nsprc
