// Every sweep along a stored cycle reports a stop as its result's status and message, naming the
// sweep and the segment, instead of throwing; the analyses carry those statuses on.

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "nsprc/prc/sensitivity_analysis.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

// CVODES refuses tolerances finer than double precision resolves (CV_TOO_MUCH_ACC) on the first
// step of any sweep: a failure reachable with valid options.
constexpr Accuracy kTooFine{1e-20, 1e-20};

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
  const testing::ComputedCycle c = testing::ComputeCycle("stuart-landau", 0);
  ASSERT_TRUE(c.cycle.ok());
  IprcOptions options;
  options.accuracy = kTooFine;
  const Iprc iprc = ComputeIprc(*c.model, c.cycle, options);
  EXPECT_FALSE(iprc.ok());
  EXPECT_EQ(iprc.status, LinearFlowStatus::kSolverFailure);
  const auto& segments = c.cycle.trajectory.segments;
  size_t last = segments.size();
  while (segments[last - 1].t_end == segments[last - 1].t_begin) --last;
  EXPECT_TRUE(Contains(iprc.message, "adjoint sweep stopped in segment " + std::to_string(last) +
                                         " of " + std::to_string(segments.size())))
      << iprc.message;
  EXPECT_TRUE(Contains(iprc.message, "CV_TOO_MUCH_ACC")) << iprc.message;
  // What is left of it cannot feed the period sensitivities: that would be a bug.
  EXPECT_THROW(ComputePeriodSensitivities(*c.model, c.cycle, iprc, {0}), std::logic_error);
}

TEST(LinearFlowStatus, PeriodSensitivityAndShapeSweepsThatStopAreTheirStatus) {
  const testing::ComputedCycle c = testing::ComputeCycle("stuart-landau");
  ASSERT_TRUE(c.iprc.ok()) << c.iprc.message;
  SensitivityOptions options;
  options.accuracy = kTooFine;
  const PeriodSensitivities periods =
      ComputePeriodSensitivities(*c.model, c.cycle, c.iprc, {0, 1}, options);
  EXPECT_EQ(periods.status, LinearFlowStatus::kSolverFailure);
  EXPECT_TRUE(periods.entries.empty());  // no number that could be mistaken for dT/dp
  EXPECT_TRUE(Contains(periods.message, "period sensitivity sweep stopped in segment"))
      << periods.message;

  // Forward: it stops in the first segment.
  const ShapeResponse shape = ComputeShapeResponse(*c.model, c.cycle, c.iprc, 0, options);
  EXPECT_EQ(shape.status, LinearFlowStatus::kSolverFailure);
  EXPECT_TRUE(shape.samples.empty());
  EXPECT_TRUE(Contains(shape.message, "shape response sweep stopped in segment 1 of"))
      << shape.message;
}

// The analysis records the iPRC's own status as its step's status and skips the steps that need
// z; Overall() names the step.
TEST(LinearFlowStatus, SensitivityAnalysisRecordsTheIprcStatus) {
  const testing::ComputedCycle c = testing::ComputeCycle("stuart-landau", 0);
  ASSERT_TRUE(c.cycle.ok());
  SensitivityRequest request;
  request.table = {0, 1};
  request.shapes = {0};
  request.options.accuracy = kTooFine;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*c.model, c.cycle, request);
  EXPECT_EQ(analysis.iprc_step.status, "solver_failure");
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
