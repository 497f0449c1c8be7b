// Period sensitivities and the iSRC against exact answers and against each other: the adjoint
// quadrature, the forward sweep, and finite differences of simulated cycles.

#include "nsprc/prc/period_sensitivity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "models/registry.h"
#include "nsprc/model/errors.h"
#include "nsprc/prc/finite_difference_sensitivity.h"
#include "nsprc/prc/shape_agreement.h"
#include "nsprc/prc/shape_response.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

using Computed = nsprc::testing::ComputedCycle;

Computed Compute(const std::string& name) { return nsprc::testing::ComputeCycle(name); }

std::vector<int> AllParameters(const HybridModel& model) {
  std::vector<int> all(model.num_parameters());
  for (int i = 0; i < model.num_parameters(); ++i) all[i] = i;
  return all;
}

TEST(PeriodSensitivity, StuartLandauIsExact) {
  const Computed c = Compute("stuart-landau");
  ASSERT_TRUE(c.cycle.ok());
  const double w = c.model->parameter("w"), b = c.model->parameter("b");
  const PeriodSensitivities s = ComputePeriodSensitivities(
      *c.model, c.cycle, c.iprc,
      {ParameterIndexOrThrow(*c.model, "w"), ParameterIndexOrThrow(*c.model, "b")});
  // T = 2 pi / (w - b).
  const double exact = 2 * std::numbers::pi / ((w - b) * (w - b));
  EXPECT_NEAR(s.entries[0].dT_dp, -exact, 1e-8 * exact);
  EXPECT_NEAR(s.entries[1].dT_dp, exact, 1e-8 * exact);
  EXPECT_EQ(s.entries[0].event_terms, 0.0);  // nothing moves the marker section
  EXPECT_LT(s.periodicity_error, 1e-7);
}

TEST(PeriodSensitivity, StuartLandauShapeDoesNotChange) {
  // The cycle is the unit circle for every w and b: in rescaled time gamma_1 = 0.
  const Computed c = Compute("stuart-landau");
  ASSERT_TRUE(c.cycle.ok());
  for (const char* name : {"w", "b"}) {
    const ShapeResponse r =
        ComputeShapeResponse(*c.model, c.cycle, c.iprc, ParameterIndexOrThrow(*c.model, name));
    for (const ShapeSample& s : r.samples) EXPECT_LT(s.gamma1.norm(), 1e-7) << name << " t " << s.t;
  }
}

TEST(PeriodSensitivity, SquareWallsMatchesTheClosedForm) {
  // (a, w) -> (a + e, w - e): dT/de = dT/da - dT/dw (method.md).
  const Computed c = Compute("square-walls");
  ASSERT_TRUE(c.cycle.ok());
  const PeriodSensitivities s = ComputePeriodSensitivities(*c.model, c.cycle, c.iprc, {0, 1});
  const double dT_de = s.entries[0].dT_dp - s.entries[1].dT_dp;
  EXPECT_NEAR(dT_de, 10.7842622131, 1e-6 * 10.7842622131);
}

TEST(PeriodSensitivity, ForwardSweepAgreesWithTheAdjoint) {
  for (const char* name : {"square-walls", "stuart-landau", "sns-hip"}) {
    SCOPED_TRACE(name);
    const Computed c = Compute(name);
    ASSERT_TRUE(c.cycle.ok());
    const PeriodSensitivities s =
        ComputePeriodSensitivities(*c.model, c.cycle, c.iprc, AllParameters(*c.model));
    double scale = 0.0;
    for (const auto& e : s.entries) scale = std::max(scale, std::abs(e.relative_effect));
    for (const auto& e : s.entries) {
      const ShapeResponse r = ComputeShapeResponse(*c.model, c.cycle, c.iprc, e.parameter);
      const double p = c.model->parameters()[e.parameter];
      // Compare as relative effects (p / T dT/dp), so parameters of any unit count alike.
      const double factor = p != 0.0 ? std::abs(p) / c.cycle.period : 1.0 / c.cycle.period;
      EXPECT_NEAR(r.dT_dp * factor, e.dT_dp * factor, 1e-7 * scale)
          << c.model->spec().parameters[e.parameter].name;
      EXPECT_LT(r.periodicity_error, 1e-6) << c.model->spec().parameters[e.parameter].name;
      EXPECT_LT(r.phase_condition_error, 1e-9) << c.model->spec().parameters[e.parameter].name;
    }
  }
}

// The iSRC against the central difference of two simulated cycles, away from events (where the
// finite difference straddles the shifted event time).
void ExpectShapeMatchesFiniteDifference(const Computed& c, const std::string& name, double window,
                                        double tolerance) {
  SCOPED_TRACE(name);
  const int p = ParameterIndexOrThrow(*c.model, name);
  const ShapeResponse r = ComputeShapeResponse(*c.model, c.cycle, c.iprc, p);
  const std::vector<double> times = ShapeTimesAwayFromEvents(c.cycle, r, window);
  ASSERT_GT(times.size(), r.samples.size() / 2);
  const FiniteDifferenceSensitivity fd = FiniteDifferenceSensitivityOf(*c.model, c.cycle, p, times);
  ASSERT_TRUE(fd.ok()) << fd.message;
  const ShapeAgreement agreement = CompareShapes(c.cycle, r, fd, window);
  for (int i = 0; i < c.model->num_states(); ++i) {
    const ShapeComponentAgreement& a = agreement.components[i];
    EXPECT_LE(a.max_difference, tolerance * a.max_abs_gamma1)
        << "state " << c.model->spec().states[i].name;
  }
}

TEST(ShapeResponse, SquareWallsMatchesFiniteDifferences) {
  const Computed c = Compute("square-walls");
  ASSERT_TRUE(c.cycle.ok());
  for (const char* name : {"a", "w"}) {
    ExpectShapeMatchesFiniteDifference(c, name, 1e-3 * c.cycle.period, 1e-3);
  }
}

TEST(PeriodSensitivity, UnknownParameterIsAnInputError) {
  const auto model = MakeBuiltinModel("square-walls");
  EXPECT_THROW(ParameterIndexOrThrow(*model, "nope"), InputError);
}

}  // namespace
}  // namespace nsprc
