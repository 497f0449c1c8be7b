// Sweep shards: K/N read and refused as typed, and the assignment, point i to shard i mod N + 1,
// a partition of the grid whatever N.

#include "nsprc/prc/sweep_shard.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "models/registry.h"
#include "nsprc/model/errors.h"
#include "nsprc/prc/parameter_sweep.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;

TEST(SweepShard, ReadsKOfN) {
  const SweepShard shard = ParseSweepShard("2/3");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 3);
  EXPECT_EQ(shard.Text(), "2/3");
  EXPECT_EQ(ParseSweepShard("1/1"), (SweepShard{1, 1}));
  EXPECT_EQ(ParseSweepShard("10/10"), (SweepShard{10, 10}));
}

TEST(SweepShard, BadShardsAreNamed) {
  const auto message = [](const std::string& text) {
    try {
      ParseSweepShard(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message("0/3"), HasSubstr("shard '0/3': K must be from 1 to N = 3"));
  EXPECT_THAT(message("4/3"), HasSubstr("shard '4/3': K must be from 1 to N = 3"));
  EXPECT_THAT(message("-1/3"), HasSubstr("K must be from 1"));
  EXPECT_THAT(message("1/0"), HasSubstr("N must be from 1"));
  for (const char* text : {"a/b", "3", "", "1/3x", " 1/3", "1.5/3", "+1/3", "1//3", "1/3/5"}) {
    EXPECT_THAT(message(text), HasSubstr("expected K/N")) << text;
  }
}

// Every point in exactly one shard, in grid order, for grids smaller and larger than N.
TEST(SweepShard, ShardsPartitionTheGrid) {
  for (int count = 1; count <= 5; ++count) {
    for (int grid = count; grid <= 13; ++grid) {
      std::vector<int> owner(grid, 0);
      for (int k = 1; k <= count; ++k) {
        const SweepShard shard{k, count};
        const std::vector<int> points = shard.Points(grid);
        EXPECT_TRUE(std::is_sorted(points.begin(), points.end()));
        for (const int i : points) {
          EXPECT_TRUE(shard.Contains(i));
          EXPECT_EQ(i % count + 1, k);
          ++owner[i];
        }
      }
      EXPECT_EQ(owner, std::vector<int>(grid, 1)) << count << " shards of " << grid;
    }
  }
}

TEST(SweepShard, MoreShardsThanPointsAreRefused) {
  const auto model = MakeBuiltinModel("stuart-landau");
  SweepOptions options;
  options.axes = {ParseSweepAxis("w=2:3:3")};
  options.shard = SweepShard{1, 4};
  try {
    options.Validate(*model);
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("the grid has 3 points, fewer than its 4 shards"));
  }
  options.shard = SweepShard{3, 3};
  EXPECT_NO_THROW(options.Validate(*model));
  EXPECT_EQ(options.PointIndices(), std::vector<int>{2});
}

}  // namespace
}  // namespace nsprc
