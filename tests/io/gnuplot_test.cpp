// Plot scripts: names shown literally despite gnuplot's enhanced text.

#include <gtest/gtest.h>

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
  // In the script's double-quoted string the backslash itself is escaped once more.
  EXPECT_NE(GnuplotScript(spec).find("\"iSRC of I\\\\_max\""), std::string::npos);
}

}  // namespace
}  // namespace nsprc
