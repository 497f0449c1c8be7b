// The acceptance for sns-hip: dT/dp by the adjoint against central finite differences of
// the period, including parameters that move a switching surface (theta_flx) or a wall (I_max),
// and the iSRC against the finite-difference shape.

#include <gtest/gtest.h>

#include <cmath>

#include "models/registry.h"
#include "nsprc/prc/finite_difference_sensitivity.h"
#include "nsprc/prc/period_sensitivity.h"
#include "nsprc/prc/shape_agreement.h"
#include "nsprc/prc/shape_response.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

class SnsHipSensitivity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    c_ = new testing::ComputedCycle(testing::ComputeCycle("sns-hip"));
  }
  static void TearDownTestSuite() { delete c_; }
  void SetUp() override { ASSERT_TRUE(c_->cycle.ok()) << c_->cycle.message; }
  static testing::ComputedCycle* c_;
};
testing::ComputedCycle* SnsHipSensitivity::c_ = nullptr;

const char* const kParameters[] = {"gfb", "tau_ext", "Kt", "theta_flx", "I_max"};

TEST_F(SnsHipSensitivity, PeriodMatchesFiniteDifferences) {
  std::vector<int> indices;
  for (const char* name : kParameters) indices.push_back(ParameterIndexOrThrow(*c_->model, name));
  const PeriodSensitivities s =
      ComputePeriodSensitivities(*c_->model, c_->cycle, c_->iprc, indices);
  for (size_t i = 0; i < indices.size(); ++i) {
    const FiniteDifferenceSensitivity fd =
        FiniteDifferenceSensitivityOf(*c_->model, c_->cycle, indices[i], {});
    ASSERT_TRUE(fd.ok()) << fd.message;
    const PeriodSensitivity& e = s.entries[i];
    EXPECT_NEAR(e.dT_dp, fd.dT_dp, 1e-4 * std::abs(fd.dT_dp))
        << kParameters[i] << ": integral " << e.integral << ", events " << e.event_terms;
  }
}

TEST_F(SnsHipSensitivity, ShapeMatchesFiniteDifferences) {
  const double window = 1e-3 * c_->cycle.period;
  for (const char* name : kParameters) {
    SCOPED_TRACE(name);
    const int p = ParameterIndexOrThrow(*c_->model, name);
    const ShapeResponse r = ComputeShapeResponse(*c_->model, c_->cycle, c_->iprc, p);
    const FiniteDifferenceSensitivity fd = FiniteDifferenceSensitivityOf(
        *c_->model, c_->cycle, p, ShapeTimesAwayFromEvents(c_->cycle, r, window));
    ASSERT_TRUE(fd.ok()) << fd.message;
    const ShapeAgreement agreement = CompareShapes(c_->cycle, r, fd, window);
    for (int i = 0; i < c_->model->num_states(); ++i) {
      const ShapeComponentAgreement& a = agreement.components[i];
      EXPECT_LE(a.max_difference, 1e-3 * a.max_abs_gamma1)
          << "state " << c_->model->spec().states[i].name;
    }
  }
}

}  // namespace
}  // namespace nsprc
