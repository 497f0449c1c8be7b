#pragma once

// A shard's folder (nsprc sweep --shard K/N) read back, for sweep-merge.

#include <filesystem>
#include <string>
#include <vector>

#include "nsprc/io/run_summary.h"
#include "nsprc/prc/parameter_sweep.h"

namespace nsprc {

// What a shard's summary.json says.
struct SweepShardSummary {
  std::filesystem::path dir;
  std::string where;  // the folder as messages name it: 'DIR'
  RunInputs inputs;   // the model, parameter values, choices and options, as rerun reads them
  std::string version;  // of nsprc that wrote it
  std::string status;   // "complete", "interrupted" or "running"
  SweepShard shard;
  SweepReference reference;  // as the shard computed it (its point: the shard's first ok point)
  double seconds = 0.0;      // the shard's wall-clock, reference included
  int threads = 1;
};

// Reads DIR/summary.json. Throws InputError naming the folder if it has none, or if it is not a
// sweep's (its "result"), has no "shard" (a sweep run whole) or is malformed.
SweepShardSummary ReadSweepShardSummary(const std::filesystem::path& dir);

// The shard's points, from its sweep.csv and shard.csv (see ReadSweepTables), for a sweep over
// `axes` of a model of `num_states` states. Throws InputError naming the folder and the file.
std::vector<SweepPoint> ReadSweepShardPoints(const SweepShardSummary& summary,
                                             const std::vector<SweepAxis>& axes, int num_states);

}  // namespace nsprc
