#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace nsprc {

// One of `count` slices of a sweep's grid, so that a sweep too large for one machine runs as
// `count` jobs and is merged afterwards. Point i of the grid (counted from 0 in grid order, the
// last parameter varying fastest) belongs to shard i mod count + 1: interleaved rather than in
// blocks, so that every shard gets its share of each region of the grid, where neighbouring
// points cost alike. The points do not depend on one another (each starts from the model's
// initial state), so a shard computes its points exactly as the whole sweep does.
struct SweepShard {
  int index = 1;  // K, from 1 to count
  int count = 1;  // N

  bool Contains(int point) const { return point % count + 1 == index; }
  // This shard's points of a grid of `grid_points`, in grid order.
  std::vector<int> Points(int grid_points) const;
  std::string Text() const;  // "K/N"
  bool operator==(const SweepShard&) const = default;
};

// The assignment as summary.json and the documentation state it.
inline constexpr const char* kSweepShardAssignment =
    "point i (counted from 0 in grid order) belongs to shard i mod N + 1";

// Parses K/N: whole numbers with 1 <= K <= N. Throws InputError naming the shard option and the
// text.
SweepShard ParseSweepShard(std::string_view text);

}  // namespace nsprc
