#include "nsprc/prc/sweep_shard.h"

#include <charconv>

#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "nsprc/model/option_fields.h"

namespace nsprc {
namespace {

// As many shards as a grid may have points (parameter_sweep.cpp's limit).
constexpr long kMaxShards = 1'000'000;

bool ReadWhole(std::string_view text, long& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc() && end == text.data() + text.size();
}

}  // namespace

std::vector<int> SweepShard::Points(int grid_points) const {
  std::vector<int> points;
  for (int i = index - 1; i < grid_points; i += count) points.push_back(i);
  return points;
}

std::string SweepShard::Text() const {
  std::string text = std::to_string(index);
  text += '/';
  text += std::to_string(count);
  return text;
}

SweepShard ParseSweepShard(std::string_view text) {
  std::string where = OptionName("shard");
  where += ' ';
  where += QuoteInput(text);
  const size_t slash = text.find('/');
  long index = 0, count = 0;
  if (slash == std::string_view::npos || !ReadWhole(text.substr(0, slash), index) ||
      !ReadWhole(text.substr(slash + 1), count)) {
    throw InputError(where + ": expected K/N, shard K of N (whole numbers, 1 <= K <= N), e.g. 2/3");
  }
  if (count < 1 || count > kMaxShards) {
    throw InputError(where + ": N must be from 1 to " + std::to_string(kMaxShards));
  }
  if (index < 1 || index > count) {
    throw InputError(where + ": K must be from 1 to N = " + std::to_string(count) +
                     " (shards are counted from 1)");
  }
  return {static_cast<int>(index), static_cast<int>(count)};
}

}  // namespace nsprc
