// Parameter sweeps: periods and iPRCs against the closed forms at every grid point, the grid's
// order, results independent of the thread count, failed points recorded, the rhythm signature,
// and bad sweeps rejected before any computation.

#include "nsprc/prc/parameter_sweep.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "models/registry.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/prc/rhythm_signature.h"
#include "prc/closed_forms.h"
#include "sim/test_models.h"

namespace nsprc {
namespace {

using nsprc::testing::kPeriod;
using nsprc::testing::StuartLandauIprc;

constexpr double kPi = std::numbers::pi;

SweepOptions Sweep(std::vector<std::string> axes, int threads = 0) {
  SweepOptions options;
  for (const auto& text : axes) options.axes.push_back(ParseSweepAxis(text));
  options.iprc.phases = 20;
  options.threads = threads;
  return options;
}

TEST(ParameterSweep, AxisValuesAreEquallySpacedAndRounded) {
  const SweepAxis axis = ParseSweepAxis("gfb=0.02:0.4:20");
  EXPECT_EQ(axis.name, "gfb");
  const std::vector<double> values = axis.Values();
  ASSERT_EQ(values.size(), 20u);
  EXPECT_EQ(values.front(), 0.02);
  EXPECT_EQ(values[1], 0.04);  // not 0.039999999999999994
  EXPECT_EQ(values[10], 0.22);
  EXPECT_EQ(values.back(), 0.4);
  EXPECT_EQ(ParseSweepAxis("w=+3:1:3").Values(), (std::vector<double>{3, 2, 1}));  // descending
  EXPECT_EQ(ParseSweepAxis("w=2:2:1").Values(), std::vector<double>{2});
}

// Listed values: as given (any spacing, any order), their text exact, the text read back as the
// same axis.
TEST(ParameterSweep, ListedAxisValuesAreTheValuesGiven) {
  const std::vector<double> values = {0.3, 0.1 + 0.2, 0.02, 1.0 / 3};
  const SweepAxis axis = SweepAxis::Listed("gfb", values);
  EXPECT_EQ(axis.Values(), values);
  EXPECT_EQ(axis.count, 4);
  EXPECT_EQ(axis.start, 0.3);
  EXPECT_EQ(axis.stop, 1.0 / 3);
  EXPECT_EQ(axis.Text(), "gfb=0.3,0.30000000000000004,0.02,0.3333333333333333");
  const SweepAxis read = ParseSweepAxis(axis.Text());
  EXPECT_EQ(read.name, "gfb");
  EXPECT_EQ(read.Values(), values);
  EXPECT_EQ(read.Text(), axis.Text());
  EXPECT_EQ(ParseSweepAxis("w=+2").Values(), std::vector<double>{2});  // one value
  EXPECT_EQ(ParseSweepAxis("w=0.5:1:2").Text(), "w=0.5:1:2");          // a range stays one
}

// A listed axis sweeps its values in the order given: the periods are the closed form's at each.
TEST(ParameterSweep, ListedAxisIsSweptInItsOrder) {
  const auto model = MakeBuiltinModel("stuart-landau");  // b = 1
  SweepOptions options = Sweep({});
  options.axes = {SweepAxis::Listed("w", {3.0, 1.5, 2.25})};
  const ParameterSweep sweep = RunParameterSweep(*model, options);
  ASSERT_EQ(sweep.points.size(), 3u);
  const double expected[] = {3.0, 1.5, 2.25};
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE("point " + std::to_string(j));
    ASSERT_TRUE(sweep.points[j].ok()) << sweep.points[j].message;
    EXPECT_EQ(sweep.points[j].values, std::vector<double>{expected[j]});
    const double period = 2 * kPi / (expected[j] - 1);
    EXPECT_NEAR(sweep.points[j].period, period, 1e-8 * period);
  }
}

// Stuart-Landau: T = 2 pi / (w - b) and z in closed form at every point of a 4 x 3 grid, whose
// last axis varies fastest.
TEST(ParameterSweep, StuartLandauPeriodAndIprcAtEveryPoint) {
  const auto model = MakeBuiltinModel("stuart-landau");
  const ParameterSweep sweep = RunParameterSweep(*model, Sweep({"w=1.5:3:4", "b=0:0.5:3"}));
  ASSERT_EQ(sweep.points.size(), 12u);
  EXPECT_EQ(sweep.Count(SweepStatus::kOk), 12);
  EXPECT_EQ(sweep.reference.status, CycleStatus::kOk);
  // The marker is the only surface: down at x = -1, then up at phase zero, which alone shapes
  // the rhythm.
  EXPECT_EQ(sweep.reference.events, "y = 0-; y = 0+");
  EXPECT_EQ(sweep.reference.rhythm, "y = 0+");
  for (const SweepPoint& p : sweep.points) {
    SCOPED_TRACE("point " + std::to_string(p.index));
    ASSERT_TRUE(p.ok()) << p.message;
    const double w = p.values[0], b = p.values[1];
    EXPECT_EQ(w, 1.5 + 0.5 * (p.index / 3));
    EXPECT_EQ(b, 0.25 * (p.index % 3));
    const double period = 2 * kPi / (w - b);
    // rtol = 1e-10 over one period, closed by Newton shooting (as in the limit-cycle tests).
    EXPECT_NEAR(p.period, period, 1e-8 * period);
    EXPECT_EQ(p.rhythm_period, p.period);
    EXPECT_NEAR(p.max_multiplier, std::exp(-2 * period), 1e-8);
    EXPECT_LT(p.trivial_multiplier_error, 1e-7);
    EXPECT_EQ(p.same_rhythm, RhythmMatch::kSame);
    ASSERT_TRUE(p.iprc.has_value());
    EXPECT_LT(p.max_normalization_error, 1e-7);
    for (const IprcSample& s : p.iprc->samples) {
      const Vector exact = StuartLandauIprc(w, b, s.t);
      EXPECT_LT((s.z - exact).norm(), 1e-7 * exact.norm()) << "t = " << s.t;  // as for one cycle
    }
  }
}

// Square-walls: the field is linear and the walls fixed, so (a, w) -> (a c, w c) divides the
// period by c: T(0.1, 0.5) = 2 T(0.2, 1), and T(0.2, 1) is the closed form.
TEST(ParameterSweep, SquareWallsPeriodScalesWithTheRates) {
  const auto model = MakeBuiltinModel("square-walls");
  const ParameterSweep sweep = RunParameterSweep(*model, Sweep({"a=0.1:0.2:2", "w=0.5:1:2"}));
  ASSERT_EQ(sweep.points.size(), 4u);
  ASSERT_EQ(sweep.Count(SweepStatus::kOk), 4);
  EXPECT_NEAR(sweep.points[0].period, 2 * kPeriod, 2e-8 * kPeriod);
  EXPECT_NEAR(sweep.points[3].period, kPeriod, 1e-8 * kPeriod);
  // Phase zero is the liftoff from x <= 1; then each wall in turn, counter-clockwise.
  EXPECT_EQ(sweep.reference.rhythm,
            "landing y <= 1; liftoff y <= 1; landing x >= -1; liftoff x >= -1; "
            "landing y >= -1; liftoff y >= -1; landing x <= 1; liftoff x <= 1");
  EXPECT_EQ(sweep.reference.events, sweep.reference.rhythm);  // walls only
  for (const SweepPoint& p : sweep.points) {
    EXPECT_EQ(p.same_rhythm, RhythmMatch::kSame) << p.index << ": " << p.rhythm;
    EXPECT_NEAR(p.max_multiplier, 0.0, 1e-12);  // the landing projects the variation away
  }
}

// At gfb = 0.16 the neurons cross their kinks (U = 0, U = R) in another order than at the
// default 0.1, but the field's jumps and the walls come in the same order: the same rhythm.
TEST(ParameterSweep, SnsHipKinksMovingDoNotChangeTheRhythm) {
  const auto model = MakeBuiltinModel("sns-hip");
  const ParameterSweep sweep = RunParameterSweep(*model, Sweep({"gfb=0.1:0.16:2"}));
  ASSERT_EQ(sweep.Count(SweepStatus::kOk), 2);
  const SweepPoint &at_default = sweep.points[0], &stronger = sweep.points[1];
  EXPECT_EQ(at_default.events, sweep.reference.events);
  EXPECT_NE(stronger.events, sweep.reference.events);
  EXPECT_EQ(stronger.rhythm, sweep.reference.rhythm);
  EXPECT_EQ(stronger.same_rhythm, RhythmMatch::kSame);
  EXPECT_EQ(sweep.reference.rhythm,
            "theta = theta_flx+; landing I >= -I_max; liftoff I >= -I_max; theta = theta_flx-; "
            "friction sign-; theta = theta_ext+; landing I <= I_max; liftoff I <= I_max; "
            "theta = theta_ext-; friction sign+; theta = 10 deg+");
}

// w = b: r = 1 is a circle of fixed points, so there is no oscillation; the point is recorded,
// the others are computed as usual.
TEST(ParameterSweep, PointWithoutOscillationIsRecorded) {
  const auto model = MakeBuiltinModel("stuart-landau");  // b = 1
  std::vector<int> reported;
  const ParameterSweep sweep = RunParameterSweep(
      *model, Sweep({"w=0.5:2:4"}), [&](const SweepPoint& p, int done, int total) {
        reported.push_back(p.index);
        EXPECT_EQ(done, static_cast<int>(reported.size()));
        EXPECT_EQ(total, 4);
      });
  EXPECT_EQ(reported.size(), 4u);
  ASSERT_EQ(sweep.points.size(), 4u);
  const SweepPoint& still = sweep.points[1];
  EXPECT_EQ(still.values[0], 1.0);
  EXPECT_EQ(still.status, SweepStatus::kNoOscillation);
  EXPECT_NE(still.message.find("no phase-reference event"), std::string::npos) << still.message;
  EXPECT_TRUE(std::isnan(still.period));
  EXPECT_FALSE(still.iprc.has_value());
  EXPECT_TRUE(still.rhythm.empty());  // a fixed point: nothing observed either
  EXPECT_EQ(still.same_rhythm, RhythmMatch::kUnknown);
  // w < b turns clockwise, still through the marker upward (at x = -1): T = 2 pi / |w - b|.
  EXPECT_TRUE(sweep.points[0].ok()) << sweep.points[0].message;
  EXPECT_NEAR(sweep.points[0].period, 4 * kPi, 1e-8 * 4 * kPi);
  EXPECT_NEAR(sweep.points[3].period, 2 * kPi, 1e-8 * 2 * kPi);
  EXPECT_EQ(sweep.Count(SweepStatus::kOk), 3);
  EXPECT_EQ(sweep.Count(SweepStatus::kNoOscillation), 1);
}

TEST(ParameterSweep, WithoutAReferenceCycleTheFirstOkPointIsTheReference) {
  auto model = MakeBuiltinModel("stuart-landau");
  model->SetParameter("w", 1.0);  // = b: no cycle at the model's own values
  const ParameterSweep sweep = RunParameterSweep(*model, Sweep({"w=1:3:3"}));
  EXPECT_EQ(sweep.reference.status, CycleStatus::kNoOscillation);
  EXPECT_EQ(sweep.reference.point, 1);
  EXPECT_EQ(sweep.points[0].same_rhythm, RhythmMatch::kUnknown);
  EXPECT_EQ(sweep.points[1].same_rhythm, RhythmMatch::kSame);
  EXPECT_EQ(sweep.points[2].same_rhythm, RhythmMatch::kSame);
}

// The same point, bit for bit: NaN where there is no cycle, so the text of the numbers.
void ExpectSamePoint(const SweepPoint& a, const SweepPoint& b) {
  SCOPED_TRACE("point " + std::to_string(a.index));
  EXPECT_EQ(a.index, b.index);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(FormatNumber(a.period), FormatNumber(b.period));
  EXPECT_EQ(a.multipliers, b.multipliers);
  EXPECT_EQ(a.rhythm, b.rhythm);
  EXPECT_EQ(a.same_rhythm, b.same_rhythm);
  ASSERT_EQ(a.iprc.has_value(), b.iprc.has_value());
  if (!a.iprc) return;
  ASSERT_EQ(a.iprc->samples.size(), b.iprc->samples.size());
  for (size_t k = 0; k < a.iprc->samples.size(); ++k) {
    EXPECT_EQ(a.iprc->samples[k].z, b.iprc->samples[k].z);
  }
}

TEST(ParameterSweep, ResultsDoNotDependOnTheThreadCount) {
  const auto model = MakeBuiltinModel("stuart-landau");
  const ParameterSweep one = RunParameterSweep(*model, Sweep({"w=0.5:2.5:5", "b=1:1.5:2"}, 1));
  const ParameterSweep two = RunParameterSweep(*model, Sweep({"w=0.5:2.5:5", "b=1:1.5:2"}, 2));
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  ASSERT_EQ(one.points.size(), two.points.size());
  for (size_t j = 0; j < one.points.size(); ++j) ExpectSamePoint(one.points[j], two.points[j]);
  EXPECT_EQ(one.Count(SweepStatus::kNoOscillation), 2);  // w = b = 1 and w = b = 1.5
}

// Shard 2 of 3 computes points 1, 4, 7, ... exactly as the whole sweep does; its rhythms are
// compared with its own first ok point while the model's values have no cycle, and MatchRhythms
// on the three shards' points together compares them as the whole sweep does.
TEST(ParameterSweep, ShardsComputeTheirPointsAsTheWholeSweep) {
  auto model = MakeBuiltinModel("stuart-landau");
  model->SetParameter("w", 1.0);  // = b: no cycle at the model's own values
  SweepOptions options = Sweep({"w=1:3:5", "b=1:1.5:2"}, 2);
  const ParameterSweep whole = RunParameterSweep(*model, options);
  ASSERT_EQ(whole.reference.point, 1);  // (w, b) = (1, 1.5): point 0, w = b, has none
  ParameterSweep gathered;
  gathered.grid_points = 10;
  gathered.points.resize(10);
  for (int k = 1; k <= 3; ++k) {
    options.shard = SweepShard{k, 3};
    const ParameterSweep shard = RunParameterSweep(*model, options);
    EXPECT_EQ(shard.grid_points, 10);
    ASSERT_EQ(shard.points.size(), k == 1 ? 4u : 3u);
    for (size_t j = 0; j < shard.points.size(); ++j) {
      EXPECT_EQ(shard.points[j].index, k - 1 + 3 * static_cast<int>(j));
      SweepPoint same = whole.points[shard.points[j].index];
      same.same_rhythm = shard.points[j].same_rhythm;  // against the shard's own reference
      ExpectSamePoint(shard.points[j], same);
      gathered.points[shard.points[j].index] = shard.points[j];
    }
    if (k == 1) gathered.reference = shard.reference;
  }
  EXPECT_EQ(gathered.reference.point, 6);  // shard 1's first ok point: (w, b) = (2.5, 1)
  MatchRhythms(gathered);
  EXPECT_EQ(gathered.reference.point, whole.reference.point);
  for (int j = 0; j < 10; ++j) ExpectSamePoint(gathered.points[j], whole.points[j]);
}

TEST(ParameterSweep, ExceptionFromTheCallbackStopsTheSweep) {
  const auto model = MakeBuiltinModel("stuart-landau");
  EXPECT_THROW(
      RunParameterSweep(*model, Sweep({"w=2:3:4"}, 2),
                        [](const SweepPoint&, int, int) { throw std::runtime_error("disk full"); }),
      std::runtime_error);
}

// a = 1000: the cycle exists and is stable, but its variational flow leaves double range on the
// way (see TransientGrowth); the point says so, and the a = 1 point is computed as usual.
TEST(ParameterSweep, PointWhoseMonodromyOverflowsIsALinearFlowFailure) {
  const auto model = testing::Make<testing::TransientGrowth>();
  const ParameterSweep sweep = RunParameterSweep(*model, Sweep({"a=1:1000:2"}));
  ASSERT_EQ(sweep.points.size(), 2u);
  EXPECT_TRUE(sweep.points[0].ok()) << sweep.points[0].message;
  EXPECT_NEAR(sweep.points[0].period, 2 * kPi, 1e-8 * 2 * kPi);
  const SweepPoint& overflowed = sweep.points[1];
  EXPECT_EQ(overflowed.status, SweepStatus::kLinearFlowFailed);
  EXPECT_STREQ(ToString(overflowed.status), "linear_flow_failed");
  EXPECT_NE(overflowed.message.find("monodromy"), std::string::npos) << overflowed.message;
  EXPECT_FALSE(overflowed.iprc.has_value());
  EXPECT_EQ(sweep.Count(SweepStatus::kLinearFlowFailed), 1);
}

// Every cycle is found, but the iPRC is asked for at an accuracy too coarse for its own
// invariant (z . F = 1 to sqrt(rtol)): the points keep their cycle's numbers and say which step
// failed.
TEST(ParameterSweep, PointWhoseIprcFailsIsAnAdjointFailure) {
  const auto model = MakeBuiltinModel("stuart-landau");
  SweepOptions options = Sweep({"w=2.5:3:2"});
  options.iprc.accuracy = Accuracy{1e-2, 1e-2};  // z . F off by 0.13 and 0.15
  const ParameterSweep sweep = RunParameterSweep(*model, options);
  EXPECT_EQ(sweep.Count(SweepStatus::kAdjointFailed), 2);
  for (const SweepPoint& p : sweep.points) {
    EXPECT_STREQ(ToString(p.status), "adjoint_failed");
    EXPECT_EQ(p.message.rfind("iPRC: max |z . F - 1| = ", 0), 0u) << p.message;
    const double period = 2 * kPi / (p.values[0] - 1.0);
    EXPECT_NEAR(p.period, period, 1e-8 * period);  // the cycle is still reported
    EXPECT_FALSE(p.iprc.has_value());
    EXPECT_TRUE(std::isnan(p.max_normalization_error));
  }
}

// An exception inside a point's numerics is a bug, not a status: it leaves the sweep once the
// workers have stopped, whatever the thread count.
TEST(ParameterSweep, ExceptionFromAPointPropagates) {
  const auto model = testing::Make<testing::BuggyAtOne>();
  for (int threads : {1, 2}) {
    EXPECT_THROW(RunParameterSweep(*model, Sweep({"bug=0:1:4"}, threads)), std::logic_error);
  }
}

TEST(ParameterSweep, ObservedRhythmOfAModelWithoutItsPhaseReference) {
  // The default Stuart-Landau settles on r = 1 within the first half of 50 time units.
  const auto model = MakeBuiltinModel("stuart-landau");
  const ObservedRhythm seen = ObserveRhythm(*model, model->InitialState(), 50.0, {});
  ASSERT_TRUE(seen.found) << seen.message;
  EXPECT_EQ(seen.events, "y = 0+; y = 0-");
  EXPECT_EQ(seen.signature, "y = 0+");
  EXPECT_NEAR(seen.period, 2 * kPi, 1e-6);
  // Square-walls: one repeat is the eight wall events, from the smallest token on.
  const auto square = MakeBuiltinModel("square-walls");
  const ObservedRhythm walls = ObserveRhythm(*square, square->InitialState(), 60.0, {});
  ASSERT_TRUE(walls.found) << walls.message;
  EXPECT_EQ(walls.signature,
            "landing x <= 1; liftoff x <= 1; landing y <= 1; liftoff y <= 1; "
            "landing x >= -1; liftoff x >= -1; landing y >= -1; liftoff y >= -1");
  EXPECT_NEAR(walls.period, kPeriod, 1e-6 * kPeriod);
}

void ExpectInputError(const HybridModel& model, const SweepOptions& options,
                      const std::string& problem) {
  try {
    options.Validate(model);
    ADD_FAILURE() << "no error; expected one naming " << problem;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
  }
}

TEST(ParameterSweep, BadRangesAreRejectedNamingTheProblem) {
  auto expect_parse_error = [](const std::string& text, const std::string& problem) {
    try {
      ParseSweepAxis(text);
      ADD_FAILURE() << text << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
    }
  };
  expect_parse_error("gfb", "NAME=START:STOP:COUNT");
  expect_parse_error("gfb=0.1:0.3", "NAME=START:STOP:COUNT");
  expect_parse_error("=0.1:0.3:4", "NAME=START:STOP:COUNT");
  expect_parse_error("gfb=0.1:x:4", "STOP 'x' is not a number");
  expect_parse_error("gfb=nan:0.3:4", "START must be finite");
  expect_parse_error("gfb=0.1:0.3:2.5", "COUNT '2.5' is not a whole number");
  expect_parse_error("gfb=0.1:0.3:0", "COUNT must be from 1");
  expect_parse_error("gfb=0.1,x", "value 'x' is not a number");
  expect_parse_error("gfb=", "value '' is not a number");
  expect_parse_error("gfb=0.1,,0.2", "value '' is not a number");
  expect_parse_error("gfb=0.1,inf", "value must be finite");
  try {
    SweepAxis::Listed("gfb", {});
    ADD_FAILURE() << "no error for an empty list";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'gfb': no values"), std::string::npos) << e.what();
  }

  const auto hip = MakeBuiltinModel("sns-hip");
  ExpectInputError(*hip, {}, "at least one parameter");
  ExpectInputError(*hip, Sweep({"friction=0:1:2"}), "'friction' is a choice");
  ExpectInputError(*hip, Sweep({"gfx=0:1:2"}), "unknown parameter 'gfx'");
  ExpectInputError(*hip, Sweep({"gfb=0:1:2", "gfb=0:2:3"}), "swept twice");
  ExpectInputError(*hip, Sweep({"gfb=-0.1:0.3:5"}), "'gfb' must be non-negative, got -0.1");
  ExpectInputError(*hip, Sweep({"gfb=0.1:0.2:1"}), "STOP must equal START");
  ExpectInputError(*hip, Sweep({"gfb=0.1:0.1:3"}), "COUNT must be 1");
  ExpectInputError(*hip, Sweep({"gfb=0:1:1000", "dEfb=0:1:1001"}), "more than 1000000 points");
  SweepOptions listed = Sweep({});
  listed.axes = {SweepAxis::Listed("gfb", {0.1, -0.2})};
  ExpectInputError(*hip, listed, "'gfb' must be non-negative, got -0.2");
  listed.axes = {SweepAxis::Listed("gfb", {0.1, NAN})};
  ExpectInputError(*hip, listed, "every value must be finite");
  SweepOptions bad_threads = Sweep({"gfb=0:1:2"});
  bad_threads.threads = -1;
  ExpectInputError(*hip, bad_threads, "threads");
}

}  // namespace
}  // namespace nsprc
