#pragma once

#include "nsprc/api/run_record.h"
#include "nsprc/io/bench_output.h"

namespace nsprc {

// nsprc bench: speed on this machine, measured in one run, so that the ratios hold whatever the
// machine's load: one period, the analytical iPRC end to end, the brute force.
struct BenchRunOptions {
  int phases = 250;  // of both iPRCs
  std::string file;  // the same model as a model file, timed side by side (empty: none)
  int runs = 5;      // rounds behind each median, each timing every figure once
  bool skip_bruteforce = false;

  template <class Self, class Visitor>
  static void Fields(Self& self, Visitor& visit) {
    visit({"phases", "Phases of both iPRCs, 1 to 100000 (fewer: a quicker run)", PhaseCount()}, self.phases);
    visit({.name = "file",
           .doc = "The same model as a model file: one period and the iPRC end to end are timed "
                  "for it too, side by side, with their ratios to the model's",
           .type_name = "FILE"},
          self.file);
    visit({"runs",
           "Rounds behind each median, each timing one period and then the iPRC, 1 to 100 (1: a "
           "quicker run of a large model)",
           Between(1, 100)},
          self.runs);
    visit({.name = "skip_bruteforce",
           .doc = "Leave out the brute force (for large models, where it takes long)",
           .flag = "--no-bruteforce"},
          self.skip_bruteforce);
  }
};

struct BenchRun : RunRecord {
  BenchRunOptions options;
  LimitCycle cycle;
  BenchReport bench;

  std::string BriefReport() const override;

 protected:
  std::string ResultsReport() const override;
  std::string FilesText() const override;
};

// Writes bench.json. The brute force uses Fitzpatrick et al.'s one-sided settings.
BenchRun RunBench(const HybridModel& model, const BenchRunOptions& options = {},
                  const RunContext& context = {});

}  // namespace nsprc
