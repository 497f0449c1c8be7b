// nsprc coupling through the api: an interrupt at any point of the run leaves a record and an
// output folder that say what was done and what not (never a crash, never an empty result read
// as a result), and bad tolerances are refused as the other analyses refuse them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "nsprc/api/coupling_run.h"
#include "nsprc/api/model_catalogue.h"
#include "nsprc/model/errors.h"
#include "nsprc/prc/parallel_for.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

using testing::ReadFile;

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = testing::FreshTempPath("nsprc_coupling", name);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string Diffusive(const std::string& driver, const std::string& driven) {
  return "[[coupling]]\nname = \"" + driver + "_to_" + driven + "\"\ntarget = \"" + driven +
         ".x\"\nterm = \"k*(" + driver + ".x - " + driven + ".x)\"\n";
}

// Two Stuart-Landau oscillators coupled both ways (the pairs are the network), or a ring of three
// (they are not: the whole network's phase model runs too).
std::unique_ptr<HybridModel> Network(const std::filesystem::path& dir, bool ring) {
  std::string text =
      "format = \"nsprc-network 1\"\nname = \"net\"\n"
      "[instances.a]\nmodel = \"stuart-landau\"\n"
      "[instances.b]\nmodel = \"stuart-landau\"\ninit = { x = -0.5 }\n";
  if (ring) text += "[instances.c]\nmodel = \"stuart-landau\"\ninit = { y = 0.5 }\n";
  text += "[parameters]\nk = 0.05\n";
  text += ring ? Diffusive("a", "b") + Diffusive("b", "c") + Diffusive("c", "a")
               : Diffusive("a", "b") + Diffusive("b", "a");
  const auto path = dir / (ring ? "ring.toml" : "pair.toml");
  std::ofstream(path) << text;
  return LoadModel({path.string(), "", {}});
}

CouplingRunOptions Options() {
  CouplingRunOptions options;
  options.lags = 16;
  options.check = true;
  options.check_strengths = {1.0};
  return options;
}

// What an interrupted run wrote agrees with itself: coupling.csv has a column for every term the
// summary calls tabulated, the report names the stages not done and never counts the phase
// model's locks when it did not end.
void ExpectConsistent(const CouplingRun& run, const std::filesystem::path& out,
                      const std::string& where) {
  SCOPED_TRACE(where);
  ASSERT_TRUE(std::filesystem::exists(out / "summary.json"));
  const auto summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(summary["status"], run.status.code);
  const std::string report = run.Report();
  int tabulated = 0;
  for (const auto& term : summary["terms"]) tabulated += term["tabulated"].get<bool>() ? 1 : 0;
  if (std::filesystem::exists(out / "coupling.csv")) {
    const std::string csv = ReadFile(out / "coupling.csv");
    const std::string header = csv.substr(0, csv.find('\n'));
    EXPECT_EQ(std::count(header.begin(), header.end(), 'H'), tabulated) << header;
  } else {
    EXPECT_EQ(tabulated, 0);
  }
  if (!run.network_locks_done()) {
    EXPECT_TRUE(summary["network_locks"].is_null());
    EXPECT_THAT(report, Not(HasSubstr("stable locks and")));
    EXPECT_THAT(run.status.message, HasSubstr("whole network's phase model"));
  }
  if (run.status.code == "interrupted") {
    EXPECT_THAT(run.status.message, HasSubstr("interrupted"));
    EXPECT_THAT(report, Not(HasSubstr("H from 0 to 0")));
  }
}

// Stops the run at the k-th progress call, for every k up to the whole run's count, writing the
// folder each time (the writer used to read the H of terms not yet tabulated).
void InterruptAtEveryProgressCall(bool ring) {
  const auto dir = TempDir(ring ? "ring" : "pair");
  const auto model = Network(dir, ring);
  int calls = 0;
  {
    RunContext context;
    context.progress = [&](int, int) { ++calls; };
    const CouplingRun whole = RunCoupling(*model, Options(), context);
    ASSERT_TRUE(whole.ok()) << whole.status.message;
    EXPECT_TRUE(whole.network_locks_done());
  }
  ASSERT_GT(calls, 1);
  for (int k = 1; k <= calls; ++k) {
    const auto out = dir / ("out" + std::to_string(k));
    RunContext context;
    context.output = OutputTarget{out, {}};
    int seen = 0;
    context.progress = [&](int, int) {
      if (++seen == k) throw Interrupted();
    };
    const CouplingRun run = RunCoupling(*model, Options(), context);
    EXPECT_EQ(run.status.code, "interrupted") << "at call " << k;
    ExpectConsistent(run, out, "progress call " + std::to_string(k) + " of " +
                                   std::to_string(calls));
    if (ring && k <= 3) {
      EXPECT_FALSE(run.network_locks_done()) << k;  // during the terms' H
    }
  }
  std::filesystem::remove_all(dir);
}

TEST(CouplingRun, AnInterruptAtAnyProgressCallWritesWhatWasDone) {
  InterruptAtEveryProgressCall(false);
}

TEST(CouplingRun, AnInterruptBeforeTheWholeNetworksPhaseModelEndsSaysSo) {
  InterruptAtEveryProgressCall(true);
}

// The stop asked for inside the cycle searches (the instances', the check's) and between stages:
// after n asks, n from 1 to past the whole run's count.
TEST(CouplingRun, AStopRequestedAtAnyPointWritesWhatWasDone) {
  const auto dir = TempDir("stop");
  const auto model = Network(dir, false);
  long asks = 0;
  {
    RunContext context;
    context.interrupt_requested = [&] {
      ++asks;
      return false;
    };
    ASSERT_TRUE(RunCoupling(*model, Options(), context).ok());
  }
  ASSERT_GT(asks, 2);
  std::vector<long> points;
  for (long n = 1; n < asks; n = n < 32 ? n + 1 : n * 3 / 2) points.push_back(n);
  points.push_back(asks);
  for (long n : points) {
    const auto out = dir / ("out" + std::to_string(n));
    RunContext context;
    context.output = OutputTarget{out, {}};
    long seen = 0;
    context.interrupt_requested = [&] { return ++seen >= n; };
    const CouplingRun run = RunCoupling(*model, Options(), context);
    EXPECT_EQ(run.status.code, "interrupted") << "at ask " << n << " of " << asks;
    ExpectConsistent(run, out, "ask " + std::to_string(n) + " of " + std::to_string(asks));
  }
  std::filesystem::remove_all(dir);
}

TEST(CouplingRun, TheInterruptedStatusNamesTheStagesNotDone) {
  const auto dir = TempDir("stages");
  const auto model = Network(dir, true);
  RunContext context;
  context.progress = [](int done, int) {
    if (done == 1) throw Interrupted();
  };
  const CouplingRun run = RunCoupling(*model, Options(), context);
  EXPECT_EQ(run.status.message,
            "interrupted: done: the instances' own cycles and iPRCs; not done: H of 2 of 3 "
            "coupling terms, the pairs' drifts and locked lags, the whole network's phase "
            "model, the check");
  EXPECT_FALSE(run.network_locks_done());
  EXPECT_THAT(run.Report(), HasSubstr("H not computed (interrupted)"));
  EXPECT_THAT(run.Report(), HasSubstr("phase model was not run to its end (interrupted)"));
  std::filesystem::remove_all(dir);
}

TEST(CouplingRun, AnAtolForNoStateOfTheNetworkIsRefused) {
  const auto dir = TempDir("atol");
  const auto model = Network(dir, false);
  for (const std::string name : {"zz", "x", "a.zz"}) {
    CouplingRunOptions options = Options();
    options.accuracy.atol.by_name = {{name, 1e-9}};
    const std::string message =
        testing::InputErrorMessage([&] { RunCoupling(*model, options); });
    EXPECT_THAT(message, HasSubstr("atol")) << name;
    EXPECT_THAT(message, HasSubstr("has no state '" + name + "'")) << name;
  }
  CouplingRunOptions options;
  options.lags = 16;
  options.accuracy.atol.by_name = {{"a.x", 1e-9}};
  EXPECT_TRUE(RunCoupling(*model, options).ok());
  std::filesystem::remove_all(dir);
}

TEST(CouplingRun, TheCheckCountsConfigurationsFromOne) {
  const auto dir = TempDir("config");
  const auto model = Network(dir, false);
  const auto out = dir / "out";
  RunContext context;
  context.output = OutputTarget{out, {}};
  const CouplingRun run = RunCoupling(*model, Options(), context);
  ASSERT_TRUE(run.ok()) << run.status.message;
  const auto summary = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(summary["checks"][0]["configuration"], 1);
  EXPECT_THAT(ReadFile(out / "checks.csv"), HasSubstr("\n1,"));
  std::filesystem::remove_all(dir);
}

// The network file at `path`, analysed on 32 lags with the check.
CouplingRun CheckedRun(const std::filesystem::path& path) {
  const auto model = LoadModel({path.string(), "", {}});
  CouplingRunOptions options;
  options.lags = 32;
  options.check = true;
  return RunCoupling(*model, options);
}

// A one-way drive k a.x: at k = 0.05 the check's errors halve with the strength; at k = 50 the
// cycles are distorted and they grow as it falls (0.19, 0.22, 0.26 cycles), which the run says.
TEST(CouplingRun, ACouplingBeyondTheWeakRangeIsWarnedOf) {
  const auto dir = TempDir("strong");
  for (const double k : {0.05, 50.0}) {
    const auto path = dir / "drive.toml";
    std::ofstream(path) << "format = \"nsprc-network 1\"\nname = \"drive\"\n"
                           "[instances.a]\nmodel = \"stuart-landau\"\n"
                           "[instances.b]\nmodel = \"stuart-landau\"\n"
                           "[parameters]\nk = " << k << "\n"
                           "[[coupling]]\nname = \"drive\"\ntarget = \"b.x\"\nterm = \"k*a.x\"\n";
    const CouplingRun run = CheckedRun(path);
    ASSERT_TRUE(run.ok()) << run.status.message;
    if (k < 1) {
      EXPECT_EQ(run.warning, "") << k;
    } else {
      EXPECT_THAT(run.warning, HasSubstr("do not shrink with the coupling strength"));
      EXPECT_THAT(run.Report(), HasSubstr("warning: the check's lag errors"));
    }
  }
}

// A detuned pair that locks at the full strength and not at a quarter of it: that check is not
// run, says why, and fails nothing.
TEST(CouplingRun, ACheckWhereNoLockIsPredictedFailsNothing) {
  const auto dir = TempDir("unlocked");
  const auto path = dir / "detuned.toml";
  std::ofstream(path) << "format = \"nsprc-network 1\"\nname = \"detuned\"\n"
                         "[instances.a]\nmodel = \"stuart-landau\"\nparameters = { b = 0.5 }\n"
                         "[instances.b]\nmodel = \"stuart-landau\"\n"
                         "parameters = { w = 2.02, b = 0.5 }\n"
                         "[parameters]\nk1 = 0.06\nk2 = 0.04\n"
                         "[[coupling]]\nname = \"ab\"\ntarget = \"b.x\"\nterm = \"k1*(a.x - b.x)\"\n"
                         "[[coupling]]\nname = \"ba\"\ntarget = \"a.y\"\nterm = \"k2*(b.x - a.y)\"\n";
  const CouplingRun run = CheckedRun(path);
  ASSERT_TRUE(run.ok()) << run.status.message;
  ASSERT_EQ(run.coupling.checks.size(), 3u);
  EXPECT_EQ(run.coupling.checks[0].status, "ok");
  EXPECT_TRUE(run.coupling.checks[2].skipped());
  EXPECT_THAT(run.Report(), HasSubstr("coupling_scale 0.25: no lock predicted at this strength"));
}

}  // namespace
}  // namespace nsprc
