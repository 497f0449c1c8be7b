// Limit cycles: periods against closed forms, the monodromy's invariants, and clear statuses when
// there is no stable cycle.

#include "nsprc/orbit/limit_cycle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "models/registry.h"
#include "nsprc/model/active_field.h"
#include "nsprc/model_file/file_model.h"
#include "nsprc/model/autodiff_model.h"
#include "nsprc/orbit/cycle_measures.h"
#include "nsprc/orbit/monodromy.h"
#include "sim/test_models.h"

namespace nsprc {

// Found by GoogleTest through argument-dependent lookup, so it must live in CycleStatus' namespace.
void PrintTo(CycleStatus status, std::ostream* os) { *os << ToString(status); }

namespace {

constexpr double kSquarePeriod = 6.76618295818624;

// A Stuart-Landau oscillator (w = 2, b = 1) driving kChain decaying states z_i' = x - k_i z_i. The
// Jacobian is block lower triangular, so the Floquet multipliers are the oscillator's, 1 and
// exp(-2 T), and exp(-k_i T), with T = 2 pi. Past 8 states the monodromy takes its dynamic path.
template <int kChain>
struct DrivenChain {
  static double Rate(int i) { return 0.1 * (i + 1); }
  static ModelSpec Spec() {
    ModelSpec s;
    s.name = "driven-chain";
    s.title = "Stuart-Landau oscillator driving a chain of decaying states";
    s.time_unit = "1";
    s.states = {{"x", "1", ""}, {"y", "1", ""}};
    for (int i = 0; i < kChain; ++i) {
      s.states.push_back({"z", "1", ""});
      s.states.back().name += std::to_string(i);
    }
    s.surfaces = {{"y = 0", SurfaceKind::kMarker, ""}};
    s.phase_reference = {0, +1};
    s.initial_state.assign(2 + kChain, 0.0);
    s.initial_state[0] = 0.5;
    s.default_t_end = 50.0;
    return s;
  }
  template <class T>
  void Field(const DiscreteState&, const T* x, const T*, T* f) const {
    const T r2 = x[0] * x[0] + x[1] * x[1];
    f[0] = x[0] - 2.0 * x[1] - r2 * (x[0] - x[1]);
    f[1] = 2.0 * x[0] + x[1] - r2 * (x[0] + x[1]);
    for (int i = 0; i < kChain; ++i) f[2 + i] = x[0] - Rate(i) * x[2 + i];
  }
  template <class T>
  T Surface(int, const DiscreteState&, const T* x, const T*) const {
    return x[1];
  }
};

template <int kChain>
void ExpectDrivenChainMultipliers() {
  const AutoDiffModel<DrivenChain<kChain>> model;
  const LimitCycle cycle = FindLimitCycle(model, model.InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  const double period = 2 * std::numbers::pi;
  EXPECT_NEAR(cycle.period, period, 1e-8 * period);
  std::vector<double> expected = {1.0, std::exp(-2 * period)};
  for (int i = 0; i < kChain; ++i)
    expected.push_back(std::exp(-DrivenChain<kChain>::Rate(i) * period));
  std::sort(expected.rbegin(), expected.rend());
  ASSERT_EQ(cycle.multipliers.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    // The trivial one as in StuartLandauHasItsExactPeriodAndMultipliers. The period's relative
    // error e (1e-8 at most, as tested) moves exp(-k T) by k T exp(-k T) e < 0.4 e; the monodromy
    // itself is known to better than that.
    EXPECT_NEAR(std::abs(cycle.multipliers[i]), expected[i], i == 0 ? 1e-7 : 1e-8)
        << "multiplier " << i;
  }
}

// States beyond 1e154 overflow a plain sum of squares (a transient from 1e300 reported that its
// returns "still differ by -nan").
TEST(LimitCycle, RelativeDistanceOfHugeStatesIsFinite) {
  const Vector w = Vector::Ones(2);
  Vector a(2), b(2);
  a << 1.5e300, 1e300;
  b << 1e300, 1e300;
  EXPECT_NEAR(RelativeDistance(a, b, w), 0.5e300 / (std::sqrt(2.0) * 1e300), 1e-15);
  a << 1.5, 1.0;
  b << 1.0, 1.0;
  EXPECT_EQ(RelativeDistance(a, b, w), 0.5 / std::sqrt(2.0));
}

TEST(LimitCycle, StuartLandauHasItsExactPeriodAndMultipliers) {
  auto model = MakeBuiltinModel("stuart-landau");
  const double w = model->parameter("w"), b = model->parameter("b");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  const double period = 2 * std::numbers::pi / (w - b);
  // rtol = 1e-10 over one period; Newton closes the orbit to the integration accuracy.
  EXPECT_NEAR(cycle.period, period, 1e-8 * period);
  EXPECT_LT(cycle.closure_residual, 1e-8);
  // The radial multiplier of the Hopf normal form is exp(-2 T).
  ASSERT_EQ(cycle.multipliers.size(), 2u);
  EXPECT_NEAR(std::abs(cycle.multipliers[0]), 1.0, 1e-7);
  EXPECT_NEAR(std::abs(cycle.multipliers[1]), std::exp(-2 * period), 1e-8);
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-7);
}

TEST(LimitCycle, SquareWallsPeriodAndSuperstableMultiplier) {
  auto model = MakeBuiltinModel("square-walls");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  EXPECT_NEAR(cycle.period, kSquarePeriod, 1e-8 * kSquarePeriod);
  // Landing on a wall collapses the normal direction: the non-trivial multiplier is exactly 0.
  ASSERT_EQ(cycle.multipliers.size(), 2u);
  EXPECT_NEAR(std::abs(cycle.multipliers[1]), 0.0, 1e-12);
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-7);
  // One period: 4 landings and 4 liftoffs, the last being the phase reference at T.
  EXPECT_EQ(cycle.trajectory.events.size(), 8u);
  EXPECT_EQ(cycle.trajectory.events.back().t, cycle.period);
}

// With a slow expansion (a = 1e-5) the orbit is nearly the inscribed circle and meets each wall
// almost tangentially: within one step the state went 1.6e-5 beyond a wall and back, CVODES saw
// no landing, and the cycle found (ok) was three turns long. Exact: from the liftoff (1, a/w) the
// free flow e^(a t) R(w t) lands on y = 1 at t1, and the slide x' = a x - w from x_L lifts off at
// x = -a/w; each quarter takes t1 plus that slide.
TEST(LimitCycle, SquareWallsLandsOnEveryWallWhenItNearlyGrazes) {
  auto model = MakeBuiltinModel("square-walls");
  const double a = 1e-5, w = 1.0;
  model->SetParameter("a", a);
  // y(t) = e^(a t) (sin w t + (a / w) cos w t) reaches 1 first between t = 1 and pi / 2, where its
  // slope is nearly 0: by bisection.
  double below = 1.0, above = std::numbers::pi / 2;
  for (int i = 0; i < 100; ++i) {
    const double t = 0.5 * (below + above);
    (std::exp(a * t) * (std::sin(w * t) + a / w * std::cos(w * t)) < 1 ? below : above) = t;
  }
  const double t1 = 0.5 * (below + above);
  const double x_landing = std::exp(a * t1) * (std::cos(w * t1) - a / w * std::sin(w * t1));
  const double slide = std::log((w / a + a / w) / (w / a - x_landing)) / a;
  const double period = 4 * (t1 + slide);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  EXPECT_NEAR(cycle.period, period, 1e-7 * period);
  EXPECT_EQ(cycle.trajectory.events.size(), 8u);  // a landing and a liftoff on each wall
}

// A jump surface 3e-5 inside the Stuart-Landau circle: the cycle crosses it and back within one
// step at the default tolerances, which the root finding (comparing a step's ends) cannot see.
// The message says so and what to do, not that the cycle comes within 1e-17 of it "without
// crossing it"; with tighter tolerances both crossings are located and the cycle is ok.
TEST(LimitCycle, ACrossingAndBackWithinOneStepIsNamedAsSuch) {
  const std::string text =
      "format = \"nsprc-model 1\"\nname = \"sl-graze\"\nt_end = 50\n"
      "state = [{ name = \"x\", init = 0.5 }, { name = \"y\", init = 0 }]\n"
      "[parameters]\nw = 2.0\nk = 0.01\nd = 3e-5\n"
      "[dynamics]\nequations = \"\"\"\nr2 = x^2 + y^2\n"
      "x' = x - w*y - r2*x + k*heav(y - 1 + d)\ny' = w*x + y - r2*y\n\"\"\"\n"
      "[phase]\nsurface = \"y\"\ndirection = \"rising\"\n";
  const auto model = ModelFromText(text, "sl-graze.toml");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kNearGrazing) << cycle.message;
  EXPECT_NE(cycle.message.find("and back within one integration step"), std::string::npos)
      << cycle.message;
  CycleOptions tight;
  tight.simulation.accuracy.rtol = tight.simulation.accuracy.atol.all = 1e-13;
  const LimitCycle located = FindLimitCycle(*model, model->InitialState(), tight);
  EXPECT_EQ(located.status, CycleStatus::kOk) << located.message;
}

TEST(LimitCycle, MonodromyMapsTheFlowDirectionToItself) {
  auto model = MakeBuiltinModel("sns-hip");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
  ActiveField active(*model);
  Vector f(model->num_states());
  active.Field(cycle.discrete0, cycle.x0.data(), f.data());
  // M F(x0) = F(x(T)) = F(x0) on a periodic orbit, to the integration accuracy.
  EXPECT_LT((cycle.monodromy * f - f).norm() / f.norm(), 1e-6);
  EXPECT_NEAR(cycle.period, 540.956, 0.01);
  EXPECT_LT(cycle.trivial_multiplier_error, 1e-6);
  EXPECT_LT(cycle.closure_residual, 1e-8);
  for (size_t i = 1; i < cycle.multipliers.size(); ++i) {
    EXPECT_LT(std::abs(cycle.multipliers[i]), 0.01) << "multiplier " << i;  // strongly stable
  }
}

// Three methods: the Magnus sweep along the stored cycle (what FindLimitCycle uses), CVODES
// forward sensitivities during the integration, and CVODES on the linear flow with its own steps.
TEST(LimitCycle, MonodromyByMagnusMatchesSensitivitiesAndALinearFlowSweep) {
  for (const char* name : {"sns-hip", "square-walls", "stuart-landau"}) {
    auto model = MakeBuiltinModel(name);
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
    ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
    SimulationOptions variational;
    variational.variational = true;
    const SimulationResult one =
        IntegrateOnePeriod(*model, cycle.x0, cycle.discrete0, 3 * cycle.period, variational);
    ASSERT_TRUE(one.ok()) << one.message;
    const MonodromyResult by_linear_flow =
        MonodromyByLinearFlow(*model, cycle.trajectory, Accuracy{});
    ASSERT_TRUE(by_linear_flow.ok()) << by_linear_flow.message;
    const Matrix& sweep = by_linear_flow.matrix;
    const double scale = cycle.monodromy.cwiseAbs().maxCoeff();
    // All three are integrated to rtol = 1e-10; the sweeps also carry the dense output's error.
    EXPECT_LT((one.variational - cycle.monodromy).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << name << "\n"
        << cycle.monodromy << "\nsensitivities:\n"
        << one.variational;
    EXPECT_LT((sweep - cycle.monodromy).cwiseAbs().maxCoeff(), 1e-6 * scale)
        << name << "\n"
        << cycle.monodromy << "\nlinear flow:\n"
        << sweep;
  }
}

// The coarse monodromy a Newton step takes: fewer, longer Magnus steps, close to the cycle's own.
TEST(LimitCycle, CoarseMonodromyForANewtonStepIsCloseToTheAccurateOne) {
  for (const char* name : {"sns-hip", "square-walls", "stuart-landau"}) {
    auto model = MakeBuiltinModel(name);
    const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
    ASSERT_EQ(cycle.status, CycleStatus::kOk) << cycle.message;
    const MonodromyResult coarse = Monodromy(*model, cycle.trajectory, nullptr, /*coarse=*/true);
    ASSERT_TRUE(coarse.ok()) << coarse.message;
    const double scale = cycle.monodromy.cwiseAbs().maxCoeff();
    EXPECT_LT((coarse.matrix - cycle.monodromy).cwiseAbs().maxCoeff(), 1e-5 * scale) << name;
  }
}

// Started near the cycle, Newton starts from a coarse return and integrates its first iterate
// at a looser tolerance (or, if that iterate is already closer than the looser integration
// resolves, integrates it again accurately). Either way the cycle is the one found from a
// settled transient: same period, phase-zero state and steps (its period integrated accurately).
TEST(LimitCycle, AStartNearTheCycleFindsTheSameCycle) {
  for (const char* name : {"sns-hip", "stuart-landau", "square-walls"}) {
    auto model = MakeBuiltinModel(name);
    const LimitCycle settled = FindLimitCycle(*model, model->InitialState());
    ASSERT_EQ(settled.status, CycleStatus::kOk) << settled.message;
    for (const double offset : {0.0, 1e-3}) {  // on the cycle, and off it (inward: walls)
      CycleOptions near;
      near.near_cycle_period = settled.period;
      Vector x0 = settled.x0;
      x0 *= 1 - offset;
      const LimitCycle cycle = FindLimitCycle(*model, x0, near);
      ASSERT_EQ(cycle.status, CycleStatus::kOk) << name << " " << offset << ": " << cycle.message;
      EXPECT_NEAR(cycle.period, settled.period, 1e-9 * settled.period) << name << " " << offset;
      EXPECT_LT((cycle.x0 - settled.x0).cwiseAbs().maxCoeff(),
                1e-7 * settled.x0.cwiseAbs().maxCoeff())
          << name << " " << offset;
      const double steps = static_cast<double>(cycle.trajectory.times.size());
      EXPECT_NEAR(steps, static_cast<double>(settled.trajectory.times.size()), 0.02 * steps)
          << name << " " << offset;
    }
  }
}

// A step's propagator kept as the blocks of its groups (states 0 and 2 coupled, 1 alone), or as
// the identity: U^T z equals the block-diagonal matrix's, also after the steps of a later part
// are appended (their chunks move over).
TEST(LimitCycle, StepPropagatorsApplyTheirBlocksTransposed) {
  const std::vector<std::vector<int>> groups = {{0, 2}, {1}};
  Matrix u(3, 3);
  u << 1, 0, 2,  //
      0, 5, 0,   //
      3, 0, 4;
  const double blocks[] = {1, 3, 2, 4, 5};  // {0, 2} column-major, then {1}
  StepPropagators first, later;
  first.n = later.n = 3;
  first.Append({}, groups, blocks);
  later.Append({}, {}, nullptr);  // the identity
  later.Append({}, groups, blocks);
  first.Append(std::move(later));
  ASSERT_EQ(first.steps.size(), 3u);
  EXPECT_TRUE(later.steps.empty());
  const Vector z = (Vector(3) << 0.5, -1.0, 2.0).finished();
  Vector out(3);
  for (size_t step : {size_t{0}, size_t{2}}) {
    first.ApplyTransposed(step, z, out);
    EXPECT_LT((out - u.transpose() * z).cwiseAbs().maxCoeff(), 1e-15) << step;
  }
  first.ApplyTransposed(1, z, out);
  EXPECT_EQ(out, z);
}

TEST(LimitCycle, DrivenChainMultipliersWithEightStates) { ExpectDrivenChainMultipliers<6>(); }
TEST(LimitCycle, DrivenChainMultipliersWithTwelveStates) { ExpectDrivenChainMultipliers<10>(); }
// One group of 20 coupled states: the sweep's dynamic exponential.
TEST(LimitCycle, DrivenChainMultipliersWithTwentyStates) { ExpectDrivenChainMultipliers<18>(); }

TEST(LimitCycle, WithoutSodiumCurrentTheHipDoesNotOscillate) {
  auto model = MakeBuiltinModel("sns-hip");
  model->SetParameter("GNa", 0.0);  // no persistent sodium: the CPG decays to rest
  CycleOptions options;
  options.max_quiet_time_factor = 0.4;  // give up after 2000 ms without a phase event
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), options);
  EXPECT_EQ(cycle.status, CycleStatus::kNoOscillation);
  EXPECT_NE(cycle.message.find("theta = 10 deg"), std::string::npos) << cycle.message;
  EXPECT_NE(cycle.message.find("settles to a fixed point"), std::string::npos) << cycle.message;
  EXPECT_EQ(cycle.period, 0.0);  // no number that could be mistaken for a period
}

// Oscillating between its walls but never reaching x = 5, the phase reference asked for: the
// message says it may oscillate without crossing it (it only said it settles or wanders off).
TEST(LimitCycle, AnOscillationThatNeverReachesItsPhaseReferenceIsSaidToSwitch) {
  const auto model = ModelFromText(
      "format = \"nsprc-model 1\"\nname = \"square\"\nt_end = 10\n"
      "state = [{ name = \"x\", init = 1 }, { name = \"y\", init = 0 }]\n"
      "[parameters]\na = 0.2\nw = 1.0\n"
      "[dynamics]\nequations = \"\"\"\nx' = a*x - w*y\ny' = w*x + a*y\n\"\"\"\n"
      "[[walls]]\nname = \"right\"\nc = \"1 - x\"\n[[walls]]\nname = \"top\"\nc = \"1 - y\"\n"
      "[[walls]]\nname = \"left\"\nc = \"1 + x\"\n[[walls]]\nname = \"bottom\"\nc = \"1 + y\"\n"
      "[phase]\nsurface = \"x - 5\"\ndirection = \"rising\"\n",
      "square.toml");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  EXPECT_EQ(cycle.status, CycleStatus::kNoOscillation);
  EXPECT_NE(cycle.message.find("or oscillates without crossing its phase reference that way"),
            std::string::npos)
      << cycle.message;
}

TEST(LimitCycle, TransientBudgetTooShortIsNotConverged) {
  auto model = MakeBuiltinModel("stuart-landau");
  CycleOptions options;
  options.max_transient_periods = 2;
  options.transient_tolerance = 1e-14;  // unreachable in two periods from r = 0.5
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState(), options);
  EXPECT_EQ(cycle.status, CycleStatus::kNotConverged);
  EXPECT_FALSE(cycle.message.empty());
}

// With a = 1 the variational flow stays bounded and the multipliers are the closed forms; with
// a = 1000 the same multipliers are exact, but the flow of z grows to e^998 on the way, which no
// double holds: the cycle search reports a linear-flow failure naming the sweep, not a number.
TEST(LimitCycle, TransientGrowthBeyondDoubleRangeIsALinearFlowFailure) {
  auto model = testing::Make<testing::TransientGrowth>();
  const LimitCycle bounded = FindLimitCycle(*model, model->InitialState());
  ASSERT_EQ(bounded.status, CycleStatus::kOk) << bounded.message;
  EXPECT_NEAR(bounded.period, 2 * std::numbers::pi, 1e-8);
  ASSERT_EQ(bounded.multipliers.size(), 3u);
  // The three multipliers, by decreasing modulus, each to the integration accuracy (rtol 1e-10
  // over one period, and the dense output's error in the Magnus sweep).
  EXPECT_NEAR(std::abs(bounded.multipliers[0] - 1.0), 0.0, 1e-6);
  EXPECT_NEAR(bounded.multipliers[1].real(), std::exp(-2 * std::numbers::pi), 1e-6);
  EXPECT_NEAR(bounded.multipliers[2].real(), std::exp(-4 * std::numbers::pi), 1e-6);

  model->SetParameter("a", 1000.0);
  const LimitCycle overflowed = FindLimitCycle(*model, model->InitialState());
  EXPECT_EQ(overflowed.status, CycleStatus::kLinearFlowFailed);
  EXPECT_STREQ(ToString(overflowed.status), "linear_flow_failed");
  EXPECT_NE(overflowed.message.find("monodromy (Magnus sweep) stopped in segment"),
            std::string::npos)
      << overflowed.message;
  EXPECT_NE(overflowed.message.find("not finite"), std::string::npos) << overflowed.message;
}

// A model whose derivatives are not finite on the cycle: the linear-flow monodromy reports it
// on its first segment instead of throwing.
TEST(LimitCycle, MonodromyByLinearFlowReportsANonFiniteJacobian) {
  auto model = testing::Make<testing::NonFiniteJacobian>();
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  model->SetParameter("nan", 1.0);
  const MonodromyResult m = MonodromyByLinearFlow(*model, cycle.trajectory, Accuracy{});
  EXPECT_EQ(m.status, LinearFlowStatus::kNonFinite);
  EXPECT_STREQ(ToString(m.status), "non_finite");
  EXPECT_NE(m.message.find("monodromy (linear-flow sweep) stopped in segment 1 of"),
            std::string::npos)
      << m.message;
  EXPECT_NE(m.message.find("not finite"), std::string::npos) << m.message;
}

}  // namespace
}  // namespace nsprc
