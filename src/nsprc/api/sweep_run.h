#pragma once

#include <string>
#include <vector>

#include "nsprc/api/model_catalogue.h"
#include "nsprc/api/run_record.h"
#include "nsprc/prc/parameter_sweep.h"

namespace nsprc {

// nsprc sweep: period, Floquet multipliers, rhythm and adjoint iPRC at every point of a grid.
struct SweepRunOptions {
  Accuracy accuracy;
  // NAME=START:STOP:COUNT or NAME=V1,V2,... each; the grid is their product
  std::vector<std::string> params;
  IprcOptions iprc;                 // its accuracy is set from `accuracy`
  SweepOptions sweep;               // only its own fields (threads) are read from here
  // K/N: only shard K of N of the grid (SweepShard); empty: the whole grid
  std::string shard;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    Accuracy::Fields(self.accuracy, visit);
    visit({.name = "params",
           .doc = "A swept parameter: COUNT equally spaced values from START to STOP inclusive, "
                  "or the values listed (repeatable: the grid is the product, the last varying "
                  "fastest)",
           .flag = "--param",
           .type_name = "NAME=START:STOP:COUNT|NAME=V1,V2,...",
           .required = true},
          self.params);
    IprcOptions::Fields(self.iprc, visit);
    SweepOptions::Fields(self.sweep, visit);
    visit({.name = "shard",
           .doc = "Compute only shard K of N of the grid, K from 1 to N: point i (counted from "
                  "0 in grid order) belongs to shard i mod N + 1; sweep-merge joins the shards' "
                  "folders into the whole sweep's",
           .type_name = "K/N",
           .nonempty = true},
          self.shard);
  }
  // The library's options for `model`, validated: throws InputError naming the problem.
  SweepOptions ToSweepOptions(const HybridModel& model) const;
  // Throws InputError for a swept parameter that the request also sets (--set): the sweep's
  // reference is the model without the sweep, and a value set for it contradicts that.
  void CheckRequest(const ModelRequest& request) const;
  // The name of the folder a front end writes to when given none: the model's, or for a shard
  // "MODEL-shard-K-of-N", so that shards run without one never replace each other's.
  std::string FolderName(const std::string& model) const;
};

struct SweepRun : RunRecord {
  SweepRunOptions options;
  ParameterSweep sweep;
  int merged_shards = 0;  // the shards it was merged from (MergeSweepShards), else 0

  std::string BriefReport() const override;

 protected:
  std::string ResultsReport() const override;
  std::string FilesText() const override;
};

// Points without a stable cycle are results of the sweep, not its failure: the run is ok unless
// it was interrupted (the progress callback threw Interrupted; the points done are kept). With an
// output target it writes as points complete (sweep.csv every few seconds, one iPRC file per ok
// point) and at the end sweep.csv, summary.json and the plot (and a shard's shard.csv).
SweepRun RunSweep(const HybridModel& model, const SweepRunOptions& options,
                  const RunContext& context = {});

}  // namespace nsprc
