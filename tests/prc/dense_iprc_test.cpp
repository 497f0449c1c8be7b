// The adjoint iPRC as a continuous function of t (IprcOptions::record_dense): against the
// samples, the closed forms of method.md, and both sides of every event.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>

#include "models/registry.h"
#include "nsprc/prc/adjoint_iprc.h"
#include "prc/closed_forms.h"

namespace nsprc {
namespace {

struct DenseCycle {
  std::unique_ptr<HybridModel> model;
  LimitCycle cycle;
  Iprc iprc;
};

DenseCycle ComputeDense(const std::string& name, int phases) {
  DenseCycle c;
  c.model = MakeBuiltinModel(name);
  c.cycle = FindLimitCycle(*c.model, c.model->InitialState());
  EXPECT_TRUE(c.cycle.ok()) << c.cycle.message;
  if (!c.cycle.ok()) return c;
  IprcOptions options;
  options.phases = phases;
  options.record_dense = true;
  c.iprc = ComputeIprc(*c.model, c.cycle, options);
  EXPECT_TRUE(c.iprc.ok()) << c.iprc.message;
  EXPECT_TRUE(c.iprc.has_dense());
  EXPECT_EQ(c.iprc.segment_pieces.size(), c.cycle.trajectory.segments.size() + 1);
  return c;
}

// The segment of positive length with t strictly inside, or -1.
int SegmentStrictlyContaining(const Trajectory& tr, double t) {
  for (size_t s = 0; s < tr.segments.size(); ++s) {
    if (tr.segments[s].t_begin < t && t < tr.segments[s].t_end) return static_cast<int>(s);
  }
  return -1;
}

// The two samples of event e: before it, after it (in forward time).
std::pair<const IprcSample*, const IprcSample*> EventSides(const Iprc& iprc, int e) {
  const IprcSample* before = nullptr;
  const IprcSample* after = nullptr;
  for (const IprcSample& s : iprc.samples) {
    if (s.event != e) continue;
    (before ? after : before) = &s;
  }
  return {before, after};
}

double RelativeError(const Vector& z, const Vector& expected) {
  return (z - expected).norm() / expected.norm();
}

// --- (a) Every sample on its segment. ---

class DenseIprcSamples : public ::testing::TestWithParam<std::string> {};

TEST_P(DenseIprcSamples, EqualsEverySampleOnItsSegment) {
  const DenseCycle c = ComputeDense(GetParam(), 100);
  ASSERT_TRUE(c.iprc.has_dense());
  const Trajectory& tr = c.cycle.trajectory;
  // Interior samples are interpolated from the step's polynomial that the piece stores
  // re-expanded about the step's other end, and a segment's ends are where its first and last
  // steps begin and land: only rounding differs.
  const double tolerance = 1e-12;
  int compared = 0;
  for (const IprcSample& sample : c.iprc.samples) {
    if (sample.event >= 0 || sample.t <= 0.0) continue;
    const int s = SegmentStrictlyContaining(tr, sample.t);
    ASSERT_GE(s, 0) << "t = " << sample.t;
    EXPECT_LT(RelativeError(c.iprc.Evaluate(sample.t, s), sample.z), tolerance)
        << "t = " << sample.t;
    ++compared;
  }
  EXPECT_GE(compared, 90);
  // At phase zero: the first sample, z(0+) where the sweep ended.
  ASSERT_EQ(c.iprc.samples.front().t, 0.0);
  EXPECT_LT(RelativeError(c.iprc.Evaluate(0.0, 0), c.iprc.samples.front().z), tolerance);
  // At each segment's events: its end is the side before the first, the next segment's start
  // the side after the last.
  size_t sides = 0;
  for (size_t s = 0; s < tr.segments.size(); ++s) {
    const auto [first, end] = tr.EventsEnding(s);
    if (first == end) continue;
    const double t = tr.events[first].t;
    const IprcSample* before = EventSides(c.iprc, static_cast<int>(first)).first;
    ASSERT_NE(before, nullptr);
    EXPECT_LT(RelativeError(c.iprc.Evaluate(t, static_cast<int>(s)), before->z), tolerance)
        << "before event " << first << " at t = " << t;
    ++sides;
    if (s + 1 == tr.segments.size()) continue;
    const IprcSample* after = EventSides(c.iprc, static_cast<int>(end - 1)).second;
    ASSERT_NE(after, nullptr);
    EXPECT_LT(RelativeError(c.iprc.Evaluate(t, static_cast<int>(s + 1)), after->z), tolerance)
        << "after event " << end - 1 << " at t = " << t;
    ++sides;
  }
  EXPECT_EQ(sides, 2 * tr.events.size());  // no events at one instant in these cycles
}

INSTANTIATE_TEST_SUITE_P(Models, DenseIprcSamples,
                         ::testing::Values("stuart-landau", "square-walls", "sns-hip"));

// --- (b) Between the samples, against the closed forms. ---

TEST(DenseIprc, StuartLandauMatchesTheClosedFormAtRandomTimes) {
  const DenseCycle c = ComputeDense("stuart-landau", 10);  // few samples: z comes from the pieces
  ASSERT_TRUE(c.iprc.has_dense());
  const double w = c.model->parameter("w"), b = c.model->parameter("b");
  std::mt19937 random(11);
  std::uniform_real_distribution<double> uniform(0.0, c.cycle.period);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    const double t = uniform(random);
    const int s = SegmentStrictlyContaining(c.cycle.trajectory, t);
    ASSERT_GE(s, 0) << "t = " << t;
    worst = std::max(
        worst, RelativeError(c.iprc.Evaluate(t, s), nsprc::testing::StuartLandauIprc(w, b, t)));
  }
  // rtol = 1e-10 accumulated over one period of the cycle and the sweep.
  EXPECT_LT(worst, 3e-8);
}

TEST(DenseIprc, SquareWallsMatchesTheClosedFormAtRandomTimesIncludingSliding) {
  const DenseCycle c = ComputeDense("square-walls", 10);
  ASSERT_TRUE(c.iprc.has_dense());
  const Trajectory& tr = c.cycle.trajectory;
  std::mt19937 random(13);
  std::uniform_real_distribution<double> uniform(0.0, c.cycle.period);
  int sliding = 0;
  for (int i = 0; i < 1000; ++i) {
    const double t = uniform(random);
    // Event times are located to ~1e-8: keep clear of them, as the closed form's are exact.
    bool near_event = false;
    for (const Event& e : tr.events) near_event |= std::abs(e.t - t) < 1e-6;
    if (near_event) continue;
    const int s = SegmentStrictlyContaining(tr, t);
    ASSERT_GE(s, 0) << "t = " << t;
    const Vector z = c.iprc.Evaluate(t, s);
    // As the Stuart-Landau's: rtol = 1e-10 accumulated over the cycle and the sweep.
    EXPECT_LT((z - nsprc::testing::SquareWallsIprc(t)).cwiseAbs().maxCoeff(), 1e-7)
        << "t = " << t << " z = " << z.transpose();
    bool slides = false;
    for (int j = 0; j < c.model->num_walls(); ++j) slides |= tr.segments[s].discrete.Sliding(j);
    sliding += slides;
  }
  EXPECT_GT(sliding, 100);  // the sliding segments are a good part of the period
}

// The coarse z(t) (IprcOptions::coarse_dense: cubic Hermite pieces between the cycle's step
// propagators, for a start's H) against the accurate one at random times away from events.
TEST(DenseIprc, CoarseDenseIsCloseToTheAccurateOneAndCostsNoIntegration) {
  for (const char* name : {"stuart-landau", "square-walls", "sns-hip"}) {
    const DenseCycle c = ComputeDense(name, 10);
    ASSERT_TRUE(c.iprc.has_dense()) << name;
    ASSERT_TRUE(c.cycle.propagators) << name;
    IprcOptions options;
    options.phases = 10;
    options.record_dense = true;
    options.coarse_dense = true;
    const Iprc coarse = ComputeIprc(*c.model, c.cycle, options);
    ASSERT_TRUE(coarse.ok() && coarse.has_dense()) << name << ": " << coarse.message;
    EXPECT_EQ(coarse.counters.steps, 0) << name;  // no adjoint integration
    const Trajectory& tr = c.cycle.trajectory;
    std::mt19937 random(17);
    std::uniform_real_distribution<double> uniform(0.0, c.cycle.period);
    double worst = 0.0, scale = 0.0;
    for (int i = 0; i < 2000; ++i) {
      const double t = uniform(random);
      bool near_event = false;
      for (const Event& e : tr.events) near_event |= std::abs(e.t - t) < 1e-6 * c.cycle.period;
      const int s = SegmentStrictlyContaining(tr, t);
      if (near_event || s < 0) continue;
      const Vector accurate = c.iprc.Evaluate(t, s);
      worst = std::max(worst, (coarse.Evaluate(t, s) - accurate).cwiseAbs().maxCoeff());
      scale = std::max(scale, accurate.cwiseAbs().maxCoeff());
    }
    // Inside a long step the stiff modes of z decay in a boundary layer that the cubic only
    // follows roughly (1e-4 of z's scale, where the step is long for sns-hip's sodium gates);
    // H averages that out (network_validation_test: the start's H to 1e-6).
    EXPECT_LT(worst, 1e-3 * scale) << name;
  }
}

// --- (c) Just before and after each event: the event-side samples, the jump resolved. ---

class DenseIprcEvents : public ::testing::TestWithParam<std::string> {};

TEST_P(DenseIprcEvents, EachSideOfAnEventIsItsSample) {
  const DenseCycle c = ComputeDense(GetParam(), 50);
  ASSERT_TRUE(c.iprc.has_dense());
  const Trajectory& tr = c.cycle.trajectory;
  const double delta = 1e-9 * c.cycle.period;
  int jumps = 0;
  for (size_t s = 0; s + 1 < tr.segments.size(); ++s) {
    const auto [first, end] = tr.EventsEnding(s);
    if (first == end || tr.segments[s + 1].t_begin == tr.segments[s + 1].t_end) continue;
    const double t = tr.events[first].t;
    const IprcSample* before = EventSides(c.iprc, static_cast<int>(first)).first;
    const IprcSample* after = EventSides(c.iprc, static_cast<int>(end - 1)).second;
    ASSERT_TRUE(before && after);
    // z moves by about |dz/dt| delta within delta of the event.
    EXPECT_LT(RelativeError(c.iprc.Evaluate(t - delta, static_cast<int>(s)), before->z), 1e-7)
        << "before event " << first << " at t = " << t;
    EXPECT_LT(RelativeError(c.iprc.Evaluate(t + delta, static_cast<int>(s + 1)), after->z), 1e-7)
        << "after event " << end - 1 << " at t = " << t;
    jumps += RelativeError(before->z, after->z) > 1e-3;
  }
  EXPECT_GT(jumps, 0);  // some events make z jump: a wrong side would be seen
}

INSTANTIATE_TEST_SUITE_P(Models, DenseIprcEvents, ::testing::Values("square-walls", "sns-hip"));

// --- The contract around it. ---

TEST(DenseIprc, NotRecordedUnlessAsked) {
  auto model = MakeBuiltinModel("stuart-landau");
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  IprcOptions options;
  options.phases = 10;
  const Iprc iprc = ComputeIprc(*model, cycle, options);
  EXPECT_FALSE(iprc.has_dense());
  EXPECT_TRUE(iprc.dense.empty());
  EXPECT_THROW(iprc.Evaluate(1.0, 0), std::logic_error);
}

TEST(DenseIprc, EvaluateRefusesAMissingSegmentAndClampsTime) {
  const DenseCycle c = ComputeDense("stuart-landau", 10);
  ASSERT_TRUE(c.iprc.has_dense());
  const int segments = static_cast<int>(c.cycle.trajectory.segments.size());
  EXPECT_THROW(c.iprc.Evaluate(1.0, segments), std::out_of_range);
  EXPECT_THROW(c.iprc.Evaluate(1.0, -1), std::out_of_range);
  // Outside its segment a side is held at the segment's end, not extrapolated.
  const double t_end = c.cycle.trajectory.segments[0].t_end;
  EXPECT_EQ(c.iprc.Evaluate(t_end + 1.0, 0), c.iprc.Evaluate(t_end, 0));
}

}  // namespace
}  // namespace nsprc
