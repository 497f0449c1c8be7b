#pragma once

// Internal to the io layer: the CSV tables laid out by state (t,<state names> and the event log),
// shared by the outputs of every command so that they read the same way.

#include <string>
#include <vector>

#include "nsprc/io/csv.h"
#include "nsprc/sim/trajectory.h"

namespace nsprc {

// `leading` column names followed by the state names.
std::vector<std::string> StateHeader(const ModelSpec& spec, std::vector<std::string> leading);

// One row t,<x> of a table headed StateHeader(spec, {"t"}).
void AddStateRow(CsvTable& table, double t, const Vector& x);

// t,<states> at every recorded step point of the trajectory.
std::string TrajectoryCsv(const ModelSpec& spec, const Trajectory& trajectory);

// t,kind,name,direction,<states> for every event.
std::string EventsCsv(const ModelSpec& spec, const std::vector<Event>& events);

}  // namespace nsprc
