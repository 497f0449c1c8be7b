#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "nsprc/io/gnuplot.h"
#include "nsprc/io/provenance.h"
#include "nsprc/sim/simulate.h"

namespace nsprc {

// Writes a simulation to `dir`: trajectory.csv (t,<states>), events.csv, summary.json and the
// plot (trajectory.gp, trajectory.png). Each file is written whole or not at all.
struct SimulationOutput {
  std::vector<std::filesystem::path> files;
  PlotResult plot;
};

SimulationOutput WriteSimulationOutput(const std::filesystem::path& dir, const HybridModel& model,
                                       const SimulationOptions& options,
                                       const SimulationResult& result,
                                       const Provenance& provenance);

// The plot panels of a model for a CSV laid out as t,<states> (shared by later outputs). With
// `per_state` (e.g. "z"), the columns are a time per unit of each state, such as an iPRC: drawn
// per display unit and labelled z_theta [ms/deg] (as "z_{theta}", gnuplot's subscript). With
// `points`, each series is drawn as dots (a curve known only at sampled phases).
std::vector<PlotPanel> StatePanels(const ModelSpec& spec, const std::string& file,
                                   const std::string& suffix = "",
                                   const std::string& per_state = "", bool points = false);

}  // namespace nsprc
