// Model files on the command line: every analysis reads a file where it reads a model name, with
// --set and --params; `nsprc check` prints what the loader understood and exits 2 on an error at
// file:line:column; a name given for a file (and the reverse) is told apart; rerun reads the file
// again.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

#include "cli/cli_runner.h"

namespace nsprc {
namespace {

using namespace cli_test;
using ::testing::HasSubstr;

std::string SourceFile(const std::string& relative) {
  return ShellQuote(std::string(NSPRC_SOURCE_DIR) + "/" + relative);
}

const std::string kRelay = "examples/relay_oscillator/relay_oscillator.toml";

TEST_F(CliTest, AnalysesReadAModelFileWithSettings) {
  std::ofstream(dir_ / "p.json") << R"({"zeta": 0.3})";
  const CliRun run = RunCli("iprc " + SourceFile(kRelay) + " --params " + Quoted("p.json") +
                            " --set omega=2 --phases 20 --out " + Quoted("out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // The closed form 2 pi / (omega sqrt(1 - zeta^2)) at zeta = 0.3, omega = 2.
  EXPECT_THAT(run.output, HasSubstr("period: 3.29328"));
  const std::string summary = ReadFile(dir_ / "out" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("\"model_file\": "));
  EXPECT_THAT(summary, HasSubstr("relay_oscillator.toml"));
  const CliRun again = RunCli("rerun " + Quoted("out/summary.json") + " --out " + Quoted("again"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(ReadFile(dir_ / "again" / "iprc.csv"), ReadFile(dir_ / "out" / "iprc.csv"));
}

// The relay's period hardly depends on b (dT/dp 5e-9, p/T dT/dp 1e-9): the iSRC's forward dot
// product of far larger terms resolves it only to some 1e-5, so the report gives both numbers
// and that resolution, not "within 0.63 of the adjoint's".
TEST_F(CliTest, ADerivativeNearZeroIsComparedWithinItsResolution) {
  const CliRun run = RunCli("sensitivity " + SourceFile(kRelay) + " --param b");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("iSRC of b: forward dT/dp "));
  EXPECT_THAT(run.output, HasSubstr("(within the resolution "));
  EXPECT_THAT(run.output, ::testing::Not(HasSubstr("forward dT/dp within")));
}

// Linux paths are bytes; summary.json is UTF-8 text. A file name that is not UTF-8 ended the run,
// its work done, in an internal error (exit 3, nothing written): its bad bytes are written as
// U+FFFD.
TEST_F(CliTest, AFileNameThatIsNotUtf8IsRecordedReplaced) {
  std::ifstream in(std::string(NSPRC_SOURCE_DIR) + "/" + kRelay);
  std::ofstream(dir_ / "relay_\xff.toml") << in.rdbuf();
  const CliRun run = RunCli("iprc " + Quoted("relay_\xff.toml") + " --phases 10 --out " +
                            Quoted("out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = ReadFile(dir_ / "out" / "summary.json");
  EXPECT_THAT(summary, HasSubstr("relay_\xef\xbf\xbd.toml"));  // U+FFFD in UTF-8
}

// A state's own atol from the model file is in summary.json beside the options' accuracy.
TEST_F(CliTest, TheModelsOwnToleranceIsRecorded) {
  std::ifstream in(std::string(NSPRC_SOURCE_DIR) + "/" + kRelay);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t state = text.find("name = \"x\"");
  ASSERT_NE(state, std::string::npos);
  text.insert(state, "atol = 1e-13, ");
  std::ofstream(dir_ / "relay.toml") << text;
  const CliRun run = RunCli("cycle " + Quoted("relay.toml") + " --out " + Quoted("out"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(ReadFile(dir_ / "out" / "summary.json"),
              HasSubstr("\"state_atol\": {\n    \"x\": 1e-13\n  }"));
}

TEST_F(CliTest, CheckPrintsTheSurfacesAndTheirOrigins) {
  const CliRun run = RunCli("check " + SourceFile("models/sns_hip/sns_hip.toml"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("surfaces (8):"));
  EXPECT_THAT(run.output, HasSubstr("flexing  [jump, may slide] g = theta - theta_flx*"));
  EXPECT_THAT(run.output, HasSubstr("U1 = R  [kink] g = U1 - R"));
  EXPECT_THAT(run.output, HasSubstr("friction_sign  [jump, may slide] g = (friction: theta -> theta; omega -> omega)"));
  EXPECT_THAT(run.output, HasSubstr("phase zero: surface 8"));
  EXPECT_THAT(run.output, HasSubstr("is a valid model file"));
}

TEST_F(CliTest, CheckNamesTheErrorsPlace) {
  std::ofstream(dir_ / "bad.toml") << "format = \"nsprc-model 1\"\nname = \"bad\"\n"
                                      "state = [{ name = \"x\" }]\n[dynamics]\n"
                                      "equations = \"x' = -x + omgea\"\n[phase]\nsurface = \"x\"\n";
  const std::string file = (dir_ / "bad.toml").string();
  const CliRun run = RunCli("check " + ShellQuote(file));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_THAT(run.output, HasSubstr("nsprc: error: " + file + ":5:24: unknown name 'omgea'"));
  ExpectBadInput("cycle " + ShellQuote(file), file + ":5:24: unknown name 'omgea'");
}

// A wall or surface whose expression is not finite at the initial state (a division by zero)
// was reported as a violation of the wall.
TEST_F(CliTest, AWallOrSurfaceNotFiniteAtTheStartIsNamed) {
  const std::string model = "format = \"nsprc-model 1\"\nname = \"m\"\n"
                            "state = [{ name = \"x\", init = 1 }, { name = \"y\" }]\n";
  std::ofstream(dir_ / "wall.toml")
      << model << "[dynamics]\nequations = \"x' = y\\ny' = -x\"\n"
      << "[[walls]]\nname = \"w1\"\nc = \"1 - x/0\"\n[phase]\nsurface = \"x\"\n";
  ExpectBadInput("simulate " + Quoted("wall.toml"),
                 "wall 'w1': c is not finite at the initial state (-inf)");
  std::ofstream(dir_ / "surface.toml")
      << model << "[dynamics]\nequations = \"x' = y\\ny' = -x + heav(y/0)\"\n"
      << "[phase]\nsurface = \"x\"\n";
  ExpectBadInput("simulate " + Quoted("surface.toml"),
                 "surface 'y/0 = 0': g is not finite at the initial state (nan)");
}

// Finite at the default parameters and not with --set p=0: the integrator said "initial state
// must have 2 finite values", naming neither the state nor its place.
TEST_F(CliTest, AnInitialValueNotFiniteWithASettingIsNamed) {
  std::ofstream(dir_ / "initp.toml")
      << "format = \"nsprc-model 1\"\nname = \"initp\"\n"
         "state = [{ name = \"x\", init = \"1/p\" }, { name = \"y\" }]\n[parameters]\np = 1\n"
         "[dynamics]\nequations = \"x' = y\\ny' = -x\"\n[phase]\nsurface = \"x\"\n";
  ExpectBadInput("iprc " + Quoted("initp.toml") + " --set p=0",
                 "initp.toml:3:32: the initial value of 'x' is not finite with p = 0");
}

// The name is the default output folder's: 100 000 characters failed there, quoted in full.
TEST_F(CliTest, ALongModelNameIsRefusedAtLoad) {
  std::ofstream(dir_ / "long.toml") << "format = \"nsprc-model 1\"\nname = \""
                                    << std::string(100000, 'a')
                                    << "\"\nstate = [{ name = \"x\" }]\n[dynamics]\n"
                                       "equations = \"x' = -x\"\n[phase]\nsurface = \"x\"\n";
  const CliRun run = RunCli("cycle " + Quoted("long.toml"));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output.substr(0, 400);
  EXPECT_THAT(run.output,
              HasSubstr("long.toml:2:8: the name is 100000 characters long, at most 200"));
  EXPECT_LT(run.output.size(), 400u) << run.output.substr(0, 400);
}

TEST_F(CliTest, NamesAndFilesAreToldApart) {
  ExpectBadInput("check sns-hip", "check reads a model file (a path ending in .toml), got 'sns-hip'");
  ExpectBadInput("cycle sns-hip.toml",
                 "model file 'sns-hip.toml' does not exist ('sns-hip' is a built-in model: write "
                 "it without a path)");
  ExpectBadInput("cycle " + Quoted("nothing.toml"), "does not exist");
  std::filesystem::create_directories(dir_ / "folder.toml");
  ExpectBadInput("cycle " + Quoted("folder.toml"), "is a folder, not a file");
}

}  // namespace
}  // namespace nsprc
