// Resets in model files: what the loader reads ([[resets]], [phase] reset), its errors at
// file:line:column, the reset map's exact derivatives, and the statuses of resets that go wrong
// (Zeno, a guard met tangentially, a reset behind a wall or to a non-finite state).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "nsprc/model_file/file_model.h"
#include "nsprc/sim/saltation.h"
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

// v -> 0 on the guard: the state is left on it, tangent, and the next instant is undefined (it
// used to fire again below the ground and then fall through it, status ok).
TEST(ResetStatuses, AResetThatLeavesTheStateTangentOnItsGuardIsGrazing) {
  const std::string text =
      "format = \"nsprc-model 1\"\nname = \"drop\"\n"
      "state = [{ name = \"x\", init = 1 }, { name = \"v\", init = 0 }]\n"
      "[dynamics]\nequations = \"\"\"\nx' = v\nv' = -1\n\"\"\"\n"
      "[[resets]]\nname = \"impact\"\nguard = \"x\"\ndirection = \"falling\"\nset = \"v = 0\"\n"
      "[phase]\nreset = \"impact\"\n";
  const SimulationResult r = Simulated(text, 10.0);
  EXPECT_EQ(r.status, SimulationStatus::kGrazing) << r.message;
  EXPECT_THAT(r.message, HasSubstr("leaves the state on the guard, tangent to it"));
  EXPECT_NEAR(r.t_end, std::sqrt(2.0), 1e-6);
}

// Stick-slip on a belt at y = 1 with a push h that switches on at x > 0.8: crossed while the
// mass sticks, it makes both fields point down (y' = -(x + 1) above, -(x - 1) - 5 below), so the
// mass leaves the belt there, into y < 1, where it used to stick on until the end.
TEST(EventsAtOneInstant, AJumpThatEndsFilippovSlidingEndsItThen) {
  const std::string text =
      "format = \"nsprc-model 1\"\nname = \"slide-exit\"\n"
      "state = [{ name = \"x\", init = 0 }, { name = \"y\", init = 0.5 }]\n"
      "[parameters]\nh = -5\n"
      "[dynamics]\nequations = \"\"\"\nfaster = y > 1\nforward = y > 0\nright = x > 0.8\n"
      "c = if forward then 1 else 0.5\nx' = y\n"
      "y' = if faster then -(x + 1) else -(x - c) + h*right\n\"\"\"\n"
      "[phase]\nsliding_exit = \"faster\"\ndirection = \"falling\"\n";
  const SimulationResult r = Simulated(text, 3.0);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  const auto& events = r.trajectory.events;
  const auto entry = std::find_if(events.begin(), events.end(), [](const Event& e) {
    return e.kind == EventKind::kSurfaceEntry;
  });
  ASSERT_NE(entry, events.end());
  // The crossing of x = 0.8 and the exit into y < 1 at the same instant.
  ASSERT_GE(events.end() - entry, 3);
  EXPECT_EQ(entry[1].kind, EventKind::kCrossing);
  EXPECT_EQ(entry[2].kind, EventKind::kSurfaceExit);
  EXPECT_EQ(entry[2].direction, -1);
  EXPECT_EQ(entry[1].t, entry[2].t);
  EXPECT_NEAR(entry[2].x[0], 0.8, 1e-9);
  EXPECT_LT(r.final_state[1], 1.0);
  // The jump's field after is the free one below the belt: its saltation matrix carries the
  // whole change, the exit's is the identity.
  EXPECT_LT(entry[1].field_after[1], 0.0);
}

// A marker at the instant of a jump that ends sliding on a wall: the jump's saltation carries the
// change to the free field; the marker's and the liftoff's are the identity (the marker's used
// to take the change again with its own normal).
TEST(EventsAtOneInstant, AMarkerAfterAJumpThatEndsSlidingSeesTheFreeField) {
  const std::string text =
      "format = \"nsprc-model 1\"\nname = \"belt\"\n"
      "state = [{ name = \"x\", init = 0 }, { name = \"y\", init = 0.5 }]\n"
      "[parameters]\nxs = 0.8\n"  // the jump at x = xs, the marker at x = 0.8: two surfaces
      "[dynamics]\nequations = \"\"\"\nright = x > xs\nc = if y > 0 then 1 else 0.5\n"
      "x' = y\ny' = -(x - c) - 0.5*right\n\"\"\"\n"
      "[[walls]]\nname = \"belt\"\nc = \"1 - y\"\n"
      "[phase]\nsurface = \"x - 0.8\"\ndirection = \"rising\"\n";
  const SimulationResult r = Simulated(text, 3.0);
  ASSERT_EQ(r.status, SimulationStatus::kOk) << r.message;
  const auto& events = r.trajectory.events;
  const auto jump = std::find_if(events.begin(), events.end(), [](const Event& e) {
    return e.kind == EventKind::kCrossing && e.direction == 1 && e.t > 0.9 && e.t < 1.0;
  });
  ASSERT_GE(events.end() - jump, 3);
  EXPECT_EQ(jump[2].kind, EventKind::kLiftoff);
  EXPECT_TRUE(jump[2].at_jump);
  EXPECT_EQ(jump[1].t, jump[0].t);
  EXPECT_LT(jump[0].field_after[1], 0.0);  // off the belt, y' = -0.3
  EXPECT_EQ(jump[1].field_before, jump[0].field_after);
  EXPECT_EQ(jump[1].field_after, jump[0].field_after);
  EXPECT_TRUE(SaltationMatrix(jump[1]).isIdentity(1e-15));
}

}  // namespace
}  // namespace nsprc
