// The bruteforce, compare and bench commands: their files on the closed-form models (few phases,
// so that the suite stays quick), results independent of the thread count, bad options (exit 2,
// named) and a failed cycle search (exit 1, summary.json only).

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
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
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

class BruteForceCompareCliTest : public cli_test::CliTest {
 protected:
  // Runs `nsprc ARGUMENTS --out DIR/FOLDER`.
  CliRun RunInto(const std::string& arguments, const std::string& folder = "out") const {
    return RunCli(arguments + " --out " + Quoted(folder));
  }
  std::filesystem::path Out(const std::string& file, const std::string& folder = "out") const {
    return dir_ / folder / file;
  }
  nlohmann::json Summary() const { return nlohmann::json::parse(ReadFile(Out("summary.json"))); }
};

TEST_F(BruteForceCompareCliTest, HelpListsTheCommands) {
  const CliRun run = RunCli("--help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("bruteforce"), HasSubstr("compare"), HasSubstr("bench")));
}

// One row per phase, laid out as iprc.csv, against the closed form of the model's README:
// z(th) = (-sin th - b cos th, cos th - b sin th) / (w - b), th = (w - b) t; w = 2, b = 1.
TEST_F(BruteForceCompareCliTest, BruteForceOfStuartLandau) {
  const CliRun run = RunInto("bruteforce stuart-landau --phases 10 --central --eps 1e-3");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("brute-force iPRC at 10 phases"));
  EXPECT_THAT(run.output, Not(HasSubstr("\033[K")));  // no progress bar off a terminal

  const Csv csv = ReadCsv(Out("bruteforce.csv"));
  EXPECT_EQ(csv.header, "t,x,y");
  ASSERT_EQ(csv.rows.size(), 10u);
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), 3u);
    const double th = row[0];
    // Central differences with eps ~ 6e-4: an O(eps^2) error, far below 1e-4; a swapped column
    // or a wrong sign is off by O(1).
    EXPECT_NEAR(row[1], -std::sin(th) - std::cos(th), 1e-4) << "t = " << th;
    EXPECT_NEAR(row[2], std::cos(th) - std::sin(th), 1e-4) << "t = " << th;
  }

  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary.at("result"), "bruteforce");
  EXPECT_EQ(summary.at("status"), "ok");
  EXPECT_EQ(summary.at("options").at("phases"), 10);
  EXPECT_EQ(summary.at("options").at("central"), true);
  EXPECT_EQ(summary.at("bruteforce").at("failed"), 0);
  EXPECT_TRUE(summary.at("bruteforce").at("eps").contains("y"));
  EXPECT_GT(summary.at("timing").at("bruteforce_seconds").get<double>(), 0.0);
  EXPECT_THAT(ReadFile(Out("bruteforce.gp")),
              AllOf(HasSubstr("bruteforce.csv"), HasSubstr("with points")));
}

TEST_F(BruteForceCompareCliTest, CompareOfSquareWalls) {
  const CliRun run = RunInto("compare square-walls --phases 20 --central --eps 1e-4");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("max diff"), HasSubstr("x faster")));

  const Csv compare = ReadCsv(Out("compare.csv"));
  EXPECT_EQ(compare.header, "t,x_adjoint,x_bruteforce,y_adjoint,y_bruteforce");
  EXPECT_EQ(compare.rows.size(), 20u);
  EXPECT_EQ(ReadCsv(Out("bruteforce.csv")).rows.size(), 20u);
  EXPECT_GE(ReadCsv(Out("iprc.csv")).rows.size(), 20u + 2 * 8);  // and both sides of 8 events

  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary.at("result"), "compare");
  EXPECT_EQ(summary.at("status"), "ok");
  const nlohmann::json& agreement = summary.at("agreement");
  // Central differences with eps = 1e-4 of mean |x|: the finite-eps error is ~1e-4 relative even
  // at phases near a landing or liftoff (measured 4e-4 at worst), against O(1) for a mismatch.
  EXPECT_LT(agreement.at("worst").get<double>(), 1e-3);
  for (const char* state : {"x", "y"}) {
    EXPECT_LT(agreement.at("components").at(state).at("max_difference_all").get<double>(), 1e-3)
        << state;
  }
  EXPECT_EQ(
      agreement.at("phases_compared").get<int>() + agreement.at("phases_near_events").get<int>(),
      20);
  // 20 phases x (1 + 2 x 2) perturbed runs against one adjoint sweep: far more than break-even.
  EXPECT_GT(summary.at("timing").at("speedup").get<double>(), 1.0);
  EXPECT_THAT(ReadFile(Out("compare.gp")),
              AllOf(HasSubstr("'iprc.csv'"), HasSubstr("'bruteforce.csv'")));
}

// An event window that covers every phase leaves nothing compared away from events: no
// difference there (n/a, null), not a difference of 0.
TEST_F(BruteForceCompareCliTest, AWindowOverEveryPhaseComparesNothingAwayFromEvents) {
  const CliRun run = RunInto("compare square-walls --phases 5 --event-window 100");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("at 0 of 5 phases"), HasSubstr("n/a"),
                                Not(HasSubstr(" 0 %"))));
  const nlohmann::json summary = Summary();
  const nlohmann::json& agreement = summary.at("agreement");
  EXPECT_TRUE(agreement.at("worst").is_null());
  EXPECT_TRUE(agreement.at("components").at("x").at("max_difference").is_null());
  EXPECT_GT(agreement.at("components").at("x").at("max_difference_all").get<double>(), 0.0);
}

// Each phase is computed on its own, so the split over threads cannot change a digit.
TEST_F(BruteForceCompareCliTest, ResultIsTheSameOnOneOrTwoThreads) {
  const std::string command = "bruteforce square-walls --phases 12";
  const CliRun one = RunInto(command + " --threads 1", "one");
  const CliRun two = RunInto(command + " --threads 2", "two");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  ASSERT_EQ(two.exit_code, 0) << two.output;
  EXPECT_THAT(one.output, HasSubstr("on 1 thread;"));
  EXPECT_THAT(two.output, HasSubstr("on 2 threads;"));
  EXPECT_EQ(ReadFile(Out("bruteforce.csv", "one")), ReadFile(Out("bruteforce.csv", "two")));
}

TEST_F(BruteForceCompareCliTest, BadOptionsAreNamed) {
  for (const std::string command : {"bruteforce", "compare"}) {
    const std::string base = command + " stuart-landau ";
    const std::string out = " --out " + Quoted("out");
    ExpectBadInput(base + "--phases 0" + out, "--phases must be at least 1");
    ExpectBadInput(base + "--eps 0" + out, "--eps");
    ExpectBadInput(base + "--eps -1" + out, "--eps");
    ExpectBadInput(base + "--eps nan" + out, "--eps");
    ExpectBadInput(base + "--settle 0" + out, "--settle");
    ExpectBadInput(base + "--threads -1" + out, "--threads");
    ExpectBadInput(command + " nope" + out, "unknown model 'nope'");
  }
  ExpectBadInput("compare stuart-landau --event-window -1 --out " + Quoted("out"),
                 "--event-window");
}

// With b = w the rotation stops: no cycle to perturb. The command says so and keeps summary.json.
TEST_F(BruteForceCompareCliTest, NoCycleExitsOneWithASummary) {
  const CliRun run = RunInto("compare stuart-landau --set b=2 --phases 5");
  EXPECT_EQ(run.exit_code, kExitNumericalFailure) << run.output;
  EXPECT_THAT(run.output, HasSubstr("no_oscillation"));
  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary.at("result"), "compare");
  EXPECT_EQ(summary.at("status"), "no_oscillation");
  EXPECT_FALSE(std::filesystem::exists(Out("compare.csv")));
  EXPECT_FALSE(std::filesystem::exists(Out("bruteforce.csv")));
}

TEST_F(BruteForceCompareCliTest, BenchWritesItsTimings) {
  const CliRun run = RunInto("bench stuart-landau --phases 4");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output,
              AllOf(HasSubstr("hardware threads"), HasSubstr("brute force / analytical")));
  const nlohmann::json bench = nlohmann::json::parse(ReadFile(Out("bench.json")));
  EXPECT_EQ(bench.at("result"), "bench");
  EXPECT_EQ(bench.at("bruteforce").at("options").at("phases"), 4);
  EXPECT_GT(bench.at("one_period").at("events_only_seconds").get<double>(), 0.0);
  EXPECT_GT(bench.at("ratio").get<double>(), 0.0);
  // Every figure also in periods of the same run.
  const double period = bench.at("one_period").at("events_only_seconds").get<double>();
  EXPECT_NEAR(bench.at("adjoint").at("periods").get<double>() * period,
              bench.at("adjoint").at("seconds").get<double>(), 1e-12);
  EXPECT_LE(bench.at("adjoint").at("cycle_seconds").get<double>(),
            bench.at("adjoint").at("seconds").get<double>());
  EXPECT_THAT(run.output, HasSubstr(" periods"));
  // Each round times one period and then the iPRC: its ratio, for every one of the five rounds.
  const auto& by_round = bench.at("adjoint").at("periods_by_round");
  ASSERT_EQ(by_round.size(), 5u);
  for (const auto& ratio : by_round) EXPECT_GT(ratio.get<double>(), 0.0);
  EXPECT_THAT(run.output, HasSubstr(" periods (rounds: "));
}

// A bench without the brute force, one run per median: for large models. A second bench into
// the same folder replaces the first.
TEST_F(BruteForceCompareCliTest, BenchWithoutTheBruteForce) {
  for (int i = 0; i < 2; ++i) {
    const CliRun run = RunInto("bench stuart-landau --phases 4 --runs 1 --no-bruteforce");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    EXPECT_THAT(run.output, Not(HasSubstr("brute")));
    const nlohmann::json bench = nlohmann::json::parse(ReadFile(Out("bench.json")));
    EXPECT_EQ(bench.at("one_period").at("runs"), 1);
    EXPECT_FALSE(bench.contains("bruteforce"));
    EXPECT_FALSE(bench.contains("ratio"));
  }
  EXPECT_EQ(RunInto("bench stuart-landau --runs 0").exit_code, cli_test::kExitBadInput);
}

}  // namespace
}  // namespace nsprc
