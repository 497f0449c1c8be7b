// A sweep's tables read back: sweep.csv and shard.csv give the points they were written from,
// so that writing them again gives the same text; a table that is not a sweep's is named.

#include "nsprc/io/sweep_table.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "nsprc/model/errors.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;

std::vector<SweepAxis> Axes() { return {ParseSweepAxis("w=0.5:2:4"), ParseSweepAxis("b=1,3")}; }

// One point of each kind: ok with complex multipliers, no oscillation with an observed rhythm and
// a message that needs quotes, interrupted with nothing computed.
std::vector<SweepPoint> Points() {
  SweepPoint ok;
  ok.index = 2;
  ok.values = {1, 1};
  ok.period = 6.283185307179586;
  ok.multipliers = {{1.0000000000000002, 0}, {0.1, -0.25}};
  ok.max_multiplier = std::abs(ok.multipliers[1]);
  ok.trivial_multiplier_error = 2.2e-16;
  ok.max_normalization_error = 3.5e-9;
  ok.rhythm = "y = 0+";
  ok.events = "y = 0-; y = 0+";
  ok.rhythm_period = ok.period;
  ok.same_rhythm = RhythmMatch::kSame;
  ok.counters = {1234, 5678, 90, 12, 3, 4};
  ok.seconds = 0.0125;
  SweepPoint observed;
  observed.index = 5;
  observed.values = {1.5, 3};
  observed.status = SweepStatus::kNoOscillation;
  observed.message = "no event, \"quiet\";\nbut a rhythm";
  observed.rhythm = "x = 1+";
  observed.rhythm_period = 230.5;
  observed.observed = true;
  observed.same_rhythm = RhythmMatch::kDifferent;
  observed.seconds = 1.5;
  SweepPoint stopped;
  stopped.index = 7;
  stopped.values = {2, 3};
  stopped.status = SweepStatus::kInterrupted;
  return {ok, observed, stopped};
}

TEST(SweepTable, ReadBackAsWritten) {
  const std::vector<SweepPoint> points = Points();
  const std::string sweep = SweepCsv(Axes(), points), details = SweepDetailsCsv(points, 2);
  const std::vector<SweepPoint> read = ReadSweepTables(sweep, details, Axes(), 2, "'shard'");
  ASSERT_EQ(read.size(), points.size());
  for (size_t j = 0; j < points.size(); ++j) {
    SCOPED_TRACE("point " + std::to_string(points[j].index));
    EXPECT_EQ(read[j].index, points[j].index);
    EXPECT_EQ(read[j].values, points[j].values);
    EXPECT_EQ(read[j].status, points[j].status);
    EXPECT_EQ(read[j].message, points[j].message);
    EXPECT_EQ(read[j].multipliers, points[j].multipliers);
    EXPECT_EQ(read[j].observed, points[j].observed);
    EXPECT_EQ(read[j].same_rhythm, points[j].same_rhythm);
    EXPECT_EQ(read[j].seconds, points[j].seconds);
    EXPECT_EQ(read[j].counters.steps, points[j].counters.steps);
    EXPECT_EQ(read[j].counters.events, points[j].counters.events);
  }
  // Every other field: the tables written again are the same text.
  EXPECT_EQ(SweepCsv(Axes(), read), sweep);
  EXPECT_EQ(SweepDetailsCsv(read, 2), details);
}

TEST(SweepTable, TablesOfAnotherSweepAreNamed) {
  const std::vector<SweepPoint> points = Points();
  const std::string sweep = SweepCsv(Axes(), points), details = SweepDetailsCsv(points, 2);
  const auto message = [](const std::string& s, const std::string& d,
                          const std::vector<SweepAxis>& axes, int states) {
    try {
      ReadSweepTables(s, d, axes, states, "'shard'");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message(sweep, details, {ParseSweepAxis("w=0.5:2:4")}, 2),
              HasSubstr("'shard': sweep.csv: its header is not that of a sweep of w"));
  EXPECT_THAT(message(sweep, details, Axes(), 3), HasSubstr("shard.csv: its header is not"));
  EXPECT_THAT(message(sweep, SweepDetailsCsv({points[0]}, 2), Axes(), 2),
              HasSubstr("shard.csv has 1 points, sweep.csv 3"));
  std::string bad = sweep;
  bad.replace(bad.find(",ok,"), 4, ",fine,");
  EXPECT_THAT(message(bad, details, Axes(), 2),
              HasSubstr("sweep.csv, line 2, column status: 'fine' is not a sweep point's status"));
  EXPECT_THAT(message(SweepCsv(Axes(), {points[1], points[0]}),
                      SweepDetailsCsv({points[1], points[0]}, 2), Axes(), 2),
              HasSubstr("column index: '2' is not after the row before's"));
  std::vector<SweepPoint> beyond = {points[0]};
  beyond[0].index = 8;  // the grid has 4 x 2 points
  EXPECT_THAT(message(SweepCsv(Axes(), beyond), SweepDetailsCsv(beyond, 2), Axes(), 2),
              HasSubstr("'8' is not a whole number from 0 to 7"));
}

}  // namespace
}  // namespace nsprc
