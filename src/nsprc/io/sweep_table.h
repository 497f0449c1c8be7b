#pragma once

// A sweep's tables, written and read back: sweep.csv (what a user reads) and, in a shard's folder,
// shard.csv (what a merge needs beyond it), so that shards merged give the whole sweep's points.

#include <string>
#include <vector>

#include "nsprc/prc/parameter_sweep.h"

namespace nsprc {

// sweep.csv's columns after index and the swept parameters.
const std::vector<std::string>& SweepResultColumns();

// The text of sweep.csv, one row per point given (in grid order): index, <swept parameters>,
// status, message, period, max_nontrivial_multiplier (modulus), trivial_multiplier_error,
// max_normalization_error (max |z . F - 1|), rhythm (RhythmSignature), same_rhythm (as the
// reference's: yes, no or empty), rhythm_period, events (EventSequence), iprc_file. Numbers not
// computed are nan, texts not known empty.
std::string SweepCsv(const std::vector<SweepAxis>& axes, const std::vector<SweepPoint>& points);

// The iPRC file of an ok point, relative to the output folder: iprc/point_0007.csv (at least four
// digits, enough for every index of the grid). Named by the grid's index, so that the files of
// different shards never collide.
std::string SweepIprcFile(int index, int points);

// The text of shard.csv, one row per point as in sweep.csv: index, observed (1 if its rhythm was
// seen in a simulation, else 0), seconds, the integration counters (steps, rhs_evaluations,
// jacobian_evaluations, root_function_evaluations, restarts, events), multipliers (how many) and
// mu1_re, mu1_im, ... for `num_states` multipliers (nan beyond a point's own).
std::string SweepDetailsCsv(const std::vector<SweepPoint>& points, int num_states);

// The points of a sweep.csv and its shard.csv (of a model of `num_states` states), without their
// iPRCs. Throws InputError naming
// `where` (the folder), the file and the line for a table that is not one of these (a header
// other than the axes' and the columns above, a cell that is not what its column holds, rows of
// different points in the two files).
std::vector<SweepPoint> ReadSweepTables(const std::string& sweep_csv,
                                        const std::string& details_csv,
                                        const std::vector<SweepAxis>& axes, int num_states,
                                        const std::string& where);

// Whether `text` is an ok point's iPRC file as the sweep wrote it: the header t and the model's
// states, finite numbers in order of t, ending at the point's period. Throws InputError naming
// `where` (the file) and the line.
void CheckSweepIprcFile(const std::string& text, const std::string& where, const ModelSpec& spec,
                        const SweepPoint& point);

}  // namespace nsprc
