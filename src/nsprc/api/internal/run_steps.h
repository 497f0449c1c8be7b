#pragma once

// Internal to the api layer: the steps every analysis call takes in the same way.

#include <chrono>
#include <string>

#include "nsprc/api/report_text.h"
#include "nsprc/api/run_record.h"
#include "nsprc/io/cycle_output.h"
#include "nsprc/io/staged_folder.h"

namespace nsprc {

// Starts a record: the analysis' name, the model as configured (copied, so that the record
// outlives the caller's instance) and the options as given.
template <class Record, class Options>
Record StartRecord(const std::string& analysis, const HybridModel& model, const Options& options) {
  Record record;
  record.command = analysis;
  record.model = model.Clone();
  record.options = options;
  return record;
}

// The provenance to write: the target's, with the run's options from their field list.
template <class Options>
Provenance ProvenanceOf(const OutputTarget& target, const Options& options) {
  Provenance provenance = target.provenance;
  provenance.options = CollectOptions(options);
  return provenance;
}

// A run's output folder, written all or nothing (see StagedFolder): writers write into dir(),
// Commit() swaps it in. Made after the options are validated, so that bad input writes nothing;
// it holds the target's lock for the rest of the run.
class StagedOutput {
 public:
  explicit StagedOutput(const RunContext& context);  // nothing staged without an output target
  bool active() const { return folder_ != nullptr; }
  const std::filesystem::path& dir() const { return folder_->staging(); }
  // Swaps the folder in; the files are named as the user named the target.
  WrittenFiles Commit(const CycleOutput& written);

 private:
  std::unique_ptr<StagedFolder> folder_;
  std::filesystem::path shown_;
};

// For a run that stopped at or after its cycle: summary.json alone, with the run's status.
template <class Options>
void WriteStopped(StagedOutput& stage, const RunContext& context, RunRecord& run,
                  const Options& options, const Accuracy& accuracy, const LimitCycle& cycle) {
  if (!stage.active()) return;
  run.output = stage.Commit(WriteStoppedRun(stage.dir(), *run.model,
                                            {run.command, run.status.code, run.status.message},
                                            accuracy, cycle, ProvenanceOf(*context.output, options)));
}

// Finds the cycle (FindModelCycle) and tells the context as soon as it is found.
LimitCycle FindCycleFor(const HybridModel& model, const CycleOptions& options,
                        const RunContext& context);

// The first step of every run that starts from the cycle: finds it into run.cycle; if there is
// none, records the status, writes the summary and returns false.
template <class Record, class Options>
bool FindCycleOrStop(Record& run, StagedOutput& stage, const CycleOptions& cycle_options,
                     const Options& options, const RunContext& context) {
  run.cycle = FindCycleFor(*run.model, cycle_options, context);
  if (run.cycle.ok()) return true;
  run.status = CycleFailureStatus(run.cycle);
  WriteStopped(stage, context, run, options, options.accuracy, run.cycle);
  return false;
}

class Stopwatch {
 public:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace nsprc
