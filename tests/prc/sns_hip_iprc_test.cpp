// The flagship model's iPRC: diagnostics, the jumps at the switching surfaces, and zero current
// sensitivity while the current slides along its limit.

#include <gtest/gtest.h>

#include "models/registry.h"
#include "models/sns_hip/sns_hip.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

class SnsHipIprc : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    c_ = new testing::ComputedCycle(testing::ComputeCycle("sns-hip"));
  }
  static void TearDownTestSuite() { delete c_; }
  static testing::ComputedCycle* c_;
};
testing::ComputedCycle* SnsHipIprc::c_ = nullptr;

TEST_F(SnsHipIprc, DiagnosticsMeetTheSpecification) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  EXPECT_NEAR(c_->cycle.period, 540.956, 0.01);
  EXPECT_LT(c_->iprc.max_normalization_error, 1e-6);
  EXPECT_LT(c_->iprc.periodicity_error, 1e-6);
  EXPECT_LT(c_->cycle.trivial_multiplier_error, 1e-6);
}

TEST_F(SnsHipIprc, JumpsAtTheFlexionExtensionAndFrictionSurfaces) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  const auto& samples = c_->iprc.samples;
  int jumps[sns_hip::kNumSurfaces] = {};
  for (size_t i = 0; i + 1 < samples.size(); ++i) {
    const IprcSample& before = samples[i];
    const IprcSample& after = samples[i + 1];
    if (before.event < 0 || after.event != before.event) continue;
    const Event& e = c_->cycle.trajectory.events[before.event];
    if (e.kind != EventKind::kCrossing) continue;
    const double jump = std::abs(after.z[sns_hip::kTheta] - before.z[sns_hip::kTheta]);
    if (e.index == sns_hip::kFlexion || e.index == sns_hip::kExtension ||
        e.index == sns_hip::kFrictionSign) {
      // The field jumps across these: z_theta jumps by a visible amount (ms/rad).
      EXPECT_GT(jump, 0.1) << c_->model->spec().surfaces[e.index].name << " at t = " << e.t;
      ++jumps[e.index];
    } else {
      // Kinks and the phase marker: continuous field, no jump.
      EXPECT_LT(jump, 1e-6 * std::abs(before.z[sns_hip::kTheta]) + 1e-9)
          << c_->model->spec().surfaces[e.index].name << " at t = " << e.t;
    }
    ++i;  // skip the after-side sample
  }
  EXPECT_EQ(jumps[sns_hip::kFlexion], 2);  // on and off once per cycle
  EXPECT_EQ(jumps[sns_hip::kExtension], 2);
  EXPECT_EQ(jumps[sns_hip::kFrictionSign], 2);  // theta = 0 crossed both ways
}

TEST_F(SnsHipIprc, CurrentComponentIsZeroWhileSliding) {
  ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message;
  int sliding_samples = 0;
  for (const IprcSample& s : c_->iprc.samples) {
    for (const Segment& seg : c_->cycle.trajectory.segments) {
      if (!seg.discrete.AnySliding() || s.t <= seg.t_begin || s.t >= seg.t_end) continue;
      EXPECT_EQ(s.z[sns_hip::kI], 0.0) << "t = " << s.t;  // projected exactly
      ++sliding_samples;
    }
  }
  EXPECT_GT(sliding_samples, 40);  // about 30% of the cycle slides along +-I_max
}

}  // namespace
}  // namespace nsprc
