// States near 1e-8 and slow landings on hard walls, at the default accuracy: each state's own
// absolute tolerance, and a landing test that asks only for the sign of an affine wall's rate.

#include <gtest/gtest.h>

#include <cmath>

#include "nsprc/model/active_field.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/sim/simulate.h"
#include "orbit/small_states_models.h"

namespace nsprc {
namespace {

using testing::SlowSquare;
using testing::SlowSquareCycle;

// The uncertainty of a landing's rate n . F as the integrator computes it (method.md, Events).
double RateUncertainty(const HybridModel& model, const Event& e, const Accuracy& a) {
  const int n = model.num_states();
  const std::vector<double> atol = StateAbsoluteTolerances(model.spec(), a);
  Matrix jacobian(n, n);
  model.FreeJacobian(e.before, e.x.data(), jacobian.data());
  Vector free(n);
  model.FreeField(e.before, e.x.data(), free.data());
  double u = 0;
  for (int i = 0; i < n; ++i) {
    double error = a.rtol * std::abs(free[i]);
    for (int k = 0; k < n; ++k) {
      error += std::abs(jacobian(i, k)) * (a.rtol * std::abs(e.x[k]) + atol[k]);
    }
    u += std::abs(e.normal[i]) * error;
  }
  return u;
}

TEST(SmallStates, PerStateToleranceIsUsedWhereGiven) {
  const AutoDiffModel<SlowSquare<true>> small;
  const std::vector<double> atol = StateAbsoluteTolerances(small.spec(), Accuracy{});
  EXPECT_EQ(atol, (std::vector<double>{1e-18, 1e-18}));
  const AutoDiffModel<SlowSquare<true, false>> unit;
  EXPECT_EQ(StateAbsoluteTolerances(unit.spec(), Accuracy{}),
            (std::vector<double>{1e-10, 1e-10}));
}

TEST(SmallStates, ClosedFormReproducesTheSpecification) {
  const SlowSquareCycle exact;  // guards the formula: method.md's values to their 14 digits
  EXPECT_NEAR(exact.t1(), 0.79373167047037, 1e-13);
  EXPECT_NEAR(exact.landing_x(), 0.65469560881530, 1e-13);
  EXPECT_NEAR(exact.period(), 6.76618295818624, 1e-13);
}

// States near 1e-8 with the default absolute tolerance 1e-10: every landing's rate (about 8.5e-9)
// is below the crossing rule's GrazingMargin (1e5) times its uncertainty (about 1.2e-10), which
// refused it; it is transversal, and it slides.
TEST(SmallStates, SlowLandingsOnAffineWallsAreAccepted) {
  const AutoDiffModel<SlowSquare<true, false>> model;
  const SlowSquareCycle exact;
  const double scale = SlowSquare<true, false>::kScale;
  const Accuracy accuracy;
  const SimulationResult r = Simulate(model, model.InitialState(), 0.0, 2 * exact.period());
  ASSERT_TRUE(r.ok()) << r.message;
  int landings = 0;
  for (const Event& e : r.trajectory.events) {
    if (e.kind != EventKind::kLanding) continue;
    ++landings;
    Vector free(2);
    model.FreeField(e.before, e.x.data(), free.data());
    const double rate = std::abs(e.normal.dot(free));
    // The exact rate at scale 1, times the scale, to a few percent only: atol = 1e-10 is 1% of
    // the state, and the error builds up over the turn (measured 3%); hence per-state tolerances.
    EXPECT_NEAR(rate, scale * (exact.w * exact.landing_x() + exact.a), 5e-2 * scale);
    const double uncertainty = RateUncertainty(model, e, accuracy);
    EXPECT_LT(rate, accuracy.GrazingMargin() * uncertainty);
    EXPECT_GT(rate, accuracy.LandingMargin() * uncertainty);
  }
  EXPECT_GE(landings, 7);  // four per period, the first after a quarter turn
}

// The same cycle at scale 1e-8 with per-state tolerances of 1e-18 behaves as the unit one at the
// default accuracy: the same period, the same multipliers, an iPRC 1e8 times the unit one.
TEST(SmallStates, StatesNear1e8WorkAtTheDefaultAccuracy) {
  const AutoDiffModel<SlowSquare<true>> small;
  const AutoDiffModel<SlowSquare<false>> unit;
  const SlowSquareCycle exact;
  const double scale = SlowSquare<true>::kScale;
  const LimitCycle cycle = FindLimitCycle(small, small.InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  EXPECT_NEAR(cycle.period, exact.period(), 1e-8 * exact.period());
  EXPECT_LT(cycle.closure_residual, Accuracy{}.ReturnTolerance());
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-7);  // as square-walls at scale 1
  ASSERT_EQ(cycle.trajectory.events.size(), 8u);
  EXPECT_NEAR(cycle.x0[1], scale * exact.a / exact.w, 1e-8 * scale);  // the liftoff point

  const LimitCycle unit_cycle = FindLimitCycle(unit, unit.InitialState());
  ASSERT_EQ(unit_cycle.status, CycleStatus::kOk) << unit_cycle.message;
  IprcOptions options;
  options.phases = 37;  // no phase on an event: liftoffs are at multiples of T / 4
  const Iprc z = ComputeIprc(small, cycle, options);
  const Iprc z_unit = ComputeIprc(unit, unit_cycle, options);
  EXPECT_NEAR(unit_cycle.period, cycle.period, 1e-8 * exact.period());
  ASSERT_TRUE(z.ok()) << z.message;
  ASSERT_TRUE(z_unit.ok()) << z_unit.message;
  ASSERT_EQ(z.samples.size(), z_unit.samples.size());
  for (size_t i = 0; i < z.samples.size(); ++i) {
    if (z.samples[i].event >= 0) continue;  // event times differ by their location error
    bool near_event = false;  // z jumps at events: a sample that close could be on either side
    for (const Event& e : cycle.trajectory.events) near_event |= std::abs(e.t - z.samples[i].t) < 1e-6;
    if (near_event) continue;
    // Both are integrated to rtol = 1e-10 with the same relative tolerances; 1e-6 is the
    // iPRC tests' accuracy for sliding cycles (square-walls), as close to an event as 1e-5.
    const Vector unit_z = z_unit.samples[i].z / scale;
    EXPECT_LT((z.samples[i].z - unit_z).norm(), 1e-6 * unit_z.norm()) << "t = " << z.samples[i].t;
  }
}

}  // namespace
}  // namespace nsprc
