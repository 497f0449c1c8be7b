// The sensitivity command, run as a user would: square-walls against its closed-form dT/de,
// sns-hip's table over every parameter sorted by relative effect and its finite-difference check,
// a strongly curved period checked at half the step, bad input (exit 2, nothing written) and a
// failed cycle search (exit 1, summary.json only).

#include <cmath>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli_runner.h"

namespace nsprc {
namespace {

using cli_test::CliRun;
using cli_test::Csv;
using cli_test::kExitNumericalFailure;
using cli_test::ReadCsv;
using cli_test::ReadFile;
using cli_test::RunCli;
using cli_test::ShellQuote;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

// sensitivity.csv has text cells (names, units): rows of cells, the header first.
std::vector<std::vector<std::string>> ReadCells(const std::filesystem::path& path) {
  std::istringstream in(ReadFile(path));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream row(line + ",");  // so that a trailing empty cell is kept
    for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// The table as column name -> cell, one map per row.
std::vector<std::map<std::string, std::string>> ReadTable(const std::filesystem::path& path) {
  const auto cells = ReadCells(path);
  std::vector<std::map<std::string, std::string>> rows;
  for (size_t r = 1; r < cells.size(); ++r) {
    std::map<std::string, std::string> row;
    for (size_t c = 0; c < cells[0].size() && c < cells[r].size(); ++c) {
      row[cells[0][c]] = cells[r][c];
    }
    rows.push_back(row);
  }
  return rows;
}

class SensitivityCliTest : public cli_test::CliTest {
 protected:
  CliRun RunInto(const std::string& arguments) const {
    return RunCli("sensitivity " + arguments + " --out " + Quoted("out"));
  }
  std::filesystem::path Out(const std::string& file) const { return dir_ / "out" / file; }
  nlohmann::json Summary() const { return nlohmann::json::parse(ReadFile(Out("summary.json"))); }
};

TEST_F(SensitivityCliTest, BadInputNamesTheProblem) {
  const std::string out = " --out " + Quoted("out");
  ExpectBadInput("sensitivity square-walls" + out, "--param NAME");
  ExpectBadInput("sensitivity square-walls --param nope" + out,
                 "has no parameter 'nope' (parameters: a, w)");
  ExpectBadInput("sensitivity sns-hip --param friction" + out, "'friction' is a choice");
  ExpectBadInput("sensitivity square-walls --param a --phases 0" + out, "--phases");
  ExpectBadInput("sensitivity nope --all" + out, "unknown model 'nope'");
}

// (a, w) -> (a + e, w - e): dT/de = dT/da - dT/dw, the closed form of method.md.
TEST_F(SensitivityCliTest, SquareWallsMatchesTheClosedForm) {
  const CliRun run = RunInto("square-walls --param a --param w --param a --phases 40");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("dT/dp"), HasSubstr("iSRC of a"), HasSubstr("isrc_a.csv"),
                                HasSubstr("sensitivity.csv")));

  const auto table = ReadTable(Out("sensitivity.csv"));
  ASSERT_EQ(table.size(), 2u);  // the repeated a counts once, in the order given
  EXPECT_EQ(table[0].at("parameter"), "a");
  EXPECT_EQ(table[1].at("parameter"), "w");
  for (const char* column : {"value", "unit", "dT_dp", "dT_dp_unit", "integral", "event_terms",
                             "relative_effect", "forward_dT_dp"}) {
    EXPECT_TRUE(table[0].contains(column)) << column;
  }
  const double dT_de = std::stod(table[0].at("dT_dp")) - std::stod(table[1].at("dT_dp"));
  EXPECT_NEAR(dT_de, 10.7842622131, 1e-6 * 10.7842622131);

  const nlohmann::json summary = Summary();
  EXPECT_EQ(summary.at("result"), "sensitivity");
  EXPECT_EQ(summary.at("status"), "ok");
  const double period = summary.at("period").get<double>();
  const nlohmann::json& a = summary.at("sensitivities").at(0);
  EXPECT_EQ(a.at("parameter"), "a");
  EXPECT_NEAR(a.at("dT_dp").get<double>(),
              a.at("integral").get<double>() + a.at("event_terms").get<double>(), 1e-12);
  const nlohmann::json& isrc = a.at("isrc");
  EXPECT_EQ(isrc.at("status"), "ok");
  EXPECT_EQ(isrc.at("file"), "isrc_a.csv");
  EXPECT_LT(isrc.at("forward_relative_difference").get<double>(), 1e-6);
  EXPECT_LT(isrc.at("diagnostics").at("periodicity_error").get<double>(), 1e-6);
  EXPECT_LT(isrc.at("diagnostics").at("phase_condition_error").get<double>(), 1e-6);
  EXPECT_LT(summary.at("diagnostics").at("iprc").at("max_normalization_error").get<double>(), 1e-6);
  EXPECT_LT(summary.at("period_sensitivity").at("periodicity_error").get<double>(), 1e-6);
  EXPECT_THAT(summary.at("files").dump(), AllOf(HasSubstr("isrc_w.csv"), HasSubstr("isrc_a.gp")));

  // 40 phases and both sides of each of the 8 events, t in [0, T].
  const Csv shape = ReadCsv(Out("isrc_a.csv"));
  EXPECT_EQ(shape.header, "t,x,y");
  EXPECT_EQ(shape.rows.size(), 40u + 2 * 8);
  for (const auto& row : shape.rows) {
    ASSERT_EQ(row.size(), 3u);
    EXPECT_GE(row[0], 0.0);
    EXPECT_LE(row[0], period);
  }
  EXPECT_THAT(ReadFile(Out("isrc_a.gp")), AllOf(HasSubstr("isrc_a.csv"), HasSubstr("dT/da")));
}

// Every parameter, sorted by |p/T dT/dp|, printed and saved; no iSRC without --param.
TEST_F(SensitivityCliTest, SnsHipTableOfEveryParameter) {
  const CliRun run = RunInto("sns-hip --all");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto table = ReadTable(Out("sensitivity.csv"));
  ASSERT_EQ(table.size(), 22u);
  size_t printed_at = 0;
  for (size_t i = 0; i < table.size(); ++i) {
    if (i > 0) {
      EXPECT_GE(std::abs(std::stod(table[i - 1].at("relative_effect"))),
                std::abs(std::stod(table[i].at("relative_effect"))))
          << table[i].at("parameter");
    }
    // Printed in the same order, one row each.
    const size_t at = run.output.find("\n    " + table[i].at("parameter") + " ", printed_at);
    ASSERT_NE(at, std::string::npos) << table[i].at("parameter") << "\n" << run.output;
    printed_at = at + 1;
  }
  EXPECT_FALSE(table[0].contains("forward_dT_dp"));
  EXPECT_EQ(table[0].at("dT_dp_unit").substr(0, 3), "ms/");
  EXPECT_EQ(Summary().at("sensitivities").size(), 22u);
  for (const auto& entry : std::filesystem::directory_iterator(dir_ / "out")) {
    EXPECT_NE(entry.path().filename().string().substr(0, 5), "isrc_") << entry.path();
  }
}

// The adjoint dT/dp and iSRC of a parameter that moves a wall, against finite differences.
TEST_F(SensitivityCliTest, SnsHipCheckAgreesWithFiniteDifferences) {
  const CliRun run = RunInto("sns-hip --param I_max --check");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("against finite differences"));
  const auto table = ReadTable(Out("sensitivity.csv"));
  ASSERT_EQ(table.size(), 1u);
  EXPECT_LT(std::stod(table[0].at("fd_relative_difference")), 1e-4);
  EXPECT_NE(std::stod(table[0].at("event_terms")), 0.0);  // I_max moves the current limit

  const nlohmann::json check = Summary().at("sensitivities").at(0).at("check");
  EXPECT_EQ(check.at("status"), "ok");
  EXPECT_LT(check.at("relative_difference").get<double>(), 1e-4);
  EXPECT_LT(check.at("shape").at("worst").get<double>(), 1e-3);
  EXPECT_GT(check.at("shape").at("samples_compared").get<int>(), 200);
  // The step h sufficed: no cycles at h/2.
  EXPECT_EQ(check.at("steps").size(), 1u);
  EXPECT_FALSE(check.contains("dT_dp_truncation"));
  EXPECT_THAT(run.output, Not(HasSubstr("extrapolated")));
}

// A LIF neuron just above threshold, T = ln(I / (I - 1)) strongly curved: the difference at h
// alone was off by 0.0034 and the run failed the check; the report and summary.json say that the
// differences were taken at h/2 too, and by how much h alone was off.
TEST_F(SensitivityCliTest, AStronglyCurvedPeriodIsCheckedAtHalfTheStep) {
  const CliRun run = RunInto(ShellQuote(std::string(NSPRC_SOURCE_DIR) + "/models/lif/lif.toml") +
                             " --param I --set I=1.001 --check");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output,
              HasSubstr("finite differences of I at h = 0.0001 and h/2, extrapolated: truncation "
                        "estimate 0.0025 of dT/dp"));
  const nlohmann::json check = Summary().at("sensitivities").at(0).at("check");
  EXPECT_EQ(check.at("status"), "ok");
  ASSERT_EQ(check.at("steps").size(), 2u);
  EXPECT_DOUBLE_EQ(check.at("steps").at(1).get<double>(),
                   0.5 * check.at("steps").at(0).get<double>());
  EXPECT_NEAR(check.at("dT_dp_truncation").get<double>(), 2.52, 0.05);
  EXPECT_LT(check.at("relative_difference").get<double>(), 1e-5);
  EXPECT_TRUE(check.at("shape").at("components").at("v").contains("max_truncation"));
}

// A later run in the same folder leaves no iSRC it did not compute.
TEST_F(SensitivityCliTest, AnEarlierRunsFilesGo) {
  ASSERT_EQ(RunInto("square-walls --param a --param w --phases 20").exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(Out("isrc_w.csv")));
  const CliRun run = RunInto("square-walls --param a --phases 20");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(std::filesystem::exists(Out("isrc_a.csv")));
  EXPECT_FALSE(std::filesystem::exists(Out("isrc_w.csv")));
  EXPECT_FALSE(std::filesystem::exists(Out("isrc_w.gp")));
  EXPECT_EQ(ReadTable(Out("sensitivity.csv")).size(), 1u);
}

// With b = w there is no oscillation: exit 1, the status in summary.json, and no table (an
// earlier run's goes).
TEST_F(SensitivityCliTest, NoCycleExitsOneWithASummary) {
  ASSERT_EQ(RunInto("stuart-landau --param w --phases 20").exit_code, 0);
  ASSERT_TRUE(std::filesystem::exists(Out("isrc_w.csv")));
  const CliRun run = RunInto("stuart-landau --set b=2 --param w");
  EXPECT_EQ(run.exit_code, kExitNumericalFailure) << run.output;
  EXPECT_THAT(run.output, HasSubstr("no_oscillation"));
  EXPECT_EQ(Summary().at("status"), "no_oscillation");
  EXPECT_FALSE(std::filesystem::exists(Out("sensitivity.csv")));
  EXPECT_FALSE(std::filesystem::exists(Out("isrc_w.csv")));
}

}  // namespace
}  // namespace nsprc
