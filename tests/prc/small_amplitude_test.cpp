// A cycle of size 1e-6, integrated with absolute tolerances to match: the Stuart-Landau
// oscillator scaled by s, whose period is 2 pi whatever s and whose z scales as 1 / s.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "nsprc/model/format.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/adjoint_iprc.h"

namespace nsprc {
namespace {

// It was a point (converged_to_equilibrium): distances between states had a floor of 1 in their
// units, and the coarse transient's atol of 1e-5 swamped the cycle.
TEST(SmallAmplitude, ACycleOfSizeOneMillionthIsACycle) {
  const double s = 1e-6;
  const std::unique_ptr<HybridModel> model = ModelFromText(
      "format = \"nsprc-model 1\"\nname = \"small\"\nt_end = 50\n"
      "state = [{ name = \"x\", init = \"0.5*s\" }, { name = \"y\", init = 0 }]\n"
      "[parameters]\ns = " + FormatNumber(s) + "\n"
      "[dynamics]\nequations = \"\"\"\nr2 = (x^2 + y^2)/s^2\n"
      "x' = x - 2*y - r2*(x - y)\ny' = 2*x + y - r2*(x + y)\n\"\"\"\n"
      "[phase]\nsurface = \"y\"\ndirection = \"rising\"\n",
      "small.toml");
  CycleOptions options;
  options.simulation.accuracy.atol = 1e-10 * s;
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), options);
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  EXPECT_NEAR(cycle.period, 2 * std::numbers::pi, 100 * 1e-10 * 2 * std::numbers::pi);  // as s = 1
  EXPECT_NEAR(cycle.x0[0], s, 1e-8 * s);
  IprcOptions iprc_options;
  iprc_options.accuracy = options.simulation.accuracy;
  const Iprc iprc = ComputeIprc(*model, cycle, iprc_options);
  ASSERT_TRUE(iprc.ok()) << iprc.message;
  // z = grad(theta - ln r) / (w - b): (-1, 1) / s at (s, 0).
  EXPECT_NEAR(iprc.z0[0] * s, -1.0, 1e-7);
  EXPECT_NEAR(iprc.z0[1] * s, 1.0, 1e-7);
}

}  // namespace
}  // namespace nsprc
