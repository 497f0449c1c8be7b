// nsprc import-ode, run as a user would: the model file on stdout or written with -o, and bad
// input exiting with status 2 and the file, line and column.

#include <string>

#include "cli/cli_runner.h"

namespace nsprc {
namespace {

using cli_test::CliRun;
using cli_test::CliTest;
using cli_test::kExitBadInput;
using cli_test::ReadFile;
using cli_test::RunCli;
using cli_test::ShellQuote;
using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

std::string Fixture(const std::string& name) {
  return ShellQuote(std::string(NSPRC_ODE_DIR) + "/" + name);
}

TEST_F(CliTest, ImportOdePrintsTheModelFile) {
  const CliRun run = RunCli("import-ode " + Fixture("fhn.ode"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  // Only the model file: its notes are comments in it.
  EXPECT_THAT(run.output, StartsWith("# Imported from the XPPAUT file fhn.ode"));
  EXPECT_THAT(run.output,
              AllOf(HasSubstr("\nformat = \"nsprc-model 1\"\n"), HasSubstr("\nname = \"fhn\"\n"),
                    HasSubstr("\nt_end = 500\n"), HasSubstr("v' = v - v^3/3 - w + i0\n"),
                    HasSubstr("\nsurface = \"v + 1\"\ndirection = \"rising\"\n")));
  EXPECT_THAT(run.output, Not(HasSubstr("wrote")));
}

TEST_F(CliTest, ImportOdeWritesTheFileWithO) {
  const std::string printed = RunCli("import-ode " + Fixture("morris_lecar.ode")).output;
  const CliRun run =
      RunCli("import-ode " + Fixture("morris_lecar.ode") + " -o " + Quoted("sub/ml.toml"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, StartsWith("wrote " + (dir_ / "sub/ml.toml").string() + "\n"));
  EXPECT_THAT(run.output, HasSubstr("\nnote: "));
  EXPECT_THAT(run.output, HasSubstr("aux 'ica' is written as a definition"));
  EXPECT_EQ(ReadFile(dir_ / "sub/ml.toml"), printed);
}

TEST_F(CliTest, ImportOdeName) {
  CliRun run = RunCli("import-ode " + Fixture("relay.ode") + " --name relay-2");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("\nname = \"relay-2\"\n"));
  // The default comes from the file's name, made of the characters a name may have.
  std::ofstream(dir_ / "my model.v2.ode") << "x'=-x\n";
  run = RunCli("import-ode " + Quoted("my model.v2.ode"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("\nname = \"my_model_v2\"\n"));
  ExpectBadInput("import-ode " + Fixture("relay.ode") + " --name 'a b'", "invalid model name");
  // Given empty, it is refused, not read as the default.
  ExpectBadInput("import-ode " + Fixture("relay.ode") + " --name ''",
                 "--name needs a model name, got ''");
}

TEST_F(CliTest, ImportOdeBadInputExitsWith2) {
  const std::string path = std::string(NSPRC_ODE_DIR) + "/bad_time.ode";
  const CliRun run = RunCli("import-ode " + ShellQuote(path) + " -o " + Quoted("out.toml"));
  EXPECT_EQ(run.exit_code, kExitBadInput) << run.output;
  EXPECT_EQ(run.output, "nsprc: error: " + path +
                            ":3:21: time 't' is not supported: nsprc models are autonomous\n");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out.toml"));
  ExpectBadInput("import-ode " + Quoted("missing.ode"), "missing.ode cannot be read");
  ExpectBadInput("import-ode " + Quoted(""), "is a folder, not a file");
  ExpectBadInput("import-ode " + Fixture("fhn.ode") + " -o ''", "-o needs a file name");
  ExpectBadInput("import-ode", "file");
}

// -o writes a file: never over the .ode itself, a folder or a device; through a link to its file.
TEST_F(CliTest, ImportOdeWritesOnlyAFile) {
  std::ofstream(dir_ / "decay.ode") << "x'=-x\n";
  ExpectBadInput("import-ode " + Quoted("decay.ode") + " -o " + Quoted("decay.ode"),
                 "is the .ode file being imported");
  EXPECT_EQ(ReadFile(dir_ / "decay.ode"), "x'=-x\n");
  std::filesystem::create_directories(dir_ / "folder");
  ExpectBadInput("import-ode " + Quoted("decay.ode") + " -o " + Quoted("folder"),
                 "-o '" + (dir_ / "folder").string() + "' exists and is not a regular file");
  std::filesystem::create_symlink("model.toml", dir_ / "link.toml");
  const CliRun run = RunCli("import-ode " + Quoted("decay.ode") + " -o " + Quoted("link.toml"));
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(std::filesystem::is_symlink(dir_ / "link.toml"));
  EXPECT_THAT(ReadFile(dir_ / "model.toml"), HasSubstr("name = \"decay\""));
}

// What the converter passes but the loader refuses is refused at the import, not by a later
// check: here a global flag whose new value is not smooth.
TEST_F(CliTest, ImportOdeRefusesAConvertedModelThatDoesNotLoad) {
  std::ofstream(dir_ / "kick.ode") << "x'=1\nglobal 1 x-1 {x=abs(x)}\n";
  ExpectBadInput("import-ode " + Quoted("kick.ode") + " -o " + Quoted("kick.toml"),
                 "a new value must be a smooth function of the state");
  EXPECT_FALSE(std::filesystem::exists(dir_ / "kick.toml"));
}

// Such a refusal is placed in the .ode file, at the statement the converted line came from: it
// named a line of the converted text, which the user never sees.
TEST_F(CliTest, ImportOdeRefusalsOfTheConvertedModelNameTheOdeLine) {
  std::ofstream(dir_ / "gns.ode") << "x'=1\nglobal 1 heav(x-1)-0.5 {x=0}\ndone\n";
  ExpectBadInput("import-ode " + Quoted("gns.ode"),
                 "gns.ode:2:10: reset 'global_1': the guard must be a smooth function");
  std::ofstream(dir_ / "kick.ode") << "x'=1\n\nglobal 1 x-1 {x=abs(x)}\n";
  ExpectBadInput("import-ode " + Quoted("kick.ode"),
                 "kick.ode:3:15: reset 'global_1': a new value must be a smooth function");
}

// An .ode file given as the model is refused at once with how to convert it, not read as TOML or
// looked up as a built-in model's name; the conversion it gives then loads.
TEST_F(CliTest, AnOdeFileAsTheModelSaysHowToConvertIt) {
  std::ofstream(dir_ / "ml1.ode") << "x'=y\ny'=-x\ninit x=1\n";
  const std::string ode = (dir_ / "ml1.ode").string();
  const std::string advice = "'" + ode + "' is an XPPAUT file: convert it first with nsprc " +
                             "import-ode " + ode + " -o " + (dir_ / "ml1.toml").string();
  ExpectBadInput("iprc " + Quoted("ml1.ode"), advice);
  ExpectBadInput("cycle " + Quoted("ml1.ode"), advice);
  ExpectBadInput("check " + Quoted("ml1.ode"), advice);
  const CliRun run = RunCli("iprc " + Quoted("ml1.ode") + " --out " + Quoted("out"));
  EXPECT_EQ(run.output, "nsprc: error: " + advice + "\n");
  EXPECT_EQ(RunCli("import-ode " + Quoted("ml1.ode") + " -o " + Quoted("ml1.toml")).exit_code, 0);
  const CliRun check = RunCli("check " + Quoted("ml1.toml"));
  EXPECT_EQ(check.exit_code, 0) << check.output;
}

// A flat sum of thousands of terms is not nested: it converts, and the model file loads.
TEST_F(CliTest, ImportOdeConvertsALongFlatSum) {
  std::string sum = "x'=-x";
  for (int i = 0; i < 20000; ++i) sum += "+0*x";
  std::ofstream(dir_ / "flat.ode") << sum << "\n";
  const CliRun run = RunCli("import-ode " + Quoted("flat.ode") + " -o " + Quoted("flat.toml"));
  EXPECT_EQ(run.exit_code, 0) << run.output.substr(0, 400);
  EXPECT_THAT(ReadFile(dir_ / "flat.toml"), HasSubstr("x' = -x + 0*x + 0*x"));
}

TEST_F(CliTest, ImportOdeHelp) {
  const CliRun run = RunCli("import-ode --help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, AllOf(HasSubstr("XPPAUT"), HasSubstr("FILE.ode"), HasSubstr("-o"),
                                HasSubstr("--name"), HasSubstr("XPPAUT subset")));
  // Of the global flags only 'global 0' is refused: the help says so.
  EXPECT_THAT(run.output,
              AllOf(HasSubstr("'global 0' (resets both ways"), Not(HasSubstr("global flags"))));
  EXPECT_THAT(RunCli("--help").output, HasSubstr("import-ode"));
}

}  // namespace
}  // namespace nsprc
