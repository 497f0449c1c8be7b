#pragma once

// The rows of a long table that a line plot needs. A 1000-pixel-wide plot of a network's
// trajectory (tens of thousands of steps, a hundred columns) took gnuplot tens of seconds, one
// pass over the whole file per line drawn; at the image's resolution the same lines come from a
// few thousand rows of the few columns each panel draws.

#include <optional>
#include <string>
#include <vector>

namespace nsprc {

// The x column and the y columns (1-based; x ascending) of `csv`, with its header, at the rows
// that are, for each of `buckets` equal spans of x, the span's first and last and those where
// each y column is smallest and largest (M4 aggregation, Jugel et al., PVLDB 7 (2014) 797):
// lines through them cover the same pixels as lines through every row. Fields are copied as
// written. nullopt if `csv` has at most 4 x `buckets` rows or a field that is not a number.
std::optional<std::string> PlotRows(const std::string& csv, int x_column,
                                    const std::vector<int>& y_columns, int buckets);

}  // namespace nsprc
