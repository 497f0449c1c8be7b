// The SNS hip with Coulomb friction (friction=omega) sticks where a turnaround comes while the motor
// torque is below the static friction. With the paper's inertia the current has long reversed
// when omega reaches zero, and the hip never sticks; with a light limb (J = 0.001 kg m^2, which
// follows the torque within a millisecond) it sticks at both turnarounds, for about 0.5 ms, while
// the current passes through +-tau_ext/Kt. A sweep of J goes through the onset of sticking with
// the Filippov rule, and at one sticking point the iPRC agrees with the brute force.

#include <gtest/gtest.h>

#include <algorithm>

#include "models/registry.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/bruteforce_iprc.h"
#include "nsprc/prc/iprc_agreement.h"
#include "nsprc/prc/parameter_sweep.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {
namespace {

std::unique_ptr<HybridModel> StickyHip(double inertia) {
  auto model = MakeBuiltinModel("sns-hip");
  model->SetChoice("friction", "omega");
  model->SetParameter("J", inertia);
  return model;
}

int Count(const LimitCycle& cycle, EventKind kind) {
  int count = 0;
  for (const Event& e : cycle.trajectory.events) count += e.kind == kind;
  return count;
}

TEST(SnsHipSticking, ALightLimbSticksAtBothTurnarounds) {
  const auto model = StickyHip(0.001);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  EXPECT_EQ(Count(cycle, EventKind::kSurfaceEntry), 2);
  EXPECT_EQ(Count(cycle, EventKind::kSurfaceExit), 2);
  EXPECT_TRUE(cycle.SlidesAlongASurface());
  const Iprc iprc = ComputeIprc(*model, cycle, IprcOptions{});
  ASSERT_TRUE(iprc.ok()) << iprc.message;
  EXPECT_LT(iprc.max_sliding_constraint, 1e-9);

  BruteForceOptions options;
  options.phases = 40;
  options.eps_rel = 1e-4;
  options.central = true;
  const BruteForceIprc bruteforce = ComputeBruteForceIprc(*model, cycle, options);
  EXPECT_EQ(bruteforce.failed, 0) << bruteforce.first_failure;
  IprcOptions at_phases;
  at_phases.phases = options.phases;
  const IprcAgreement agreement =
      CompareIprcs(cycle, ComputeIprc(*model, cycle, at_phases), bruteforce, 1e-3 * cycle.period);
  EXPECT_GT(agreement.phases_compared, 30);
  // Brute-force scatter of about 1% (omega's z is small against the shift's resolution).
  EXPECT_LT(agreement.worst, 2e-2);
}

// The paper's literal start, at rest with no current: with Coulomb friction the hip sticks at
// omega = 0 until Kt I exceeds tau_ext, then breaks away (with sign(theta) it is a status).
TEST(SnsHipSticking, FromRestWithNoCurrentTheHipSticksUntilBreakaway) {
  auto model = StickyHip(0.444);
  Vector x0 = model->InitialState();
  x0[0] = 0.0;  // I
  const SimulationResult r = Simulate(*model, x0, 0.0, 5.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& events = r.trajectory.events;
  const auto exit = std::find_if(events.begin(), events.end(), [](const Event& e) {
    return e.kind == EventKind::kSurfaceExit;
  });
  ASSERT_NE(exit, events.end());
  EXPECT_NEAR(exit->x[0], model->parameter("tau_ext") / model->parameter("Kt"), 1e-6);
  EXPECT_LT(exit->t, 0.1);  // about 0.05 ms
}

TEST(SnsHipSticking, ASweepOfTheInertiaGoesThroughTheOnsetOfSticking) {
  const auto model = StickyHip(0.444);
  SweepOptions options;
  options.axes.push_back(SweepAxis::Listed("J", {0.444, 0.01, 0.003, 0.001, 0.0003}));
  options.iprc.phases = 20;
  const ParameterSweep sweep = RunParameterSweep(*model, options);
  ASSERT_EQ(sweep.points.size(), 5u);
  for (const SweepPoint& p : sweep.points) {
    EXPECT_EQ(p.status, SweepStatus::kOk) << "J = " << p.values[0] << ": " << p.message;
  }
  // No sticking with the paper's inertia, sticking with the lightest.
  EXPECT_EQ(sweep.points.front().rhythm.find("sliding on"), std::string::npos)
      << sweep.points.front().rhythm;
  EXPECT_NE(sweep.points.back().rhythm.find("sliding on friction sign"), std::string::npos)
      << sweep.points.back().rhythm;
}

}  // namespace
}  // namespace nsprc
