#include "nsprc/model/jacobian_coloring.h"

#include <algorithm>

namespace nsprc {

JacobianColoring JacobianColoring::FromRows(int cols,
                                            const std::vector<std::vector<int>>& row_columns) {
  JacobianColoring out;
  out.rows = static_cast<int>(row_columns.size());
  out.cols = cols;
  out.column_rows.assign(cols, {});
  for (int r = 0; r < out.rows; ++r) {
    for (int c : row_columns[r]) out.column_rows[c].push_back(r);
  }
  out.color.assign(cols, -1);
  std::vector<int> used_by(cols + 1, -1);  // colour -> the column that last saw it as taken
  for (int c = 0; c < cols; ++c) {
    // Colours of every coloured column that shares a row with c are taken.
    for (int r : out.column_rows[c]) {
      for (int other : row_columns[r]) {
        if (out.color[other] >= 0) used_by[out.color[other]] = c;
      }
    }
    int k = 0;
    while (used_by[k] == c) ++k;
    out.color[c] = k;
    out.colors = std::max(out.colors, k + 1);
  }
  return out;
}

}  // namespace nsprc
