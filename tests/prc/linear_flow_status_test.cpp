// Every sweep along a stored cycle reports a stop as its result's status and message, naming the
// sweep and the segment, instead of throwing; the analyses carry those statuses on.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "nsprc/prc/sensitivity_analysis.h"
#include "prc/computed_cycle.h"
#include "sim/test_models.h"

namespace nsprc {
namespace {

// The cycle of a model whose derivatives are not finite once `nan` is set (the field is not
// changed): every sweep along it stops on its first step, with valid options.
struct PoisonedCycle {
  std::unique_ptr<HybridModel> model = testing::Make<testing::NonFiniteJacobian>();
  LimitCycle cycle;
  Iprc iprc;  // at nan = 0
  PoisonedCycle() {
    cycle = FindLimitCycle(*model, model->InitialState());
    EXPECT_TRUE(cycle.ok()) << cycle.message;
    iprc = ComputeIprc(*model, cycle);
    EXPECT_TRUE(iprc.ok()) << iprc.message;
    model->SetParameter("nan", 1.0);
  }
};

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(LinearFlowStatus, CodesAreSnakeCase) {
  EXPECT_STREQ(ToString(LinearFlowStatus::kOk), "ok");
  EXPECT_STREQ(ToString(LinearFlowStatus::kNonFinite), "non_finite");
  EXPECT_STREQ(ToString(LinearFlowStatus::kSolverFailure), "solver_failure");
}

// The adjoint runs backward, so it stops in the cycle's last segment of nonzero length (the
// phase-reference event may end an empty one).
TEST(LinearFlowStatus, AdjointSweepThatStopsIsTheIprcStatus) {
  const PoisonedCycle c;
  const Iprc iprc = ComputeIprc(*c.model, c.cycle);
  EXPECT_FALSE(iprc.ok());
  EXPECT_EQ(iprc.status, LinearFlowStatus::kNonFinite);
  const auto& segments = c.cycle.trajectory.segments;
  size_t last = segments.size();
  while (segments[last - 1].t_end == segments[last - 1].t_begin) --last;
  EXPECT_TRUE(Contains(iprc.message, "adjoint sweep stopped in segment " + std::to_string(last) +
                                         " of " + std::to_string(segments.size())))
      << iprc.message;
  EXPECT_TRUE(Contains(iprc.message, "not finite")) << iprc.message;
  // What is left of it cannot feed the period sensitivities: that would be a bug.
  EXPECT_THROW(ComputePeriodSensitivities(*c.model, c.cycle, iprc, {0}), std::logic_error);
}

TEST(LinearFlowStatus, PeriodSensitivityAndShapeSweepsThatStopAreTheirStatus) {
  const PoisonedCycle c;
  const PeriodSensitivities periods = ComputePeriodSensitivities(*c.model, c.cycle, c.iprc, {0});
  EXPECT_EQ(periods.status, LinearFlowStatus::kNonFinite);
  EXPECT_TRUE(periods.entries.empty());  // no number that could be mistaken for dT/dp
  EXPECT_TRUE(Contains(periods.message, "period sensitivity sweep stopped in segment"))
      << periods.message;

  // Forward: it stops in the first segment.
  const ShapeResponse shape = ComputeShapeResponse(*c.model, c.cycle, c.iprc, 0);
  EXPECT_EQ(shape.status, LinearFlowStatus::kNonFinite);
  EXPECT_TRUE(shape.samples.empty());
  EXPECT_TRUE(Contains(shape.message, "shape response sweep stopped in segment 1 of"))
      << shape.message;
}

// The analysis records the iPRC's own status as its step's status and skips the steps that need
// z; Overall() names the step.
TEST(LinearFlowStatus, SensitivityAnalysisRecordsTheIprcStatus) {
  const PoisonedCycle c;
  SensitivityRequest request;
  request.table = {0};
  request.shapes = {0};
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*c.model, c.cycle, request);
  EXPECT_EQ(analysis.iprc_step.status, "non_finite");
  EXPECT_TRUE(Contains(analysis.iprc_step.message, "iPRC: adjoint sweep stopped in segment"))
      << analysis.iprc_step.message;
  EXPECT_TRUE(analysis.shapes.empty());
  EXPECT_EQ(analysis.PeriodOf(0), nullptr);
  const StepStatus overall = analysis.Overall();
  EXPECT_EQ(overall.status, "iprc_failed");
  EXPECT_EQ(overall.message, analysis.iprc_step.message);
}

}  // namespace
}  // namespace nsprc
