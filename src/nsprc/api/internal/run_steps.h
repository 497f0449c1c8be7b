#pragma once

// Internal to the api layer: the steps every analysis call takes in the same way.

#include <chrono>
#include <string>

#include "nsprc/api/run_record.h"
#include "nsprc/io/cycle_output.h"

namespace nsprc {

// Starts a record: the analysis' name and the model as configured, copied so that the record
// outlives the caller's instance.
template <class Record>
Record StartRecord(const std::string& analysis, const HybridModel& model) {
  Record record;
  record.command = analysis;
  record.model = model.Clone();
  return record;
}

// The provenance to write: the target's, with the run's options from their field list.
template <class Options>
Provenance ProvenanceOf(const OutputTarget& target, const Options& options) {
  Provenance provenance = target.provenance;
  provenance.options = CollectOptions(options);
  return provenance;
}

WrittenFiles Written(const OutputTarget& target, const CycleOutput& output);

// Finds the cycle from the model's initial state and tells the context as soon as it is found.
LimitCycle FindCycleFor(const HybridModel& model, const CycleOptions& options,
                        const RunContext& context);

class Stopwatch {
 public:
  double Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace nsprc
