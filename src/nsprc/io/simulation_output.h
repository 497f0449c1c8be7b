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

// What the columns of a t,<states> CSV hold, for StatePanels.
struct StatePanelStyle {
  // e.g. "z": a time per unit of each state, such as an iPRC, drawn per display unit and labelled
  // z_theta [ms/deg] (as "z_{theta}", gnuplot's subscript).
  std::string per_state;
  // e.g. a parameter's unit: a change of each state per unit of it, such as an iSRC, drawn like
  // the state and labelled theta [deg/uS].
  std::string per_unit;
  bool points = false;  // dots instead of lines (a curve known only at sampled phases)
};

// The plot panels of a model for a CSV laid out as t,<states> (shared by later outputs): the
// states themselves unless `style` says otherwise.
std::vector<PlotPanel> StatePanels(const ModelSpec& spec, const std::string& file,
                                   const StatePanelStyle& style = {});

}  // namespace nsprc
