// Dense output reproduces the exact solution between steps to the integration accuracy.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "models/registry.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {
namespace {

TEST(DenseOutput, MatchesTheExactStuartLandauCycleBetweenSteps) {
  auto model = MakeBuiltinModel("stuart-landau");
  const double omega = model->parameter("w") - model->parameter("b");
  Vector x0(2);
  x0 << 1.0, 0.0;  // on the cycle: x = cos(omega t), y = sin(omega t)
  const SimulationResult r = Simulate(*model, x0, 0.0, 10.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const DenseOutput& dense = r.trajectory.dense;
  ASSERT_GT(dense.num_pieces(), 100);
  auto error = [&](double t, const Vector& x) {
    return std::hypot(x[0] - std::cos(omega * t), x[1] - std::sin(omega * t));
  };
  double worst_at_steps = 0.0;
  for (size_t i = 0; i < r.trajectory.times.size(); ++i) {
    worst_at_steps = std::max(worst_at_steps, error(r.trajectory.times[i], r.trajectory.states[i]));
  }
  double worst = 0.0, worst_rate = 0.0;
  Vector x(2), dx(2);
  for (int piece = 0; piece < dense.num_pieces(); piece += 7) {
    const double t = 0.5 * (dense.t_begin(piece) + dense.t_end(piece));  // mid-step
    dense.Evaluate(piece, t, x.data());
    worst = std::max(worst, error(t, x));
    dense.EvaluateDerivative(piece, t, dx.data());
    worst_rate = std::max(worst_rate, std::hypot(dx[0] + omega * std::sin(omega * t),
                                                 dx[1] - omega * std::cos(omega * t)));
  }
  // The interpolant is of the method's order: mid-step values are as accurate as the steps
  // themselves (whose global error, rtol = 1e-10 over 10 time units, is ~1e-8).
  EXPECT_LT(worst, 1.5 * worst_at_steps + 1e-10) << "at steps " << worst_at_steps;
  EXPECT_LT(worst_at_steps, 1e-7);
  EXPECT_LT(worst_rate, 1e-6);  // one order less for the derivative of the interpolant
}

TEST(DenseOutput, SegmentsTileTheRunAndSplitAtEvents) {
  auto model = MakeBuiltinModel("square-walls");
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 7.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const auto& segments = r.trajectory.segments;
  ASSERT_EQ(segments.size(), r.trajectory.events.size() + 1);
  EXPECT_EQ(segments.front().t_begin, 0.0);
  EXPECT_EQ(segments.back().t_end, 7.0);
  for (size_t i = 0; i + 1 < segments.size(); ++i) {
    EXPECT_EQ(segments[i].t_end, segments[i + 1].t_begin);
    EXPECT_EQ(segments[i].t_end, r.trajectory.events[i].t);
    EXPECT_EQ(segments[i].end_piece, segments[i + 1].first_piece);
    EXPECT_LT(segments[i].first_piece, segments[i].end_piece);
  }
}

TEST(DenseOutput, ReverseKeepsEachPieceAndOrdersThemAscending) {
  // Three pieces of different orders, appended in decreasing t as a backward sweep does.
  DenseOutput dense(2);
  const double late[] = {1.0, 2.0};                       // order 0 on [2, 3]
  const double middle[] = {3.0, 4.0, 0.5, -0.5};          // order 1 on [1, 2]
  const double early[] = {5.0, 6.0, 1.0, 1.0, 2.0, 3.0};  // order 2 on [0, 1]
  dense.Append(2.0, 3.0, 0, late);
  dense.Append(1.0, 2.0, 1, middle);
  dense.Append(0.0, 1.0, 2, early);
  Vector before(2), after(2);
  std::vector<Vector> values;
  for (int piece = 0; piece < 3; ++piece) {
    dense.Evaluate(piece, dense.t_begin(piece) + 0.25, before.data());
    values.push_back(before);
  }
  dense.Reverse();
  ASSERT_EQ(dense.num_pieces(), 3);
  for (int piece = 0; piece < 3; ++piece) {
    EXPECT_EQ(dense.t_begin(piece), piece);
    EXPECT_EQ(dense.t_end(piece), piece + 1.0);
    dense.Evaluate(piece, piece + 0.25, after.data());
    EXPECT_EQ(after, values[2 - piece]) << "piece " << piece;
  }
  EXPECT_EQ(dense.FindPiece(1.5), 1);
}

TEST(DenseOutput, LongRecordsKeepEveryPieceAcrossStorageBlocksAndCopies) {
  // 40 states at order 5 fill a storage block every few hundred pieces; each piece's constant
  // coefficients are its index, so a piece read from the wrong place shows.
  const int n = 40, pieces = 3000;
  DenseOutput dense(n);
  std::vector<double> c(6 * n);
  for (int piece = 0; piece < pieces; ++piece) {
    std::fill(c.begin(), c.end(), 0.0);
    for (int i = 0; i < n; ++i) c[i] = piece + 0.001 * i;
    dense.Append(piece, piece + 1.0, piece % 6, c.data());
  }
  const DenseOutput copy = dense;
  dense.Reverse();
  std::vector<double> x(n), y(n);
  for (int piece = 0; piece < pieces; ++piece) {
    copy.Evaluate(piece, piece + 1.0, x.data());
    dense.Evaluate(pieces - 1 - piece, piece + 1.0, y.data());
    for (int i = 0; i < n; ++i) {
      ASSERT_EQ(x[i], piece + 0.001 * i) << "piece " << piece << ", state " << i;
      ASSERT_EQ(y[i], x[i]) << "reversed piece " << piece << ", state " << i;
    }
  }
}

// A slice of a record (what a recording hands over while it goes on): its segments, events and
// pieces numbered from 0, evaluating as the record's own, reading the record's coefficients.
TEST(DenseOutput, ASliceOfARecordEvaluatesAsTheRecord) {
  auto model = MakeBuiltinModel("sns-hip");
  const SimulationResult r = Simulate(*model, model->InitialState(), 0.0, 2000.0);
  ASSERT_TRUE(r.ok()) << r.message;
  const Trajectory& whole = r.trajectory;
  ASSERT_GT(whole.segments.size(), 10u);
  const size_t first = 3, end = whole.segments.size() - 2;
  const Trajectory slice = whole.Slice(first, end);
  ASSERT_EQ(slice.segments.size(), end - first);
  EXPECT_EQ(slice.segments.front().first_piece, 0);
  EXPECT_EQ(slice.segments.front().first_event, 0);
  EXPECT_EQ(slice.events.size(), static_cast<size_t>(whole.segments[end].first_event -
                                                     whole.segments[first].first_event));
  EXPECT_EQ(slice.events.front().t, whole.events[whole.segments[first].first_event].t);
  const int offset = whole.segments[first].first_piece;
  EXPECT_EQ(slice.dense.num_pieces(), whole.segments[end - 1].end_piece - offset);
  Vector a(model->num_states()), b(model->num_states());
  for (int piece = 0; piece < slice.dense.num_pieces(); ++piece) {
    const double t = 0.5 * (slice.dense.t_begin(piece) + slice.dense.t_end(piece));
    EXPECT_EQ(slice.dense.t_begin(piece), whole.dense.t_begin(piece + offset));
    slice.dense.Evaluate(piece, t, a.data());
    whole.dense.Evaluate(piece + offset, t, b.data());
    ASSERT_EQ(a, b) << piece;
  }
  // A copy of the slice owns its coefficients: it outlives the record.
  DenseOutput copy;
  {
    const SimulationResult again = Simulate(*model, model->InitialState(), 0.0, 200.0);
    copy = again.trajectory.Slice(0, again.trajectory.segments.size()).dense;
    DenseOutput owned = copy;  // a deep copy
    copy = std::move(owned);
  }
  copy.Evaluate(copy.num_pieces() / 2, copy.t_end(copy.num_pieces() / 2), a.data());
  EXPECT_TRUE(a.allFinite());
  // A view cannot grow.
  DenseOutput view = whole.dense.Slice(0, 1);
  const std::vector<double> c(model->num_states(), 0.0);
  EXPECT_THROW(view.Append(0.0, 1.0, 0, c.data()), std::logic_error);
}

}  // namespace
}  // namespace nsprc
