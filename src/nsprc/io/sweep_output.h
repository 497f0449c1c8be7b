#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/prc/parameter_sweep.h"

namespace nsprc {

using SweepOutput = CycleOutput;  // the same: files written and the plot's outcome

// The text of sweep.csv, one row per point given (in grid order): index, <swept parameters>,
// status, message, period, max_nontrivial_multiplier (modulus), trivial_multiplier_error,
// max_normalization_error (max |z . F - 1|), rhythm (RhythmSignature), same_rhythm (as the
// reference's: yes, no or empty), rhythm_period, events (EventSequence), iprc_file. Numbers not
// computed are nan, texts not known empty.
std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepPoint>& points);

// The iPRC file of an ok point, relative to the output folder: iprc/point_0007.csv (at least four
// digits, enough for every index of the grid).
std::string SweepIprcFile(int index, int points);

// Writes a sweep to its folder as it runs, so that nothing computed is lost if it stops: at the
// start summary.json with status "running"; as each point completes, its iPRC file (iprc.csv's
// layout) and, every few seconds, sweep.csv with the points done so far; at the end sweep.csv,
// summary.json (provenance, the grid, the reference, points per status, distinct rhythms, work
// and timings) and the plot sweep.gp, sweep.png (period and largest non-trivial |mu| against the
// first swept parameter, each kind of point drawn differently). Not thread-safe: Add is called
// from the sweep's serialised callback.
class SweepWriter {
 public:
  // Creates the folder and removes the point files an earlier sweep left in its iprc/ folder.
  SweepWriter(std::filesystem::path dir, const HybridModel& model, const SweepOptions& options,
              const Provenance& provenance);

  void Add(const SweepPoint& point);
  SweepOutput Finish(const ParameterSweep& sweep);

 private:
  void WriteTable();

  std::filesystem::path dir_;
  const HybridModel& model_;
  const SweepOptions& options_;
  Provenance provenance_;
  int total_;
  std::vector<SweepPoint> done_;  // without their iPRCs, in grid order
  std::vector<std::filesystem::path> files_;
  std::chrono::steady_clock::time_point last_table_;
};

}  // namespace nsprc
