// The cycle's summary.json reports how near the cycle comes to each surface and wall it does not
// cross, so that a near-grazing cycle can be seen in the files, not only in a status.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include "models/registry.h"
#include "nsprc/io/cycle_output.h"

namespace nsprc {
namespace {

TEST(CycleOutput, ClearancesAreInTheSummary) {
  const auto model = MakeBuiltinModel("sns-hip");
  LimitCycle cycle;
  cycle.status = CycleStatus::kNearGrazing;
  cycle.message = "near grazing";
  cycle.clearances = {{Clearance::Kind::kSurface, 1, 2e-9, 12.5, 1e-8},
                      {Clearance::Kind::kWall, 0, 0.3, 40.0, 1e-8}};
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("nsprc_cycle_output_" + std::to_string(getpid()));
  WriteCycleOutput(dir, *model, {}, cycle, {});
  std::ifstream in(dir / "summary.json");
  const auto summary = nlohmann::json::parse(
      std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
  std::filesystem::remove_all(dir);
  EXPECT_EQ(summary.at("status"), "near_grazing");
  const auto& c = summary.at("clearances");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].at("kind"), "surface");
  EXPECT_EQ(c[0].at("name"), model->spec().surfaces[1].name);
  EXPECT_EQ(c[0].at("distance"), 2e-9);
  EXPECT_EQ(c[0].at("near_grazing"), true);
  EXPECT_EQ(c[1].at("kind"), "wall");
  EXPECT_EQ(c[1].at("name"), model->spec().walls[0].name);
  EXPECT_EQ(c[1].at("near_grazing"), false);
}

}  // namespace
}  // namespace nsprc
