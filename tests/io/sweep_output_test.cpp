// The sweep's files while it runs and at the end: point file names, the table's quoting, the
// running summary, stale point files removed, each iPRC file written as its point completes.

#include "nsprc/io/sweep_output.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "models/registry.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;

std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

SweepPoint OkPoint(int index, double w) {
  SweepPoint p;
  p.index = index;
  p.values = {w};
  p.status = SweepStatus::kOk;
  p.period = 6.5;
  p.rhythm = p.events = "y = 0+";
  p.same_rhythm = RhythmMatch::kSame;
  Iprc iprc;
  iprc.samples.push_back({0.0, (Vector(2) << 1.0, 2.0).finished(), -1});
  p.iprc = iprc;
  return p;
}

TEST(SweepOutput, PointFilesHaveEnoughDigitsForTheGrid) {
  EXPECT_EQ(SweepIprcFile(7, 20), "iprc/point_0007.csv");
  EXPECT_EQ(SweepIprcFile(12345, 20000), "iprc/point_12345.csv");
  EXPECT_EQ(SweepIprcFile(3, 20000), "iprc/point_00003.csv");
}

TEST(SweepOutput, MessagesWithCommasAreQuoted) {
  SweepPoint failed;
  failed.index = 1;
  failed.values = {1.0};
  failed.status = SweepStatus::kNoOscillation;
  failed.message = "no event, \"quiet\"";
  const std::string csv = SweepCsv({ParseSweepAxis("w=0.5:1:2")}, {OkPoint(0, 0.5), failed});
  EXPECT_THAT(csv, HasSubstr("\n1,1,no_oscillation,\"no event, \"\"quiet\"\"\",nan,"));
  EXPECT_THAT(csv, HasSubstr("\n0,0.5,ok,,6.5,nan,nan,nan,y = 0+,yes,nan,y = 0+,"
                             "iprc/point_0000.csv\n"));
}

TEST(SweepOutput, WritesAsItRunsAndCompletesAtTheEnd) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "nsprc_sweep_output_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "iprc");
  std::ofstream(dir / "iprc" / "point_0099.csv") << "from an earlier sweep\n";
  std::ofstream(dir / "iprc" / "notes.txt") << "the user's\n";

  const auto model = MakeBuiltinModel("stuart-landau");
  SweepOptions options;
  options.axes = {ParseSweepAxis("w=1.5:2:2")};
  SweepWriter writer(dir, *model, options, Provenance{});
  EXPECT_FALSE(std::filesystem::exists(dir / "iprc" / "point_0099.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "iprc" / "notes.txt"));
  EXPECT_EQ(nlohmann::json::parse(Read(dir / "summary.json")).at("status"), "running");

  ParameterSweep sweep;
  sweep.axes = options.axes;
  sweep.points = {OkPoint(0, 1.5), OkPoint(1, 2.0)};
  writer.Add(sweep.points[1]);  // out of order, as threads finish
  EXPECT_EQ(Read(dir / "iprc" / "point_0001.csv"), "t,x,y\n0,1,2\n");
  writer.Add(sweep.points[0]);

  const SweepOutput output = writer.Finish(sweep);
  const nlohmann::json summary = nlohmann::json::parse(Read(dir / "summary.json"));
  EXPECT_EQ(summary.at("status"), "complete");
  EXPECT_EQ(summary.at("status_counts").at("ok"), 2);
  EXPECT_EQ(summary.at("rhythms").at(0).at("points"), 2);
  EXPECT_THAT(Read(dir / "sweep.csv"), HasSubstr("\n1,2,ok,"));
  EXPECT_EQ(std::count_if(output.files.begin(), output.files.end(),
                          [](const auto& f) { return f.parent_path().filename() == "iprc"; }),
            2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace nsprc
