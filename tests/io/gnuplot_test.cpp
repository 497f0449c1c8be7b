// Plot scripts: names shown literally despite gnuplot's enhanced text.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "nsprc/io/gnuplot.h"

namespace nsprc {
namespace {

TEST(Gnuplot, ModelNamesAreShownLiterally) {
  EXPECT_EQ(EnhancedTextLiteral("theta_flx"), "theta\\_flx");
  EXPECT_EQ(EnhancedTextLiteral("a^{2}"), "a\\^\\{2\\}");
  EXPECT_EQ(EnhancedTextLiteral("plain"), "plain");
  PlotSpec spec;
  spec.title = "iSRC of " + EnhancedTextLiteral("I_max");
  spec.panels.push_back({"z", {}});
  spec.script = "plot.gp";
  spec.image = "plot.png";
  // Single-quoted in the script: the backslash reaches the enhanced text as it is.
  EXPECT_NE(GnuplotScript(spec).find("'iSRC of I\\_max'"), std::string::npos);
}

// gnuplot runs `command` found inside a double-quoted string: a model's title, unit or state name
// could run anything when its plot was drawn.
TEST(Gnuplot, TextNeverRunsACommand) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("nsprc-gnuplot-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "data.csv") << "t,x\n0,0\n1,1\n";
  PlotSpec spec;
  spec.title = "T `touch ran` it's \"quoted\"\nnext";
  spec.x_label = "t `touch ran`";
  spec.panels.push_back({"x `touch ran`", {{"data.csv", 1, 2, 1.0, "x `touch ran`"}}});
  spec.script = folder / "plot.gp";
  spec.image = folder / "plot.png";
  const std::string script = GnuplotScript(spec);
  EXPECT_NE(script.find("'T `touch ran` it''s \"quoted\" next'"), std::string::npos) << script;
  const PlotResult result = RenderPlot(spec);
  EXPECT_FALSE(std::filesystem::exists(folder / "ran"));
  if (result.rendered) EXPECT_TRUE(std::filesystem::exists(spec.image));
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace nsprc
