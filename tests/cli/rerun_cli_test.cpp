// nsprc rerun: every command's run repeated from its summary.json writes the same result files.

#include <nlohmann/json.hpp>

#include "cli/cli_runner.h"

namespace nsprc::cli_test {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

// The summary without what differs between two runs of the same inputs: where and when it ran
// (provenance) and how long it took.
Json Reproducible(const Json& value) {
  if (value.is_object()) {
    Json out = Json::object();
    for (const auto& [key, item] : value.items()) {
      if (key == "provenance" || key == "timing" || key.find("seconds") != std::string::npos) {
        continue;
      }
      out[key] = Reproducible(item);
    }
    return out;
  }
  if (value.is_array()) {
    Json out = Json::array();
    for (const Json& item : value) out.push_back(Reproducible(item));
    return out;
  }
  return value;
}

class RerunTest : public CliTest, public ::testing::WithParamInterface<const char*> {
 protected:
  // Runs `arguments` into first/, reruns its summary into second/, and compares every file.
  void ExpectSameFiles(const std::string& arguments) {
    const CliRun first = RunCli(arguments + " --out " + Quoted("first"));
    ASSERT_EQ(first.exit_code, 0) << first.output;
    const CliRun second =
        RunCli("rerun " + Quoted("first/summary.json") + " --out " + Quoted("second"));
    ASSERT_EQ(second.exit_code, 0) << second.output;
    int compared = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir_ / "first")) {
      if (!entry.is_regular_file()) continue;
      const auto relative = std::filesystem::relative(entry.path(), dir_ / "first");
      const auto twin = dir_ / "second" / relative;
      ASSERT_TRUE(std::filesystem::exists(twin)) << relative;
      if (relative.extension() == ".png") continue;  // gnuplot's own bytes
      if (relative == "summary.json") {
        EXPECT_EQ(Reproducible(Json::parse(ReadFile(entry.path()))),
                  Reproducible(Json::parse(ReadFile(twin))));
        // The second run says where it came from.
        EXPECT_THAT(Json::parse(ReadFile(twin)).at("provenance").at("command").get<std::string>(),
                    HasSubstr("rerun"));
      } else {
        EXPECT_EQ(ReadFile(entry.path()), ReadFile(twin)) << relative;
      }
      ++compared;
    }
    EXPECT_GE(compared, 2);  // at least summary.json and one result table
  }
};

// Each command with options away from their defaults and a parameter set, so that a rerun that
// dropped any of them would write different files.
TEST_P(RerunTest, WritesTheSameFiles) { ExpectSameFiles(GetParam()); }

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

}  // namespace
}  // namespace nsprc::cli_test
