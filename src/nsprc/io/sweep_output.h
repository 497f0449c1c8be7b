#pragma once

#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "nsprc/io/cycle_output.h"
#include "nsprc/io/provenance.h"
#include "nsprc/io/sweep_table.h"
#include "nsprc/prc/parameter_sweep.h"

namespace nsprc {

using SweepOutput = CycleOutput;  // the same: files written and the plot's outcome

// Writes a sweep to its folder as it runs, so that nothing computed is lost if it stops: at the
// start summary.json with status "running"; as each point completes, its iPRC file (iprc.csv's
// layout) and, every few seconds, sweep.csv with the points done so far; at the end sweep.csv,
// summary.json (provenance, the grid, the reference, points per status, distinct rhythms, work
// and timings) and the plot sweep.gp, sweep.png (period and largest non-trivial |mu| against the
// first swept parameter, each kind of point drawn differently); a shard's folder also shard.csv
// and, in summary.json, the shard. Not thread-safe: Add is called from the sweep's serialised
// callback.
class SweepWriter {
 public:
  // Creates the folder and removes the point files an earlier sweep left in its iprc/ folder.
  SweepWriter(std::filesystem::path dir, const HybridModel& model, const SweepOptions& options,
              const Provenance& provenance);

  void Add(const SweepPoint& point);
  // An ok point's iPRC file as another folder holds it (a shard's, for a merge), copied whole
  // once CheckSweepIprcFile finds it whole (InputError naming `where` if not).
  void AddIprcFile(const SweepPoint& point, const std::filesystem::path& source,
                   const std::string& where);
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
