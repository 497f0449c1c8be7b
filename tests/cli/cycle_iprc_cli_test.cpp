// The cycle and iprc commands: their files against the closed-form answers of stuart-landau and
// square-walls, both sides of every event in iprc.csv, bad input (exit 2) and a failed cycle
// search (exit 1, summary.json only).

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_runner.h"

namespace nsprc {
namespace {

using cli_test::CliRun;
using cli_test::Csv;
using cli_test::ReadCsv;
using cli_test::kExitNumericalFailure;
using cli_test::ReadFile;
using cli_test::RunCli;
using cli_test::ShellQuote;
using ::testing::AllOf;
using ::testing::HasSubstr;

class CycleIprcCliTest : public cli_test::CliTest {
 protected:
  // Runs `nsprc ARGUMENTS --out DIR/out` and returns the run.
  CliRun RunInto(const std::string& arguments) const {
    return RunCli(arguments + " --out " + Quoted("out"));
  }
  std::filesystem::path Out(const std::string& file) const { return dir_ / "out" / file; }
  nlohmann::json Summary() const { return nlohmann::json::parse(ReadFile(Out("summary.json"))); }
};

TEST_F(CycleIprcCliTest, HelpListsTheCommands) {
  const CliRun run = RunCli("--help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("cycle"), HasSubstr("iprc")));
}

TEST_F(CycleIprcCliTest, IprcOfStuartLandau) {
  const CliRun run = RunInto("iprc stuart-landau --phases 20");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("period: 6.283185"));  // 2 pi to the 1e-7 asked of the cycle

  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary.at("result"), "iprc");
  EXPECT_EQ(summary.at("status"), "ok");
  const double period = summary.at("period").get<double>();
  // T = 2 pi / (w - b) with the defaults w = 2, b = 1; the cycle is found to about rtol = 1e-10
  // per period, so 1e-7 leaves a wide margin without hiding a wrong phase section.
  EXPECT_NEAR(period, 2 * std::numbers::pi / (2.0 - 1.0), 1e-7);
  // z . F = 1 holds to the integration accuracy along the whole backward sweep.
  EXPECT_LT(summary.at("diagnostics").at("max_normalization_error").get<double>(), 1e-6);
  EXPECT_EQ(summary.at("phases").get<int>(), 20);

  const Csv iprc = ReadCsv(Out("iprc.csv"));
  EXPECT_EQ(iprc.header, "t,x,y");
  EXPECT_GE(iprc.rows.size(), 20u);
  for (const auto& row : iprc.rows) {
    ASSERT_EQ(row.size(), 3u);
    EXPECT_GE(row[0], 0.0);
    EXPECT_LE(row[0], period);
  }
  EXPECT_THAT(ReadFile(Out("iprc.gp")), AllOf(HasSubstr("iprc.csv"), HasSubstr("z_{x}")));
}

bool HasZeroComponent(const std::vector<double>& row) {
  // While sliding, z's component normal to the wall is zero (exactly, by the projection; the
  // closed form also makes it zero just before a landing, here to ~1e-14).
  return std::abs(row[1]) < 1e-9 || std::abs(row[2]) < 1e-9;
}

// Each landing and liftoff (4 walls: 8 events per period) gives two rows with the same t, the
// before side first: at a liftoff z jumps from the sliding side (normal component zero) to the
// free side. The normalization z . F = 1 must survive the jumps.
TEST_F(CycleIprcCliTest, IprcOfSquareWallsHasBothSidesOfEachEvent) {
  const CliRun run = RunInto("iprc square-walls --phases 40");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const Csv iprc = ReadCsv(Out("iprc.csv"));
  EXPECT_EQ(iprc.header, "t,x,y");
  int event_sides = 0;
  int liftoff_jumps = 0;
  for (size_t i = 1; i < iprc.rows.size(); ++i) {
    const auto& before = iprc.rows[i - 1];
    const auto& after = iprc.rows[i];
    EXPECT_LE(before[0], after[0]) << "row " << i;  // ordered by t
    if (after[0] != before[0]) continue;
    event_sides += 2;
    EXPECT_FALSE(!HasZeroComponent(before) && HasZeroComponent(after))
        << "sides swapped, row " << i;
    if (HasZeroComponent(before) && !HasZeroComponent(after)) ++liftoff_jumps;
  }
  EXPECT_GE(event_sides, 2 * 8) << ReadFile(Out("iprc.csv"));
  EXPECT_EQ(liftoff_jumps, 4) << ReadFile(Out("iprc.csv"));
  EXPECT_LT(Summary().at("diagnostics").at("max_normalization_error").get<double>(), 1e-6);
}

TEST_F(CycleIprcCliTest, CycleOfSquareWalls) {
  const CliRun run = RunInto("cycle square-walls");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary.at("result"), "cycle");
  EXPECT_EQ(summary.at("status"), "ok");
  // The closed form of models/square_walls/README.md, to the integration accuracy with margin.
  const double exact = 6.76618295818624;
  const double period = summary.at("period").get<double>();
  EXPECT_NEAR(period, exact, 1e-7 * exact);
  EXPECT_EQ(summary.at("multipliers").size(), 2u);
  EXPECT_TRUE(summary.at("x0").contains("x"));

  // One period from phase zero (liftoff from x = 1) to the next.
  const Csv cycle = ReadCsv(Out("cycle.csv"));
  EXPECT_EQ(cycle.header, "t,x,y");
  ASSERT_FALSE(cycle.rows.empty());
  EXPECT_EQ(cycle.rows.front()[0], 0.0);
  EXPECT_EQ(cycle.rows.back()[0], period);
  const std::string events = ReadFile(Out("events.csv"));
  EXPECT_EQ(events.substr(0, events.find('\n')), "t,kind,name,direction,x,y");
  EXPECT_EQ(std::count(events.begin(), events.end(), '\n'), 1 + 8) << events;
  EXPECT_THAT(ReadFile(Out("cycle.gp")), HasSubstr("cycle.csv"));
}

TEST_F(CycleIprcCliTest, BadPhases) {
  ExpectBadInput("iprc stuart-landau --phases 0", "--phases");
  ExpectBadInput("iprc stuart-landau --phases -3", "--phases");
}

TEST_F(CycleIprcCliTest, UnknownModel) {
  ExpectBadInput("cycle nope", "unknown model 'nope'");
  ExpectBadInput("iprc nope", "unknown model 'nope'");
}

// With b = w the rotation stops on the unit circle: no oscillation. The command says so, keeps
// summary.json with the status and writes no iPRC; an earlier run's iPRC in the folder goes, so
// that it is not taken for this run's.
TEST_F(CycleIprcCliTest, NoCycleExitsOneWithASummary) {
  ASSERT_EQ(RunInto("iprc stuart-landau").exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(Out("iprc.csv")));
  const CliRun run = RunInto("iprc stuart-landau --set b=2");
  EXPECT_EQ(run.exit_code, kExitNumericalFailure) << run.output;
  EXPECT_THAT(run.output, HasSubstr("no_oscillation"));
  EXPECT_EQ(Summary().at("status"), "no_oscillation");
  EXPECT_FALSE(std::filesystem::exists(Out("iprc.csv")));
}

}  // namespace
}  // namespace nsprc
