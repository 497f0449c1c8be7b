// The nsprc command line: listings, one short simulation and its files, and bad input, which must
// exit with code 2 and a message "nsprc: error: ..." naming the problem (never a crash).

#include "cli/cli_runner.h"

#include <nlohmann/json.hpp>
#include <string>

namespace nsprc {
namespace {

using ::testing::AllOf;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;
using cli_test::CliRun;
using cli_test::CliTest;
using cli_test::kExitBadInput;
using cli_test::ReadFile;
using cli_test::RunCli;
using cli_test::ShellQuote;

TEST_F(CliTest, HelpListsTheSubcommands) {
  const CliRun run = RunCli("--help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("models"), HasSubstr("params"), HasSubstr("simulate")));
}

TEST_F(CliTest, ModelsListsTheBuiltins) {
  const CliRun run = RunCli("models");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(ContainsRegex("(^|\n)sns-hip "), ContainsRegex("\nstuart-landau "),
                                ContainsRegex("\nsquare-walls ")));
}

TEST_F(CliTest, ParamsListsValuesUnitsAndChoices) {
  const CliRun run = RunCli("params sns-hip");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, ContainsRegex("\n +gfb +0\\.1 +uS "));
  EXPECT_THAT(run.output, ContainsRegex("\n +L +0\\.000463 +H "));
  EXPECT_THAT(run.output, ContainsRegex("\n +friction +theta +theta\\|omega"));
}

TEST_F(CliTest, ParamsShowsValuesSet) {
  const CliRun run = RunCli("params sns-hip --set gfb=0.25 --set friction=omega");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, ContainsRegex("\n +gfb +0\\.25 +uS "));
  EXPECT_THAT(run.output, ContainsRegex("\n +friction +omega "));
}

TEST_F(CliTest, MissingSubcommandOrModel) {
  CliRun run = RunCli("");
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("subcommand"));
  run = RunCli("simulate");
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("model"));
}

TEST_F(CliTest, UnknownModel) {
  ExpectBadInput("simulate nope", "unknown model 'nope'");
  ExpectBadInput("params nope", "unknown model 'nope'");
  ExpectBadInput("params nope", "sns-chain-N, or a model file");
  // The chain's range, not the list of compiled models.
  ExpectBadInput("params sns-chain-65", "sns-chain-N takes N from 1 to 64");
  ExpectBadInput("params sns-chain-0", "sns-chain-N takes N from 1 to 64");
}

TEST_F(CliTest, UnknownParameter) {
  ExpectBadInput("simulate sns-hip --set nope=1", "unknown parameter 'nope'");
}

TEST_F(CliTest, MalformedSet) {
  ExpectBadInput("simulate sns-hip --set gfb", "--set expects NAME=VALUE, got 'gfb'");
  ExpectBadInput("simulate sns-hip --set =1", "--set expects NAME=VALUE, got '=1'");
  // Given twice, it used to take the last value silently.
  ExpectBadInput("simulate sns-hip --set gfb=0.2 --set gfb=0.3",
                 "'gfb' is set twice (to '0.2' and to '0.3'): give it once");
}

TEST_F(CliTest, BadParameterValue) {
  ExpectBadInput("simulate sns-hip --set gfb=inf", "'gfb' must be finite");
  ExpectBadInput("simulate sns-hip --set gfb=abc", "'abc' is not a number");
  ExpectBadInput("simulate sns-hip --set gfb=", "'' is not a number");
  ExpectBadInput("simulate sns-hip --set L=0", "'L' must be positive");
  ExpectBadInput("simulate sns-hip --set friction=foo", "'foo'");
}

TEST_F(CliTest, BadParameterFile) {
  std::ofstream(dir_ / "bad.json") << R"({"gfb": 0.2,)";
  ExpectBadInput("simulate sns-hip --params " + Quoted("bad.json"), "not valid JSON");
  ExpectBadInput("simulate sns-hip --params " + Quoted("missing.json"),
                 (dir_ / "missing.json").string() + "' cannot be read");
  std::ofstream(dir_ / "wrong.json") << R"({"gfb": true})";
  ExpectBadInput("simulate sns-hip --params " + Quoted("wrong.json"), "'gfb' must be a number");
  // A value is quoted as a short excerpt, never whole.
  std::ofstream(dir_ / "long.json") << R"({"gfb": ")" << std::string(5000, 'x') << R"("})";
  const CliRun run = RunCli("simulate sns-hip --params " + Quoted("long.json"));
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_LT(run.output.size(), 400u) << run.output;
}

// Limits that follow from the method: beyond them a run would fail or mislead, so it is refused.
TEST_F(CliTest, LimitsAreBadInput) {
  ExpectBadInput("simulate stuart-landau --t-end 1e9", "--t-end = 1e+09 is beyond 1000 times");
  ExpectBadInput("iprc stuart-landau --phases 10000000",
                 "--phases must be at least 1 and at most 100000, got 10000000");
  const std::string out = " --out " + Quoted("out");
  ExpectBadInput("bruteforce stuart-landau --eps 1e-300" + out, "--eps must be a finite number in");
  ExpectBadInput("bruteforce stuart-landau --eps 1e-9" + out, "is below 1000 x --rtol");
  ExpectBadInput("bruteforce stuart-landau --settle 100000" + out,
                 "--settle must be at least 1 and at most 1000");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));
}

// A long name given by the user is quoted as an excerpt, never whole.
TEST_F(CliTest, LongNamesAreQuotedShort) {
  const std::string name(5000, 'q');
  for (const std::string& arguments :
       {"simulate stuart-landau --set " + name + "=1", "simulate " + name,
        "simulate stuart-landau --set " + name}) {
    const CliRun run = RunCli(arguments + " --out " + Quoted("out"));
    EXPECT_EQ(run.exit_code, kExitBadInput);
    EXPECT_THAT(run.output, HasSubstr("qqq..."));
    EXPECT_LT(run.output.size(), 400u) << run.output.substr(0, 400);
  }
}

// An output path too long for the file system is named by an excerpt too (it was quoted whole).
TEST_F(CliTest, LongOutputPathsAreQuotedShort) {
  const std::string out = std::string(100000, 'o');
  const CliRun run = RunCli("simulate stuart-landau --out " + Quoted(out));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output.substr(0, 400);
  EXPECT_THAT(run.output, HasSubstr("ooo...ooo"));
  EXPECT_LT(run.output.size(), 400u) << run.output.substr(0, 400);
}

// Inputs that used to crash, be called a bug, or be ignored: each is bad input, named.
TEST_F(CliTest, HostileParameterFilesAndEmptyNames) {
  // Nested deeper than any parameter file needs (it would exhaust the stack of a recursive walk).
  std::ofstream(dir_ / "deep.json") << R"({"w": )" << std::string(100000, '[')
                                    << std::string(100000, ']') << "}";
  ExpectBadInput("simulate stuart-landau --params " + Quoted("deep.json"), "nested more than");
  std::filesystem::create_directories(dir_ / "folder.json");
  ExpectBadInput("simulate stuart-landau --params " + Quoted("folder.json"),
                 "is a folder, not a file");
  ExpectBadInput("simulate stuart-landau --params ''", "--params needs a file name");
  const CliRun run = RunCli("simulate stuart-landau --out ''");
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("--out needs a folder name"));
}

// rtol below 1e-14 asks for steps set by rounding noise; --atol takes a number, or STATE=VALUE
// for a state of the model.
TEST_F(CliTest, BadTolerance) {
  const std::string rtol_range = "--rtol must be a finite number in [1e-14, 1)";
  ExpectBadInput("simulate square-walls --rtol 0", rtol_range + ", got 0");
  ExpectBadInput("simulate square-walls --rtol -1", rtol_range);
  ExpectBadInput("simulate square-walls --rtol 2", rtol_range);
  ExpectBadInput("simulate square-walls --rtol 1e-20", rtol_range + ", got 1e-20");
  ExpectBadInput("simulate square-walls --atol nan", "--atol must be a finite number in (0, 1)");
  ExpectBadInput("simulate square-walls --atol x=0", "--atol 'x' must be a finite number in (0, 1)");
  ExpectBadInput("simulate square-walls --atol x=abc",
                 "--atol expects VALUE|STATE=VALUE, got 'x=abc'");
  ExpectBadInput("simulate square-walls --atol =1e-3", "--atol expects VALUE|STATE=VALUE");
  ExpectBadInput("simulate square-walls --atol Ca=1e-12",
                 "--atol: model 'square-walls' has no state 'Ca' (states: x, y)");
  // Given twice, it used to take the last value silently (a repeated --set is refused).
  ExpectBadInput("simulate square-walls --atol x=1e-8 --atol x=1e-6",
                 "--atol 'x' is given twice (1e-08 and 1e-06): give it once");
  ExpectBadInput("simulate square-walls --atol 1e-8 --atol 1e-6",
                 "--atol is given twice ('1e-8' and '1e-6'): give it once");
}

// Per-state tolerances reach the run and its summary, and a list option takes one value per flag,
// so the model after it stays the model.
TEST_F(CliTest, AtolPerStateIsRecorded) {
  const CliRun run = RunCli("cycle --atol 1e-11 --atol y=1e-12 square-walls --out " + Quoted("atol"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = ReadFile(dir_ / "atol" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"atol\": [\n      \"1e-11\",\n      \"y=1e-12\"\n    ]"));
}

// A negative or NaN --t-end is an error, not "use the default".
TEST_F(CliTest, BadEndTime) {
  ExpectBadInput("simulate square-walls --t-end -5", "--t-end must be a positive finite time");
  ExpectBadInput("simulate square-walls --t-end nan", "--t-end must be a positive finite time");
}

TEST_F(CliTest, SimulateWritesItsFiles) {
  const auto out = dir_ / "sq";
  const CliRun run = RunCli("simulate square-walls --t-end 7 --out " + ShellQuote(out.string()));
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const std::string trajectory = ReadFile(out / "trajectory.csv");
  EXPECT_EQ(trajectory.substr(0, trajectory.find('\n')), "t,x,y");
  EXPECT_EQ(trajectory.substr(0, 10), "t,x,y\n0,1,");  // starts at the initial state (1, 0)
  const std::string events = ReadFile(out / "events.csv");
  EXPECT_EQ(events.substr(0, events.find('\n')), "t,kind,name,direction,x,y");
  EXPECT_THAT(ReadFile(out / "trajectory.gp"), HasSubstr("trajectory.csv"));

  const nlohmann::json summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(summary.at("model"), "square-walls");
  EXPECT_EQ(summary.at("status"), "ok");
  EXPECT_EQ(summary.at("accuracy").at("rtol").get<double>(), 1e-10);  // the default, verbatim
  EXPECT_EQ(summary.at("t_end").get<double>(), 7.0);
  EXPECT_GT(summary.at("counts").at("steps").get<long>(), 0);
  EXPECT_THAT(summary.at("provenance").at("version").get<std::string>(), Not(::testing::IsEmpty()));
  EXPECT_THAT(summary.at("provenance").at("command").get<std::string>(),
              HasSubstr("simulate square-walls --t-end 7"));
}

}  // namespace
}  // namespace nsprc
