#pragma once

// Compressed Jacobians (Curtis, Powell and Reid 1974): columns that share no nonzero row get one
// colour, and one forward-mode derivative direction per colour gives all of them at once. A
// network of N joints has a Jacobian of N nearly independent blocks: a few colours whatever N,
// where one direction per state would make each Jacobian cost O(N^2).

#include <vector>

namespace nsprc {

struct JacobianColoring {
  int rows = 0, cols = 0;
  int colors = 0;
  std::vector<int> color;                   // per column
  std::vector<std::vector<int>> column_rows;  // per column, its structurally nonzero rows

  // From the structurally nonzero columns of each row, coloured greedily in column order.
  static JacobianColoring FromRows(int cols, const std::vector<std::vector<int>>& row_columns);
};

}  // namespace nsprc
