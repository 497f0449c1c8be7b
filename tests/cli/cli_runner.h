#pragma once

// Runs the nsprc binary (path NSPRC_CLI, set by the test's CMake target) as a user would, for the
// CLI test suites: the command's exit code and output, and a temporary folder per test.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.h"

namespace nsprc::cli_test {

inline constexpr int kExitNumericalFailure = 1;
inline constexpr int kExitBadInput = 2;

struct CliRun {
  int exit_code = -1;  // 128 + signal if the process was killed
  std::string output;  // stdout and stderr together
};

inline std::string ShellQuote(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Runs `nsprc ARGUMENTS` (arguments already shell-quoted where needed).
inline CliRun RunCli(const std::string& arguments) {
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

using nsprc::testing::ReadFile;

// A test with its own temporary folder, removed afterwards.
class CliTest : public ::testing::Test {
 protected:
  CliTest() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::path(::testing::TempDir()) /
           ("nsprc_cli_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
            std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~CliTest() override { std::filesystem::remove_all(dir_); }

  std::string Quoted(const std::string& name) const { return ShellQuote((dir_ / name).string()); }

  // A command given bad input must exit 2 with "nsprc: error:" and `problem`. Commands that write
  // results are pointed at a temporary folder, which must stay unwritten.
  void ExpectBadInput(const std::string& arguments, const std::string& problem) {
    using ::testing::AllOf;
    using ::testing::HasSubstr;
    using ::testing::Not;
    SCOPED_TRACE("nsprc " + arguments);
    const bool writes = arguments.starts_with("simulate") || arguments.starts_with("cycle") ||
                        arguments.starts_with("iprc");
    const CliRun run = RunCli(arguments + (writes ? " --out " + Quoted("out") : ""));
    EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
    EXPECT_THAT(run.output, AllOf(HasSubstr("nsprc: error:"), HasSubstr(problem)));
    EXPECT_THAT(run.output, Not(HasSubstr("internal error")));
    // Bad input is rejected before anything is written.
    EXPECT_FALSE(std::filesystem::exists(dir_ / "out")) << run.output;
  }

  std::filesystem::path dir_;
};

// A numeric CSV file: its header line and its rows.
struct Csv {
  std::string header;
  std::vector<std::vector<double>> rows;
};

inline Csv ReadCsv(const std::filesystem::path& path) {
  std::istringstream in(ReadFile(path));
  Csv csv;
  std::getline(in, csv.header);
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    csv.rows.push_back(row);
  }
  return csv;
}

}  // namespace nsprc::cli_test
