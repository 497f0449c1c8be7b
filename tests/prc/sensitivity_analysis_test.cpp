// The steps after the cycle as the sensitivity command runs them: the table's order, the check
// against finite differences, and a failed step recorded without losing the others.

#include "nsprc/prc/sensitivity_analysis.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "models/registry.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/model_cycle.h"
#include "prc/computed_cycle.h"

namespace nsprc {
namespace {

using ModelCycle = nsprc::testing::ComputedCycle;
using ::testing::HasSubstr;

// The cycle only: the analysis computes its own iPRC.
ModelCycle Cycle(const std::string& name) { return nsprc::testing::ComputeCycle(name, 0); }

TEST(SensitivityAnalysis, SortsTheTableByRelativeEffect) {
  const ModelCycle s = Cycle("square-walls");
  ASSERT_TRUE(s.cycle.ok());
  SensitivityRequest request;
  request.table = {0, 1};  // a (p/T dT/dp about 0.1), w (about -1.1)
  request.sort_by_effect = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*s.model, s.cycle, request);
  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  ASSERT_EQ(analysis.periods.entries.size(), 2u);
  EXPECT_EQ(analysis.table, (std::vector<int>{1, 0}));
  EXPECT_EQ(analysis.periods.entries[0].parameter, 1);
  EXPECT_EQ(analysis.PeriodOf(0), &analysis.periods.entries[1]);
  EXPECT_EQ(analysis.ShapeOf(0), nullptr);
  EXPECT_TRUE(analysis.checks.empty());
}

TEST(SensitivityAnalysis, ChecksPeriodAndShapeAgainstFiniteDifferences) {
  const ModelCycle s = Cycle("square-walls");
  ASSERT_TRUE(s.cycle.ok());
  SensitivityRequest request;
  request.table = {0, 1};
  request.shapes = {0};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*s.model, s.cycle, request);
  ASSERT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  ASSERT_EQ(analysis.checks.size(), 2u);
  const ParameterCheck* a = analysis.CheckOf(0);
  ASSERT_NE(a, nullptr);
  EXPECT_LT(a->relative_difference, 1e-6);
  ASSERT_TRUE(a->has_shape);
  EXPECT_GT(a->shape.samples_compared, 200);
  EXPECT_EQ(a->shape.samples_near_events, 250 + 16 - a->shape.samples_compared);
  EXPECT_LT(a->shape.worst, 1e-3);
  EXPECT_FALSE(analysis.CheckOf(1)->has_shape);  // w has no iSRC here
  EXPECT_LT(analysis.CheckOf(1)->relative_difference, 1e-6);
}

// The square-walls model as a file, with a third parameter (after a and w) and its four walls
// c >= 0, right, top, left and bottom; phase zero at the liftoff from the right one.
std::unique_ptr<HybridModel> Square(const std::string& parameter, const std::string& right,
                                    const std::string& top, const std::string& left,
                                    const std::string& bottom) {
  std::string text =
      "format = \"nsprc-model 1\"\nname = \"square\"\n"
      "state = [{ name = \"x\", init = 1 }, { name = \"y\", init = 0 }]\n"
      "[parameters]\na = 0.2\nw = 1.0\n" + parameter + "\n"
      "[dynamics]\nequations = \"\"\"\nx' = a*x - w*y\ny' = w*x + a*y\n\"\"\"\n";
  for (const auto& [name, c] : {std::pair{"right", right}, std::pair{"top", top},
                                std::pair{"left", left}, std::pair{"bottom", bottom}}) {
    text += "[[walls]]\nname = \"" + std::string(name) + "\"\nc = \"" + c + "\"\n";
  }
  return ModelFromText(text + "[phase]\nliftoff = \"right\"\n", "square.toml");
}

// The square's top wall tilted by a parameter, y <= 1 - b x: while the state slides along it,
// b turns the projector P = I - n n^T / |n|^2, and dT/db takes dP/db F_free (it was 0.403 where
// the periods' differences give 0.00656, with the check printing the difference and status ok).
TEST(SensitivityAnalysis, AParameterThatTiltsAWallIsRightAndAWrongOneFailsTheCheck) {
  const auto model = Square("b = 0.1", "1 - x", "1 - y - b*x", "1 + x", "1 + y");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  SensitivityRequest request;
  request.table = {0, 1, 2};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  ASSERT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  for (int p : {0, 1, 2}) {
    EXPECT_LT(analysis.CheckOf(p)->relative_difference, 1e-4) << p;
    EXPECT_TRUE(analysis.CheckOf(p)->disagreement.empty()) << p;
  }
  EXPECT_NEAR(analysis.PeriodOf(2)->dT_dp, 0.0065568, 1e-6);
  // A derivative the check disagrees with fails the analysis, naming the parameter.
  SensitivityAnalysis wrong = analysis;
  ParameterCheck& b = wrong.checks.back();
  b.disagreement = "dT/dp of 'b': ...";
  EXPECT_EQ(wrong.Overall().status, "check_failed");
  EXPECT_EQ(wrong.Overall().message, "dT/dp of 'b': ...");
}

// The square's walls rotated by phi about the origin: the field commutes with rotations, so the
// cycle turns with them, dT/dphi = 0 and gamma_1(t) = J gamma(t), J the rotation by 90 degrees.
// The liftoff condition n . F_free = 0 turns with the wall: without dn/dphi . F_free in it the
// iSRC was off by 1.7 of its size, and the check printed that with status ok; such a difference
// now fails the check.
TEST(SensitivityAnalysis, TheISRCOfARotationOfTheWallsTurnsTheCycle) {
  const auto model = Square("phi = 0.2", "1 - (x*cos(phi) + y*sin(phi))",
                            "1 - (y*cos(phi) - x*sin(phi))", "1 + (x*cos(phi) + y*sin(phi))",
                            "1 + (y*cos(phi) - x*sin(phi))");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  SensitivityRequest request;
  request.table = {2};
  request.shapes = {2};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  ASSERT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  EXPECT_NEAR(analysis.PeriodOf(2)->dT_dp, 0.0, 1e-7);
  EXPECT_LT(analysis.CheckOf(2)->shape.worst, 1e-5);
  const ShapeResponse& shape = analysis.ShapeOf(2)->response;
  ASSERT_FALSE(shape.samples.empty());
  double worst = 0.0;
  Vector x(2);
  for (const ShapeSample& sample : shape.samples) {
    cycle.trajectory.StateAt(cycle.trajectory.SegmentAt(sample.t), sample.t, x.data());
    worst = std::max({worst, std::abs(sample.gamma1[0] + x[1]), std::abs(sample.gamma1[1] - x[0])});
  }
  EXPECT_LT(worst, 1e-6);
}

// A square whose field jumps on x + y = c, crossed while the state slides along the top wall
// y <= h, and again on the right wall x <= 1.2 at y = c - 1.2, where the jump lifts the state off
// at once: phase zero (that liftoff) sits on the jump's surface, so gamma_1(0) = (0, 1) for c
// (from the liftoff condition it was (0.05, 0.01)). dT/dh takes the top wall's offset through
// the jump's saltation; both agree with the periods' and shapes' differences.
TEST(SensitivityAnalysis, PhaseZeroAtALiftoffThatAJumpForces) {
  const auto model = ModelFromText(
      "format = \"nsprc-model 1\"\nname = \"jump-while-sliding\"\n"
      "state = [{ name = \"x\", init = 1 }, { name = \"y\", init = 0 }]\n"
      "[parameters]\na = 0.2\nw = 1.0\nh = 0.9\nc = 1.2\nk = 0.3\n"
      "[dynamics]\nequations = \"\"\"\npast = x + y > c\nx' = a*x - w*y - k*past\n"
      "y' = w*x + a*y\n\"\"\"\n"
      "[[walls]]\nname = \"top\"\nc = \"h - y\"\n[[walls]]\nname = \"bottom\"\nc = \"1 + y\"\n"
      "[[walls]]\nname = \"left\"\nc = \"1.2 + x\"\n[[walls]]\nname = \"right\"\nc = \"1.2 - x\"\n"
      "[phase]\nliftoff = \"right\"\n",
      "jump-while-sliding.toml");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  const int h = model->spec().ParameterIndex("h"), c = model->spec().ParameterIndex("c");
  SensitivityRequest request;
  request.table = {h, c};
  request.shapes = {c};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  ASSERT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  const ShapeSample& zero = analysis.ShapeOf(c)->response.samples.front();
  EXPECT_NEAR(zero.gamma1[0], 0.0, 1e-7);
  EXPECT_NEAR(zero.gamma1[1], 1.0, 1e-7);
  EXPECT_LT(analysis.CheckOf(h)->relative_difference, 1e-5);
  EXPECT_LT(analysis.CheckOf(c)->shape.worst, 1e-5);
}

// The stick-slip oscillator rotated by phi; s shifts x' while faster than the belt.
constexpr const char* kRotatedStickSlip = R"(format = "nsprc-model 1"
name = "rotated-stick-slip"
t_end = 50
state = [{ name = "u", init = 0 }, { name = "w", init = 0.5 }]
[parameters]
c1 = 0.5
c2 = 1.0
mu = 1.0
v0 = 1.0
phi = 0.7
s = 0
[dynamics]
equations = """
x = cos(phi)*u + sin(phi)*w
y = -sin(phi)*u + cos(phi)*w
above = y > v0
forward = y > 0
c = if forward then c2 else c1
yd = if above then -(x + mu) else -(x - c)
xd = if above then y + s else y
u' = cos(phi)*xd - sin(phi)*yd
w' = sin(phi)*xd + cos(phi)*yd
"""
[phase]
sliding_exit = "above"
direction = "falling"
)";

// Parameters that leave a state's shape or the period alone: omega only rescales the relay's
// time, so gamma_1 of x is zero (the iSRC's 2e-7 and the differences' 4e-6 are both noise: the
// check failed by 1.9 of its floor); the friction mu of a rotated stick-slip acts only off the
// cycle's sliding, so dT/dmu is roundoff on both sides (isrc_failed with no message).
TEST(SensitivityAnalysis, ZerosAreNotDisagreements) {
  {
    auto model = LoadModelFile(std::string(NSPRC_SOURCE_DIR) +
                               "/examples/relay_oscillator/relay_oscillator.toml");
    model->SetParameter("zeta", 0.9);
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
    ASSERT_TRUE(cycle.ok()) << cycle.message;
    SensitivityRequest request;
    request.table = {model->spec().ParameterIndex("omega")};
    request.shapes = request.table;
    request.check = true;
    const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
    EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  }
  {
    auto model = ModelFromText(kRotatedStickSlip, "rotated.toml");
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
    ASSERT_TRUE(cycle.ok()) << cycle.message;
    SensitivityRequest request;
    request.table = {model->spec().ParameterIndex("mu")};
    request.shapes = request.table;
    const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
    EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
    ASSERT_EQ(analysis.shapes.size(), 1u);
    EXPECT_EQ(analysis.shapes[0].disagreement, "");
  }
}

// Phase zero at the sliding exit is a tangency: the finite differences' perturbed cycles started
// there, and the moved surface made the start a grazing one (check_failed for c1).
TEST(SensitivityAnalysis, FiniteDifferencesStartAwayFromATangentPhaseZero) {
  auto model = ModelFromText(kRotatedStickSlip, "rotated.toml");
  model->SetParameter("phi", 0.3);
  model->SetParameter("s", 0.5);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  SensitivityRequest request;
  request.table = {model->spec().ParameterIndex("c1")};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  ASSERT_EQ(analysis.checks.size(), 1u);
  EXPECT_LT(analysis.checks[0].relative_difference, 1e-5);
}

// A parameter at the edge of its domain (the bouncing ball's restitution e = 0, nonnegative): the
// check's p - h is no model, so its difference is one-sided. It stopped the run with "'e' must be
// non-negative, got -1e-04", a value the user never gave.
TEST(SensitivityAnalysis, AParameterAtTheEdgeOfItsDomainIsDifferencedOneSided) {
  auto model = LoadModelFile(std::string(NSPRC_SOURCE_DIR) +
                             "/models/bouncing_ball/bouncing_ball.toml");
  model->SetParameter("e", 0.0);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  SensitivityRequest request;
  request.table = {model->spec().ParameterIndex("e")};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  ASSERT_EQ(analysis.checks.size(), 1u);
  EXPECT_TRUE(analysis.checks[0].fd.one_sided);
  EXPECT_LT(analysis.checks[0].relative_difference, 1e-3);
}

// The two criteria a result fails by: the iSRC's forward dT/dp against the adjoint's (two zeros
// computed as 1e-8 and 3e-8 agree; 0 against -1 does not), and the iSRC against the shapes'
// differences (beyond a tenth of a component's largest |gamma_1|, naming the worst).
TEST(SensitivityAnalysis, TheCriteriaOfAWrongResult) {
  const Accuracy accuracy;  // rtol 1e-10: sqrt(rtol) = 1e-5 of the dot product's terms
  ShapeResponse shape;
  shape.dT_dp = 3e-8;
  shape.dT_dp_scale = 1.0;
  EXPECT_EQ(ForwardDisagreement("R", shape, 1e-8, accuracy), "");
  shape.dT_dp = -1.0;
  EXPECT_THAT(ForwardDisagreement("h", shape, 0.0, accuracy),
              HasSubstr("iSRC of 'h': its forward dT/dp -1 and the adjoint's 0 differ"));
  shape.dT_dp = 0.0065568 * (1 + 2e-3);
  shape.dT_dp_scale = 0.01;
  EXPECT_NE(ForwardDisagreement("b", shape, 0.0065568, accuracy), "");
  // A parameter the cycle does not depend on: roundoff on both sides, with no terms to speak of.
  shape.dT_dp = 3e-17;
  shape.dT_dp_scale = 1e-17;
  EXPECT_NE(ForwardDisagreement("mu", shape, -2e-17, accuracy), "");
  const double unresolved = UnresolvedPeriodSensitivity(accuracy, 6.97, 1.0);
  EXPECT_DOUBLE_EQ(unresolved, 6.97e-10);
  EXPECT_EQ(ForwardDisagreement("mu", shape, -2e-17, accuracy, unresolved), "");
  shape.dT_dp = 1e-6;
  EXPECT_NE(ForwardDisagreement("mu", shape, -2e-17, accuracy, unresolved), "");

  ModelSpec spec;
  spec.states.resize(2);
  spec.states[0].name = "x";
  spec.states[1].name = "y";
  ShapeAgreement agreement;
  agreement.samples_compared = 200;
  agreement.components.resize(2);
  agreement.components[0].relative_difference = 0.05;
  agreement.components[1].relative_difference = 0.3;
  agreement.worst = 0.3;
  agreement.worst_component = 1;
  EXPECT_THAT(ShapeDisagreement("phi", agreement, spec),
              HasSubstr("iSRC of 'phi': it and the cycles' central difference differ by 0.3 of "
                        "the state's max |gamma_1| (y, beyond 0.1)"));
  agreement.worst = agreement.components[1].relative_difference = 0.09;
  EXPECT_EQ(ShapeDisagreement("phi", agreement, spec), "");
  // Extrapolated differences allow a quarter of their truncation estimate too, and no more.
  agreement.components[1].relative_truncation = 0.4;
  agreement.worst = agreement.components[1].relative_difference = 0.19;
  EXPECT_EQ(ShapeDisagreement("phi", agreement, spec), "");
  agreement.worst = agreement.components[1].relative_difference = 0.21;
  EXPECT_THAT(ShapeDisagreement("phi", agreement, spec),
              HasSubstr("extrapolated differences differ by 0.21 of the state's max |gamma_1| (y, "
                        "beyond 0.1 and 0.25 of the truncation estimate 0.4)"));
  // Nothing compared (every sample near an event or its span) is no agreement.
  agreement.worst = agreement.components[1].relative_difference = 0.0;
  agreement.samples_compared = 0;
  EXPECT_THAT(ShapeDisagreement("phi", agreement, spec), HasSubstr("cannot check it"));
}

// A leaky integrate-and-fire neuron just above threshold, I = theta + 1e-3: T = ln((I - v_r) /
// (I - theta)) is strongly curved in I, dT/dI = 1/(I - v_r) - 1/(I - theta) = -999.001. The
// periods' central difference at h = 1e-4 I errs by h^2 T'''/6, 0.0034 of dT/dI, and the check
// blamed the adjoint (check_failed) where it is right to 1e-9. The differences at h/2 say the
// step's truncation explains it, and their extrapolation agrees with the adjoint to 1e-5.
TEST(SensitivityAnalysis, AStronglyCurvedPeriodIsExtrapolatedBeforeTheAdjointIsBlamed) {
  auto model = LoadModelFile(std::string(NSPRC_SOURCE_DIR) + "/models/lif/lif.toml");
  const double current = 1.001;
  model->SetParameter("I", current);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  const int i = model->spec().ParameterIndex("I");
  const double exact = 1.0 / current - 1.0 / (current - 1.0);
  SensitivityRequest request;
  request.table = {i};
  request.shapes = {i};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  ASSERT_NE(analysis.PeriodOf(i), nullptr);
  const double adjoint = analysis.PeriodOf(i)->dT_dp;
  EXPECT_NEAR(adjoint, exact, 1e-9 * std::abs(exact));
  // One step alone disagrees with the adjoint beyond the tolerance: the old check's verdict.
  const FiniteDifferenceSensitivity at_h =
      FiniteDifferenceSensitivityOf(*model, cycle, i, {}, request.check_cycle);
  ASSERT_TRUE(at_h.ok()) << at_h.message;
  EXPECT_GT(std::abs(at_h.dT_dp - exact), 3e-3 * std::abs(exact));
  EXPECT_NE(PeriodCheckDisagreement("I", adjoint, at_h), "");

  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  const ParameterCheck* check = analysis.CheckOf(i);
  ASSERT_NE(check, nullptr);
  EXPECT_TRUE(check->fd.extrapolated);
  EXPECT_NEAR(check->fd.dT_dp, exact, 1e-5 * std::abs(exact));
  EXPECT_LT(check->relative_difference, 1e-5);
  // 3/4 of the step's 0.0034.
  EXPECT_NEAR(check->fd.dT_dp_truncation / std::abs(exact), 0.0025, 2e-4);
  ASSERT_TRUE(check->has_shape);
  EXPECT_LT(check->shape.worst, 1e-3);
  EXPECT_GT(check->shape.components[0].max_truncation, 0.0);
  // A wrong adjoint still fails: 1e-3 and a quarter of the 0.0025 truncation estimate allow
  // some 0.0016 of it, not the 0.0034 of the single step's own error.
  EXPECT_THAT(PeriodCheckDisagreement("I", adjoint * 1.0034, check->fd),
              HasSubstr("the periods' differences at h and h/2, extrapolated,"));
  EXPECT_EQ(PeriodCheckDisagreement("I", adjoint * 1.0012, check->fd), "");
}

// Two adapting integrate-and-fire neurons coupled through their potentials, b driven 0.0025
// harder than a: they lock in lag, weakly (a Floquet multiplier 0.993, near the end of the
// locking range), and the period is strongly curved in the neurons' parameters. The periods'
// central difference at h = 1e-4 p erred by 1.6% for b.I, 1.9% for a.theta (check_failed); the
// extrapolation from h and h/2 agrees with the adjoint to 2e-4, and one from steps five times
// smaller, of tighter cycles, to 3e-6.
constexpr const char* kAdaptingLif = R"(format = "nsprc-model 1"
name = "adapting-lif"
t_end = 50
state = [{ name = "v", init = 0 }, { name = "w", init = 0 }]
[parameters]
I = 2.0
tau_w = 5.0
b = 0.2
theta = 1.0
[dynamics]
equations = """
v' = I - v - w
w' = -w / tau_w
"""
[[resets]]
name = "spike"
guard = "v - theta"
direction = "rising"
set = """
v = 0
w = w + b
"""
[phase]
reset = "spike"
)";

// The pair, b driven 0.0025 harder, coupled diffusively through v (k = 0.05).
std::unique_ptr<HybridModel> AdaptingLifPair() {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("nsprc-adapting-lif-" + std::to_string(::getpid()) + ".toml");
  std::ofstream(file) << kAdaptingLif;
  const std::string network =
      "format = \"nsprc-network 1\"\nname = \"adapting-lif-pair\"\n"
      "[instances.a]\nmodel = \"" + file.string() + "\"\n"
      "[instances.b]\nmodel = \"" + file.string() + "\"\nparameters = { I = 2.0025 }\n"
      "[parameters]\nk = 0.05\n"
      "[[coupling]]\nname = \"a_to_b\"\ntarget = \"b.v\"\nterm = \"k*(a.v - b.v)\"\n"
      "[[coupling]]\nname = \"b_to_a\"\ntarget = \"a.v\"\nterm = \"k*(b.v - a.v)\"\n";
  auto model = ModelFromNetwork(CompileNetworkText(network, "adapting-lif-pair.toml"));
  std::filesystem::remove(file);
  return model;
}

TEST(SensitivityAnalysis, AWeaklyLockedDetunedPairIsCheckedByExtrapolation) {
  const auto model = AdaptingLifPair();
  const LimitCycle cycle = FindModelCycle(*model, CycleOptions{});
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  const int b_i = model->spec().ParameterIndex("b.I");
  const int a_theta = model->spec().ParameterIndex("a.theta");
  SensitivityRequest request;
  request.table = {b_i, a_theta};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  CycleOptions tight = request.check_cycle;
  tight.simulation.accuracy.rtol = 1e-12;
  tight.simulation.accuracy.atol = 1e-12;
  for (int p : request.table) {
    const std::string& name = model->spec().parameters[p].name;
    const double adjoint = analysis.PeriodOf(p)->dT_dp;
    const FiniteDifferenceSensitivity at_h =
        FiniteDifferenceSensitivityOf(*model, cycle, p, {}, request.check_cycle);
    ASSERT_TRUE(at_h.ok()) << at_h.message;
    EXPECT_NE(PeriodCheckDisagreement(name, adjoint, at_h), "") << name;
    const ParameterCheck* check = analysis.CheckOf(p);
    ASSERT_NE(check, nullptr);
    EXPECT_TRUE(check->fd.extrapolated) << name;
    EXPECT_GT(check->fd.dT_dp_truncation, 5e-3 * std::abs(adjoint)) << name;
    EXPECT_LT(check->relative_difference, 1e-3) << name;
    // The reference: differences at steps 2e-5 and 1e-5 of p, extrapolated, from cycles to
    // rtol 1e-12 (at 1e-10 their errors make some 2e-4 of it). The adjoint agrees to 3e-6.
    const FiniteDifferenceSensitivity fine = ExtrapolatedFromHalfStep(
        *model, cycle, FiniteDifferenceSensitivityOf(*model, cycle, p, {}, tight, 2e-5), tight);
    ASSERT_TRUE(fine.ok()) << fine.message;
    EXPECT_NEAR(adjoint, fine.dT_dp, 1e-5 * std::abs(adjoint)) << name;
  }
}

// The same pair's shape response to b.I: b's spike moves by some 0.02 of a cycle between the
// cycles at b.I +- h, twenty times the event window, and the differences straddle its jump
// there (a mismatch of 51 times b.w's largest |gamma_1|). The samples over that span are set
// apart; the rest agree.
TEST(SensitivityAnalysis, AnEventTheParameterMovesFarIsSetApartOverItsSpan) {
  const auto model = AdaptingLifPair();
  const LimitCycle cycle = FindModelCycle(*model, CycleOptions{});
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  const int b_i = model->spec().ParameterIndex("b.I");
  SensitivityRequest request;
  request.table = {b_i};
  request.shapes = {b_i};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  const ParameterCheck* check = analysis.CheckOf(b_i);
  ASSERT_NE(check, nullptr);
  ASSERT_TRUE(check->has_shape);
  EXPECT_LT(check->shape.worst, 1e-3);
  double widest = 0.0;
  for (const auto& [low, high] : check->fd.event_spans) widest = std::max(widest, high - low);
  EXPECT_GT(widest, 10 * check->shape.event_window);
  // The span is set apart, not the whole period.
  EXPECT_GT(check->shape.samples_compared, 200);
}

// The check's criterion for dT/dp: kCheckTolerance of the differences' value plus their
// resolution, plus their truncation estimate where extrapolated.
TEST(SensitivityAnalysis, TheCriterionOfAWrongDerivative) {
  FiniteDifferenceSensitivity fd;
  fd.dT_dp = 2.0;
  fd.dT_dp_resolution = 1e-6;
  EXPECT_EQ(PeriodCheckDisagreement("p", 2.0019, fd), "");
  EXPECT_THAT(PeriodCheckDisagreement("p", 2.0021, fd),
              HasSubstr("dT/dp of 'p': the adjoint's 2.0021 and the periods' central difference "
                        "2 differ by"));
  EXPECT_NE(PeriodCheckDisagreement("p", -2.0, fd), "");
  fd.extrapolated = true;
  fd.dT_dp_truncation = 0.04;
  EXPECT_EQ(PeriodCheckDisagreement("p", 2.0119, fd), "");
  EXPECT_THAT(PeriodCheckDisagreement("p", 2.0121, fd),
              HasSubstr("0.25 of the truncation estimate 0.02)"));
  // Zero against zero within the resolution; a zero adjoint against a derivative is wrong.
  fd = FiniteDifferenceSensitivity{};
  fd.dT_dp = 3e-7;
  fd.dT_dp_resolution = 1e-6;
  EXPECT_EQ(PeriodCheckDisagreement("p", 0.0, fd), "");
  fd.dT_dp = 1.0;
  EXPECT_NE(PeriodCheckDisagreement("p", 0.0, fd), "");
}

// Differences with errors c h^2 (central) and c h (one-sided) extrapolate to the derivative; the
// truncation estimate is |D(h) - D(h/2)|, the noise adds up with the weights' magnitudes.
TEST(SensitivityAnalysis, RichardsonExtrapolationCancelsTheLeadingTruncationError) {
  const double h = 1e-2, c = 3.0, exact = -1.5;
  const auto Differences = [&](double step, bool one_sided) {
    FiniteDifferenceSensitivity fd;
    fd.parameter = 2;
    fd.step = step;
    fd.one_sided = one_sided;
    const double error = one_sided ? c * step : c * step * step;
    fd.dT_dp = exact + error;
    fd.dT_dp_resolution = 1e-8 / step;
    fd.times = {0.5};
    fd.gamma1 = {Vector::Constant(2, 0.25 - error)};
    fd.gamma1_resolution = Vector::Constant(2, 1e-7 / step);
    return fd;
  };
  const FiniteDifferenceSensitivity central =
      RichardsonExtrapolation(Differences(h, false), Differences(h / 2, false));
  EXPECT_TRUE(central.extrapolated);
  EXPECT_DOUBLE_EQ(central.step, h);
  EXPECT_NEAR(central.dT_dp, exact, 1e-14);
  EXPECT_NEAR(central.dT_dp_truncation, 0.75 * c * h * h, 1e-14);
  EXPECT_NEAR(central.dT_dp_resolution, 3e-8 / h, 1e-14);  // (4 * 2 + 1) / 3
  ASSERT_EQ(central.gamma1.size(), 1u);
  EXPECT_NEAR(central.gamma1[0][1], 0.25, 1e-14);
  ASSERT_EQ(central.gamma1_truncation.size(), 1u);
  EXPECT_NEAR(central.gamma1_truncation[0][0], 0.75 * c * h * h, 1e-14);
  EXPECT_NEAR(central.gamma1_resolution[0], 3e-7 / h, 1e-12);

  const FiniteDifferenceSensitivity one_sided =
      RichardsonExtrapolation(Differences(h, true), Differences(h / 2, true));
  EXPECT_NEAR(one_sided.dT_dp, exact, 1e-14);
  EXPECT_NEAR(one_sided.dT_dp_truncation, 0.5 * c * h, 1e-14);
  EXPECT_NEAR(one_sided.dT_dp_resolution, 5e-8 / h, 1e-14);  // 2 * 2 + 1
  EXPECT_NEAR(one_sided.gamma1[0][0], 0.25, 1e-14);

  EXPECT_THROW(RichardsonExtrapolation(Differences(h, false), Differences(h / 2, true)),
               std::logic_error);
  EXPECT_THROW(RichardsonExtrapolation(Differences(h, false), Differences(h / 3, false)),
               std::logic_error);
}

// Phase zero is the liftoff from x <= R: the cycles at R - h start on the moved wall, where they
// started behind it and the check was bad input (exit 2).
TEST(SensitivityAnalysis, TheCheckOfAParameterThatMovesThePhaseZerosWallStartsOnIt) {
  const auto model = Square("R = 1.0", "R - x", "R - y", "R + x", "R + y");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  SensitivityRequest request;
  request.table = {2};
  request.check = true;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  ASSERT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  // The field is linear: a larger square is the same cycle scaled, of the same period.
  EXPECT_NEAR(analysis.PeriodOf(2)->dT_dp, 0.0, 1e-7);
  EXPECT_NEAR(analysis.CheckOf(2)->fd.dT_dp, 0.0, 1e-5);
}

// With b = 1.5 and w = 2, a step of a third of b takes b + h to w, where the rotation stops: the
// check fails with that status, and the dT/dp and the iSRC computed before it are kept.
TEST(SensitivityAnalysis, AFailedCheckKeepsTheRest) {
  ModelCycle s = Cycle("stuart-landau");
  s.model->SetParameter("b", 1.5);
  s.cycle = FindLimitCycle(*s.model, s.model->InitialState());
  ASSERT_TRUE(s.cycle.ok()) << s.cycle.message;
  const int b = s.model->spec().ParameterIndex("b");
  SensitivityRequest request;
  request.table = {b};
  request.shapes = {b};
  request.check = true;
  request.check_step = 1.0 / 3.0;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*s.model, s.cycle, request);
  EXPECT_TRUE(analysis.periods_step.ok());
  ASSERT_NE(analysis.PeriodOf(b), nullptr);
  ASSERT_EQ(analysis.shapes.size(), 1u);
  EXPECT_TRUE(analysis.shapes[0].step.ok());
  ASSERT_NE(analysis.CheckOf(b), nullptr);
  EXPECT_EQ(analysis.CheckOf(b)->step.status, "no_oscillation");
  EXPECT_NE(analysis.CheckOf(b)->step.message.find("b + h"), std::string::npos);
  EXPECT_EQ(analysis.Overall().status, "check_failed");
}

}  // namespace
}  // namespace nsprc
