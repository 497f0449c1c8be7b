// The api layer: each analysis is one call returning a record with its status, its results, the
// text report and the files it wrote; expected failures are statuses, bad input throws.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <numbers>
#include <unistd.h>

#include "nsprc/api/bruteforce_run.h"
#include "nsprc/api/compare_run.h"
#include "nsprc/api/iprc_run.h"
#include "nsprc/api/model_catalogue.h"
#include "nsprc/api/rerun.h"
#include "nsprc/api/simulate_run.h"
#include "nsprc/api/sweep_run.h"
#include "nsprc/model/errors.h"
#include "nsprc/model/format.h"
#include "prc/closed_forms.h"
#include "test_util.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::filesystem::path TempDir(const std::string& name) {
  return testing::FreshTempPath("nsprc_api", name);
}

TEST(ApiRuns, IprcRecordCarriesTheClosedFormWithItsDiagnostics) {
  const auto model = LoadModel({"stuart-landau", "", {{"w", "3"}}});
  IprcRunOptions options;
  options.iprc.phases = 40;
  const IprcRun run = RunIprc(*model, options);
  ASSERT_TRUE(run.ok()) << run.status.message;
  EXPECT_EQ(run.command, "iprc");
  const double w = 3.0, b = model->parameter("b");
  EXPECT_NEAR(run.cycle.period, 2 * std::numbers::pi / (w - b), 1e-7);  // the 1e-10 tolerances
  double worst = 0.0;
  for (const IprcSample& s : run.iprc.samples) {
    worst = std::max(worst, (s.z - testing::StuartLandauIprc(w, b, s.t)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  // The record owns its model: the caller's instance may go.
  EXPECT_EQ(run.model->parameter("w"), 3.0);
  EXPECT_THAT(run.Report(), HasSubstr("max |z . F - 1|"));
  EXPECT_THAT(run.Report(), StartsWith("stuart-landau: limit cycle found"));
  EXPECT_THAT(run.Report({.cycle = false}), StartsWith("stuart-landau: iPRC at 40 phases"));
  EXPECT_THAT(run.BriefReport(), HasSubstr("iPRC ok at 40 phases"));
  EXPECT_FALSE(run.output.written());  // no target, no files
}

TEST(ApiRuns, NoCycleIsAStatusNotAnException) {
  const auto model = LoadModel({"stuart-landau", "", {{"w", "1"}}});  // w = b: no rotation
  const auto dir = TempDir("no_cycle");
  RunContext context;
  context.output = OutputTarget{dir, {}};
  const IprcRun run = RunIprc(*model, {}, context);
  EXPECT_FALSE(run.ok());
  EXPECT_EQ(run.status.code, "no_oscillation");
  EXPECT_THAT(run.status.message, HasSubstr("no usable limit cycle (no_oscillation)"));
  EXPECT_THAT(run.Report(), HasSubstr("no usable limit cycle"));
  EXPECT_TRUE(run.iprc.samples.empty());
  // What was computed is written: the summary with the status.
  EXPECT_TRUE(std::filesystem::exists(dir / "summary.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "iprc.csv"));
  std::filesystem::remove_all(dir);
}

TEST(ApiRuns, BadOptionsThrowBeforeAnythingIsWritten) {
  const auto model = LoadModel({"stuart-landau", "", {}});
  const auto dir = TempDir("bad");
  RunContext context;
  context.output = OutputTarget{dir, {}};
  BruteForceRunOptions options;
  options.bruteforce.phases = 0;
  EXPECT_THROW(RunBruteForce(*model, options, context), InputError);
  options = {};
  options.accuracy.rtol = 2;
  EXPECT_THROW(RunBruteForce(*model, options, context), InputError);
  EXPECT_FALSE(std::filesystem::exists(dir));
  EXPECT_THROW(LoadModel({"no-such-model", "", {}}), InputError);
  EXPECT_THROW(LoadModel({"stuart-landau", "", {{"nope", "1"}}}), InputError);
}

// A dimensionless model's time unit "1" is no unit to print: "simulated to 5 1" read as 51.
TEST(ApiRuns, ADimensionlessTimeIsPrintedWithoutAUnit) {
  const auto model = LoadModel({"stuart-landau", "", {}});
  SimulateRunOptions options;
  options.t_end = 5;
  const SimulateRun run = RunSimulate(*model, options);
  EXPECT_THAT(run.BriefReport(), HasSubstr("simulated to 5, "));
  EXPECT_THAT(run.Report(), HasSubstr("simulated 0 to 5 in "));
  options.t_end = 1e9;
  EXPECT_THAT(testing::InputErrorMessage([&] { RunSimulate(*model, options); }),
              HasSubstr("'s run time (50000): simulate in pieces"));
  EXPECT_EQ(WithUnit("5", "1"), "5");
  EXPECT_EQ(WithUnit("5", "ms"), "5 ms");
  EXPECT_EQ(AxisLabel("t", "1"), "t");
  EXPECT_EQ(AxisLabel("t", "ms"), "t [ms]");
  EXPECT_EQ(CountOf(1, "number"), "1 number");
  EXPECT_EQ(CountOf(3, "number"), "3 numbers");
}

TEST(ApiRuns, TheContextSeesTheCycleFirstThenProgressToTheTotal) {
  const auto model = LoadModel({"stuart-landau", "", {}});
  CompareRunOptions options;
  options.bruteforce.phases = 6;
  std::vector<std::string> seen;
  int last = 0;
  RunContext context;
  context.cycle_found = [&](const HybridModel&, const LimitCycle& cycle) {
    seen.push_back("cycle");
    EXPECT_TRUE(cycle.ok());
  };
  context.progress = [&](int done, int total) {
    if (seen.empty() || seen.back() != "progress") seen.push_back("progress");
    EXPECT_EQ(total, 6);
    EXPECT_GE(done, last);
    last = done;
  };
  const CompareRun run = RunCompare(*model, options, context);
  ASSERT_TRUE(run.ok()) << run.status.message;
  EXPECT_EQ(seen, (std::vector<std::string>{"cycle", "progress"}));
  EXPECT_EQ(last, 6);
  EXPECT_EQ(run.agreement.components.size(), 2u);
  EXPECT_GT(run.times.speedup, 0.0);
}

TEST(ApiRuns, RerunRepeatsTheRecordedInputs) {
  const auto model = LoadModel({"stuart-landau", "", {{"w", "2.5"}}});
  const auto dir = TempDir("rerun");
  RunContext context;
  context.output = OutputTarget{dir, {}};
  IprcRunOptions options;
  options.iprc.phases = 13;
  options.accuracy.rtol = 1e-9;
  const IprcRun first = RunIprc(*model, options, context);
  ASSERT_TRUE(first.ok());
  const auto again = Rerun(dir / "summary.json");
  const auto* second = dynamic_cast<const IprcRun*>(again.get());
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(second->options.iprc.phases, 13);
  EXPECT_EQ(second->options.accuracy.rtol, 1e-9);
  EXPECT_EQ(second->model->parameter("w"), 2.5);
  ASSERT_EQ(second->iprc.samples.size(), first.iprc.samples.size());
  for (size_t i = 0; i < first.iprc.samples.size(); ++i) {
    EXPECT_EQ(second->iprc.samples[i].z, first.iprc.samples[i].z);  // deterministic, bit for bit
  }
  std::filesystem::remove_all(dir);
}

// Shards run without an output folder each get their own, beside the whole sweep's.
TEST(ApiRuns, ASweepShardHasAFolderOfItsOwn) {
  SweepRunOptions options;
  EXPECT_EQ(options.FolderName("sns-hip"), "sns-hip");
  options.shard = "2/10";
  EXPECT_EQ(options.FolderName("sns-hip"), "sns-hip-shard-2-of-10");
}

}  // namespace
}  // namespace nsprc
