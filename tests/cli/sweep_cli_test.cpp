// The sweep command, run as a user would: the table, the iPRC files, the summary and the plot on
// the closed-form Stuart-Landau model, results independent of the thread count, bad sweeps (exit
// 2, named, nothing written), and the SNS hip's rebound rhythm at strong feedback.

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_runner.h"

namespace nsprc {
namespace {

using cli_test::CliRun;
using cli_test::ReadFile;
using cli_test::RunCli;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

// sweep.csv's rows by column name; cells may be quoted (the messages hold commas).
using Row = std::map<std::string, std::string>;

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

std::vector<Row> ReadTable(const std::filesystem::path& path) {
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    EXPECT_EQ(cells.size(), header.size()) << line;
    Row row;
    for (size_t k = 0; k < header.size() && k < cells.size(); ++k) row[header[k]] = cells[k];
    rows.push_back(row);
  }
  return rows;
}

class SweepCliTest : public cli_test::CliTest {
 protected:
  CliRun RunInto(const std::string& arguments, const std::string& folder = "out") const {
    return RunCli(arguments + " --out " + Quoted(folder));
  }
  std::filesystem::path Out(const std::string& file, const std::string& folder = "out") const {
    return dir_ / folder / file;
  }
};

// b = 1 and w = 0.5, 1, 1.5, 2: T = 2 pi / |w - b| except at w = b, a circle of fixed points.
TEST_F(SweepCliTest, StuartLandauTableFilesAndPlot) {
  const CliRun run = RunInto("sweep stuart-landau --param w=0.5:2:4 --phases 10");
  ASSERT_EQ(run.exit_code, 0) << run.output;  // a point without a cycle is a result, not a failure
  EXPECT_THAT(run.output,
              AllOf(HasSubstr("sweep of w from 0.5 to 2 (4 points)"),
                    HasSubstr("3 ok: 3 of the reference's rhythm"),
                    HasSubstr("1 no_oscillation (at w = 1)"), HasSubstr("3 iPRCs in iprc/")));
  EXPECT_THAT(run.output, Not(HasSubstr("\033[K")));  // no progress bar off a terminal

  EXPECT_THAT(ReadFile(Out("sweep.csv")),
              ::testing::StartsWith("index,w,status,message,period,max_nontrivial_multiplier,"
                                  "trivial_multiplier_error,max_normalization_error,rhythm,"
                                  "same_rhythm,rhythm_period,events,iprc_file\n"));
  const std::vector<Row> rows = ReadTable(Out("sweep.csv"));
  ASSERT_EQ(rows.size(), 4u);
  for (const Row& row : rows) {
    SCOPED_TRACE("w = " + row.at("w"));
    const double w = std::stod(row.at("w"));
    if (w == 1.0) {
      EXPECT_EQ(row.at("status"), "no_oscillation");
      EXPECT_THAT(row.at("message"), HasSubstr("no phase-reference event"));
      EXPECT_EQ(row.at("period"), "nan");
      EXPECT_EQ(row.at("same_rhythm"), "");
      EXPECT_EQ(row.at("iprc_file"), "");
      EXPECT_FALSE(std::filesystem::exists(Out("iprc/point_0001.csv")));
      continue;
    }
    EXPECT_EQ(row.at("status"), "ok");
    const double period = 2 * std::numbers::pi / std::abs(w - 1.0);
    EXPECT_NEAR(std::stod(row.at("period")), period, 1e-8 * period);  // rtol 1e-10, Newton
    EXPECT_LT(std::stod(row.at("max_normalization_error")), 1e-7);
    EXPECT_EQ(row.at("rhythm"), "y = 0+");
    EXPECT_EQ(row.at("events"), "y = 0-; y = 0+");
    EXPECT_EQ(row.at("same_rhythm"), "yes");
    const std::string file = "iprc/point_000" + row.at("index") + ".csv";
    EXPECT_EQ(row.at("iprc_file"), file);
    EXPECT_THAT(ReadFile(Out(file)), ::testing::StartsWith("t,x,y\n"));
  }

  const nlohmann::json summary = nlohmann::json::parse(ReadFile(Out("summary.json")));
  EXPECT_EQ(summary.at("result"), "sweep");
  EXPECT_EQ(summary.at("status"), "complete");
  EXPECT_EQ(summary.at("grid").at(0).at("values"), (std::vector<double>{0.5, 1, 1.5, 2}));
  EXPECT_EQ(summary.at("status_counts").at("ok"), 3);
  EXPECT_EQ(summary.at("status_counts").at("no_oscillation"), 1);
  EXPECT_EQ(summary.at("reference").at("status"), "ok");
  EXPECT_GT(summary.at("timing").at("total_seconds").get<double>(), 0.0);
  EXPECT_THAT(ReadFile(Out("sweep.gp")),
              AllOf(HasSubstr("'sweep.csv' using 2:"), HasSubstr("title 'same rhythm'"),
                    HasSubstr("title 'no cycle'"), HasSubstr("pt 2")));
}

// Listed values are swept in their order, recorded as given, and rerun reads them back.
TEST_F(SweepCliTest, ListedValuesAreSweptInTheirOrder) {
  ASSERT_EQ(RunInto("sweep stuart-landau --param w=3,1.5,2.25 --phases 5", "listed").exit_code, 0);
  const std::vector<Row> rows = ReadTable(Out("sweep.csv", "listed"));
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("w"), "3");
  EXPECT_EQ(rows[1].at("w"), "1.5");
  EXPECT_EQ(rows[2].at("w"), "2.25");
  EXPECT_NEAR(std::stod(rows[1].at("period")), 4 * std::numbers::pi, 1e-7);
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(Out("summary.json", "listed")));
  EXPECT_EQ(summary.at("grid").at(0).at("values"), (std::vector<double>{3, 1.5, 2.25}));
  EXPECT_EQ(summary.at("options").at("params"), (std::vector<std::string>{"w=3,1.5,2.25"}));
  ASSERT_EQ(RunCli("rerun " + Quoted("listed/summary.json") + " --out " + Quoted("again")).exit_code,
            0);
  EXPECT_EQ(ReadFile(Out("sweep.csv", "again")), ReadFile(Out("sweep.csv", "listed")));
}

TEST_F(SweepCliTest, ResultIsTheSameOnOneOrTwoThreads) {
  const std::string sweep = "sweep stuart-landau --param w=0.5:2.5:5 --param b=1:1.5:2 --phases 8";
  ASSERT_EQ(RunInto(sweep + " --threads 1", "one").exit_code, 0);
  ASSERT_EQ(RunInto(sweep + " --threads 2", "two").exit_code, 0);
  EXPECT_EQ(ReadFile(Out("sweep.csv", "one")), ReadFile(Out("sweep.csv", "two")));
  for (const auto& entry : std::filesystem::directory_iterator(dir_ / "one" / "iprc")) {
    const std::string name = "iprc/" + entry.path().filename().string();
    EXPECT_EQ(ReadFile(Out(name, "one")), ReadFile(Out(name, "two"))) << name;
  }
  // 5 x 2 points, the last parameter fastest: b alternates.
  const std::vector<Row> rows = ReadTable(Out("sweep.csv", "one"));
  ASSERT_EQ(rows.size(), 10u);
  EXPECT_EQ(rows[3].at("w"), "1");
  EXPECT_EQ(rows[3].at("b"), "1.5");
}

TEST_F(SweepCliTest, BadSweepsAreNamed) {
  const std::string out = " --out " + Quoted("out");
  ExpectBadInput("sweep stuart-landau --param q=0:1:3" + out, "unknown parameter 'q'");
  ExpectBadInput("sweep sns-hip --param friction=0:1:2" + out, "'friction' is a choice");
  ExpectBadInput("sweep stuart-landau --param w=1:2" + out, "expected NAME=START:STOP:COUNT");
  ExpectBadInput("sweep stuart-landau --param w=1:x:3" + out, "STOP 'x' is not a number");
  ExpectBadInput("sweep stuart-landau --param w=1,x" + out, "value 'x' is not a number");
  ExpectBadInput("sweep stuart-landau --param w=1:2:0" + out, "COUNT must be from 1");
  ExpectBadInput("sweep stuart-landau --param w=1:2:1" + out, "STOP must equal START");
  ExpectBadInput("sweep stuart-landau --param w=1:2:3 --param w=3:4:2" + out, "swept twice");
  // The reference is the model's value without the sweep: one set for it contradicts that (it
  // used to be taken at the value set).
  ExpectBadInput("sweep stuart-landau --param w=1:2:3 --set w=5" + out,
                 "'w' is both swept (--param 'w=1:2:3') and set (--set 'w=5'): give one or the "
                 "other");
  ExpectBadInput("sweep square-walls --param a=-1:1:3" + out, "'a' must be positive, got -1");
  ExpectBadInput("sweep stuart-landau --param w=1:2:3 --threads -1" + out, "--threads");
  ExpectBadInput("sweep stuart-landau --param w=1:2:3 --phases 0" + out, "--phases");
  ExpectBadInput("sweep stuart-landau --param w=1:2:3 --rtol 0" + out, "rtol");
  // Without a range CLI11 itself objects, also with exit code 2.
  const CliRun run = RunCli("sweep stuart-landau" + out);
  EXPECT_EQ(run.exit_code, cli_test::kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--param is required"));
}

// gfb = 0.1 (the default), 0.15, ..., 0.35: past about 0.27 the strong hyperpolarisation makes
// the neurons rebound before the hip reaches theta_ext, and it swings about theta_flx instead, in
// a rhythm of about 230 ms that never crosses the phase reference (theta = 10 deg).
TEST_F(SweepCliTest, SnsHipReboundRhythmAtStrongFeedback) {
  const CliRun run = RunInto("sweep sns-hip --param gfb=0.1:0.35:6 --phases 50");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("4 ok: 4 of the reference's rhythm"),
                                HasSubstr("2 no_oscillation (at gfb = 0.3, 0.35)"),
                                HasSubstr("2 of them oscillate without the phase reference")));
  const std::vector<Row> rows = ReadTable(Out("sweep.csv"));
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_NEAR(std::stod(rows[0].at("period")), 540.956, 0.01);  // the model's reference period
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(rows[j].at("status"), "ok") << rows[j].at("message");
    EXPECT_THAT(rows[j].at("rhythm"), HasSubstr("theta = theta_ext+"));
    EXPECT_TRUE(std::filesystem::exists(Out(rows[j].at("iprc_file"))));
  }
  for (int j = 4; j < 6; ++j) {
    SCOPED_TRACE("gfb = " + rows[j].at("gfb"));
    EXPECT_EQ(rows[j].at("status"), "no_oscillation");
    EXPECT_EQ(rows[j].at("same_rhythm"), "no");
    EXPECT_THAT(rows[j].at("message"), HasSubstr("settles into a rhythm without it"));
    EXPECT_THAT(rows[j].at("rhythm"), AllOf(HasSubstr("theta = theta_flx+"),
                                            Not(HasSubstr("theta_ext")), Not(HasSubstr("10 deg"))));
    const double repeat = std::stod(rows[j].at("rhythm_period"));
    EXPECT_GT(repeat, 200.0);
    EXPECT_LT(repeat, 260.0);
  }
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(Out("summary.json")));
  EXPECT_EQ(summary.at("status_counts").at("observed_rhythm"), 2);
  EXPECT_EQ(summary.at("files").at("iprc_files"), 4);
  EXPECT_TRUE(std::filesystem::exists(Out("sweep.gp")));
  if (summary.at("plot") == "sweep.png") {  // else gnuplot is missing and the script is there
    EXPECT_TRUE(std::filesystem::exists(Out("sweep.png")));
  }
  EXPECT_THAT(ReadFile(Out("sweep.gp")), HasSubstr("title 'simulated'"));
}

}  // namespace
}  // namespace nsprc
