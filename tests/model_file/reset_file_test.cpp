// Resets in model files: what the loader reads ([[resets]], [phase] reset), its errors at
// file:line:column, the reset map's exact derivatives, and the statuses of resets that go wrong
// (Zeno, a guard met tangentially, a reset behind a wall or to a non-finite state).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "nsprc/model_file/file_model.h"
#include "nsprc/sim/simulate.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;
using testing::InputErrorMessage;

// A ball (x, v) with an impact reset; `reset` is the [[resets]] table's body, `extra` more TOML.
std::string Ball(const std::string& reset = "name = \"impact\"\nguard = \"x\"\ndirection = \"falling\"\n"
                                            "set = \"v = -e*v + D\"\n",
                 const std::string& phase = "reset = \"impact\"", const std::string& extra = "") {
  return "format = \"nsprc-model 1\"\n"
         "name = \"ball\"\n"
         "state = [{ name = \"x\", init = 1 }, { name = \"v\" }]\n"
         "[parameters]\n"
         "e = 0.5\n"
         "D = 1\n"
         "[dynamics]\n"
         "equations = \"\"\"\n"
         "x' = v\n"
         "v' = -1\n"
         "\"\"\"\n" +
         extra + "[[resets]]\n" + reset + "[phase]\n" + phase + "\n";
}

std::string ErrorOf(const std::string& text) {
  return InputErrorMessage([&] { CompileModelText(text, "ball.toml"); });
}

TEST(ResetFiles, TheGuardIsAResetSurfaceWithItsDirection) {
  const model_file::CompiledModel m = CompileModelText(Ball(), "ball.toml");
  ASSERT_EQ(m.spec.surfaces.size(), 1u);
  EXPECT_EQ(m.spec.surfaces[0].name, "impact");
  EXPECT_EQ(m.spec.surfaces[0].kind, SurfaceKind::kReset);
  EXPECT_EQ(m.spec.surfaces[0].direction, -1);
  EXPECT_EQ(m.spec.phase_reference.surface, 0);
  EXPECT_EQ(m.spec.phase_reference.direction, -1);
  EXPECT_EQ(m.reset_maps[0], "v = -e*v + D");
  EXPECT_THAT(DescribeCompiledModel(m), HasSubstr("just after reset 'impact'"));
}

TEST(ResetFiles, TheMapAndItsDerivativesAreExact) {
  auto model = ModelFromText(Ball(), "ball.toml");
  const DiscreteState d = model->DiscreteAt(model->InitialState());
  const double x[2] = {0.0, -3.0};
  double after[2], jacobian[4], dp[4];
  model->Reset(0, d, x, after);
  EXPECT_EQ(after[0], 0.0);  // unset states keep their values
  EXPECT_EQ(after[1], 2.5);  // -0.5 (-3) + 1
  model->ResetJacobian(0, d, x, jacobian);
  EXPECT_EQ(jacobian[0], 1.0);   // dx+/dx
  EXPECT_EQ(jacobian[1], 0.0);   // dv+/dx
  EXPECT_EQ(jacobian[2], 0.0);   // dx+/dv
  EXPECT_EQ(jacobian[3], -0.5);  // dv+/dv = -e
  model->ResetParameterJacobian(0, d, x, dp);
  EXPECT_EQ(dp[1], 3.0);  // dv+/de = -v
  EXPECT_EQ(dp[3], 1.0);  // dv+/dD
}

TEST(ResetFiles, ErrorsNameTheirPlace) {
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\nset = \"w = 0\"\n")),
              HasSubstr("ball.toml:15:8: reset 'impact': 'w' is not a state"));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\nset = \"v' = 0\"\n")),
              HasSubstr("each line of set is STATE = EXPR"));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\nset = \"\"\"\nv = 0\nv = 1\"\"\"\n")),
              HasSubstr("'v' is set twice"));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"e - 1\"\nset = \"v = 0\"\n")),
              HasSubstr("ball.toml:14:10: reset 'impact': the guard does not depend on the state"));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"abs(x)\"\nset = \"v = 0\"\n")),
              HasSubstr("the guard must be a smooth function of the state"));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\nset = \"v = max(v, 0)\"\n")),
              HasSubstr("a new value must be a smooth function of the state"));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\ndirection = \"down\"\nset = \"v = 0\"\n")),
              HasSubstr("direction must be \"rising\" or \"falling\""));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\n")), HasSubstr("set"));
  EXPECT_THAT(ErrorOf(Ball(Ball().substr(0, 0) + "name = \"impact\"\nguard = \"x\"\nset = \"v = 0\"\n",
                           "reset = \"impakt\"")),
              HasSubstr("phase reset 'impakt' is not a reset (did you mean 'impact'?)"));
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\nset = \"v = 0\"\n",
                           "reset = \"impact\"\ndirection = \"rising\"")),
              HasSubstr("a reset's direction is its guard's"));
}

TEST(ResetFiles, TwoResetsOnOneGuardAreRefused) {
  const std::string second = "[[resets]]\nname = \"again\"\nguard = \"-x\"\nset = \"v = 0\"\n";
  EXPECT_THAT(ErrorOf(Ball("name = \"impact\"\nguard = \"x\"\ndirection = \"falling\"\n"
                           "set = \"v = -e*v + D\"\n" + second)),
              HasSubstr("reset 'again' has the guard of reset 'impact'"));
}

SimulationResult Simulated(const std::string& text, double t_end = 50.0) {
  auto model = ModelFromText(text, "ball.toml");
  return Simulate(*model, model->InitialState(), 0.0, t_end);
}

TEST(ResetStatuses, BouncesThatShrinkToNothingAreZeno) {
  // No kick: the bounces shrink by e each time and pile up at t = 1 + sqrt 2 (2 + 2 e + ...).
  const SimulationResult r = Simulated(Ball("name = \"impact\"\nguard = \"x\"\ndirection = \"falling\"\n"
                                      "set = \"v = -e*v\"\n"));
  EXPECT_EQ(r.status, SimulationStatus::kZeno) << r.message;
  EXPECT_THAT(r.message, HasSubstr("ever shorter"));
  EXPECT_LT(r.t_end, std::sqrt(2.0) * 3 + 1e-6);
}

TEST(ResetStatuses, AResetThatKeepsTheStateMovingOnIsPastItsGuard) {
  // v -> v/2: the ball goes on into the ground, slower; the guard is behind it, not met again.
  const SimulationResult r = Simulated(Ball("name = \"impact\"\nguard = \"x\"\ndirection = \"falling\"\n"
                                            "set = \"v = v/2\"\n"),
                                       3.0);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  ASSERT_EQ(r.trajectory.events.size(), 1u);
  EXPECT_TRUE(r.trajectory.events[0].IsReset());
  EXPECT_LT(r.final_state[0], 0.0);
}

TEST(ResetStatuses, AGuardMetTangentiallyIsGrazing) {
  // Thrown up from x = 1 with v = 0 under the guard x = 1 (falling): it starts tangent to it.
  const SimulationResult r = Simulated(Ball("name = \"top\"\nguard = \"x - 1 + 1e-14\"\ndirection = \"falling\"\n"
                                      "set = \"v = 1\"\n",
                                      "reset = \"top\""));
  EXPECT_EQ(r.status, SimulationStatus::kGrazing) << r.message;
  EXPECT_THAT(r.message, HasSubstr("grazing guard 'top'"));
}

TEST(ResetStatuses, AResetBehindAWallOrToNonFiniteStatesIsBad) {
  const std::string wall = "[[walls]]\nname = \"above ground\"\nc = \"x + 1\"\n";
  const SimulationResult behind = Simulated(Ball("name = \"impact\"\nguard = \"x\"\ndirection = \"falling\"\n"
                                           "set = \"x = -2\"\n",
                                           "reset = \"impact\"", wall));
  EXPECT_EQ(behind.status, SimulationStatus::kBadReset) << behind.message;
  EXPECT_THAT(behind.message, HasSubstr("behind hard wall 'above ground'"));
  const SimulationResult infinite = Simulated(Ball("name = \"impact\"\nguard = \"x\"\ndirection = \"falling\"\n"
                                             "set = \"v = log(x - 1)\"\n"));
  EXPECT_EQ(infinite.status, SimulationStatus::kBadReset) << infinite.message;
}

// Two integrate-and-fire states, u 1e-5 behind v: after u's reset, v is 3e-6 below its
// threshold and rising. It must still fire there, not be taken as already past its guard.
TEST(ResetStatuses, AGuardReachedJustAfterAnotherResetStillFires) {
  const std::string text =
      "format = \"nsprc-model 1\"\nname = \"two\"\n"
      "state = [{ name = \"v\", init = 0 }, { name = \"u\", init = 1e-5 }]\n"
      "[parameters]\nI = 1.5\n"
      "[dynamics]\nequations = \"\"\"\nv' = I - v\nu' = I - u\n\"\"\"\n"
      "[[resets]]\nname = \"sv\"\nguard = \"v - 1\"\ndirection = \"rising\"\nset = \"v = 0\"\n"
      "[[resets]]\nname = \"su\"\nguard = \"u - 1\"\ndirection = \"rising\"\nset = \"u = 0\"\n"
      "[phase]\nreset = \"sv\"\n";
  const SimulationResult r = Simulated(text, 10.0);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  int v_resets = 0, u_resets = 0;
  for (const Event& e : r.trajectory.events) {
    v_resets += e.IsReset() && e.index == 0;
    u_resets += e.IsReset() && e.index == 1;
  }
  EXPECT_EQ(u_resets, 9);  // every log(3) = 1.0986
  EXPECT_EQ(v_resets, 9);
  EXPECT_LT(r.final_state[0], 1.0);
}

}  // namespace
}  // namespace nsprc
