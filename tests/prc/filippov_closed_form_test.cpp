// Filippov sliding against closed forms (docs/method.md): the stick-slip oscillator (the field
// jump d parallel to the normal, where the hard-wall rule would agree) and the oblique-sliding
// problem (d oblique, where only the Filippov rule z . d = 0 is right). Period, multipliers,
// z through the arcs, across both crossings and along the sticking segment, dT/dp for field and
// surface parameters, and the brute force. Integrated at rtol = atol = 1e-12.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <numbers>
#include <string>

#include "nsprc/model_file/file_model.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "nsprc/prc/bruteforce_iprc.h"
#include "nsprc/prc/iprc_agreement.h"
#include "nsprc/prc/period_sensitivity.h"
#include "nsprc/prc/sensitivity_analysis.h"

namespace nsprc {
namespace {

constexpr double kPi = std::numbers::pi;
const double kSqrt3 = std::sqrt(3.0);

std::string ModelPath(const std::string& folder) {
  return std::string(NSPRC_SOURCE_DIR) + "/models/" + folder + "/" + folder + ".toml";
}

Accuracy Tight() {
  Accuracy a;
  a.rtol = 1e-12;
  a.atol = 1e-12;
  return a;
}

struct SlidingCycle {
  std::unique_ptr<HybridModel> model;
  LimitCycle cycle;
  Iprc iprc;

  // z at t, off events, from the dense adjoint.
  Vector ZAt(double t) const { return iprc.Evaluate(t, cycle.trajectory.SegmentAt(t)); }
  // dT/dp and the iSRC of one parameter, checked against finite differences.
  SensitivityAnalysis CheckedShape(const std::string& name) const {
    SensitivityRequest request;
    request.table = {model->spec().ParameterIndex(name)};
    request.shapes = request.table;
    request.check = true;
    return AnalyzeSensitivity(*model, cycle, request);
  }
  double Sensitivity(const std::string& name) const {
    SensitivityOptions options;
    options.accuracy = Tight();
    const PeriodSensitivities s = ComputePeriodSensitivities(
        *model, cycle, iprc, {model->spec().ParameterIndex(name)}, options);
    EXPECT_TRUE(s.ok()) << s.message;
    return s.entries.at(0).dT_dp;
  }
};

SlidingCycle Compute(const std::string& folder) {
  SlidingCycle c;
  c.model = LoadModelFile(ModelPath(folder));
  CycleOptions options;
  options.simulation.accuracy = Tight();
  c.cycle = FindLimitCycle(*c.model, c.model->InitialState(), options);
  EXPECT_TRUE(c.cycle.ok()) << c.cycle.message;
  if (c.cycle.ok()) {
    IprcOptions iprc_options;
    iprc_options.accuracy = Tight();
    iprc_options.record_dense = true;
    c.iprc = ComputeIprc(*c.model, c.cycle, iprc_options);
    EXPECT_TRUE(c.iprc.ok()) << c.iprc.message;
  }
  return c;
}

// The brute force (central, eps = 1e-4, phase marker at the sliding exit) against the adjoint.
SlidingCycle ComputeFromText(const std::string& text) {
  SlidingCycle c;
  c.model = ModelFromText(text, "jump.toml");
  CycleOptions options;
  options.simulation.accuracy = Tight();
  c.cycle = FindLimitCycle(*c.model, c.model->InitialState(), options);
  EXPECT_TRUE(c.cycle.ok()) << c.cycle.message;
  if (c.cycle.ok()) {
    IprcOptions iprc_options;
    iprc_options.accuracy = Tight();
    c.iprc = ComputeIprc(*c.model, c.cycle, iprc_options);
    EXPECT_TRUE(c.iprc.ok()) << c.iprc.message;
  }
  return c;
}

// `out`, if given, receives the brute force.
double WorstBruteForceDifference(const SlidingCycle& c, BruteForceIprc* out = nullptr) {
  BruteForceOptions options;
  options.phases = 40;
  options.eps_rel = 1e-4;
  options.central = true;
  options.simulation.accuracy.rtol = 1e-12;
  options.simulation.accuracy.atol = 1e-12;
  const BruteForceIprc bruteforce = ComputeBruteForceIprc(*c.model, c.cycle, options);
  EXPECT_EQ(bruteforce.failed, 0) << bruteforce.first_failure;
  IprcOptions iprc_options;
  iprc_options.phases = options.phases;
  iprc_options.accuracy = Tight();
  const Iprc adjoint = ComputeIprc(*c.model, c.cycle, iprc_options);
  const IprcAgreement agreement = CompareIprcs(c.cycle, adjoint, bruteforce, 1e-2 * c.cycle.period);
  EXPECT_GT(agreement.phases_compared, 30);
  if (out) *out = bruteforce;
  return agreement.worst;
}

// On every arc z rotates with the flow: z(t) = R(t - t_k) z(t_k).
Vector Rotate(const Vector& z, double tau) {
  Vector out(2);
  out << std::cos(tau) * z[0] + std::sin(tau) * z[1], -std::sin(tau) * z[0] + std::cos(tau) * z[1];
  return out;
}

// ---------------------------------------------------------------------------------------------
// Stick-slip (the specification's table): T = 5 pi/3 + sqrt 3, multipliers {1, 0}.

class StickSlip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { c_ = new SlidingCycle(Compute("stick_slip")); }
  static void TearDownTestSuite() { delete c_; }
  static SlidingCycle* c_;
};
SlidingCycle* StickSlip::c_ = nullptr;

TEST_F(StickSlip, PeriodAndMultipliers) {
  ASSERT_TRUE(c_->cycle.ok());
  EXPECT_NEAR(c_->cycle.period, 5 * kPi / 3 + kSqrt3, 1e-9);
  ASSERT_EQ(c_->cycle.multipliers.size(), 2u);
  EXPECT_NEAR(std::abs(c_->cycle.multipliers[0]), 1.0, 1e-9);
  EXPECT_LT(std::abs(c_->cycle.multipliers[1]), 1e-9);  // sliding kills one direction
  EXPECT_NEAR(c_->cycle.x0[0], 1.0, 1e-10);
  EXPECT_NEAR(c_->cycle.x0[1], 1.0, 1e-10);
}

TEST_F(StickSlip, IprcMatchesTheTable) {
  ASSERT_TRUE(c_->iprc.ok());
  struct Row { double t, zx, zy; };
  const Row rows[] = {
      {1e-9, 1, -0.866025403784},
      {0.5, 0.462387866236, -1.239434331119},
      {kPi / 2 - 1e-9, -0.866025403784, -1},
      {kPi / 2 + 1e-9, -0.866025403784, -0.666666666667},
      {3.0, -0.782208509696, 0.763278646239},
      {3 * kPi / 2 - 1e-9, 0.866025403784, 0.666666666667},
      {3 * kPi / 2 + 1e-9, 0.866025403784, 0.5},
      {5.0, 0.972283874895, 0.233803478627},
      {5 * kPi / 3 + 0.5, 1, 0},  // sticking
      {c_->cycle.period - 1e-9, 1, 0},
  };
  for (const Row& r : rows) {
    const Vector z = c_->ZAt(r.t);
    EXPECT_NEAR(z[0], r.zx, 1e-8) << "t = " << r.t;
    EXPECT_NEAR(z[1], r.zy, 1e-8) << "t = " << r.t;
  }
}

TEST_F(StickSlip, PeriodSensitivities) {
  ASSERT_TRUE(c_->iprc.ok());
  EXPECT_NEAR(c_->Sensitivity("c1"), -kSqrt3, 1e-8);    // a field parameter
  EXPECT_NEAR(c_->Sensitivity("c2"), kSqrt3, 1e-8);     // the field and the exit
  EXPECT_NEAR(c_->Sensitivity("v0"), -kSqrt3 / 2, 1e-8);  // the surface translates
  EXPECT_NEAR(c_->Sensitivity("mu"), 0.0, 1e-8);        // only in the sliding mix
}

TEST_F(StickSlip, BruteForceAgreesWithTheAdjoint) {
  ASSERT_TRUE(c_->cycle.ok());
  EXPECT_LT(WorstBruteForceDifference(*c_), 1e-3);
}

// Phase zero at a marker crossed while sticking (x = 0.3 on y = v0): the monodromy carries a
// variation off the belt unchanged, so its left eigenvector had a normal part, (1, -0.17), that
// the sweep never brings back (periodicity error 0.16, status ok) and that went into dT/dv0
// through the surface's offset: -0.70 for -sqrt 3 / 2. z0 now drops it, as the sweep does.
TEST(StickSlipWithPhaseZeroWhileSticking, PeriodSensitivitiesAsFromTheSlidingExit) {
  std::ifstream file(ModelPath("stick_slip"));
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const size_t phase = text.find("[phase]");
  ASSERT_NE(phase, std::string::npos);
  text = text.substr(0, phase) + "[phase]\nsurface = \"x - 0.3\"\ndirection = \"rising\"\n";
  SlidingCycle c = ComputeFromText(text);
  ASSERT_TRUE(c.iprc.ok()) << c.iprc.message;
  EXPECT_LT(c.iprc.periodicity_error, 1e-8);
  EXPECT_NEAR(c.iprc.z0[0], 1.0, 1e-8);
  EXPECT_NEAR(c.iprc.z0[1], 0.0, 1e-8);
  EXPECT_NEAR(c.Sensitivity("v0"), -kSqrt3 / 2, 1e-8);
  EXPECT_NEAR(c.Sensitivity("c2"), kSqrt3, 1e-8);
  // The iSRC of v0, which moves the belt phase zero slides along: its forced response starts at
  // the surface's offset (from 0, its forward dT/dp was off by 0.19 and its shape by 0.3).
  const SensitivityAnalysis analysis = c.CheckedShape("v0");
  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  ASSERT_EQ(analysis.shapes.size(), 1u);
  EXPECT_LT(analysis.shapes[0].response.periodicity_error, 1e-8);
  EXPECT_LT(analysis.checks.at(0).shape.worst, 1e-5);
}

// A belt surface that k tilts, y = v0 + k x: the sliding mix a = q- / (q- - q+) moves with the
// normal, and so does the exit condition n . F- = 0. Without those terms the iSRC of k failed
// (forward dT/dp off by 0.18, shape by 1.6); dT/dk was right, z . d being 0 while sliding.
std::string StickSlipOnATiltedBeltText() {
  std::ifstream file(ModelPath("stick_slip"));
  std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::string faster = "faster = y > v0";
  EXPECT_NE(text.find(faster), std::string::npos);
  text.replace(text.find(faster), faster.size(), "faster = y - v0 - k*x > 0");
  const std::string mu = "mu = {";
  text.replace(text.find(mu), mu.size(), "k = 0.2\nmu = {");
  return text;
}

TEST(StickSlipOnATiltedBelt, TheIsrcOfTheTiltAgreesWithFiniteDifferences) {
  SlidingCycle c = ComputeFromText(StickSlipOnATiltedBeltText());
  ASSERT_TRUE(c.iprc.ok()) << c.iprc.message;
  const SensitivityAnalysis analysis = c.CheckedShape("k");
  EXPECT_TRUE(analysis.Overall().ok()) << analysis.Overall().message;
  ASSERT_EQ(analysis.shapes.size(), 1u);
  EXPECT_LT(analysis.shapes[0].forward_relative_difference, 1e-6);
  EXPECT_LT(analysis.checks.at(0).shape.worst, 1e-4);
}

// Phase zero, the exit off the tilted belt, is a tangency: n . F- = 0 there, and g at the cycle's
// state is 0 only to rounding. The brute force's unperturbed run, started on the side that
// rounding gave, crossed back into y < v0 + k x at once and stopped as grazing (t = 5e-16), and
// so did the perturbed runs of a state that g and the exit do not depend on (z, below).
TEST(StickSlipOnATiltedBelt, BruteForceFromTheSlidingExitAgreesWithTheAdjoint) {
  std::string with_z = StickSlipOnATiltedBeltText();
  const std::string y = "{ name = \"y\"";
  ASSERT_NE(with_z.find(y), std::string::npos);
  with_z.replace(with_z.find(y), y.size(), "{ name = \"z\", init = 1 },\n  " + y);
  const std::string equations = "x' = y";
  ASSERT_NE(with_z.find(equations), std::string::npos);
  with_z.replace(with_z.find(equations), equations.size(), "z' = 1 - z\n" + equations);
  for (const std::string& text : {StickSlipOnATiltedBeltText(), with_z}) {
    const SlidingCycle c = ComputeFromText(text);
    ASSERT_TRUE(c.cycle.ok()) << c.cycle.message;
    ASSERT_TRUE(c.iprc.ok()) << c.iprc.message;
    BruteForceIprc bruteforce;
    EXPECT_LT(WorstBruteForceDifference(c, &bruteforce), 1e-3) << c.model->num_states();
    EXPECT_STREQ(bruteforce.StatusCode(), "ok") << bruteforce.first_failure;
    for (const BruteForceSample& sample : bruteforce.samples) {
      EXPECT_STREQ(sample.StatusCode(), "ok") << "t = " << sample.t;
      EXPECT_TRUE(sample.z.allFinite()) << "t = " << sample.t;
    }
  }
  // At the default accuracy, the side of the belt rounding gives the cycle's state is the wrong
  // one: perturbed in z, it grazed.
  const std::unique_ptr<HybridModel> model = ModelFromText(with_z, "with-z.toml");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  // The premise: the side derived from g at the cycle's state is not the side the cycle is on.
  ASSERT_NE(model->DiscreteAt(cycle.x0).side, cycle.discrete0.side);
  BruteForceOptions options;
  options.phases = 20;
  const BruteForceIprc bruteforce = ComputeBruteForceIprc(*model, cycle, options);
  EXPECT_STREQ(bruteforce.StatusCode(), "ok") << bruteforce.first_failure;
  EXPECT_TRUE(bruteforce.samples.at(0).z.allFinite());
}

// ---------------------------------------------------------------------------------------------
// Sliding ended by a jump: the mass slides along y = v0 until x = 0.8, where a push h switches on
// and turns the field away from the line at once. The jump's saltation matrix must carry the
// whole change of field, to the free one (with the sliding one the monodromy had no multiplier 1
// and the cycle was not found), and the adjoint must not project at the liftoff or exit that
// the jump forced.

// On a hard wall y <= v0: a liftoff at the jump.
constexpr const char* kWallLiftedByAJump = R"(format = "nsprc-model 1"
name = "wall-lifted-by-a-jump"
state = [{ name = "x", init = 0 }, { name = "y", init = 0.5 }]
[parameters]
h = 0.5
[dynamics]
equations = """
right = x > 0.8
c = if y > 0 then 1 else 0.5
x' = y
y' = -(x - c) - h*right
"""
[[walls]]
name = "belt"
c = "1 - y"
[phase]
liftoff = "belt"
)";

// Along a Filippov surface y = 1 (stick-slip): an exit into y < 1 at the jump.
constexpr const char* kSlidingEndedByAJump = R"(format = "nsprc-model 1"
name = "sliding-ended-by-a-jump"
state = [{ name = "x", init = 0 }, { name = "y", init = 0.5 }]
[parameters]
h = -5
[dynamics]
equations = """
faster = y > 1
right = x > 0.8
c = if y > 0 then 1 else 0.5
x' = y
y' = if faster then -(x + 1) else -(x - c) + h*right
"""
[phase]
sliding_exit = "faster"
direction = "falling"
)";

// Sliding along y = b x ends where x = a switches both sides' y' to -k2 < 0, and a reset closes
// the cycle: every piece is linear, and the period is 0.8504761905 by hand. The crossing used to
// be taken for the start of sliding along x = a as well; with b = 0 the iPRC was NaN.
constexpr const char* kSlidingEndedAtACorner = R"(format = "nsprc-model 1"
name = "sliding-ended-at-a-corner"
state = [{ name = "x", init = 0 }, { name = "y", init = 0.4 }]
[parameters]
a = 0.6
b = 0.3
k = 2.0
s = 0.8
k2 = 1.5
d = 0.5
r = 0.4
[dynamics]
equations = """
above = y > b*x
early = x < a
x' = if above then 1 + s else 1
y' = if early then (if above then -k else k) else -k2
"""
[[resets]]
name = "drop"
guard = "y + d"
direction = "falling"
set = """
x = 0
y = r
"""
[phase]
sliding_exit = "above"
direction = "falling"
)";

// The wall lifted by the jump, with phase zero at a marker on the jump's surface: the marker is
// recorded between the jump and the liftoff, and its adjoint projection used to come before the
// jump's saltation (max |z . F - 1| 0.42, status adjoint_failed).
std::string MarkerAtTheJump() {
  std::string text = kWallLiftedByAJump;
  const std::string liftoff = "liftoff = \"belt\"";
  return text.replace(text.find(liftoff), liftoff.size(),
                      "surface = \"x - 0.8\"\ndirection = \"rising\"");
}

TEST(SlidingEndedByAJump, AdjointAgreesWithTheBruteForce) {
  for (const std::string& text : {std::string(kWallLiftedByAJump), std::string(kSlidingEndedByAJump),
                                  std::string(kSlidingEndedAtACorner), MarkerAtTheJump()}) {
    const SlidingCycle c = ComputeFromText(text);
    ASSERT_TRUE(c.cycle.ok()) << c.model->name();
    const auto& events = c.cycle.trajectory.events;
    EXPECT_TRUE(std::any_of(events.begin(), events.end(), [](const Event& e) { return e.at_jump; }))
        << c.model->name();
    EXPECT_LT(c.iprc.max_normalization_error, 1e-8) << c.model->name();
    EXPECT_LT(WorstBruteForceDifference(c), 1e-3) << c.model->name();
  }
  EXPECT_NEAR(ComputeFromText(kSlidingEndedAtACorner).cycle.period, 0.8504761905, 1e-9);
}

// A reset onto a switching surface that the state then leaves: x = 0 on "neg = x < 0", with
// x' = 1 beyond it. Met there, not grazed (the cycle used to be near_grazing, "within 0 of
// surface 'neg'"); T = k1 + sqrt(k1^2 + 2 h) from y' = k1 - t, y(0) = h, y(T) = 0.
TEST(ResetOntoASurface, IsMetNotGrazed) {
  const SlidingCycle c = ComputeFromText(R"(format = "nsprc-model 1"
name = "reset-onto-a-surface"
state = [{ name = "x", init = 0 }, { name = "y", init = 1 }]
[parameters]
k1 = 0.7
h = 1.0
w = 5.0
[dynamics]
equations = """
neg = x < 0
x' = if neg then w else 1
y' = k1 - x
"""
[[resets]]
name = "drop"
guard = "y"
direction = "falling"
set = """
x = 0
y = h
"""
[phase]
reset = "drop"
)");
  ASSERT_TRUE(c.cycle.ok()) << c.cycle.message;
  EXPECT_NEAR(c.cycle.period, 0.7 + std::sqrt(0.49 + 2.0), 1e-9);
  EXPECT_LT(WorstBruteForceDifference(c), 1e-3);
}

// ---------------------------------------------------------------------------------------------
// Oblique sliding: above y = v0 the field has an extra x-component s, so d = (s, -(c2 + mu)).
// The arcs are the stick-slip's; while sliding x' = v0 + kappa (c2 - x), kappa = s/(c2 + mu), and
// z . d = 0, z . F_s = 1 give z = (1, kappa) / x'. Everything below is closed form.

struct Oblique {
  double c1 = 0.5, c2 = 1.0, mu = 1.0, v0 = 1.0, s = 0.5;

  double Radius3() const { return 2 * c2 - 2 * c1 + v0; }
  double Landing() const { return c2 - std::sqrt(Radius3() * Radius3() - v0 * v0); }  // xL
  double Kappa() const { return s / (c2 + mu); }
  double ArcsTime() const { return 1.5 * kPi + std::asin(v0 / Radius3()); }
  double SlidingTime() const {
    return std::log(1 + Kappa() * (c2 - Landing()) / v0) / Kappa();
  }
  double Period() const { return ArcsTime() + SlidingTime(); }
  // z while sliding at x, and z(0+) carried back from the landing through the arcs and both
  // jumps at y = 0 (S = diag(1, F+_y / F-_y) there).
  Vector SlidingZ(double x) const {
    const double rate = v0 + Kappa() * (c2 - x);
    Vector z(2);
    z << 1 / rate, Kappa() / rate;
    return z;
  }
  Vector ZStart() const {
    const double r1 = v0, r2 = c2 + v0 - c1;
    Vector z = SlidingZ(Landing());
    z = Rotate(z, -std::asin(v0 / Radius3()));  // back to (2 c1 - c2 - v0, 0) at 3 pi/2+
    z[1] *= Radius3() / r2;                       // S^T at y = 0 rising: F_y from r2 to R3
    z = Rotate(z, -kPi);                          // back to (c2 + v0, 0) at pi/2+
    z[1] *= r2 / r1;                              // S^T at y = 0 falling: from r1 to r2
    return Rotate(z, -kPi / 2);                   // back to (c2, v0) at 0+
  }
};

class ObliqueSliding : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { c_ = new SlidingCycle(Compute("oblique_sliding")); }
  static void TearDownTestSuite() { delete c_; }
  static SlidingCycle* c_;
};
SlidingCycle* ObliqueSliding::c_ = nullptr;

TEST_F(ObliqueSliding, PeriodAndMultipliers) {
  ASSERT_TRUE(c_->cycle.ok());
  EXPECT_NEAR(c_->cycle.period, Oblique{}.Period(), 1e-9);
  ASSERT_EQ(c_->cycle.multipliers.size(), 2u);
  EXPECT_LT(std::abs(c_->cycle.multipliers[1]), 1e-9);
}

TEST_F(ObliqueSliding, ZIsOrthogonalToTheFieldJumpNotToTheNormal) {
  ASSERT_TRUE(c_->iprc.ok());
  const Oblique o;
  const Vector start = o.ZStart();
  EXPECT_NEAR(start[0], 1.0, 1e-12);  // z . F(0+) = 1 with F(0+) = (v0, 0): a check of ZStart
  EXPECT_NEAR(c_->iprc.z0[0], start[0], 1e-8);
  EXPECT_NEAR(c_->iprc.z0[1], start[1], 1e-8);
  // Along the first arc, and along the sticking segment at its state x(t).
  for (double t : {0.3, 1.2}) {
    const Vector z = c_->ZAt(t);
    const Vector expected = Rotate(start, t);
    EXPECT_NEAR(z[0], expected[0], 1e-8) << "t = " << t;
    EXPECT_NEAR(z[1], expected[1], 1e-8) << "t = " << t;
  }
  const double t_landing = o.ArcsTime();
  for (double fraction : {0.1, 0.5, 0.9, 1.0 - 1e-9}) {
    const double t = t_landing + fraction * o.SlidingTime();
    const int segment = c_->cycle.trajectory.SegmentAt(t);
    Vector x(2);
    c_->cycle.trajectory.StateAt(segment, t, x.data());
    const Vector z = c_->ZAt(t);
    const Vector expected = o.SlidingZ(x[0]);
    EXPECT_NEAR(z[0], expected[0], 1e-8) << "t = " << t;
    EXPECT_NEAR(z[1], expected[1], 1e-8) << "t = " << t;
    EXPECT_GT(z[1], 0.1);  // the hard-wall rule would make it 0
  }
  EXPECT_LT(c_->iprc.max_sliding_constraint, 1e-9);
}

// The adjoint from the Magnus sweep's step propagators (no dense z requested) and from the
// integrated sweep agree: both keep z . d = 0 along the sliding segment.
TEST_F(ObliqueSliding, PropagatorAndIntegratedAdjointsAgree) {
  ASSERT_TRUE(c_->iprc.ok());
  IprcOptions options;
  options.accuracy = Tight();
  const Iprc propagated = ComputeIprc(*c_->model, c_->cycle, options);
  ASSERT_TRUE(propagated.ok()) << propagated.message;
  EXPECT_LT(propagated.max_sliding_constraint, 1e-9);
  ASSERT_EQ(propagated.samples.size(), c_->iprc.samples.size());
  for (size_t i = 0; i < propagated.samples.size(); ++i) {
    EXPECT_LT((propagated.samples[i].z - c_->iprc.samples[i].z).cwiseAbs().maxCoeff(), 1e-8)
        << "t = " << propagated.samples[i].t;
  }
}

// dT/dp of the closed form T(p), by central differences of the formula itself (h = 1e-5: its
// error is about 1e-10).
double ClosedFormSensitivity(double Oblique::*parameter) {
  const double h = 1e-5;
  Oblique plus, minus;
  plus.*parameter += h;
  minus.*parameter -= h;
  return (plus.Period() - minus.Period()) / (2 * h);
}

TEST_F(ObliqueSliding, PeriodSensitivities) {
  ASSERT_TRUE(c_->iprc.ok());
  EXPECT_NEAR(c_->Sensitivity("s"), ClosedFormSensitivity(&Oblique::s), 1e-8);    // F+ only
  EXPECT_NEAR(c_->Sensitivity("v0"), ClosedFormSensitivity(&Oblique::v0), 1e-8);  // the surface
  EXPECT_NEAR(c_->Sensitivity("c1"), ClosedFormSensitivity(&Oblique::c1), 1e-8);
  EXPECT_NEAR(c_->Sensitivity("mu"), ClosedFormSensitivity(&Oblique::mu), 1e-8);
}

TEST_F(ObliqueSliding, BruteForceAgreesWithTheAdjoint) {
  ASSERT_TRUE(c_->cycle.ok());
  EXPECT_LT(WorstBruteForceDifference(*c_), 1e-3);
}

}  // namespace
}  // namespace nsprc
