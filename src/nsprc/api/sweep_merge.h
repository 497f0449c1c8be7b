#pragma once

#include <filesystem>
#include <vector>

#include "nsprc/api/sweep_run.h"

namespace nsprc {

// nsprc sweep-merge: the folders of a sweep's shards (nsprc sweep --shard K/N, a folder each)
// joined into the sweep a single run gives: its record, and with an output target the files a
// single run writes (sweep.csv, summary.json, the plot, the iPRC files), with the single run's
// options, so that nsprc rerun repeats the sweep whole. Only the provenance and the timings
// differ from a single run's. Throws InputError before anything is written, naming the folder
// and what is wrong: not a shard's folder, a shard that did not complete, shards of different
// sweeps (the first field that differs: the model, a parameter, a choice, an option, the number
// of shards, nsprc's version), a shard given twice, shards missing (with the points they hold),
// a shard's tables or iPRC files not those of its points.
SweepRun MergeSweepShards(const std::vector<std::filesystem::path>& folders,
                          const RunContext& context = {});

}  // namespace nsprc
