// State resets against their closed forms (resets-and-filippov in docs/method.md): the leaky
// integrate-and-fire neuron (an integrate-and-fire reset, DR = 0) and the bouncing ball with a
// kick (an impact, DR != 0), both from their model files, and the neuron as compiled equations
// too. Period, multipliers, z on both sides of the reset, dT/dp for a field parameter, a guard
// parameter and a reset parameter, the iSRC, and the brute force.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "nsprc/model/autodiff_model.h"
#include "nsprc/model/format.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/bruteforce_iprc.h"
#include "nsprc/prc/finite_difference_sensitivity.h"
#include "nsprc/prc/iprc_agreement.h"
#include "nsprc/prc/period_sensitivity.h"
#include "nsprc/prc/shape_response.h"
#include "nsprc/sim/saltation.h"

namespace nsprc {
namespace {

std::string ModelPath(const std::string& folder) {
  return std::string(NSPRC_SOURCE_DIR) + "/models/" + folder + "/" + folder + ".toml";
}

struct ResetCycle {
  std::unique_ptr<HybridModel> model;
  LimitCycle cycle;
  Iprc iprc;
};

ResetCycle Compute(std::unique_ptr<HybridModel> model) {
  ResetCycle c;
  c.model = std::move(model);
  c.cycle = FindLimitCycle(*c.model, c.model->InitialState());
  EXPECT_TRUE(c.cycle.ok()) << c.cycle.message;
  if (c.cycle.ok()) {
    c.iprc = ComputeIprc(*c.model, c.cycle, IprcOptions{});
    EXPECT_TRUE(c.iprc.ok()) << c.iprc.message;
  }
  return c;
}

// dT/dp for every parameter, by name.
double PeriodSensitivity(const ResetCycle& c, const std::string& name) {
  const int p = c.model->spec().ParameterIndex(name);
  const PeriodSensitivities s = ComputePeriodSensitivities(*c.model, c.cycle, c.iprc, {p}, {});
  EXPECT_TRUE(s.ok()) << s.message;
  return s.entries.at(0).dT_dp;
}

// The brute force with central differences, settled to the end, against the adjoint.
double WorstBruteForceDifference(const ResetCycle& c) {
  BruteForceOptions options;
  options.phases = 50;
  options.eps_rel = 1e-3;
  options.central = true;
  options.settle_periods = 80;
  const BruteForceIprc bruteforce = ComputeBruteForceIprc(*c.model, c.cycle, options);
  EXPECT_EQ(bruteforce.failed, 0) << bruteforce.first_failure;
  EXPECT_EQ(bruteforce.unsettled, 0);
  IprcOptions iprc_options;
  iprc_options.phases = options.phases;
  const Iprc adjoint = ComputeIprc(*c.model, c.cycle, iprc_options);
  const IprcAgreement agreement = CompareIprcs(c.cycle, adjoint, bruteforce, 1e-3 * c.cycle.period);
  EXPECT_GT(agreement.phases_compared, 40);
  return agreement.worst;
}

// ---------------------------------------------------------------------------------------------
// Leaky integrate-and-fire: v' = I - v, spike at v = theta (rising), v -> v_r. I = 1.5, theta = 1,
// v_r = 0: T = ln 3, z(t) = e^t / (I - v_r), S = 3, z(T-) = 2, z(0+) = 2/3.

// The same neuron as compiled equations, through AutoDiffModel's Reset.
struct LifEquations {
  static constexpr int kNumStates = 1;
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "lif-compiled";
    s.time_unit = "1";
    s.states = {{"v", "1", "membrane potential"}};
    s.parameters = {{"I", 1.5}, {"theta", 1.0}, {"v_r", 0.0}};
    SurfaceInfo spike{"spike", SurfaceKind::kReset, "v reaches theta"};
    spike.direction = +1;
    s.surfaces = {spike};
    s.phase_reference = {0, +1, -1};
    s.initial_state = {0.0};
    s.default_t_end = 10;
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T* p, T* f) const {
    f[0] = p[0] - x[0];
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T* p) const {
    return x[0] - p[1];
  }
  template <class T>
  T Wall(int, const DiscreteState&, const T*, const T*) const {
    return T(0.0);
  }
  template <class T>
  void Reset(int, const DiscreteState&, const T*, const T* p, T* x_after) const {
    x_after[0] = p[2];
  }
};

class LeakyIntegrateAndFire : public ::testing::TestWithParam<bool> {
 protected:
  static ResetCycle Make(bool compiled) {
    return Compute(compiled ? std::unique_ptr<HybridModel>(new AutoDiffModel<LifEquations>())
                            : LoadModelFile(ModelPath("lif")));
  }
};

TEST_P(LeakyIntegrateAndFire, PeriodMultiplierAndSaltation) {
  const ResetCycle c = Make(GetParam());
  ASSERT_TRUE(c.cycle.ok());
  EXPECT_NEAR(c.cycle.period, std::log(3.0), 1e-9);
  ASSERT_EQ(c.cycle.multipliers.size(), 1u);
  EXPECT_NEAR(std::abs(c.cycle.multipliers[0]), 1.0, 1e-8);
  const Event& spike = c.cycle.trajectory.events.back();
  ASSERT_TRUE(spike.IsReset());
  EXPECT_NEAR(spike.x_before[0], 1.0, 1e-12);  // on the guard
  EXPECT_EQ(spike.x[0], 0.0);                   // reset to v_r
  EXPECT_NEAR(SaltationMatrix(spike)(0, 0), 3.0, 1e-9);
  EXPECT_EQ(c.cycle.x0[0], 0.0);  // phase zero just after the reset
}

TEST_P(LeakyIntegrateAndFire, IprcOnBothSidesOfTheReset) {
  const ResetCycle c = Make(GetParam());
  ASSERT_TRUE(c.iprc.ok());
  EXPECT_NEAR(c.iprc.z0[0], 2.0 / 3.0, 1e-8);
  for (const IprcSample& s : c.iprc.samples) {
    if (s.event >= 0) continue;
    EXPECT_NEAR(s.z[0], std::exp(s.t) / 1.5, 1e-8) << "t = " << s.t;
  }
  // The last two samples are the reset's sides: z(T-) = 2, z(T+) = z(0+) = 2/3.
  const auto& samples = c.iprc.samples;
  ASSERT_GE(samples.size(), 2u);
  EXPECT_NEAR(samples[samples.size() - 2].z[0], 2.0, 1e-8);
  EXPECT_NEAR(samples.back().z[0], 2.0 / 3.0, 1e-8);
  EXPECT_LT(c.iprc.max_normalization_error, 1e-8);
}

TEST_P(LeakyIntegrateAndFire, PeriodSensitivitiesOfFieldGuardAndReset) {
  const ResetCycle c = Make(GetParam());
  ASSERT_TRUE(c.iprc.ok());
  EXPECT_NEAR(PeriodSensitivity(c, "I"), -4.0 / 3.0, 1e-8);     // the field
  EXPECT_NEAR(PeriodSensitivity(c, "theta"), 2.0, 1e-8);        // the guard
  EXPECT_NEAR(PeriodSensitivity(c, "v_r"), -2.0 / 3.0, 1e-8);  // the reset map
}

INSTANTIATE_TEST_SUITE_P(FileAndCompiled, LeakyIntegrateAndFire, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "Compiled" : "File"; });

TEST(LeakyIntegrateAndFireBruteForce, AgreesWithTheAdjoint) {
  const ResetCycle c = Compute(LoadModelFile(ModelPath("lif")));
  ASSERT_TRUE(c.cycle.ok());
  EXPECT_LT(WorstBruteForceDifference(c), 1e-4);
}

// ---------------------------------------------------------------------------------------------
// Bouncing ball with a kick: x' = v, v' = -g; impact at x = l falling, v -> -e v + D. g = 1,
// e = 0.5, D = 1: v* = 2, T = 4, z(t) = (-1.5, -4 + 1.5 t), S = [[-1, 0], [0.75, -0.5]].

class BouncingBall : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { c_ = new ResetCycle(Compute(LoadModelFile(ModelPath("bouncing_ball")))); }
  static void TearDownTestSuite() { delete c_; }
  static ResetCycle* c_;
};
ResetCycle* BouncingBall::c_ = nullptr;

TEST_F(BouncingBall, PeriodMultipliersAndSaltation) {
  ASSERT_TRUE(c_->cycle.ok());
  EXPECT_NEAR(c_->cycle.period, 4.0, 1e-8);
  ASSERT_EQ(c_->cycle.multipliers.size(), 2u);
  EXPECT_NEAR(std::abs(c_->cycle.multipliers[0]), 1.0, 1e-8);
  EXPECT_NEAR(std::abs(c_->cycle.multipliers[1]), 0.5, 1e-8);
  EXPECT_NEAR(c_->cycle.x0[0], 0.0, 1e-9);
  EXPECT_NEAR(c_->cycle.x0[1], 2.0, 1e-8);
  Matrix expected(2, 2);
  expected << -1.0, 0.0, 0.75, -0.5;
  EXPECT_LT((SaltationMatrix(c_->cycle.trajectory.events.back()) - expected).norm(), 1e-8);
}

TEST_F(BouncingBall, IprcOnBothSidesOfTheImpact) {
  ASSERT_TRUE(c_->iprc.ok());
  for (const IprcSample& s : c_->iprc.samples) {
    if (s.event >= 0) continue;
    EXPECT_NEAR(s.z[0], -1.5, 1e-8) << "t = " << s.t;
    EXPECT_NEAR(s.z[1], -4.0 + 1.5 * s.t, 1e-8) << "t = " << s.t;
  }
  const auto& samples = c_->iprc.samples;
  EXPECT_NEAR(samples[samples.size() - 2].z[1], 2.0, 1e-8);  // z(T-) = (-1.5, 2)
  EXPECT_NEAR(samples.back().z[1], -4.0, 1e-8);              // z(0+) = (-1.5, -4)
}

TEST_F(BouncingBall, PeriodSensitivitiesOfFieldGuardAndReset) {
  ASSERT_TRUE(c_->iprc.ok());
  EXPECT_NEAR(PeriodSensitivity(*c_, "g"), -4.0, 1e-8);
  EXPECT_NEAR(PeriodSensitivity(*c_, "D"), 4.0, 1e-8);
  EXPECT_NEAR(PeriodSensitivity(*c_, "e"), 8.0, 1e-8);
  EXPECT_NEAR(PeriodSensitivity(*c_, "l"), 0.0, 1e-8);
}

// Raising the ground lifts the whole hop: gamma_1 = (1, 0) at every phase.
TEST_F(BouncingBall, ShapeResponseToTheGroundIsATranslation) {
  ASSERT_TRUE(c_->iprc.ok());
  const ShapeResponse shape = ComputeShapeResponse(
      *c_->model, c_->cycle, c_->iprc, c_->model->spec().ParameterIndex("l"), {});
  ASSERT_TRUE(shape.ok()) << shape.message;
  for (const ShapeSample& s : shape.samples) {
    EXPECT_NEAR(s.gamma1[0], 1.0, 1e-8) << "t = " << s.t;
    EXPECT_NEAR(s.gamma1[1], 0.0, 1e-8) << "t = " << s.t;
  }
}

// T = 2 D / (g (1 - e)) where the returns start on the guard itself: a tiny hop at a tight atol
// (the first step ends with x still a rounding below the ground) and a slowly settling one.
TEST(BouncingBallCycles, StartsOnTheGuardDoNotFireTheReset) {
  struct Case { double D, e, atol; };
  for (const Case& c : {Case{0.01, 0.5, 1e-15}, Case{1e-3, 0.5, 1e-16}, Case{1.0, 0.99, 1e-10}}) {
    auto model = LoadModelFile(ModelPath("bouncing_ball"));
    model->SetParameter("D", c.D);
    model->SetParameter("e", c.e);
    CycleOptions options;
    options.simulation.accuracy.atol = c.atol;
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), options);
    ASSERT_TRUE(cycle.ok()) << "D = " << c.D << ", e = " << c.e << ": " << cycle.message;
    const double period = 2 * c.D / (1 - c.e);
    EXPECT_NEAR(cycle.period, period, 1e-7 * period) << "D = " << c.D << ", e = " << c.e;
  }
}

TEST_F(BouncingBall, BruteForceAgreesWithTheAdjoint) {
  ASSERT_TRUE(c_->cycle.ok());
  EXPECT_LT(WorstBruteForceDifference(*c_), 1e-4);
}

// ---------------------------------------------------------------------------------------------
// The hopper: a reset (touchdown) at the same instant as a field jump (flight to stance), and a
// second jump where the thrust starts. No closed form: the brute force and finite differences.

class Hopper : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { c_ = new ResetCycle(Compute(LoadModelFile(ModelPath("hopper")))); }
  static void TearDownTestSuite() { delete c_; }
  static ResetCycle* c_;
};
ResetCycle* Hopper::c_ = nullptr;

TEST_F(Hopper, OneResetAndTheSurfacesThroughItsGuard) {
  ASSERT_TRUE(c_->cycle.ok());
  int resets = 0;
  for (const Event& e : c_->cycle.trajectory.events) resets += e.IsReset();
  EXPECT_EQ(resets, 1);
  // Touchdown, liftoff, the bottom of stance, the apex: no spurious crossing just after the reset.
  EXPECT_EQ(c_->cycle.trajectory.events.size(), 6u);
  EXPECT_GT(c_->cycle.trajectory.events.front().t, 0.1);
  EXPECT_NEAR(std::abs(c_->cycle.multipliers.at(1)), 0.798, 1e-3);
}

TEST_F(Hopper, PeriodSensitivitiesAgreeWithFiniteDifferences) {
  ASSERT_TRUE(c_->iprc.ok());
  // l0 only translates the hop (y enters as y - l0): dT/dl0 = 0, to the accuracy of z here.
  EXPECT_NEAR(PeriodSensitivity(*c_, "l0"), 0.0, 1e-4);
  for (const std::string name : {"thrust", "r", "omega", "g"}) {
    const int p = c_->model->spec().ParameterIndex(name);
    const FiniteDifferenceSensitivity fd =
        FiniteDifferenceSensitivityOf(*c_->model, c_->cycle, p, {});
    ASSERT_TRUE(fd.ok()) << fd.message;
    const double analytic = PeriodSensitivity(*c_, name);
    EXPECT_NEAR(analytic, fd.dT_dp, 1e-5 * std::abs(fd.dT_dp)) << name;
  }
}

TEST_F(Hopper, BruteForceAgreesWithTheAdjoint) {
  ASSERT_TRUE(c_->cycle.ok());
  EXPECT_LT(WorstBruteForceDifference(*c_), 1e-3);
}

// A reset that ends sliding: x' = 1, y' = 1 up to y = h, then along it until x + y = L resets
// (x, y) to (0, 0). T = L - h, dT/dL = 1, dT/dh = -1; h is where the state slides, along a hard
// wall y <= h or along a switching surface whose sides both point into it (Filippov). The reset
// used to leave the Filippov sliding on (T = 2.5), and dT/dh missed the wall's offset that the
// reset ends (0).
TEST(SlidingEndedByAReset, PeriodAndSensitivitiesInClosedForm) {
  const std::string head =
      "format = \"nsprc-model 1\"\nname = \"slide-then-reset\"\n"
      "state = [{ name = \"x\", init = 0 }, { name = \"y\", init = 0 }]\n"
      "[parameters]\nL = 2.5\nh = 1.0\n";
  const std::string reset =
      "[[resets]]\nname = \"back\"\nguard = \"x + y - L\"\nset = \"\"\"\nx = 0\ny = 0\"\"\"\n"
      "[phase]\nreset = \"back\"\n";
  const std::string wall = head + "[dynamics]\nequations = \"\"\"\nx' = 1\ny' = 1\n\"\"\"\n" +
                           "[[walls]]\nname = \"top\"\nc = \"h - y\"\n" + reset;
  const std::string surface =
      head + "[dynamics]\nequations = \"\"\"\nabove = y > h\nx' = 1\n"
             "y' = if above then -1 else 1\n\"\"\"\n" + reset;
  for (const std::string& text : {wall, surface}) {
    const ResetCycle c = Compute(ModelFromText(text, "slide-then-reset.toml"));
    ASSERT_TRUE(c.iprc.ok());
    EXPECT_NEAR(c.cycle.period, 1.5, 1e-9);
    EXPECT_NEAR(PeriodSensitivity(c, "L"), 1.0, 1e-8);
    EXPECT_NEAR(PeriodSensitivity(c, "h"), -1.0, 1e-8);
  }
}

// The integrate-and-fire neuron on a fast scale, v' = (I - v) / tau:
// T = tau log(I / (I - theta)), dT/dI = tau (1/I - 1/(I - theta)), dT/dtau = T / tau.
ResetCycle FastLif(double tau, double t_end) {
  return Compute(ModelFromText(
      "format = \"nsprc-model 1\"\nname = \"fast-lif\"\nt_end = " + FormatNumber(t_end) +
          "\nstate = [{ name = \"v\", init = 0 }]\n[parameters]\nI = 1.5\ntheta = 1.0\ntau = " +
          FormatNumber(tau) +
          "\n[dynamics]\nequations = \"v' = (I - v)/tau\"\n"
          "[[resets]]\nname = \"spike\"\nguard = \"v - theta\"\ndirection = \"rising\"\n"
          "set = \"v = 0\"\n[phase]\nreset = \"spike\"\n",
      "fast-lif.toml"));
}

void ExpectFastLifClosedForm(const ResetCycle& c, double tau) {
  ASSERT_TRUE(c.iprc.ok()) << c.cycle.message;
  const double period = tau * std::log(3.0);
  EXPECT_NEAR(c.cycle.period, period, 1e-9 * period);
  EXPECT_NEAR(PeriodSensitivity(c, "I"), tau * (1 / 1.5 - 2.0), 1e-8 * tau);
  EXPECT_NEAR(PeriodSensitivity(c, "tau"), std::log(3.0), 1e-8);
}

// The adjoint and its quadratures are in time units: with absolute tolerances of 1e-10 they were
// good to 7e-6 only on a microsecond scale.
TEST(LeakyIntegrateAndFireOnAFastScale, PeriodSensitivitiesInClosedForm) {
  ExpectFastLifClosedForm(FastLif(1e-6, 1e-5), 1e-6);
}

// A period 1e-9 of the model's run time: the steps after each reset start far below 1e-13 of the
// horizon, where a fixed minimum step stopped the transient with step_too_small.
TEST(LeakyIntegrateAndFireOnAFastScale, FarBelowTheModelsRunTime) {
  ExpectFastLifClosedForm(FastLif(1e-8, 10.0), 1e-8);
}

}  // namespace
}  // namespace nsprc
