// The nsprc command line: listings, one short simulation and its files, and bad input, which must
// exit with code 2 and a message "nsprc: error: ..." naming the problem (never a crash).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

namespace nsprc {
namespace {

using ::testing::AllOf;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kExitBadInput = 2;

struct CliRun {
  int exit_code = -1;  // 128 + signal if the process was killed
  std::string output;  // stdout and stderr together
};

std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `nsprc ARGUMENTS` (arguments already shell-quoted where needed).
CliRun RunCli(const std::string& arguments) {
  const std::string command = ShellQuote(NSPRC_CLI) + " " + arguments + " 2>&1";
  CliRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "popen failed for " << command;
    return run;
  }
  char buffer[4096];
  size_t n;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) run.output.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return run;
}

class CliTest : public ::testing::Test {
 protected:
  CliTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("nsprc_cli_" + std::string(info->name()) + "_" + std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~CliTest() override { std::filesystem::remove_all(dir_); }

  std::string Quoted(const std::string& name) const { return ShellQuote((dir_ / name).string()); }

  // A command given bad input must exit 2 with "nsprc: error:" and `problem`. Simulations are
  // pointed at a temporary folder, which must stay unwritten.
  void ExpectBadInput(const std::string& arguments, const std::string& problem) {
    SCOPED_TRACE("nsprc " + arguments);
    const bool simulate = arguments.starts_with("simulate");
    const CliRun run = RunCli(arguments + (simulate ? " --out " + Quoted("out") : ""));
    EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
    EXPECT_THAT(run.output, AllOf(HasSubstr("nsprc: error:"), HasSubstr(problem)));
    EXPECT_THAT(run.output, Not(HasSubstr("internal error")));
    // Bad input is rejected before anything is written.
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out")) << run.output;
  }

  std::filesystem::path dir_;
};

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
}

TEST_F(CliTest, UnknownParameter) {
  ExpectBadInput("simulate sns-hip --set nope=1", "unknown parameter 'nope'");
}

TEST_F(CliTest, MalformedSet) {
  ExpectBadInput("simulate sns-hip --set gfb", "--set expects NAME=VALUE, got 'gfb'");
  ExpectBadInput("simulate sns-hip --set =1", "--set expects NAME=VALUE, got '=1'");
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
}

TEST_F(CliTest, BadTolerance) {
  ExpectBadInput("simulate square-walls --rtol 0", "rtol must be a finite number in (0, 1)");
  ExpectBadInput("simulate square-walls --rtol -1", "rtol must be a finite number in (0, 1)");
  ExpectBadInput("simulate square-walls --rtol 2", "rtol must be a finite number in (0, 1)");
  ExpectBadInput("simulate square-walls --atol nan", "atol must be a finite number in (0, 1)");
}

// A negative or NaN --t-end is an error, not "use the default".
TEST_F(CliTest, BadEndTime) {
  ExpectBadInput("simulate square-walls --t-end -5", "--t-end must be a positive finite time");
  ExpectBadInput("simulate square-walls --t-end nan", "--t-end must be a positive finite time");
}

std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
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
  EXPECT_THAT(summary.at("provenance").at("version").get<std::string>(), Not(testing::IsEmpty()));
  EXPECT_THAT(summary.at("provenance").at("command").get<std::string>(),
              HasSubstr("simulate square-walls --t-end 7"));
}

}  // namespace
}  // namespace nsprc
