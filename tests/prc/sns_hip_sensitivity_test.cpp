// The acceptance for sns-hip: dT/dp by the adjoint against central finite differences of
// the period, including parameters that move a switching surface (theta_flx) or a wall (I_max),
// and the iSRC against the finite-difference shape.

#include <gtest/gtest.h>

#include <cmath>

#include "models/registry.h"
#include "nsprc/prc/finite_difference_sensitivity.h"
#include "nsprc/prc/period_sensitivity.h"
#include "nsprc/prc/shape_response.h"

namespace nsprc {
namespace {

class SnsHipSensitivity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = MakeModel("sns-hip").release();
    cycle_ = new LimitCycle(FindLimitCycle(*model_, model_->InitialState()));
    ASSERT_TRUE(cycle_->ok()) << cycle_->message;
    iprc_ = new Iprc(ComputeIprc(*model_, *cycle_));
  }
  static void TearDownTestSuite() {
    delete iprc_;
    delete cycle_;
    delete model_;
  }
  static HybridModel* model_;
  static LimitCycle* cycle_;
  static Iprc* iprc_;
};
HybridModel* SnsHipSensitivity::model_ = nullptr;
LimitCycle* SnsHipSensitivity::cycle_ = nullptr;
Iprc* SnsHipSensitivity::iprc_ = nullptr;

const char* const kParameters[] = {"gfb", "tau_ext", "Kt", "theta_flx", "I_max"};

TEST_F(SnsHipSensitivity, PeriodMatchesFiniteDifferences) {
  std::vector<int> indices;
  for (const char* name : kParameters) indices.push_back(ParameterIndexOrThrow(*model_, name));
  const PeriodSensitivities s = ComputePeriodSensitivities(*model_, *cycle_, *iprc_, indices);
  for (size_t i = 0; i < indices.size(); ++i) {
    const FiniteDifferenceSensitivity fd =
        FiniteDifferenceSensitivityOf(*model_, *cycle_, indices[i], {});
    ASSERT_TRUE(fd.ok()) << fd.message;
    const PeriodSensitivity& e = s.entries[i];
    EXPECT_NEAR(e.dT_dp, fd.dT_dp, 1e-4 * std::abs(fd.dT_dp))
        << kParameters[i] << ": integral " << e.integral << ", events " << e.event_terms;
  }
}

TEST_F(SnsHipSensitivity, ShapeMatchesFiniteDifferences) {
  const double window = 1e-3 * cycle_->period;
  for (const char* name : kParameters) {
    SCOPED_TRACE(name);
    const int p = ParameterIndexOrThrow(*model_, name);
    const ShapeResponse r = ComputeShapeResponse(*model_, *cycle_, *iprc_, p);
    std::vector<double> times;
    std::vector<const ShapeSample*> compared;
    for (const ShapeSample& s : r.samples) {
      bool near_event = s.event >= 0;
      for (const Event& e : cycle_->trajectory.events) near_event |= std::abs(e.t - s.t) < window;
      if (near_event) continue;
      times.push_back(s.t);
      compared.push_back(&s);
    }
    const FiniteDifferenceSensitivity fd = FiniteDifferenceSensitivityOf(*model_, *cycle_, p, times);
    ASSERT_TRUE(fd.ok()) << fd.message;
    for (int i = 0; i < model_->num_states(); ++i) {
      double max_abs = 0.0, max_diff = 0.0;
      for (const ShapeSample& s : r.samples) max_abs = std::max(max_abs, std::abs(s.gamma1[i]));
      for (size_t k = 0; k < times.size(); ++k) {
        max_diff = std::max(max_diff, std::abs(compared[k]->gamma1[i] - fd.gamma1[k][i]));
      }
      EXPECT_LE(max_diff, 1e-3 * max_abs) << "state " << model_->spec().states[i].name;
    }
  }
}

}  // namespace
}  // namespace nsprc
