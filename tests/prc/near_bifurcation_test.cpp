// A cycle that contracts slowly, the twisted Stuart-Landau oscillator near its Hopf bifurcation:
// r' = r (m - r^2), theta' = w - b r^2, so T = 2 pi / (w - b m), the second multiplier is
// exp(-2 m T) and z = grad(theta - b ln r) / (w - b m).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "nsprc/model/format.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {
namespace {

constexpr double kW = 2.0, kB = 1.0;

struct NearHopf {
  LimitCycle cycle;
  Iprc iprc;
};

// Started on the cycle's radius, so that the transient's returns agree at once.
NearHopf Compute(double m) {
  const std::unique_ptr<HybridModel> model = ModelFromText(
      "format = \"nsprc-model 1\"\nname = \"near-hopf\"\nt_end = 5000\n"
      "state = [{ name = \"x\", init = \"sqrt(m)\" }, { name = \"y\", init = 0 }]\n"
      "[parameters]\nw = 2\nb = 1\nm = " + FormatNumber(m) + "\n"
      "[dynamics]\nequations = \"\"\"\nr2 = x^2 + y^2\n"
      "x' = m*x - w*y - r2*(x - b*y)\ny' = w*x + m*y - r2*(b*x + y)\n\"\"\"\n"
      "[phase]\nsurface = \"y\"\ndirection = \"rising\"\n",
      "near-hopf.toml");
  CycleOptions options;
  options.simulation.accuracy.atol = 1e-10 * std::sqrt(m);  // the states are of size sqrt(m)
  NearHopf out;
  out.cycle = FindLimitCycle(*model, model->InitialState(), options);
  if (out.cycle.ok()) {
    IprcOptions iprc_options;
    iprc_options.accuracy = options.simulation.accuracy;
    out.iprc = ComputeIprc(*model, out.cycle, iprc_options);
  }
  return out;
}

double WorstRelativeError(const NearHopf& c, double m) {
  const double r = std::sqrt(m), rate = kW - kB * m;
  double worst = 0.0, largest = 0.0;
  for (const IprcSample& s : c.iprc.samples) {
    const double x = r * std::cos(rate * s.t), y = r * std::sin(rate * s.t);
    const double zx = (-y - kB * x) / (m * rate), zy = (x - kB * y) / (m * rate);
    worst = std::max({worst, std::abs(s.z[0] - zx), std::abs(s.z[1] - zy)});
    largest = std::max({largest, std::abs(zx), std::abs(zy)});
  }
  return worst / largest;
}

// |mu| = 0.9937: the returns agree to 1e-9 at once, but the state is 1e-9 / 0.0063 from the
// cycle; Newton takes a step, and z is right to what its monodromy resolves.
TEST(NearHopfBifurcation, NewtonClosesWhatTheTransientsReturnsHide) {
  const NearHopf c = Compute(1e-3);
  ASSERT_TRUE(c.cycle.ok()) << c.cycle.message;
  EXPECT_GE(c.cycle.newton_iterations, 1);
  const double period = 2 * std::numbers::pi / (kW - kB * 1e-3);
  EXPECT_NEAR(c.cycle.period, period, 100 * 1e-10 * period);  // a period's error: 100 rtol
  ASSERT_TRUE(c.iprc.ok()) << c.iprc.message;
  EXPECT_LT(WorstRelativeError(c, 1e-3), 1e-5);
  // The estimate of z0's uncertainty holds the error.
  EXPECT_LT(WorstRelativeError(c, 1e-3), 3 * c.iprc.eigenvector_error);
}

// |mu| = 0.99994: z0 is uncertain by the monodromy's 1e-8 over the gap of 6e-5, and the result
// warns (it was silent with z wrong by 8.5e-3, every diagnostic near 1e-8). A warning, not a
// failure: the same bound is far from the error between weakly coupled identical instances.
TEST(NearHopfBifurcation, AnIllConditionedIprcWarns) {
  const NearHopf c = Compute(1e-5);
  ASSERT_TRUE(c.cycle.ok()) << c.cycle.message;
  EXPECT_FALSE(c.iprc.conditioning_ok());
  EXPECT_NE(c.iprc.warning.find("may be uncertain by up to"), std::string::npos) << c.iprc.warning;
  EXPECT_GT(c.iprc.eigenvector_error, c.iprc.normalization_tolerance);
  EXPECT_LT(WorstRelativeError(c, 1e-5), 3 * c.iprc.eigenvector_error);
}

}  // namespace
}  // namespace nsprc
