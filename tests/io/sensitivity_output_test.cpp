// The sensitivity command's files: units of dT/dp, and a failed step recorded in summary.json
// with everything computed before it still written.

#include "nsprc/io/sensitivity_output.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "models/registry.h"

namespace nsprc {
namespace {

using ::testing::HasSubstr;

std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(SensitivityOutputTest, UnitOfDtDp) {
  const auto hip = MakeBuiltinModel("sns-hip");
  const ModelSpec& spec = hip->spec();
  EXPECT_EQ(PeriodSensitivityUnit(spec, spec.ParameterIndex("I_max")), "ms/A");
  EXPECT_EQ(PeriodSensitivityUnit(spec, spec.ParameterIndex("Kv")), "ms/(V/(rad/s))");
  EXPECT_EQ(PeriodSensitivityUnit(spec, spec.ParameterIndex("J")), "ms/(kg m^2)");
  EXPECT_EQ(ShapeResponseFileStem(spec, spec.ParameterIndex("I_max")), "isrc_I_max");
  // Dimensionless time and parameter: a bare ratio.
  EXPECT_EQ(PeriodSensitivityUnit(MakeBuiltinModel("square-walls")->spec(), 0), "1");
}

// b + h = w stops the rotation, so the check of b fails (see sensitivity_analysis_test.cpp).
TEST(SensitivityOutputTest, AFailedCheckIsRecordedAndTheRestWritten) {
  const auto model = MakeBuiltinModel("stuart-landau");
  model->SetParameter("b", 1.5);
  const LimitCycle cycle = FindLimitCycle(*model, model->InitialState());
  ASSERT_TRUE(cycle.ok()) << cycle.message;
  const int b = model->spec().ParameterIndex("b");
  SensitivityRequest request;
  request.table = {b};
  request.shapes = {b};
  request.check = true;
  request.check_step = 1.0 / 3.0;
  const SensitivityAnalysis analysis = AnalyzeSensitivity(*model, cycle, request);
  ASSERT_EQ(analysis.Overall().status, "check_failed");

  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("nsprc_sensitivity_output_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  const SensitivityOutput output =
      WriteSensitivityOutput(dir, *model, {}, request, cycle, analysis, Provenance{});
  EXPECT_TRUE(std::filesystem::exists(dir / "isrc_b.csv"));
  const std::string csv = ReadText(dir / "sensitivity.csv");
  EXPECT_THAT(csv, HasSubstr("fd_dT_dp,fd_relative_difference\n"));
  EXPECT_THAT(csv, HasSubstr(",,\n"));  // no finite-difference cells for b
  const auto summary = nlohmann::json::parse(ReadText(dir / "summary.json"));
  EXPECT_EQ(summary.at("status"), "check_failed");
  EXPECT_THAT(summary.at("message").get<std::string>(), HasSubstr("b + h"));
  const auto& entry = summary.at("sensitivities").at(0);
  EXPECT_EQ(entry.at("check").at("status"), "no_oscillation");
  EXPECT_EQ(entry.at("isrc").at("status"), "ok");
  EXPECT_TRUE(entry.contains("dT_dp"));
  EXPECT_EQ(output.files.back().filename(), "summary.json");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace nsprc
