// The rows a line plot of a long table keeps: every bucket's first, last, lowest and highest,
// in the table's order and as written; short or non-numeric tables are left whole.

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "nsprc/io/gnuplot.h"
#include "nsprc/io/internal/plot_rows.h"

namespace nsprc {
namespace {

// t, a smooth wave, and a spike one row wide at row `spike`.
std::string Table(int rows, int spike) {
  std::ostringstream s;
  s << "t,wave,spike\n";
  for (int i = 0; i < rows; ++i) {
    s << i * 0.01 << "," << std::sin(i * 0.001) << "," << (i == spike ? 7.5 : 0.0) << "\n";
  }
  return s.str();
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(PlotRows, KeepAOneRowSpikeAndTheEndsOfALongTable) {
  const std::string table = Table(100000, 31337);
  const auto rows = PlotRows(table, 1, {2, 3}, 1000);
  ASSERT_TRUE(rows.has_value());
  const std::vector<std::string> all = Lines(table), kept = Lines(*rows);
  EXPECT_LT(kept.size(), 5000u);
  EXPECT_GE(kept.size(), 2000u);  // at least each bucket's first and last
  EXPECT_EQ(kept.front(), all.front());
  EXPECT_EQ(kept[1], all[1]);
  EXPECT_EQ(kept.back(), all.back());
  // Every kept row is a row of the table, in its order; the spike is among them.
  size_t next = 1;
  bool spike = false;
  for (size_t k = 1; k < kept.size(); ++k) {
    while (next < all.size() && all[next] != kept[k]) ++next;
    ASSERT_LT(next, all.size()) << "row " << kept[k] << " is not in the table, or out of order";
    spike |= next == 31337 + 1;
    ++next;
  }
  EXPECT_TRUE(spike);
}

TEST(PlotRows, AGapInTheLineNeitherHidesASpikeNorCloses) {
  std::string table = "t,y\n";
  for (int i = 0; i < 10000; ++i) {
    const std::string y = i % 100 == 0 ? "nan" : i == 4321 ? "9" : "0";  // each bucket opens with nan
    table += std::to_string(i) + "," + y + "\n";
  }
  const auto rows = PlotRows(table, 1, {2}, 100);
  ASSERT_TRUE(rows.has_value());
  EXPECT_NE(rows->find("\n4321,9\n"), std::string::npos);
  EXPECT_NE(rows->find("\n4300,nan\n"), std::string::npos);
}

TEST(PlotRows, LeaveShortAndNonNumericTablesWhole) {
  EXPECT_FALSE(PlotRows(Table(4000, 5), 1, {2, 3}, 1000).has_value());
  EXPECT_FALSE(PlotRows(Table(10000, 5) + "200,not a number,0\n", 1, {2}, 1000).has_value());
}

TEST(PlotRows, AScriptCarriesAPanelsRowsAndColumnsInPlaceOfItsFile) {
  PlotSpec spec;
  spec.script = "plot.gp";
  spec.image = "plot.png";
  PlotSeries line;
  line.file = "trajectory.csv";
  line.y_column = 5;
  spec.panels.push_back({"wave", {line}});
  const std::string script =
      GnuplotScript(spec, {{{0, "trajectory.csv"}, {"t,wave\n0,1\n1,2\n", {5}}}});
  EXPECT_NE(script.find("$p0_trajectory_csv << EOD\nt,wave\n0,1\n1,2\nEOD\n"), std::string::npos);
  EXPECT_NE(script.find("plot $p0_trajectory_csv using 1:($2*1)"), std::string::npos) << script;
  EXPECT_EQ(script.find("\"trajectory.csv\" using"), std::string::npos);
}

TEST(PlotRows, CopyOnlyTheColumnsAskedFor) {
  std::string table = "t,a,b,c\n";
  for (int i = 0; i < 50; ++i) table += std::to_string(i) + ",1,2.50," + std::to_string(i % 3) + "\n";
  const auto rows = PlotRows(table, 1, {4, 3}, 10);
  ASSERT_TRUE(rows.has_value());
  const std::vector<std::string> kept = Lines(*rows);
  EXPECT_EQ(kept.front(), "t,c,b");
  EXPECT_EQ(kept[1], "0,0,2.50");  // as written
}

}  // namespace
}  // namespace nsprc
