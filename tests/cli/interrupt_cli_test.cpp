// SIGINT and SIGTERM at random moments of a sweep and of a brute force: the output folder is
// always one run's, whole (the previous run's, or the new one's complete or interrupted), never a
// mix, and no staging folder is left behind.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <thread>

#include "cli/cli_runner.h"

namespace nsprc::cli_test {
namespace {

using Json = nlohmann::json;

// Starts nsprc with `arguments`, sends `signal` after `delay`, and returns its exit code
// (128 + signal if the signal ended it before nsprc could handle it).
int RunAndSignal(const std::vector<std::string>& arguments, std::chrono::milliseconds delay,
                 int signal) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv = {const_cast<char*>(NSPRC_CLI)};
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen("/dev/null", "w", stderr);
    execv(NSPRC_CLI, argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(delay);
  kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class InterruptTest : public CliTest {
 protected:
  // Nothing but the folder (and its hidden lock) beside it: no staging folder left.
  void ExpectNoStagingLeft(const std::filesystem::path& out) {
    for (const auto& entry : std::filesystem::directory_iterator(out.parent_path())) {
      const std::string name = entry.path().filename().string();
      EXPECT_TRUE(name == out.filename().string() || name[0] == '.') << name;
    }
  }

  // A sweep folder is whole: every point in sweep.csv, each iPRC file it names present, no other.
  void ExpectWholeSweep(const std::filesystem::path& out, int exit_code) {
    const Json summary = Json::parse(ReadFile(out / "summary.json"));
    const std::string status = summary.at("status");
    EXPECT_TRUE(status == "complete" || status == "interrupted") << status;
    if (status == "interrupted") {
      EXPECT_EQ(exit_code, 130);
    }
    const int points = summary.at("points");
    std::istringstream csv(ReadFile(out / "sweep.csv"));
    std::string line;
    std::getline(csv, line);  // header
    std::set<std::string> named;
    int rows = 0;
    for (; std::getline(csv, line); ++rows) {
      const std::string file = line.substr(line.rfind(',') + 1);
      if (!file.empty()) named.insert(file);
    }
    EXPECT_EQ(rows, points);
    std::set<std::string> present;
    if (std::filesystem::exists(out / "iprc")) {
      for (const auto& entry : std::filesystem::directory_iterator(out / "iprc")) {
        present.insert("iprc/" + entry.path().filename().string());
      }
    }
    EXPECT_EQ(named, present);
  }

  void ExpectWholeBruteForce(const std::filesystem::path& out, int exit_code) {
    const Json summary = Json::parse(ReadFile(out / "summary.json"));
    const std::string status = summary.at("status");
    EXPECT_TRUE(status == "ok" || status == "interrupted") << status;
    const int phases = summary.at("options").at("phases");
    const Csv csv = ReadCsv(out / "bruteforce.csv");
    ASSERT_EQ(static_cast<int>(csv.rows.size()), phases);
    int done = 0;
    for (const auto& row : csv.rows) done += !std::isnan(row[1]);
    if (status == "interrupted") {
      EXPECT_EQ(exit_code, 130);
      EXPECT_EQ(done, summary.at("bruteforce").at("phases_done").get<int>());
    } else {
      EXPECT_EQ(done, phases);
    }
  }
};

TEST_F(InterruptTest, ASweepFolderIsAlwaysOneRunWhole) {
  const auto out = dir_ / "out";
  // The previous run, which an interrupted one must not mix with.
  ASSERT_EQ(RunCli("sweep stuart-landau --param w=1.5:3:7 --out " + Quoted("out")).exit_code, 0);
  std::mt19937 random(12345);  // fixed: a failure can be repeated
  std::uniform_int_distribution<int> delay_ms(0, 1500);
  int interrupted = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int signal = trial % 2 ? SIGTERM : SIGINT;
    const int code = RunAndSignal(
        {"sweep", "stuart-landau", "--param", "w=1.5:3:600", "--out", out.string()},
        std::chrono::milliseconds(delay_ms(random)), signal);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", exit " + std::to_string(code));
    EXPECT_TRUE(code == 0 || code == 130 || code == 128 + signal) << code;
    interrupted += code == 130;
    ExpectWholeSweep(out, code);
    ExpectNoStagingLeft(out);
  }
  EXPECT_GE(interrupted, 1);  // the runs take longer than most delays
}

TEST_F(InterruptTest, ABruteForceFolderIsAlwaysOneRunWhole) {
  const auto out = dir_ / "out";
  ASSERT_EQ(RunCli("bruteforce stuart-landau --phases 5 --out " + Quoted("out")).exit_code, 0);
  std::mt19937 random(54321);
  std::uniform_int_distribution<int> delay_ms(0, 1500);
  int interrupted = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int signal = trial % 2 ? SIGINT : SIGTERM;
    const int code = RunAndSignal(
        {"bruteforce", "stuart-landau", "--phases", "1000", "--out", out.string()},
        std::chrono::milliseconds(delay_ms(random)), signal);
    SCOPED_TRACE("trial " + std::to_string(trial) + ", exit " + std::to_string(code));
    EXPECT_TRUE(code == 0 || code == 130 || code == 128 + signal) << code;
    interrupted += code == 130;
    ExpectWholeBruteForce(out, code);
    ExpectNoStagingLeft(out);
  }
  EXPECT_GE(interrupted, 1);  // the runs take longer than most delays
}

// A coupling run interrupted at any moment, before or after its terms' H: exit 130 and the
// folder this run's, marked interrupted, or the previous run's whole. Writing a folder before every
// H was done used to crash (SIGSEGV).
TEST_F(InterruptTest, ACouplingFolderIsAlwaysOneRunWhole) {
  std::ofstream(dir_ / "pair.toml")
      << "format = \"nsprc-network 1\"\nname = \"pair\"\n"
         "[instances.a]\nmodel = \"stuart-landau\"\n"
         "[instances.b]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n"
         "[parameters]\nk = 0.05\n"
         "[[coupling]]\nname = \"a_to_b\"\ntarget = \"b.x\"\nterm = \"k*(a.x - b.x)\"\n"
         "[[coupling]]\nname = \"b_to_a\"\ntarget = \"a.x\"\nterm = \"k*(b.x - a.x)\"\n";
  const auto out = dir_ / "runs" / "out";  // alone in its folder, for ExpectNoStagingLeft
  std::filesystem::create_directories(out.parent_path());
  ASSERT_EQ(RunCli("coupling " + Quoted("pair.toml") + " --lags 16 --out " + Quoted("runs/out"))
                .exit_code,
            0);
  int interrupted = 0;
  for (int delay : {5, 10, 20, 30, 50, 80, 120, 200, 400}) {
    const int code = RunAndSignal(
        {"coupling", (dir_ / "pair.toml").string(), "--check", "--out", out.string()},
        std::chrono::milliseconds(delay), SIGINT);
    SCOPED_TRACE("after " + std::to_string(delay) + " ms, exit " + std::to_string(code));
    EXPECT_TRUE(code == 0 || code == 130) << code;
    interrupted += code == 130;
    const Json summary = Json::parse(ReadFile(out / "summary.json"));
    const std::string status = summary.at("status");
    EXPECT_TRUE(status == "ok" || status == "interrupted") << status;
    if (status == "interrupted") EXPECT_EQ(code, 130);
    ExpectNoStagingLeft(out);
  }
  EXPECT_GE(interrupted, 1);
}

// A simulation and a cycle search have no work items to stop between: the integrator asks every
// thousand steps. Both used to run on to the end; the simulation now stops at once and writes
// what it integrated, status interrupted; the search stops with nothing to write.
TEST_F(InterruptTest, ASimulationAndACycleSearchStopAtOnce) {
  const auto start = std::chrono::steady_clock::now();
  const int simulated = RunAndSignal(
      {"simulate", "sns-chain-8", "--t-end", "100000", "--out", (dir_ / "sim").string()},
      std::chrono::milliseconds(1000), SIGINT);
  EXPECT_EQ(simulated, 130);
  const Json summary = Json::parse(ReadFile(dir_ / "sim" / "summary.json"));
  EXPECT_EQ(summary.at("status"), "interrupted");
  EXPECT_GT(ReadCsv(dir_ / "sim" / "trajectory.csv").rows.size(), 100u);
  ExpectNoStagingLeft(dir_ / "sim");
  const int searched = RunAndSignal({"cycle", "sns-chain-16", "--out", (dir_ / "cyc").string()},
                                    std::chrono::milliseconds(500), SIGTERM);
  EXPECT_EQ(searched, 130);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "cyc"));
  // Each alone takes many seconds (the simulation some minutes).
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(20));
}

}  // namespace
}  // namespace nsprc::cli_test
