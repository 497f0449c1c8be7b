// nsprc rerun: every command's run repeated from its summary.json writes the same result files.

#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"
#include "cli/same_files.h"

namespace nsprc::cli_test {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

class RerunTest : public CliTest, public ::testing::WithParamInterface<const char*> {
 protected:
  // Runs `arguments` into first/, reruns its summary into second/, and compares every file.
  void ExpectRerunWritesTheSame(const std::string& arguments) {
    const CliRun first = RunCli(arguments + " --out " + Quoted("first"));
    ASSERT_EQ(first.exit_code, 0) << first.output;
    const CliRun second =
        RunCli("rerun " + Quoted("first/summary.json") + " --out " + Quoted("second"));
    ASSERT_EQ(second.exit_code, 0) << second.output;
    EXPECT_GE(ExpectSameFiles(dir_ / "first", dir_ / "second"), 2);  // summary.json, a table
    // The second run says where it came from.
    EXPECT_THAT(Json::parse(ReadFile(dir_ / "second" / "summary.json"))
                    .at("provenance")
                    .at("command")
                    .get<std::string>(),
                HasSubstr("rerun"));
  }
};

// Each command with options away from their defaults and a parameter set, so that a rerun that
// dropped any of them would write different files.
TEST_P(RerunTest, WritesTheSameFiles) { ExpectRerunWritesTheSame(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    EveryCommand, RerunTest,
    ::testing::Values("simulate stuart-landau --t-end 9 --set w=1.5 --rtol 1e-9",
                      "cycle square-walls --set a=0.3 --atol 1e-9",
                      "iprc stuart-landau --phases 17 --set w=2",
                      "bruteforce stuart-landau --phases 6 --eps 1e-3 --central --threads 1",
                      "compare stuart-landau --phases 8 --settle 4 --event-window 0.01",
                      "sensitivity stuart-landau --param w --all --phases 12",
                      "sweep stuart-landau --param w=0.5:2:4 --phases 10 --threads 1"));

TEST_F(CliTest, RerunRefusesWhatIsNotASummary) {
  std::ofstream(dir_ / "bad.json") << "{\"result\": \"iprc\"}";
  const CliRun run = RunCli("rerun " + Quoted("bad.json") + " --out " + Quoted("out"));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("no \"model\""));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out"));
}

TEST_F(CliTest, RerunNamesAnUnknownOption) {
  std::ofstream(dir_ / "summary.json")
      << R"({"result": "iprc", "model": "stuart-landau", "parameters": {}, "choices": {},
            "options": {"phases": 5, "speed": 2}})";
  const CliRun run = RunCli("rerun " + Quoted("summary.json") + " --out " + Quoted("out"));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("unknown option 'speed'"));
}

// A hand-edited value out of its bounds is the summary's mistake: the error names the file.
TEST_F(CliTest, RerunNamesTheSummaryOfABadValue) {
  std::ofstream(dir_ / "summary.json")
      << R"({"result": "bruteforce", "model": "stuart-landau", "parameters": {}, "choices": {},
            "options": {"phases": 5, "threads": -1}})";
  const CliRun run = RunCli("rerun " + Quoted("summary.json") + " --out " + Quoted("out"));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("summary.json': --threads must be at least 0"));
}

}  // namespace
}  // namespace nsprc::cli_test
